"""The built-in planner ``longest_step``: the farthest safe P1 and P2 within the step limits.

Where §6.3 aims every step at the default length s_d (steps (3) and (5)),
this planner takes the longest two-step plan M allows: P2 as far ahead as
possible, then P1 as far ahead as P2 lets it, each at least ``MARGIN`` inside
the ends of M and within max_step_height of the foothold before. Without a
two-step plan it falls back on the paper (stepping gait, safe stop, rest).

Better: fewer footholds, less time to the goal and fewer stepping gaits (a
far P2 often clears a short tread the paper would step back from); see the
race table in README.md. Worse: every step sits near s_max, so the CoM moves
faster at each exchange (eqs 4-5: peak 0.57 against 0.53 m/s on the paper's
stairs) and no step is left to lengthen after a push or a re-plan; and it
has no rule of its own where no two-step plan exists (it defers to §6.1).
"""

from __future__ import annotations

from .intervals import IntervalSet
from .planner import paper
from .planning import HEIGHT_SLACK, Plan, View

MARGIN = 0.005  # [m] footholds stay this far inside the ends of M (beyond eq 12's d)
GRID = 0.002  # [m] spacing of the P1 candidates tried


def longest_step(view: View) -> Plan:
    """The longest safe two-step plan on M (see the module docstring); else ``paper(view)``."""
    p = view.params
    if view.x >= view.goal and view.turning:
        return paper(view)
    m = view.m.erode(MARGIN)
    s1 = m & IntervalSet.of(view.x + p.s_min, view.x + p.s_max)
    best: tuple[float, float] | None = None
    for p1 in _candidates(s1, view.x + p.s_max):
        z1 = _safe_height(view, p1, view.z)
        if z1 is None:
            continue
        if p1 >= view.goal:
            return Plan("goal", p1, None, f"longest step: P1 = {p1:.3f} m reaches the goal", s1=s1.intervals)
        p2 = _farthest(m & IntervalSet.of(p1 + p.s_min, p1 + p.s_max), view, z1)
        if p2 is not None and (best is None or p2 > best[1] + 1e-9):
            best = (p1, p2)
    if best is None:
        fallback = paper(view)
        return Plan(fallback.kind, fallback.p1, fallback.p2, f"no long step: {fallback.reason}", s1=fallback.s1)
    p1, p2 = best
    reason = f"longest safe steps: P1 = {p1:.3f} m ({p1 - view.x:.3f} m), P2 = {p2:.3f} m ({p2 - p1:.3f} m)"
    return Plan("walk", p1, p2, reason, s1=s1.intervals, s2=(m & IntervalSet.of(p1 + p.s_min, p1 + p.s_max)).intervals)


def _candidates(s: IntervalSet, start: float) -> list[float]:
    """Points of ``s`` every GRID from ``start`` down, plus each interval's upper end [m]."""
    points = {b for _, b in s}
    x = start
    while s and x >= s.intervals[0][0]:
        if s.contains(x):
            points.add(x)
        x -= GRID
    return sorted(points, reverse=True)


def _farthest(s: IntervalSet, view: View, z_from: float) -> float | None:
    """The farthest point [m] of ``s`` (on a GRID) whose sensed height is safe from ``z_from``."""
    for x in _candidates(s, s.intervals[-1][1] if s else 0.0):
        if _safe_height(view, x, z_from) is not None:
            return x
    return None


def _safe_height(view: View, x: float, z_from: float) -> float | None:
    """The sensed height at x [m] if it is within max_step_height (with half the referee's slack) of z_from."""
    z = view.height_at(x)
    if z is None or abs(z - z_from) > view.params.max_step_height + HEIGHT_SLACK / 2:
        return None
    return z
