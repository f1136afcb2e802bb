"""Foothold selection (§6.3, Fig 9) and the safe walking condition (§6.1): the built-in planner ``paper``.

The planner sees only the landing-area map M (what the sensor has scanned);
it never reads the true terrain. Positions are world x in [m].
"""

from __future__ import annotations

from dataclasses import dataclass

from . import native
from .intervals import IntervalSet, clip, closest_point, intersect, merge_sorted
from .params import WalkParams
from .planning import Plan, View
from .records import maker

# Slack on the step-length bounds [m], so that rounding never empties a one-point landing area.
# Step (1) gets more slack than (2)-(4), so that a P2 chosen now is still in S1 when planning from P1.
_EPS = 1e-9
_EPS_FIRST = 1e-8
# Sensed step heights may exceed max_step_height by this [m] (sensing error). P1 gets twice the slack P2 gets,
# so that a P2 accepted now is not refused as the next P1 when more samples have moved its sensed height a little.
_HEIGHT_SLACK = 0.002
_K = native.load("loop")  # the compiled selection (meltran_viz/_c/loop.c), or None: ``select_footholds`` below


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
    possible from ``p`` on ``m``. The sets are M's plain interval tuples: each
    product with one step's window is a ``clip``, with a reachable area an
    ``intersect`` (the numbers ``IntervalSet``'s ``&``, ``reachable`` and
    ``closest`` give, tests/test_planner.py).
    """
    xs = m.intervals
    if _K is not None:  # the same numbers (loop.c's ``select`` mirrors the lines below)
        p1, p2, s1k, s2k, stepping = _K.select(
            xs, p, limits.s_min, limits.s_max, limits.s_d, limits.s_step, _EPS, _EPS_FIRST
        )
        return _new_selection(p1, p2, _wrap(s1k), _wrap(s2k), stepping)
    lo, hi, s_d = limits.s_min - _EPS, limits.s_max + _EPS, limits.s_d
    s1 = clip(xs, p + limits.s_min - _EPS_FIRST, p + limits.s_max + _EPS_FIRST)  # (1)
    s2 = intersect(xs, merge_sorted([(a + lo, b + hi) for a, b in s1]))  # (2): M & S1's reachable area
    if s2:
        p2 = closest_point(s2, p + 2 * s_d)  # (3)
        assert p2 is not None
        s1_back = clip(s1, p2 - hi - _EPS, p2 - lo + _EPS)  # (4)
        return _new_selection(closest_point(s1_back, p + s_d), p2, _wrap(s1), _wrap(s2), False)  # (5)
    s3 = intersect(xs, merge_sorted([(a + -hi, b + -lo) for a, b in s1]))  # (2)': the area reachable backward
    p2 = closest_point(s3, p + limits.s_step)  # (3)'
    if p2 is None:
        return _new_selection(None, None, _wrap(s1), _wrap(s3), True)
    s1_fwd = clip(s1, p2 + lo - _EPS, p2 + hi + _EPS)  # (4)'
    return _new_selection(closest_point(s1_fwd, p + s_d), p2, _wrap(s1), _wrap(s3), True)  # (5)'


_wrap = IntervalSet._normalised  # sorted disjoint intervals as an IntervalSet (no checks)


@dataclass(frozen=True)
class Choice:
    """What §6.1 and §6.3 choose next, with the reason shown to the user."""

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
) -> Choice:
    """The safe walking condition of §6.1 on top of ``select_footholds``.

    Footholds two steps ahead must exist; otherwise the stepping gait, and when
    that is impossible too (or has been tried ``max_stepping`` times in a row),
    a safe stop: at a turning point (``turning``: patterns I/III, speed zero)
    the robot rests where it is; while passing over the foot it takes one last
    step into S1 with pattern III.
    """
    sel = select_footholds(p, m, limits)
    if p >= goal and turning:
        return _new_choice("rest", None, None, sel, f"foothold at x={p:.3f} m is past the goal: come to rest")
    if sel.p1 is not None and sel.p1 >= goal:
        return _new_choice("goal", sel.p1, None, sel, f"P1 = {sel.p1:.3f} m reaches the goal: last step, pattern III")
    if sel.p1 is not None and not sel.stepping:
        return _new_choice(
            "walk",
            sel.p1,
            sel.p2,
            sel,
            f"footholds two steps ahead: P1 = {sel.p1:.3f} m, P2 = {sel.p2:.3f} m",
        )
    if sel.p1 is not None and stepping_in_row < max_stepping:
        return _new_choice(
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
        return _new_choice("rest", None, None, sel, f"{why}: stop safely here at x={p:.3f} m")
    last = sel.s1.closest(p + limits.s_d)
    if last is None:
        return _new_choice("fall", None, None, sel, f"{why}, and no foothold one step ahead")
    return _new_choice("stop", last, None, sel, f"{why}: last step to {last:.3f} m, pattern III, then rest")


_new_selection = maker(Selection, positional=True)  # Selection(...) without the frozen __init__ (records.py)
_new_choice = maker(Choice, positional=True)  # Choice(...) without the frozen __init__ (records.py)


def paper(view: View) -> Plan:
    """The paper's planner (§6.1, §6.3) on what ``view`` knows, as a ``meltran_viz.planning`` planner.

    ``decide`` on M, leaving out the landing areas the legs cannot step onto
    (a sensed height more than max_step_height above or below the foothold
    before), one at a time, until the plan is within the limit. Where §6.1
    finds no foothold even one step ahead while the CoM passes over the foot,
    it asks to rest: the robot cannot, and falls.
    """
    p = view.params
    m = _near(view.m, view.x, p)
    left_out = 0
    while True:
        choice = decide(
            view.x,
            m,
            p,
            goal=view.goal,
            turning=view.turning,
            stepping_in_row=view.stepping_in_row,
            max_stepping=p.max_stepping_cycles,
        )
        steep = _too_steep(view, choice)
        if steep is None:
            break
        left_out += 1
        m = IntervalSet(i for i in m if not i[0] <= steep <= i[1])
    reason = choice.reason
    if left_out:
        reason += f" ({left_out} landing area(s) left out: more than {p.max_step_height * 100:.1f} cm up or down)"
    kind = "rest" if choice.kind == "fall" else choice.kind
    sel = choice.selection
    return Plan(kind, choice.p1, choice.p2, reason, s1=sel.s1.intervals, s2=sel.s2.intervals)


def _near(m: IntervalSet, x: float, limits: WalkParams) -> IntervalSet:
    """The intervals of M that reach within two steps of x [m] (whole): every set of §6.3 from x lies
    there (S1, S2 up to 2 s_max ahead, S3 up to s_max behind), so the plan is the one the whole M gives,
    at a cost that does not grow with the walk."""
    reach = 2.0 * (abs(limits.s_max) + abs(limits.s_min)) + 1e-3  # [m] more than any step pair, with the slack
    return m.window(x - reach, x + reach)


def _too_steep(view: View, choice: Choice) -> float | None:
    """The first chosen foothold [m] whose sensed height differs too much from the one before, if any."""
    z_prev = view.z
    for x, slack in ((choice.p1, 2 * _HEIGHT_SLACK), (choice.p2, _HEIGHT_SLACK)):
        if x is None:
            break
        z = view.height_at(x)
        if z is None or abs(z - z_prev) > view.params.max_step_height + slack:
            return x
        z_prev = z
    return None
