"""Foothold selection (§6.3, Fig 9) and the safe walking condition (§6.1).

The planner sees only the landing-area map M (what the sensor has scanned);
it never reads the true terrain. Positions are world x in [m].
"""

from __future__ import annotations

from dataclasses import dataclass

from .intervals import IntervalSet
from .params import WalkParams

# Slack on the step-length bounds [m], so that rounding never empties a one-point landing area.
# Step (1) gets more slack than (2)-(4), so that a P2 chosen now is still in S1 when planning from P1.
_EPS = 1e-9
_EPS_FIRST = 1e-8


@dataclass(frozen=True)
class Selection:
    """Footholds one and two steps ahead of P, as §6.3 finds them."""

    p1: float | None  # [m] P1, or None when no way on was found
    p2: float | None  # [m] P2 (behind P1 in a stepping gait)
    s1: IntervalSet  # S1: landing area one step ahead
    s2: IntervalSet  # S2, or S3 in a stepping gait
    stepping: bool  # s2 < 0: the stepping gait of §6.1 / Fig 8


def select_footholds(p: float, m: IntervalSet, limits: WalkParams) -> Selection:
    """Steps (1)-(5), and (2)'-(5)' when no foothold two steps ahead exists (§6.3).

    Returns ``p1 = None`` when neither a two-step plan nor a stepping gait is
    possible from ``p`` on ``m``.
    """
    lo, hi, s_d = limits.s_min - _EPS, limits.s_max + _EPS, limits.s_d
    s1 = m & IntervalSet.of(p + limits.s_min - _EPS_FIRST, p + limits.s_max + _EPS_FIRST)  # (1)
    s2 = m & s1.reachable(lo, hi)  # (2)
    if s2:
        p2 = s2.closest(p + 2 * s_d)  # (3)
        assert p2 is not None
        s1_back = s1 & IntervalSet.of(p2 - hi - _EPS, p2 - lo + _EPS)  # (4)
        return Selection(s1_back.closest(p + s_d), p2, s1, s2, stepping=False)  # (5)
    s3 = m & s1.reachable(lo, hi, backward=True)  # (2)'
    p2 = s3.closest(p + limits.s_step)  # (3)'
    if p2 is None:
        return Selection(None, None, s1, s3, stepping=True)
    s1_fwd = s1 & IntervalSet.of(p2 + lo - _EPS, p2 + hi + _EPS)  # (4)'
    return Selection(s1_fwd.closest(p + s_d), p2, s1, s3, stepping=True)  # (5)'


@dataclass(frozen=True)
class Plan:
    """What the robot does next, with the reason shown to the user."""

    kind: str  # "walk", "stepping", "stop" (last step on p1), "goal" (last step on p1), "rest" (rest on p), "fall"
    p1: float | None  # [m]
    p2: float | None  # [m]
    selection: Selection
    reason: str


def decide(
    p: float,
    m: IntervalSet,
    limits: WalkParams,
    *,
    goal: float,
    turning: bool,
    stepping_in_row: int,
    max_stepping: int,
) -> Plan:
    """The safe walking condition of §6.1 on top of ``select_footholds``.

    Footholds two steps ahead must exist; otherwise the stepping gait, and when
    that is impossible too (or has been tried ``max_stepping`` times in a row),
    a safe stop: at a turning point (``turning``: patterns I/III, speed zero)
    the robot rests where it is; while passing over the foot it takes one last
    step into S1 with pattern III.
    """
    sel = select_footholds(p, m, limits)
    if p >= goal and turning:
        return Plan("rest", None, None, sel, f"foothold at x={p:.3f} m is past the goal: come to rest")
    if sel.p1 is not None and sel.p1 >= goal:
        return Plan("goal", sel.p1, None, sel, f"P1 = {sel.p1:.3f} m reaches the goal: last step, pattern III")
    if sel.p1 is not None and not sel.stepping:
        return Plan(
            "walk",
            sel.p1,
            sel.p2,
            sel,
            f"footholds two steps ahead: P1 = {sel.p1:.3f} m, P2 = {sel.p2:.3f} m",
        )
    if sel.p1 is not None and stepping_in_row < max_stepping:
        return Plan(
            "stepping",
            sel.p1,
            sel.p2,
            sel,
            f"no foothold two steps ahead: stepping gait, P1 = {sel.p1:.3f} m then back to P2 = {sel.p2:.3f} m",
        )
    why = (
        f"marking time: {stepping_in_row} stepping gaits gained no ground"
        if sel.p1 is not None
        else "no foothold two steps ahead and no stepping gait"
    )
    if turning:
        return Plan("rest", None, None, sel, f"{why}: stop safely here at x={p:.3f} m")
    last = sel.s1.closest(p + limits.s_d)
    if last is None:
        return Plan("fall", None, None, sel, f"{why}, and no foothold one step ahead")
    return Plan("stop", last, None, sel, f"{why}: last step to {last:.3f} m, pattern III, then rest")
