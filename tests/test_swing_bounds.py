"""The swing search's bounds (meltran_viz/swing_bounds.py, issue 9) hold what the samples compute, and the
search decides most candidates by them (tests/test_swing_search.py checks that the paths stay the reference's)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import meltran_viz.swing as swing
import meltran_viz.swing_legs as swing_legs
from meltran_viz import Terrain, WalkParams
from meltran_viz import swing_bounds as bounds
from meltran_viz.resources import preset_path
from meltran_viz.swing import Profile, Quintic, sample_times
from meltran_viz.walk import Walker

_STATE = st.tuples(st.floats(-2.0, 2.0), st.floats(-3.0, 3.0), st.floats(-30.0, 30.0))


def _profile(t0: float, cuts: list[float], states: list[tuple[float, float, float]]) -> Profile:
    """Consecutive pieces from t0 through t0 + the cumulative cuts [s], between the given states."""
    times = [t0]
    for c in cuts:
        times.append(times[-1] + c)
    spans = zip(times, times[1:], states, states[1:], strict=False)
    return Profile(tuple(Quintic.between(a, b, s, e) for a, b, s, e in spans))


@settings(max_examples=300, deadline=None)
@given(
    t0=st.floats(-5.0, 100.0),
    cuts=st.lists(st.sampled_from([0.0, 1e-7, 0.05, 0.1, 0.3, 0.8]), min_size=1, max_size=3),
    states=st.lists(_STATE, min_size=4, max_size=4),
    window=st.tuples(st.floats(-0.2, 1.5), st.floats(1e-6, 1.0)),
)
def test_profile_hull_holds_every_sample(t0: float, cuts: list[float], states: list, window: tuple) -> None:
    """profile_hull(a, b) bounds the profile's positions (position_sorted, what the search samples) at 60
    sorted times in [a, b], and at a, b themselves: pieces of any length (zero included), windows inside,
    across and outside the pieces; value_at is position_sorted at one time, bit for bit."""
    profile = _profile(t0, cuts, states[: len(cuts) + 1])
    a = t0 + window[0]
    b = a + window[1]
    ts, ordered = sample_times(a, b)
    assert ordered
    p = profile.position_sorted(ts, ts.tolist())
    hull = bounds.profile_hull(profile.pieces, a, b)
    assert hull is not None
    assert hull[0] <= p.min() and p.max() <= hull[1]
    assert hull[1] - hull[0] < 10.0 * (np.ptp(p) + 1.0)  # a bound, not everything
    for i in (0, 17, 58):
        assert bounds.value_at(profile.pieces, ts.tolist()[i]) == p[i]


def test_hulls_say_nothing_for_nan_or_huge_pieces() -> None:
    """A piece with a NaN or overflowing coefficient gives no bound (None), never a finite wrong one; nor do
    pieces whose starts are out of order (value_at too)."""
    a, b, c = (Quintic(t, t + 1.0, (t, 1.0, 0.0, 0.0, 0.0, 0.0)) for t in (0.0, 5.0, 3.0))
    assert bounds.profile_hull((a, b, c), 0.0, 6.0) is None
    assert bounds.value_at((a, b, c), 4.0) is None
    bad = Quintic(0.0, 1.0, (0.0, math.nan, 0.0, 0.0, 0.0, 0.0))
    huge = Quintic(0.0, 1.0, (0.0, 1e305, 0.0, 0.0, 0.0, 0.0))
    backwards = Quintic(1.0, 0.5, (0.0, 0.0, 0.0, 0.0, 0.0, 0.0))
    for q in (bad, huge, backwards):
        assert bounds.profile_hull((q,), 0.0, 1.0) is None


@settings(max_examples=300, deadline=None)
@given(
    x0=st.floats(-5.0, 20.0),
    c=st.floats(-0.2, 0.2),
    s=st.floats(-0.3, 0.3),
    tau=st.tuples(st.floats(-3.0, 3.0), st.floats(0.0, 3.0)),
)
def test_lipm_range_holds_the_orbit(x0: float, c: float, s: float, tau: tuple[float, float]) -> None:
    """lipm_range bounds eq (3)'s x0 + c cosh(tau) + s sinh(tau) computed with numpy at 200 tau in the range,
    the turning point inside it included."""
    lo, hi = tau[0], tau[0] + tau[1]
    t = np.linspace(lo, hi, 200)
    x = np.cosh(t) * c + x0 + np.sinh(t) * s
    got = bounds.lipm_range(x0, c, s, (lo, hi))
    assert got is not None
    assert got[0] <= x.min() and x.max() <= got[1]
    assert bounds.lipm_range(x0, c, s, (0.0, math.nan)) is None


def test_the_walks_hip_boxes_hold_the_planned_hips(monkeypatch: pytest.MonkeyPatch) -> None:
    """On a walk, every hip box the searches use (SwingLegs._reach's hip_box) holds the planned hip (its
    ``hip`` at 60 times) over its interval, the blend onto the next constraint line included."""
    checked = [0]
    reach_of = swing_legs.SwingLegs._reach

    def checking(legs: swing_legs.SwingLegs, sp: object) -> swing.Reach:
        reach = reach_of(legs, sp)  # type: ignore[arg-type]
        assert reach.hip_box is not None
        box_of = reach.hip_box

        def hip_box(a: float, b: float) -> tuple[float, float, float, float] | None:
            box = box_of(a, b)
            assert box is not None
            hips = reach.hip(np.linspace(a, b, 60))
            assert box[0] <= hips[:, 0].min() and hips[:, 0].max() <= box[1]
            assert box[2] <= hips[:, 1].min() and hips[:, 1].max() <= box[3]
            checked[0] += 1
            return box

        return swing.Reach(
            reach.hip, reach.r_min, reach.r_max, reach.ankle, reach.joints, reach.bounds, hip_box, reach.box_joints
        )

    monkeypatch.setattr(swing_legs, "_K", None)  # the Python search (it asks the reach's boxes)
    monkeypatch.setattr(swing_legs.SwingLegs, "_reach", checking)
    Walker(Terrain.load(preset_path("paper_stairs")), WalkParams(), seed=1).run()
    assert checked[0] > 20


def test_the_walks_candidates_are_mostly_decided_without_samples(monkeypatch: pytest.MonkeyPatch) -> None:
    """On a walk over stairs and ditches, most candidate paths are decided by the bounds alone (the search
    samples neither the sole nor the hip for them), failing ones included (a probe at a few samples)."""
    decided: dict[str, int] = {"bounds": 0, "samples": 0}
    fits, times = swing._Search.fits, swing._Search.times
    sampled = [False]

    def counted_fits(self: swing._Search, x: Profile, heights: swing._Heights) -> bool:
        sampled[0] = False
        verdict = fits(self, x, heights)
        decided["samples" if sampled[0] else "bounds"] += 1
        return verdict

    def counted_times(self: swing._Search) -> tuple:
        sampled[0] = True
        return times(self)

    monkeypatch.setattr(swing_legs, "_K", None)  # the Python search
    monkeypatch.setattr(swing._Search, "fits", counted_fits)
    monkeypatch.setattr(swing._Search, "times", counted_times)
    terrain = Terrain.random(11, length=6.0, tread=(0.26, 0.40), ditch_width=(0.02, 0.04))
    Walker(terrain, WalkParams(), seed=1).run()
    assert decided["bounds"] > 2 * decided["samples"] > 0


@pytest.mark.parametrize("case", ["inf height", "nan length", "negative margin"])
def test_odd_grounds_choose_the_reference_paths(case: str) -> None:
    """A sensed height inf, a sole length NaN, a margin below the touch slack: where the bounds must stand
    aside (or say what the samples say), lift_path and land_path choose the reference search's path."""
    from tests import swing_reference as ref
    from tests.test_swing_search import _same_path

    x = np.linspace(-0.2, 0.6, 161)
    z = np.where((x > 0.1) & (x < 0.14), 0.03, 0.0)
    d, margin = 0.04, 0.02
    if case == "inf height":
        z[90] = math.inf
    elif case == "nan length":
        d = math.nan
    else:
        margin = -0.01
    new_g, old_g = swing.Ground(x, z, d), ref.Ground(x, z, d)
    for strict in (True, False):
        _same_path(
            swing.lift_path((0.0, 0.0), 0.15, 0.0, 0.4, new_g, 0.03, margin, 0.03, None, strict),
            ref.lift_path((0.0, 0.0), 0.15, 0.0, 0.4, old_g, 0.03, margin, 0.03, None, strict),  # type: ignore[arg-type]
        )
    start = ((0.15, 0.5, 0.0), (0.06, 0.0, 0.0))
    _same_path(
        swing.land_path(start, (0.3, 0.0), 0.4, 0.8, new_g, 0.03, margin, 0.03),
        ref.land_path(start, (0.3, 0.0), 0.4, 0.8, old_g, 0.03, margin, 0.03),  # type: ignore[arg-type]
    )


def test_a_nan_height_leaves_the_search_to_the_samples() -> None:
    """With a NaN among the sensed heights (Python's max would not find it), or a NaN sole length, the bounds
    stand aside: the search decides on the samples alone, as before the bounds (whose NaN handling differs from
    the reference search's already: sensed heights are never NaN in a walk)."""
    x = np.linspace(-0.2, 0.6, 161)
    z = np.zeros_like(x)
    z[90] = math.nan
    search = swing._Search(swing.Ground(x, z, 0.04), 0.0, 0.4, 0.002, 0.02, 0.0, None)
    assert not search._bounded()
    flat = swing.Ground(x, np.zeros_like(x), 0.04)
    assert swing._Search(flat, 0.0, 0.4, 0.002, 0.02, 0.0, None)._bounded()
    assert not swing._Search(swing.Ground(x, np.zeros_like(x), math.nan), 0.0, 0.4, 0.002, 0.02, 0.0, None)._bounded()


def test_a_piece_keeps_its_size_without_a_dict() -> None:
    """A quintic piece has no ``__dict__`` (a kept swing path is fewer objects for the garbage collector):
    piece_size keeps its figure in the piece's ``size`` field (-1 until computed), which equality ignores."""
    q = Quintic.between(0.0, 0.5, (0.0, 0.0, 0.0), (0.2, 0.4, 0.0))
    assert not hasattr(q, "__dict__") and q.size == -1.0
    size = bounds.piece_size(q)
    assert q.size == size > 0.0 and bounds.piece_size(q) == size
    assert q == Quintic(q.t0, q.t1, q.c)  # the cache is no part of the piece's value


@settings(max_examples=150, deadline=None)
@given(
    rest=st.floats(-0.3, 0.3),
    plan=st.floats(-0.3, 0.3),
    slopes=st.tuples(st.floats(-1.0, 1.0), st.floats(-1.0, 1.0)),
    blend=st.sampled_from([0.0, 0.1]),
    window=st.tuples(st.floats(-0.4, 0.4), st.floats(0.01, 0.5)),
)
def test_a_resting_phases_hip_boxes_hold_its_blend(rest: float, plan: float, slopes: tuple, blend: float,
                                                   window: tuple) -> None:  # fmt: skip
    """The hip's box holds the planned hip where the hip's x is held (a rest) before, at or after the time the
    hip starts blending onto the next constraint line: the blend goes by the time, not by the held one (the box
    once missed the line out when the rest began before the plan; tests/test_swing_compiled.py found it)."""
    from types import SimpleNamespace

    from meltran_viz.controller import ConstraintLine
    from meltran_viz.lipm import Orbit
    from meltran_viz.walk import default_model

    legs = object.__new__(swing_legs.SwingLegs)
    legs.model, legs.params = default_model(), WalkParams(line_blend=blend)
    t_bar = 1.0
    sp = SimpleNamespace(x=0.3, z_true=0.0, foot="right", orbit=Orbit(-0.01, 0.4, t_bar, 0.16), planned=True,
                         line_in=ConstraintLine((0.0, 0.25), (0.3, 0.25 + 0.3 * slopes[0])),
                         line_out=ConstraintLine((0.3, 0.25), (0.6, 0.25 + 0.3 * slopes[1])),
                         rest_until=t_bar + rest + 0.5, t_plan=t_bar + plan)  # fmt: skip
    reach = legs._reach(sp)  # type: ignore[arg-type]
    a = t_bar + window[0]
    b = a + window[1]
    box = reach.hip_box(a, b)  # type: ignore[misc]
    assert box is not None
    hips = reach.hip(np.linspace(a, b, 60))
    assert box[0] <= hips[:, 0].min() and hips[:, 0].max() <= box[1]
    assert box[2] <= hips[:, 1].min() and hips[:, 1].max() <= box[3]
