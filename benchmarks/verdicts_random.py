"""The full-body verdict on random terrains: how many walks Meltran II could really have done (README "Physics").

For seeds FIRST..FIRST+N-1 the robot walks ``Terrain.random(seed)`` with the
default parameters (point-mass plant); the script reads each walk's verdict
(``WalkResult.dynamics``: ZMP in the sole, F_z > 0, friction within mu, joint
torques and speeds, swing clearance) and prints the counts: feasible or not,
by the kind of the first violation, by outcome, and the seeds of each kind;
then the CPU and wall time per walk (median and range) and in all.

    python benchmarks/verdicts_random.py [--n 30] [--first 0] [--plant point_mass]
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections import Counter, defaultdict

from meltran_viz.params import WalkParams
from meltran_viz.terrain import Terrain
from meltran_viz.walk import simulate


def verdict_of(seed: int, params: WalkParams) -> tuple[str, str, str]:
    """(outcome, 'feasible' or the first violation's kind, its detail) of the walk on Terrain.random(seed)."""
    result = simulate(Terrain.random(seed), params, seed=seed)
    verdict = result.dynamics
    if verdict is None:
        return result.outcome, "no verdict", ""
    first = verdict.first_violation
    if first is None:
        return result.outcome, "feasible", ""
    return result.outcome, first.kind, f"t={first.t:.3f} s: {first.detail}"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--n", type=int, default=30, help="terrains (seeds)")
    ap.add_argument("--first", type=int, default=0, help="first seed")
    ap.add_argument("--plant", default="point_mass", help="point_mass or multibody")
    args = ap.parse_args()
    params = WalkParams(plant=args.plant)
    kinds: Counter[str] = Counter()
    outcomes: Counter[str] = Counter()
    seeds: dict[str, list[int]] = defaultdict(list)
    cpu, wall = [], []
    for seed in range(args.first, args.first + args.n):
        c0, w0 = time.process_time(), time.perf_counter()
        outcome, kind, detail = verdict_of(seed, params)
        cpu.append(time.process_time() - c0)
        wall.append(time.perf_counter() - w0)
        kinds[kind] += 1
        outcomes[outcome] += 1
        seeds[kind].append(seed)
        print(f"seed {seed:3d}: {outcome:8s} {kind}{'  ' + detail if detail else ''}")
    n = args.n
    print(f"\nTerrain.random(seed) for seeds {args.first}..{args.first + n - 1}, default parameters, {args.plant}:")
    print(f"  feasible {kinds['feasible']} of {n}; not feasible {n - kinds['feasible']} of {n}")
    for kind, count in kinds.most_common():
        if kind != "feasible":
            print(f"  first violation {kind}: {count} (seeds {', '.join(map(str, seeds[kind]))})")
    print("  outcomes: " + ", ".join(f"{k} {v}" for k, v in outcomes.most_common()))
    for what, xs in (("CPU", cpu), ("wall", wall)):
        print(
            f"  {what} per walk (walk + verdict): median {statistics.median(xs):.3f} s"
            f" [{min(xs):.3f}, {max(xs):.3f}], total {sum(xs):.1f} s"
        )


if __name__ == "__main__":
    main()
