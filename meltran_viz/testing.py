"""A harness for scripted planner tests: random staircases, a safety check of a walk, and a race of planners.

For a planner's own pytest suite (see examples/test_my_planner.py)::

    from meltran_viz import WalkParams, simulate
    from meltran_viz.testing import assert_safe_walk, race, random_staircase

    terrain = random_staircase(3)
    assert_safe_walk(simulate(terrain, WalkParams(planner="mypkg.mine:plan")), terrain)
    print(race(["paper", "mypkg.mine:plan"], n=20).to_markdown())

The checks read the true terrain, which the planner never sees: they judge
a walk from outside, as the paper's experiment does (§7).
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .errors import PlannerError
from .intervals import IntervalSet
from .lipm import Pattern, next_pattern
from .params import WalkParams
from .planning import load_planner
from .result import WalkResult
from .terrain import Edge, Terrain
from .walk import default_model, simulate

OVERHANG = 0.002  # [m] by default a sole may reach past a true edge by at most this (the walker tolerates 5 mm)
SMALL_STEP = 0.005  # [m] a sole may rest across a step lower than this (the walker's own landing rule)
HEIGHT_TOLERANCE = 0.005  # [m] believed foothold height vs the true tread height
STEP_TOLERANCE = 1e-6  # [m] on step lengths
LANDED = 1e-3  # [m] a swing sole this close to its target at the end of a fall has landed there


def random_staircase(
    seed: int,
    *,
    length: float = 3.0,
    tread: tuple[float, float] = (0.12, 0.30),
    rise: tuple[float, float] = (0.005, 0.03),
    ditch_probability: float = 0.0,
    ditch_width: tuple[float, float] = (0.02, 0.05),
) -> Terrain:
    """A seeded random staircase of about ``length`` [m]: treads of length in ``tread`` [m], each a step up
    or down of height in ``rise`` [m] from the one before, optionally ditches (``Terrain.random``)."""
    return Terrain.random(
        seed,
        length=length,
        tread=tread,
        step=rise,
        ditch_width=ditch_width,
        ditch_probability=ditch_probability,
        name=f"staircase-{seed}",
    )


def staircases(n: int, seed: int = 0, **ranges: object) -> list[Terrain]:
    """``n`` random staircases, seeds ``seed`` .. ``seed + n - 1`` (``ranges``: ``random_staircase``'s)."""
    return [random_staircase(seed + i, **ranges) for i in range(n)]  # type: ignore[arg-type]


def walk_problems(result: WalkResult, terrain: Terrain, *, overhang: float = OVERHANG) -> list[str]:
    """Everything unsafe about a walk, one line each (empty when it is safe; see ``assert_safe_walk``)."""
    p = result.params
    d = p.d if p.d is not None else default_model().d
    problems = [] if result.outcome in ("goal", "stopped") else [f"outcome {result.outcome}: {result.reason}"]
    footholds = result.log.footholds
    edges = _edges(terrain)
    for f in footholds[1:]:
        z_true = terrain.height_at(f.x)
        if z_true is None:
            problems.append(f"foothold {f.index} at x={f.x:.3f} m stands on no ground")
            continue
        if abs(z_true - f.z) > HEIGHT_TOLERANCE:
            problems.append(f"foothold {f.index} at x={f.x:.3f} m: believed z={f.z:.3f} m, true z={z_true:.3f} m")
        near = min(edges, key=lambda e: abs(e.x - f.x), default=None)
        if near is not None and abs(near.x - f.x) < d - overhang:
            past = (d - abs(near.x - f.x)) * 1000  # [mm]
            problems.append(f"foothold {f.index} at x={f.x:.3f} m: sole {past:.1f} mm past the {near.kind} edge")
    for a, b in zip(footholds, footholds[1:], strict=False):
        s = abs(b.x - a.x)
        if not p.s_min - STEP_TOLERANCE <= s <= p.s_max + STEP_TOLERANCE:
            problems.append(
                f"step {a.index}->{b.index} is {s:.3f} m, outside [s_min, s_max] = [{p.s_min}, {p.s_max}] m"
            )
        za, zb = terrain.height_at(a.x), terrain.height_at(b.x)
        if za is not None and zb is not None and abs(zb - za) > p.max_step_height + HEIGHT_TOLERANCE:
            problems.append(f"step {a.index}->{b.index} is {abs(zb - za) * 100:.1f} cm up or down")
    problems.extend(_pattern_problems(result))
    return problems


def _edges(terrain: Terrain) -> list[Edge]:
    """The true edges a sole must keep off: ditches, the ends, and steps of SMALL_STEP or more."""
    return [
        e for e in terrain.edges() if e.z_left is None or e.z_right is None or abs(e.z_left - e.z_right) >= SMALL_STEP
    ]


def paper_like(seed: int) -> WalkParams:
    """Paper-like model errors (§5.1, §7), drawn from ``seed``: pitch +-1 deg (corrected by eqs 7-8),
    mass +-5 %, y_c +-3 %, one push of at most 0.1 N s between 0.5 and 4 s."""
    rng = np.random.default_rng(seed)
    return WalkParams(
        pitch_error=math.radians(1.0),
        mass_error=float(rng.uniform(-0.05, 0.05)),
        y_c_error=float(rng.uniform(-0.03, 0.03)),
        push_time=float(rng.uniform(0.5, 4.0)),
        push_impulse=float(rng.uniform(0.0, 0.1)),
    )


def fatal_landing(result: WalkResult) -> float | None:
    """[m] x of the landing a fall came from, which the log does not keep as a foothold (the walker ends the walk
    at that touchdown, ``referee.landing_problem``); None when the walk did not end on a landing.

    The foot landed there when, at the last frame of a fall, the swing sole stands at the P1 committed in the
    last support phase (its decision's ``p1``; a stepping gait's P2 is the ``step_back`` decision's)."""
    log = result.log
    if result.outcome != "fell" or not log.footholds or not log.frames:
        return None
    support = log.footholds[-1]
    target = next((d.p1 for d in reversed(log.decisions) if d.phase == support.index and d.p1 is not None), None)
    if target is None:
        return None
    last = log.frames[-1]
    swing = last.right if support.foot == "left" else last.left
    return target if abs(swing[0] - target) <= LANDED else None


def landings(result: WalkResult) -> list[float]:
    """[m] x of every landing of the walk: the footholds after P0, then the fatal one of a fall (if any)."""
    xs = [f.x for f in result.log.footholds[1:]]
    fatal = fatal_landing(result)
    return xs if fatal is None else [*xs, fatal]


def edge_clearance(result: WalkResult, terrain: Terrain) -> float | None:
    """The smallest gap [m] between a sole (the model's half length d, as the referee's) and a true edge over
    every landing of the walk (``landings``: the footholds after P0 and the landing a fall came from;
    negative: the sole reached past the edge); None without such landings or edges. The one clearance the
    margin tests, ``race`` and benchmarks/reliability_walks.py use."""
    d = default_model().d
    edges = [e for e in _edges(terrain) if e.kind != "start"]
    gaps = [abs(e.x - x) - d for x in landings(result) for e in edges]
    return min(gaps) if gaps else None


def way_to_goal(terrain: Terrain, params: WalkParams, slack: float = 0.0) -> bool:
    """Whether any foothold sequence reaches the goal on the true ground, an upper bound for every planner.

    The landing area is M as a perfect sensor would give it (§5.2 with the margin of issue 12): every
    tread eroded by d + landing_margin (+ ``slack`` [m]) from its true edges (steps of any height, ditches,
    the ends).
    From the start, steps of length [s_min, s_max] forward, and back as a stepping gait does (§6.1),
    are taken until nothing new is reached; True if a foothold at or past the goal is.
    """
    r = (params.d if params.d is not None else default_model().d) + params.landing_margin + slack
    m = IntervalSet((a + r, b - r) for a, b, h in terrain.tread_bounds() if h is not None and b - a > 2 * r)
    reached = IntervalSet.of(terrain.start, terrain.start)
    for _ in range(10_000):
        forward = m & reached.reachable(params.s_min, params.s_max)
        grown = reached | forward | (m & forward.reachable(params.s_min, params.s_max, backward=True))
        if grown == reached:
            break
        reached = grown
    return any(b >= terrain.goal for _, b in reached)


def _pattern_problems(result: WalkResult) -> list[str]:
    """Fig 10: each foothold's pattern follows from the one before and the direction of the step after it."""
    f = result.log.footholds
    problems = [] if not f or f[0].pattern == "I" else [f"P0 has pattern {f[0].pattern}, not I (at rest)"]
    for i in range(1, len(f)):
        before = Pattern(f[i - 1].pattern)
        if i + 1 < len(f):
            allowed = {next_pattern(before, s2_forward=f[i + 1].x > f[i].x)}
        else:
            allowed = {next_pattern(before, s2_forward=True), next_pattern(before, s2_forward=False)}
            if result.outcome in ("goal", "stopped"):
                allowed &= {Pattern.I, Pattern.III}  # the robot rests on it: the CoM must turn there
        if Pattern(f[i].pattern) not in allowed:
            want = " or ".join(sorted(q.value for q in allowed)) or "none"
            problems.append(f"foothold {i}: pattern {f[i].pattern} after {before.value}; Fig 10 allows {want}")
    return problems


def assert_safe_walk(result: WalkResult, terrain: Terrain, *, overhang: float = OVERHANG) -> None:
    """Fail (``AssertionError`` listing every problem) unless the walk on ``terrain`` (the truth) was safe.

    Safe: the walk reached the goal or stopped (no fall, error or timeout);
    every foothold is on ground, at the height the robot believed, with its
    sole (half length d) past no true edge by more than ``overhang`` [m];
    every step is within [s_min, s_max] and max_step_height; the patterns
    follow Fig 10 and the last one, where the robot rests, is I or III.
    """
    problems = walk_problems(result, terrain, overhang=overhang)
    if problems:
        raise AssertionError(f"unsafe walk on {terrain.name or 'terrain'}: " + "; ".join(problems))


@dataclass(frozen=True)
class RaceRow:
    """One planner's results over the race's terrains."""

    planner: str
    walks: int
    goal: int
    stopped: int
    fell: int
    timeout: int
    error: int  # the planner raised, returned something else or took too long
    unsafe: int  # walks (of any outcome) that ``walk_problems`` finds something wrong with
    mean_time: float | None  # [s] simulated time to the goal, over the walks that reached it
    mean_footholds: float | None  # [-] footholds to the goal, over the walks that reached it
    mean_stepping: float | None  # [-] stepping gaits per walk, over the walks that ran (None: every one errored)
    min_clearance: float | None  # [m] smallest gap between a sole and a true edge over all walks
    cpu_time: float  # [s] CPU time of all its walks


@dataclass(frozen=True)
class RaceTable:
    """The rows of ``race``, one per planner, in the order given."""

    rows: tuple[RaceRow, ...]
    n: int  # terrains
    seed: int  # first terrain seed

    def row(self, planner: str) -> RaceRow:
        """The row of ``planner`` (KeyError if it did not race)."""
        for r in self.rows:
            if r.planner == planner:
                return r
        raise KeyError(planner)

    def to_markdown(self) -> str:
        """The table as Markdown (the README's race table)."""
        head = (
            "| planner | goal | stopped | fell | timeout | error | unsafe | mean time to goal [s] | mean footholds"
            " | stepping gaits per walk | min edge clearance [mm] |"
        )
        lines = [head, "|---" * 11 + "|"]
        for r in self.rows:
            t = "-" if r.mean_time is None else f"{r.mean_time:.2f}"
            k = "-" if r.mean_footholds is None else f"{r.mean_footholds:.1f}"
            counts = f"{r.goal} | {r.stopped} | {r.fell} | {r.timeout} | {r.error} | {r.unsafe}"
            c = "-" if r.min_clearance is None else f"{r.min_clearance * 1000:.1f}"
            g = "-" if r.mean_stepping is None else f"{r.mean_stepping:.2f}"
            lines.append(f"| {r.planner} | {counts} | {t} | {k} | {g} | {c} |")
        return "\n".join(lines)

    __str__ = to_markdown


def _mean(values: Sequence[float]) -> float | None:
    return sum(values) / len(values) if values else None


def race(
    planners: Sequence[str],
    n: int,
    seed: int = 0,
    params: WalkParams | None = None,
    **ranges: object,
) -> RaceTable:
    """Walk each planner over the same ``n`` random staircases (``staircases(n, seed, **ranges)``).

    ``params`` (default ``WalkParams()``) apply to every walk with its
    ``planner`` replaced. A planner that cannot even be loaded raises
    ``PlannerError``; one that fails during a walk counts as an ``error``.
    """
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ValueError(f"race: n must be a whole number >= 1, got {n!r}")
    base = params or WalkParams()
    terrains = staircases(n, seed, **ranges)
    rows = []
    for name in planners:
        load_planner(name)  # a planner that cannot be loaded raises here, before any walk
        counts = {"goal": 0, "stopped": 0, "fell": 0, "timeout": 0, "error": 0}
        times, steps, unsafe, stepping, gaps = [], [], 0, 0, []
        start = time.process_time()
        for i, terrain in enumerate(terrains):
            try:
                result = simulate(terrain, base.replace(planner=name), seed=seed + i)
            except PlannerError:
                counts["error"] += 1
                continue
            counts[result.outcome] = counts.get(result.outcome, 0) + 1
            unsafe += bool(walk_problems(result, terrain))
            stepping += result.stepping_gait_uses
            gap = edge_clearance(result, terrain)
            gaps += [] if gap is None else [gap]
            if result.outcome == "goal":
                times.append(result.sim_time)
                steps.append(len(result.log.footholds))
        cpu = time.process_time() - start
        rows.append(
            RaceRow(
                name,
                n,
                unsafe=unsafe,
                mean_time=_mean(times),
                mean_footholds=_mean(steps),
                mean_stepping=stepping / (n - counts["error"]) if counts["error"] < n else None,
                min_clearance=min(gaps, default=None),
                cpu_time=cpu,
                **counts,
            )
        )
    return RaceTable(tuple(rows), n, seed)


__all__ = [
    "paper_like",
    "RaceRow",
    "RaceTable",
    "assert_safe_walk",
    "edge_clearance",
    "fatal_landing",
    "landings",
    "way_to_goal",
    "race",
    "random_staircase",
    "staircases",
    "walk_problems",
]
