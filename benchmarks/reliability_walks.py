"""Reliability of walks: goal / stopped / fell per condition on N random staircases (issue 12).

For each condition (nominal, paper-like model errors, range noise, dropouts,
pushes) the robot walks ``Terrain.random(seed)`` for seeds 0..N-1 and the
table counts the outcomes (``--first K``: seeds K..K+N-1, staircases the
rules were not tuned on), the falls by cause (a planning decision, or the
physics: a push or model error the PID could not reject) and the closest any
sole came to a true edge of the terrain (negative: it overhung the edge).
A stop is counted apart when the true ground had a way to the goal
(``testing.way_to_goal``: treads eroded by d + landing_margin + 1 mm, steps
in [s_min, s_max], stepping back allowed): there the planner gave up or the
sensing cost the way; elsewhere no planner could have gone on.

    python -m benchmarks.reliability_walks [--n 200] [--first 0] [--jobs 2]   (from the checkout root)

Prints a Markdown table, then the CPU and wall time it took.
"""

from __future__ import annotations

import argparse
import math
import time
from collections import Counter
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass

import numpy as np

from meltran_viz import testing
from meltran_viz.params import WalkParams
from meltran_viz.terrain import Terrain
from meltran_viz.walk import simulate


def paper_like(seed: int) -> WalkParams:
    """The harness's paper-like errors, drawn apart from the terrain's seed."""
    return testing.paper_like(10_000 + seed)


def pushed(seed: int) -> WalkParams:
    """A push of 0.2-1.2 N s at a random time (the larger ones exceed what the PID rejects)."""
    rng = np.random.default_rng(20_000 + seed)
    return WalkParams(push_time=float(rng.uniform(0.5, 4.0)), push_impulse=float(rng.uniform(0.2, 1.2)))


CONDITIONS: dict[str, Callable[[int], WalkParams]] = {
    "nominal": lambda seed: WalkParams(),
    "paper-like errors": paper_like,
    "noise 1 mm": lambda seed: WalkParams(sensor_noise=0.001),
    "noise 1.5 mm": lambda seed: WalkParams(sensor_noise=0.0015),
    "noise 2 mm": lambda seed: WalkParams(sensor_noise=0.002),
    "dropout 10 %": lambda seed: WalkParams(sensor_dropout=0.10),
    "dropout 20 %": lambda seed: WalkParams(sensor_dropout=0.20),
    "noise 2 mm + dropout 20 %": lambda seed: WalkParams(sensor_noise=0.002, sensor_dropout=0.20),
    "pushes 0.2-1.2 N s": pushed,
}

BEAM_RADIUS = 0.001  # [m] a sensed edge may lie this far off (sensor.py's 2 mm beam): the way-to-goal check's slack
PHYSICS_FALLS = ("centre of mass left its reference", "leg cannot reach")


def fall_cause(reason: str) -> str:
    """'physics' for a fall the plant caused (CoM lost, legs out of reach), else 'planning'."""
    return "physics" if any(key in reason for key in PHYSICS_FALLS) else "planning"


@dataclass(frozen=True)
class Walk:
    """One walk's outcome, its fall cause ('' unless it fell), its reason, its edge clearance [m] and
    whether the true ground has a way to the goal."""

    outcome: str
    cause: str
    reason: str
    clearance: float  # [m]
    way: bool  # a foothold sequence to the goal exists on the true ground (testing.way_to_goal)


def walk(condition: str, seed: int) -> Walk:
    """Walk random staircase ``seed`` under ``condition``."""
    terrain = Terrain.random(seed)
    params = CONDITIONS[condition](seed)
    r = simulate(terrain, params, seed=seed)
    cause = fall_cause(r.reason) if r.outcome == "fell" else ""
    gap = testing.edge_clearance(r, terrain)
    way = testing.way_to_goal(terrain, params, slack=BEAM_RADIUS)
    return Walk(r.outcome, cause, r.reason, math.inf if gap is None else gap, way)


def _walk_args(args: tuple[str, int]) -> Walk:
    return walk(*args)


def run(conditions: list[str], n: int, jobs: int, first: int = 0) -> dict[str, list[Walk]]:
    """Every condition on seeds first..first+n-1, over ``jobs`` processes."""
    tasks = [(c, seed) for c in conditions for seed in range(first, first + n)]
    if jobs <= 1:
        walks = [_walk_args(t) for t in tasks]
    else:
        with ProcessPoolExecutor(jobs) as pool:
            walks = list(pool.map(_walk_args, tasks, chunksize=8))
    out: dict[str, list[Walk]] = {c: [] for c in conditions}
    for (c, _), w in zip(tasks, walks, strict=True):
        out[c].append(w)
    return out


def table(results: dict[str, list[Walk]]) -> str:
    """The Markdown table of outcomes per condition."""
    rows = [
        "| condition | walks | goal | stopped (with a way on the true ground) | fell (planning / physics) "
        "| closest sole to an edge |",
        "|---|---|---|---|---|---|",
    ]
    for condition, walks in results.items():
        outcomes = Counter(w.outcome for w in walks)
        causes = Counter(w.cause for w in walks if w.cause)
        closest = min(w.clearance for w in walks)
        way = sum(w.way for w in walks if w.outcome == "stopped")
        rows.append(
            f"| {condition} | {len(walks)} | {outcomes['goal']} | {outcomes['stopped']} ({way}) | "
            f"{outcomes['fell']} ({causes['planning']} / {causes['physics']}) | {closest * 1000:.1f} mm |"
        )
    return "\n".join(rows)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=200, help="random staircases per condition")
    parser.add_argument("--first", type=int, default=0, help="the first staircase's seed (a held-out set: 200)")
    parser.add_argument("--jobs", type=int, default=2, help="worker processes")
    parser.add_argument("--only", action="append", choices=list(CONDITIONS), help="run only these conditions")
    parser.add_argument("--reasons", action="store_true", help="also print every planning fall's reason")
    args = parser.parse_args()
    wall, cpu = time.perf_counter(), time.process_time()
    if not 0 <= args.first <= 10_000 - args.n:  # paper-like errors and pushes draw from 10,000 + seed on
        parser.error("--first must be in [0, 10000 - N]")
    results = run(args.only or list(CONDITIONS), args.n, args.jobs, args.first)
    print(table(results))
    if args.reasons:
        for condition, walks in results.items():
            for seed, w in enumerate(walks, start=args.first):
                if w.cause == "planning" or w.clearance < 0.005:
                    print(f"{condition} seed {seed}: {w.outcome} {w.clearance * 1000:.1f} mm: {w.reason}")
    print(
        f"\n{args.n} staircases (seeds {args.first}..{args.first + args.n - 1}) x {len(results)} conditions: "
        f"wall {time.perf_counter() - wall:.1f} s, "
        f"CPU of the parent {time.process_time() - cpu:.1f} s, {args.jobs} processes"
    )


if __name__ == "__main__":
    main()
