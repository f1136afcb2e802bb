"""The paper planner's foothold selection in C (meltran_viz/_c/loop.c's ``select``) against
``planner.select_footholds``'s Python code (``planner._K`` set to None), bit for bit: the footholds, S1 and
S2/S3, the stepping flag; on landing maps with single points, touching intervals and ties between two closest
points (ends on a grid of the step lengths), and with the step limits of the presets and odd ones."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from meltran_viz import native, planner
from meltran_viz.intervals import IntervalSet
from meltran_viz.params import WalkParams

KERNEL = native.load("loop")
pytestmark = pytest.mark.skipif(KERNEL is None, reason="the loop kernel is not built here (pure Python)")
P = WalkParams()
STEPS = [P, P.replace(s_step=0.05), P.replace(s_min=0.11, s_d=0.125), P.replace(s_max=0.18, s_d=0.14)]


@contextlib.contextmanager
def _python() -> Iterator[None]:
    saved, planner._K = planner._K, None
    try:
        yield
    finally:
        planner._K = saved


@st.composite
def grid_maps(draw: st.DrawFn) -> IntervalSet:
    """Landing maps whose ends lie on a 5 mm grid (ties, touching ends, single points) or anywhere."""
    grid = draw(st.booleans())
    value = st.integers(-40, 300).map(lambda k: k * 0.005) if grid else st.floats(-0.2, 1.5)
    cuts = sorted(draw(st.lists(value, min_size=0, max_size=30)))
    pieces = [(cuts[i], cuts[i + 1]) for i in range(0, len(cuts) - 1, 2)]
    points = draw(st.lists(value, max_size=4))
    return IntervalSet(pieces + [(x, x) for x in points])


def _both(p: float, m: IntervalSet, steps: WalkParams) -> tuple[planner.Selection, planner.Selection]:
    fast = planner.select_footholds(p, m, steps)
    with _python():
        slow = planner.select_footholds(p, m, steps)
    return fast, slow


@settings(max_examples=1500, deadline=None)
@given(
    m=grid_maps(),
    p=st.one_of(st.integers(-20, 200).map(lambda k: k * 0.005), st.floats(-0.3, 1.4)),
    steps=st.sampled_from(STEPS),
)
def test_the_compiled_selection_is_the_python_selection(m: IntervalSet, p: float, steps: WalkParams) -> None:
    fast, slow = _both(p, m, steps)
    assert fast == slow
    assert (fast.s1.intervals, fast.s2.intervals) == (slow.s1.intervals, slow.s2.intervals)
    assert type(fast.s1) is IntervalSet and type(fast.s2) is IntervalSet
    for x in (fast.p1, fast.p2):
        assert x is None or type(x) is float
    assert all(type(e) is float for pair in fast.s1.intervals + fast.s2.intervals for e in pair)


def test_the_compiled_selection_takes_every_branch() -> None:
    """Two steps ahead, the stepping gait, no way on at all, an empty map, targets between two intervals."""
    cases = {
        "walk": IntervalSet([(0.0, 1.0)]),
        "stepping": IntervalSet([(0.0, 0.05), (0.12, 0.13)]),  # S1 but nothing two steps ahead: back to P
        "none": IntervalSet([(0.5, 0.6)]),
        "empty": IntervalSet(),
        "tie": IntervalSet([(0.0, 0.01), (0.1, 0.115), (0.125, 0.14), (0.2, 0.235), (0.245, 0.3)]),
    }
    seen = set()
    for name, m in cases.items():
        fast, slow = _both(0.0, m, P)
        assert fast == slow, name
        seen.add(("no way on" if fast.p1 is None else "stepping" if fast.stepping else "two steps", name))
    assert {kind for kind, _ in seen} == {"two steps", "stepping", "no way on"}
    assert ("two steps", "tie") in seen


def test_the_compiled_selection_refuses_wrong_arguments() -> None:
    assert KERNEL is not None
    ok = ((0.0, 1.0),)
    KERNEL.select(ok, 0.0, 0.1, 0.16, 0.12, 0.02, 1e-9, 1e-8)
    with pytest.raises(TypeError, match="8 arguments"):
        KERNEL.select(ok, 0.0, 0.1, 0.16, 0.12, 0.02, 1e-9)
    with pytest.raises(TypeError, match="intervals"):
        KERNEL.select(((0.0, 1.0, 2.0),), 0.0, 0.1, 0.16, 0.12, 0.02, 1e-9, 1e-8)
    with pytest.raises(TypeError, match="intervals"):
        KERNEL.select(5, 0.0, 0.1, 0.16, 0.12, 0.02, 1e-9, 1e-8)
    with pytest.raises(TypeError):
        KERNEL.select(((0.0, "1"),), 0.0, 0.1, 0.16, 0.12, 0.02, 1e-9, 1e-8)
    with pytest.raises(TypeError):
        KERNEL.select(ok, None, 0.1, 0.16, 0.12, 0.02, 1e-9, 1e-8)
