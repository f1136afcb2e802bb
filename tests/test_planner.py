"""Foothold selection of §6.3 and the safe walking condition of §6.1."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from meltran_viz.intervals import IntervalSet
from meltran_viz.params import WalkParams
from meltran_viz.planner import decide, select_footholds

P = WalkParams()  # Table 2: s_max 0.16, s_min 0.10, s_d 0.12, s_step 0.02


def test_open_ground_gives_default_steps() -> None:
    """On wide landing area, P2 is the point nearest 2 s_d and P1 the point nearest s_d (steps 3, 5)."""
    sel = select_footholds(0.30, IntervalSet.of(0.0, 2.0), P)
    assert not sel.stepping
    assert sel.p1 == pytest.approx(0.42)
    assert sel.p2 == pytest.approx(0.54)
    assert [pytest.approx(v) for v in sel.s1.intervals[0]] == [0.40, 0.46]


def test_stepping_gait_by_hand() -> None:
    """M = [0, 0.32] u [0.46, 2] from P = 0.13: S1 = [0.23, 0.29], S2 = M n [0.33, 0.45] is empty.

    (2)': S3 = M n [0.07, 0.19]; (3)': P2 nearest P + s_step = 0.15 -> 0.15;
    (4)': S1' = S1 n [0.25, 0.31] = [0.25, 0.29]; (5)': P1 nearest P + s_d = 0.25 -> 0.25.
    """
    m = IntervalSet([(0.0, 0.32), (0.46, 2.0)])
    sel = select_footholds(0.13, m, P)
    assert sel.stepping
    assert sel.p2 == pytest.approx(0.15)
    assert sel.p1 == pytest.approx(0.25)
    # From P2 the robot can then go on with two steps ahead.
    assert not select_footholds(0.15, m, P).stepping


def test_decide_walk_stepping_stop_goal_rest_and_fall() -> None:
    """Each outcome of the safe walking condition, with its reason."""
    m = IntervalSet([(0.0, 0.32), (0.46, 2.0)])
    kw = {"goal": 1.5, "stepping_in_row": 0, "max_stepping": 3}
    assert decide(0.10, m, P, turning=False, **kw).kind == "walk"
    stepping = decide(0.13, m, P, turning=False, **kw)
    assert stepping.kind == "stepping" and "stepping gait" in stepping.reason
    wide = IntervalSet([(0.0, 0.32), (0.60, 2.0)])
    kw_tired = {**kw, "stepping_in_row": 3}
    stop = decide(0.20, wide, P, turning=False, **kw_tired)
    assert stop.kind == "stop" and stop.p1 == pytest.approx(0.32)
    assert decide(0.20, wide, P, turning=True, **kw_tired).kind == "rest"
    assert decide(1.40, IntervalSet.of(0.0, 2.0), P, turning=False, **kw).kind == "goal"
    fall = decide(0.25, m, P, turning=False, **kw)  # S1 = M n [0.35, 0.41] is empty
    assert fall.kind == "fall" and "no foothold one step ahead" in fall.reason
    assert decide(0.25, m, P, turning=True, **kw).kind == "rest"


@st.composite
def landing_maps(draw: st.DrawFn) -> IntervalSet:
    cuts = sorted(draw(st.lists(st.floats(0.0, 1.0), min_size=2, max_size=12)))
    pieces = [(cuts[i], cuts[i + 1]) for i in range(0, len(cuts) - 1, 2)]
    return IntervalSet(pieces)


def _grid(m: IntervalSet, lo: float, hi: float, n: int = 400) -> list[float]:
    return [lo + (hi - lo) * k / n for k in range(n + 1) if m.contains(lo + (hi - lo) * k / n)]


@settings(max_examples=150, deadline=None)
@given(m=landing_maps(), p=st.floats(0.0, 0.6))
def test_selection_respects_limits_and_map(m: IntervalSet, p: float) -> None:
    """Any selection lies in M, within [s_min, s_max] per step, forward for walking and backward for stepping;
    and a two-step plan is found whenever a brute-force search finds one."""
    sel = select_footholds(p, m, P)
    eps = 1e-6
    if sel.p1 is not None:
        assert sel.p2 is not None
        assert m.contains(sel.p1) and m.contains(sel.p2)
        assert P.s_min - eps <= sel.p1 - p <= P.s_max + eps
        s2 = sel.p2 - sel.p1
        assert P.s_min - eps <= abs(s2) <= P.s_max + eps
        assert (s2 < 0) == sel.stepping
    brute = any(_grid(m, a + P.s_min, a + P.s_max, 60) for a in _grid(m, p + P.s_min, p + P.s_max, 60))
    if brute:
        assert sel.p1 is not None and not sel.stepping


def _select_on_sets(p: float, m: IntervalSet, limits: WalkParams) -> tuple[object, ...]:
    """Steps (1)-(5) and (2)'-(5)' written with IntervalSet's operations (the planner's form before it worked on
    the plain interval tuples): the reference the tuple form must equal bit for bit."""
    eps, eps_first = 1e-9, 1e-8
    lo, hi = limits.s_min - eps, limits.s_max + eps
    s1 = m & IntervalSet.of(p + limits.s_min - eps_first, p + limits.s_max + eps_first)
    s2 = m & s1.reachable(lo, hi)
    if s2:
        p2 = s2.closest(p + 2 * limits.s_d)
        assert p2 is not None
        back = s1 & IntervalSet.of(p2 - hi - eps, p2 - lo + eps)
        return back.closest(p + limits.s_d), p2, s1, s2, False
    s3 = m & s1.reachable(lo, hi, backward=True)
    p2 = s3.closest(p + limits.s_step)
    if p2 is None:
        return None, None, s1, s3, True
    fwd = s1 & IntervalSet.of(p2 + lo - eps, p2 + hi + eps)
    return fwd.closest(p + limits.s_d), p2, s1, s3, True


STEPS = [P, P.replace(s_step=0.05), P.replace(s_min=0.11, s_d=0.125), P.replace(s_max=0.18, s_d=0.14)]


@settings(max_examples=300, deadline=None)
@given(
    m=landing_maps(),
    p=st.floats(-0.2, 1.2),
    steps=st.sampled_from(STEPS),
)
def test_selection_on_interval_tuples_is_the_interval_set_selection(
    m: IntervalSet, p: float, steps: WalkParams
) -> None:
    """The planner's selection on M's plain interval tuples (clip, intersect, closest_point) gives the
    footholds and the sets S1, S2/S3 that IntervalSet's &, reachable and closest give, exactly."""
    sel = select_footholds(p, m, steps)
    assert (sel.p1, sel.p2, sel.s1, sel.s2, sel.stepping) == _select_on_sets(p, m, steps)
    assert all(type(x) is IntervalSet for x in (sel.s1, sel.s2))
