"""Interval sets: meltran_viz.intervals.IntervalSet against the ``portion`` library.

Times the operations the foothold planner of §6.3 runs on the landing-area map
(~10 intervals): the reachable area (a Minkowski sum), the product
(intersection), removing inhibited areas (difference), the closest point, and
one whole two-step plan (steps (1)-(5) of §6.3). Prints ops/s for both and the
ratio. ``portion`` has no Minkowski sum or closest point, so those are written
here over its atomic intervals, the way a caller would have to.

    python -m benchmarks.bench_intervals [--n-intervals 10] [--seconds 0.3]   (from the checkout root)
"""

from __future__ import annotations

import argparse
import random
import timeit
from collections.abc import Callable

import portion as P

from meltran_viz.intervals import IntervalSet

S_MIN, S_MAX, S_D = 0.10, 0.16, 0.12  # [m] Table 2


def random_pairs(rng: random.Random, n: int, span: float = 3.0) -> list[tuple[float, float]]:
    """n disjoint intervals over [0, span] [m]."""
    cuts = sorted(rng.uniform(0.0, span) for _ in range(2 * n))
    return [(cuts[2 * i], cuts[2 * i + 1]) for i in range(n)]


def landing_map_pairs(rng: random.Random, n: int) -> list[tuple[float, float]]:
    """A landing-area map of n treads 0.10-0.40 m long, each losing d = 0.04 m at both edges."""
    pairs, x = [], 0.0
    for _ in range(n):
        length = rng.uniform(0.10, 0.40)
        pairs.append((x + 0.04, x + length - 0.04))
        x += length
    return pairs


def to_portion(pairs: list[tuple[float, float]]) -> P.Interval:
    return P.Interval(*[P.closed(a, b) for a, b in pairs])


def p_minkowski(x: P.Interval, lo: float, hi: float) -> P.Interval:
    return P.Interval(*[P.closed(i.lower + lo, i.upper + hi) for i in x if not i.empty])


def p_closest(x: P.Interval, target: float) -> float | None:
    best, best_dist = None, float("inf")
    for i in x:
        if i.empty:
            continue
        point = min(max(target, i.lower), i.upper)
        if abs(point - target) < best_dist:
            best, best_dist = point, abs(point - target)
    return best


def plan_ours(m: IntervalSet, p: float) -> tuple[float | None, float | None]:
    s1 = m & IntervalSet.of(p, p).reachable(S_MIN, S_MAX)
    s2 = m & s1.reachable(S_MIN, S_MAX)
    p2 = s2.closest(p + 2 * S_D)
    if p2 is None:
        return None, None
    s1b = s1 & IntervalSet.of(p2, p2).reachable(S_MIN, S_MAX, backward=True)
    return s1b.closest(p + S_D), p2


def plan_portion(m: P.Interval, p: float) -> tuple[float | None, float | None]:
    s1 = m & P.closed(p + S_MIN, p + S_MAX)
    s2 = m & p_minkowski(s1, S_MIN, S_MAX)
    p2 = p_closest(s2, p + 2 * S_D)
    if p2 is None:
        return None, None
    s1b = s1 & P.closed(p2 - S_MAX, p2 - S_MIN)
    return p_closest(s1b, p + S_D), p2


def rate(fn: Callable[[], object], seconds: float) -> float:
    """Calls per second of ``fn``, measured over about ``seconds``."""
    timer = timeit.Timer(fn)
    number, elapsed = timer.autorange()
    reps = max(1, int(seconds / max(elapsed, 1e-9)))
    best = min(timer.repeat(repeat=3, number=number * reps))
    return number * reps / best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    parser.add_argument("--n-intervals", type=int, default=10)
    parser.add_argument("--seconds", type=float, default=0.3)
    args = parser.parse_args()

    rng = random.Random(0)
    pa, pb = random_pairs(rng, args.n_intervals), random_pairs(rng, args.n_intervals)
    xa, xb = IntervalSet(pa), IntervalSet(pb)
    ya, yb = to_portion(pa), to_portion(pb)
    assert xa.to_list() == [[i.lower, i.upper] for i in ya]
    pm = landing_map_pairs(rng, args.n_intervals)
    xm, ym = IntervalSet(pm), to_portion(pm)
    p0 = pm[0][0]  # [m] current foothold at the start of the first landing area
    assert plan_ours(xm, p0) == plan_portion(ym, p0) != (None, None)

    cases: list[tuple[str, Callable[[], object], Callable[[], object]]] = [
        ("reachable", lambda: xa.reachable(S_MIN, S_MAX), lambda: p_minkowski(ya, S_MIN, S_MAX)),
        (
            "reachable backward",
            lambda: xa.reachable(S_MIN, S_MAX, backward=True),
            lambda: p_minkowski(ya, -S_MAX, -S_MIN),
        ),
        ("intersection", lambda: xa & xb, lambda: ya & yb),
        ("difference", lambda: xa - xb, lambda: ya - yb),
        ("union", lambda: xa | xb, lambda: ya | yb),
        ("closest", lambda: xa.closest(1.234), lambda: p_closest(ya, 1.234)),
        ("two-step plan (§6.3)", lambda: plan_ours(xm, p0), lambda: plan_portion(ym, p0)),
    ]
    print(f"{args.n_intervals} intervals per set")
    print(f"{'operation':<24}{'IntervalSet ops/s':>20}{'portion ops/s':>16}{'ratio':>9}")
    for name, ours, theirs in cases:
        r_ours, r_theirs = rate(ours, args.seconds), rate(theirs, args.seconds)
        print(f"{name:<24}{r_ours:>20,.0f}{r_theirs:>16,.0f}{r_ours / r_theirs:>8.1f}x")


if __name__ == "__main__":
    main()
