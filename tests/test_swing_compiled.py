"""The compiled swing searches (meltran_viz/_c/swing.c, issue 9) choose the Python search's paths, bit for bit.

Each test runs both: ``SwingLegs._lift``/``_land`` with the kernel and with ``swing_legs._K`` set to None (the
Python search, itself held to tests/swing_reference.py by tests/test_swing_search.py), on the walks of the
presets and random courses and on random sensed ground, hips and reach; and the kernel's pieces (its quintics,
its planned hip) against the Python's.
"""

from __future__ import annotations

import bisect
import collections
import math
from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import meltran_viz.swing_legs as swing_legs
from meltran_viz import Terrain, WalkParams, native
from meltran_viz.controller import ConstraintLine, SwingPath
from meltran_viz.lipm import Orbit
from meltran_viz.quintic import Profile, Quintic
from meltran_viz.resources import preset_path
from meltran_viz.swing import sample_times
from meltran_viz.swing_bounds import piece_size
from meltran_viz.swing_legs import SwingLegs
from meltran_viz.walk import Walker, default_model

_K = native.load("swing")
pytestmark = pytest.mark.skipif(_K is None, reason="the swing kernel is not built here (no C compiler)")


def _same(new: SwingPath | None, old: SwingPath | None) -> None:
    """Two half swings are the same in every number (ends, times, apex, every quintic's times and coefficients)."""
    assert (new is None) == (old is None)
    if new is None or old is None:
        return
    ends = (new.start, new.end, new.t0, new.t1, new.apex), (old.start, old.end, old.t0, old.t1, old.apex)
    assert _bits(ends[0]) == _bits(ends[1])
    for a, b in ((new.x, old.x), (new.z, old.z)):
        assert _bits([(q.t0, q.t1, q.c) for q in a.pieces]) == _bits([(q.t0, q.t1, q.c) for q in b.pieces])
    # the objects as the dataclasses' __init__ makes them (the kernel builds the chosen path)
    assert type(new) is type(old) and list(vars(new)) == list(vars(old))
    for profile in (new.x, new.z):
        assert type(profile) is Profile and list(vars(profile)) == ["pieces"] and type(profile.pieces) is tuple
        for q in profile.pieces:
            assert type(q) is Quintic and type(q.c) is tuple and len(q.c) == 6 and q.size in (-1.0, piece_size(q))


def _bits(v: Any) -> Any:
    """Numbers as their exact hex forms (the signs of zeros count, a NaN equals a NaN, np.float64 is a float)."""
    if isinstance(v, tuple | list):
        return [_bits(x) for x in v]
    return float(v).hex()


class _Counted:
    """The kernel, counting its answers by (search, status): 0 undecided, 1 fits, 2 none fits, None declined."""

    def __init__(self) -> None:
        self.seen: collections.Counter = collections.Counter()

    def lift(self, *args: Any) -> Any:
        out = _K.lift(*args)  # type: ignore[union-attr]
        self.seen["lift", None if out is None else out[0]] += 1
        return out

    def land(self, *args: Any) -> Any:
        out = _K.land(*args)  # type: ignore[union-attr]
        self.seen["land", None if out is None else out[0]] += 1
        return out


def _both(patch: pytest.MonkeyPatch, counted: _Counted) -> list[int]:
    """Make SwingLegs._lift and _land run the compiled search and the Python one on the same walker, asserting
    on each call that they return the same path (the compiled one goes on); the list counts the calls."""
    calls: list[int] = []
    lift, land = SwingLegs._lift, SwingLegs._land

    def checked(f):  # type: ignore[no-untyped-def]
        def both(self: SwingLegs, *args: Any) -> SwingPath:
            new = f(self, *args)
            with pytest.MonkeyPatch.context() as python:
                python.setattr(swing_legs, "_K", None)
                old = f(self, *args)
            _same(new, old)
            calls.append(1)
            return new

        return both

    patch.setattr(swing_legs, "_K", counted)
    patch.setattr(SwingLegs, "_lift", checked(lift))
    patch.setattr(SwingLegs, "_land", checked(land))
    return calls


@pytest.mark.parametrize(
    ("name", "pitch_error"),
    [("paper_stairs", 0.0), ("stepping", 0.02), ("ditch_cross", 0.0), ("random", 0.0), ("random", 0.05)],
)
def test_walks_choose_the_python_paths(name: str, pitch_error: float, monkeypatch: pytest.MonkeyPatch) -> None:
    """On the presets and a random course (with and without a body-pitch error), every half swing the walker
    asks for is the Python search's path, and the kernel decides (nearly) all of them itself."""
    counted = _Counted()
    calls = _both(monkeypatch, counted)
    if name == "random":
        terrain = Terrain.random(11, length=6.0, tread=(0.26, 0.40), ditch_width=(0.02, 0.04))
    else:
        terrain = Terrain.load(preset_path(name))
    Walker(terrain, WalkParams(pitch_error=pitch_error), seed=1).run()
    assert len(calls) > 10
    decided = sum(n for (_, status), n in counted.seen.items() if status in (1, 2))
    assert decided >= 0.9 * sum(counted.seen.values())


def test_the_20_m_course_walks_the_python_paths(monkeypatch: pytest.MonkeyPatch) -> None:
    """The benchmark's 20 m course (benchmarks/bench_walk.py): every half swing is the Python search's."""
    from benchmarks.bench_walk import PARAMS, course

    counted = _Counted()
    calls = _both(monkeypatch, counted)
    Walker(course(20.0), PARAMS, seed=1).run()
    assert len(calls) > 400 and counted.seen["lift", 1] > 200 and counted.seen["land", 1] > 200


class _Map:
    """GroundMap.profile_between over fixed sorted points."""

    def __init__(self, x: list[float], z: list[float]) -> None:
        self.x, self.z = x, z

    def profile_between(self, lo: float, hi: float) -> tuple[list[float], list[float]]:
        i, j = bisect.bisect_left(self.x, lo), bisect.bisect_right(self.x, hi)
        return self.x[i:j], self.z[i:j]


class _Legs(SwingLegs):
    """A walker's swing legs over a given sensed ground (the known tread: ``known`` points at height 0)."""

    def __init__(self, x: np.ndarray, z: np.ndarray, pitch_error: float, known: int = 0) -> None:
        self.model, self.params = default_model(), WalkParams(pitch_error=pitch_error)
        self.map = _Map(x.tolist(), z.tolist())  # type: ignore[assignment]
        known_x = np.arange(known) * 0.005 - 0.05
        self._sensed = (known_x, np.zeros(known))
        self._t_ds, self.t, self._swing_rest = 0.1, 0.0, (0.0, 0.0)


def _support(x: float, z: float, foot: str, line_in: ConstraintLine, orbit: Orbit, **kw: Any) -> Any:
    """A support phase with what the swing legs read of it."""
    fields = dict(planned=False, line_out=None, rest_until=None, t_plan=0.0, swing=None, t_start=0.0)
    fields.update(kw)
    return SimpleNamespace(x=x, z=z, z_true=z, foot=foot, line_in=line_in, orbit=orbit, **fields)


def _case(rng: np.random.Generator) -> int:
    """One random step, forward or (one in five) backward: sensed ground of blocks, a hip from well within the
    leg's reach to out of it (its height off the usual by -0.12 to +0.06 m), a resting or moving orbit, with and
    without a pitch error; the lift at the exchange and the landing at mid-stance (and a rest's), each compared
    with the Python's. The number of comparisons."""
    way = 1.0 if rng.uniform() < 0.8 else -1.0  # x [m] and speeds as walked forward, times way

    def at(x: float) -> float:
        return way * x

    step, rise = rng.uniform(0.05, 0.32), rng.choice([0.0, rng.uniform(-0.06, 0.06)])
    x = np.sort(rng.uniform(-0.3, step + 0.45, rng.integers(20, 500)))
    z = np.where(x > step / 2, rise, 0.0)
    for _ in range(rng.integers(0, 5)):
        lo = rng.uniform(-0.05, step + 0.2)
        z = np.where((x > lo) & (x < lo + rng.uniform(0.005, 0.1)), rng.uniform(0.0, 0.09), z)
    z = np.round(z, 3)  # sensed heights come in steps: ties are common
    if way < 0:
        x, z = -x[::-1], z[::-1]
    legs = _Legs(x, z, float(rng.choice([0.0, 0.03])), known=int(rng.choice([0, 0, 40])))
    height, t_c = 0.25 + rng.uniform(-0.12, 0.06), 0.16
    old_line = ConstraintLine((at(-0.25), height), (0.0, height))
    old = _support(0.0, 0.0, "left", old_line, Orbit(0.0, at(0.3), 0.2, t_c))
    line_in = ConstraintLine((0.0, height), (at(step), rise + height + rng.uniform(-0.01, 0.01)))
    t_start = 1.0
    orbit = Orbit(at(rng.uniform(-0.05, 0.05)), at(rng.uniform(0.0, 0.5)), t_start + rng.uniform(0.1, 0.25), t_c)
    rest = None if rng.uniform() < 0.8 else orbit.t_bar + 0.2
    new = _support(at(step), rise, "right", line_in, orbit, t_start=t_start, rest_until=rest)
    lifted = legs._lift(old, new)  # type: ignore[arg-type]
    legs.t = orbit.t_bar + rng.uniform(-0.05, 0.05)
    step2, rise2 = rng.uniform(0.05, 0.32), rng.choice([rise, rng.uniform(-0.06, 0.06)])
    line_out = ConstraintLine((at(step), rise + height), (at(step + step2), rise2 + height + rng.uniform(-0.02, 0.02)))
    new.planned, new.line_out, new.t_plan, new.swing = rng.uniform() < 0.9, line_out, legs.t, lifted
    legs._support = new
    blend = float(rng.choice([0.0, 0.1]))
    legs.params = WalkParams(pitch_error=legs.params.pitch_error, line_blend=blend)
    legs._land((at(step + step2), rise2), legs.t + rng.uniform(0.15, 0.4), float(rng.choice([0.03, 0.015])))
    new.swing = None  # a rest: the swing sole stands beside the support foot
    legs._swing_rest = (at(float(rng.uniform(-0.02, 0.02))), 0.0)
    legs._land((at(step), rise), legs.t + 0.3, 0.015)
    return 3


def test_random_steps_choose_the_python_paths(monkeypatch: pytest.MonkeyPatch) -> None:
    """On 300 random steps (see ``_case``) the compiled searches choose the Python's paths, and each of their
    answers occurs: a fitting candidate, one handed back undecided, none fitting (the most cautious timing)."""
    counted = _Counted()
    calls = _both(monkeypatch, counted)
    rng = np.random.default_rng(7)
    for _ in range(300):
        _case(rng)
    assert len(calls) == 900
    for search in ("lift", "land"):
        for status in (0, 1, 2):
            assert counted.seen[search, status] > 0, (search, status, counted.seen)


@settings(max_examples=100, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_random_steps_choose_the_python_paths_hypothesis(seed: int) -> None:
    """``test_random_steps_choose_the_python_paths`` on the steps of hypothesis's seeds."""
    with pytest.MonkeyPatch.context() as patch:
        calls = _both(patch, _Counted())
        assert _case(np.random.default_rng(seed)) == len(calls) == 3


_FLOATS = st.one_of(st.floats(-1e3, 1e3), st.sampled_from([0.0, -0.0, 1e-300, -5e-324]))


@settings(max_examples=300, deadline=None)
@given(
    t0=st.floats(-10.0, 100.0),
    h=st.one_of(st.floats(-1.0, 2.0), st.sampled_from([0.0, 1e-9, 1e-120, 1e-300])),
    a=st.tuples(_FLOATS, _FLOATS, _FLOATS),
    b=st.tuples(_FLOATS, _FLOATS, _FLOATS),
)
def test_the_kernels_quintic_is_between_bit_for_bit(t0: float, h: float, a: tuple, b: tuple) -> None:
    """The kernel's quintic (what it checks and hands back) is Quintic.between's, times and coefficients, the
    signs of zeros alike; where it declines (None), the Python raises or gives a number that is not finite."""
    got = _K.quintic(t0, t0 + h, *a, *b)  # type: ignore[union-attr]
    try:
        q = Quintic.between(t0, t0 + h, a, b)
    except ArithmeticError:
        assert got is None
        return
    if got is None:
        assert not all(math.isfinite(v) for v in (q.t0, q.t1, *q.c))
        return
    assert repr(got) == repr((q.t0, q.t1, q.c))


def _hip_numbers(legs: SwingLegs, sp: Any) -> tuple:
    return legs._reach_numbers(sp)[0]


@settings(max_examples=200, deadline=None)
@given(
    x_bar=st.floats(-0.2, 0.2),
    v_bar=st.floats(-0.8, 0.8),
    t_c=st.floats(0.05, 0.5),
    t0=st.floats(0.0, 50.0),
    span=st.floats(0.05, 1.0),
    at=st.floats(-1.0, 1.0),
    slopes=st.tuples(st.floats(-1.0, 1.0), st.floats(-1.0, 1.0)),
    blend=st.sampled_from([0.0, 0.05, 0.1]),
    planned=st.booleans(),
    rest=st.booleans(),
)
def test_the_kernels_hip_is_numpys_within_its_error(
    x_bar: float, v_bar: float, t_c: float, t0: float, span: float, at: float, slopes: tuple, blend: float,
    planned: bool, rest: bool,
) -> None:  # fmt: skip
    """The kernel's planned hip at the samples (eq 3 with libm's cosh and sinh, the lines and their blend) lies
    within its error bound of SwingLegs._reach's hip (numpy's), and that bound is at least 1e4 times what they
    differ by: a decision the kernel takes on its hip is the decision on numpy's."""
    legs = _Legs(np.zeros(1), np.zeros(1), 0.0)
    legs.params = WalkParams(line_blend=blend)
    x = 3.0 * at
    line_in = ConstraintLine((x - 0.3, 0.25), (x, 0.25 + 0.3 * slopes[0]))
    line_out = ConstraintLine((x, 0.25), (x + 0.3, 0.25 + 0.3 * slopes[1]))
    orbit = Orbit(x_bar, v_bar, t0 + span * (0.5 + at / 2), t_c)
    sp = _support(x, 0.0, "right", line_in, orbit, planned=planned, line_out=line_out, t_plan=t0 + span / 2,
                  rest_until=t0 + span if rest else None)  # fmt: skip
    got = _K.hip(_hip_numbers(legs, sp), t0, t0 + span)  # type: ignore[union-attr]
    assert got is not None
    hx, hz, err = got
    want = legs._reach(sp).hip(sample_times(t0, t0 + span)[0])
    off = max(np.abs(np.array(hx) - want[:, 0]).max(), np.abs(np.array(hz) - want[:, 1]).max())
    assert off * 1e4 <= err <= 1e-8 * max(1.0, float(np.abs(want).max()))  # (1e-9 m and more, on a walk's hips)


def test_bad_arguments_raise_not_crash() -> None:
    """A call of the wrong shape or types raises TypeError or ValueError; a ground the kernel does not take (a
    height NaN, x not sorted, a window that does not hold what the search looks at) or numbers not finite make it
    decline (None)."""
    legs = _Legs(np.linspace(-0.3, 0.6, 200), np.zeros(200), 0.0)
    sp = _support(0.2, 0.0, "right", ConstraintLine((0.0, 0.25), (0.2, 0.25)), Orbit(0.0, 0.3, 1.2, 0.16))
    hip, reach, legs_n = legs._reach_numbers(sp)
    xs, zs = legs.map.profile_between(-0.3, 0.6)
    tail = (0, 0.04, 0.015, 0.03, 0.2, 0.0, -0.3, 0.6, 1.05, 1.2, 0.0, 0.0, 0.2, 0.36, 0.0, (0.0, 0.0))
    ok = _K.lift(xs, zs, hip, reach, legs_n, *tail)  # type: ignore[union-attr]
    assert ok is not None and ok[0] == 1
    with pytest.raises(TypeError):
        _K.lift(xs, zs, hip, reach, legs_n, *tail[:-1])  # type: ignore[union-attr]
    with pytest.raises(TypeError):
        _K.lift(xs, [*zs[:-1], "a"], hip, reach, legs_n, *tail)  # type: ignore[union-attr]
    with pytest.raises(TypeError):
        _K.lift(xs, 3.0, hip, reach, legs_n, *tail)  # type: ignore[union-attr]
    with pytest.raises(ValueError, match="differ in length"):
        _K.lift(xs, zs[:-1], hip, reach, legs_n, *tail)  # type: ignore[union-attr]
    with pytest.raises(TypeError):
        _K.lift(xs, zs, hip[:-1], reach, legs_n, *tail)  # type: ignore[union-attr]
    with pytest.raises(TypeError):
        _K.lift(xs, zs, (*hip[:-1], "a"), reach, legs_n, *tail)  # type: ignore[union-attr]
    with pytest.raises(TypeError):
        _K.lift(xs, zs, hip, reach, legs_n[:-1], *tail)  # type: ignore[union-attr,index]
    with pytest.raises(TypeError):
        _K.lift(xs, zs, hip, (0.1, "x", 0.03), legs_n, *tail)  # type: ignore[union-attr]
    with pytest.raises(TypeError):
        _K.land(xs, zs, hip, reach, legs_n, 0, 0.04)  # type: ignore[union-attr]
    with pytest.raises(TypeError):
        _K.quintic(1.0)  # type: ignore[union-attr]
    with pytest.raises(TypeError):
        _K.hip((1.0,), 0.0, 1.0)  # type: ignore[union-attr]
    assert _K.lift(xs, [*zs[:-1], math.nan], hip, reach, legs_n, *tail) is None  # type: ignore[union-attr]
    assert _K.lift(xs[::-1], zs, hip, reach, legs_n, *tail) is None  # type: ignore[union-attr]
    assert _K.lift(xs, zs, hip, reach, legs_n, 0, math.inf, *tail[2:]) is None  # type: ignore[union-attr]
    assert _K.lift(xs, zs, hip, reach, legs_n, 40, *tail[1:]) is None  # type: ignore[union-attr]
    narrow = (*tail[:6], -0.01, 0.3, *tail[8:])  # a window that does not hold the ground the search looks at
    assert _K.lift(xs, zs, hip, reach, legs_n, *narrow) is None  # type: ignore[union-attr]
    assert _K.lift(xs, zs, hip, reach, legs_n, *tail[:6], 0.6, -0.3, *tail[8:]) is None  # type: ignore[union-attr]
    assert _K.lift(xs, zs, hip, reach, None, *tail)[0] == 0  # type: ignore[union-attr]  # no joint bounds: undecided


def test_a_ground_the_kernel_declines_walks_the_python_search(monkeypatch: pytest.MonkeyPatch) -> None:
    """A NaN among the sensed heights makes the kernel decline: the walker's swing legs take the Python
    search's path (the same as with the kernel off)."""
    x = np.linspace(-0.3, 0.8, 300)
    z = np.where((x > 0.1) & (x < 0.14), 0.03, 0.0)
    z[150] = math.nan
    counted = _Counted()
    _both(monkeypatch, counted)
    legs = _Legs(x, z, 0.0)
    old = _support(0.0, 0.0, "left", ConstraintLine((-0.25, 0.25), (0.0, 0.25)), Orbit(0.0, 0.3, 0.2, 0.16))
    new = _support(0.25, 0.0, "right", ConstraintLine((0.0, 0.25), (0.25, 0.25)), Orbit(0.0, 0.3, 1.2, 0.16),
                   t_start=1.0)  # fmt: skip
    legs._lift(old, new)  # type: ignore[arg-type]
    assert counted.seen == {("lift", None): 1}


@settings(max_examples=400, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    order=st.sampled_from(["up", "down", "any", "still"]),
    d=st.sampled_from([0.001, 0.04, 0.1]),
    margin=st.sampled_from([-0.001, 0.0, 0.015]),
)
def test_the_kernels_clearance_is_the_references(seed: int, order: str, d: float, margin: float) -> None:
    """The kernel's clearance check (a sliding maximum over the points under the samples when their x are
    monotone, sample by sample otherwise) says what the reference's Ground.clears says, on random sensed blocks
    and sole samples moving forward, backward, to and fro or standing, grazing the ground (samples at the
    heights the points ask, within a few ulp), the standing sole's points left out."""
    from tests import swing_reference as ref

    rng = np.random.default_rng(seed)
    x = np.sort(rng.uniform(-0.2, 0.5, rng.integers(1, 300)))
    z = np.round(np.where(rng.uniform(size=len(x)) < 0.3, rng.uniform(0.0, 0.06, len(x)), 0.0), 3)
    sx = {"up": np.sort, "down": lambda a: np.sort(a)[::-1], "any": lambda a: a, "still": lambda a: a * 0 + a[0]}[
        order
    ](rng.uniform(-0.1, 0.4, 60))
    need = np.where(z > 0.002, z + margin, z - 0.001)
    sz = np.array([need[np.abs(x - v) <= d].max(initial=0.0) for v in sx]) + rng.choice([-1e-9, 0.0, 1e-9, 0.01], 60)
    sz = np.array([np.nextafter(v, rng.choice([-np.inf, np.inf])) if rng.uniform() < 0.3 else v for v in sz])
    foothold = float(rng.choice([sx[0], sx[-1], 10.0]))
    got = _K.clears(x.tolist(), z.tolist(), d, 0.002, margin, foothold, sx.tolist(), sz.tolist())  # type: ignore[union-attr]
    want = ref.Ground(x, z, d).clears(np.column_stack([sx, sz]), 0.002, margin, foothold)
    assert got == want


def test_the_kernel_builds_the_dataclasses_as_their_init_does() -> None:
    """The kernel makes the chosen path's objects as the frozen dataclasses' generated __init__ does
    (object.__new__, then each field set in order, Quintic's size cache -1): they must have just these fields,
    defaults and no __post_init__, or the kernel's objects would not be theirs."""
    import dataclasses

    for cls, names in ((Quintic, ["t0", "t1", "c", "size"]), (Profile, ["pieces"]),
                       (SwingPath, ["start", "end", "t0", "t1", "apex", "x", "z"])):  # fmt: skip
        assert [f.name for f in dataclasses.fields(cls)] == names
        assert not hasattr(cls, "__post_init__")
    assert dataclasses.fields(Quintic)[3].default == -1.0 and Quintic.__slots__ == ("t0", "t1", "c", "size")


_STATE = st.tuples(st.floats(-2.0, 2.0), st.floats(-3.0, 3.0), st.floats(-30.0, 30.0))


@settings(max_examples=300, deadline=None)
@given(
    t0=st.floats(-5.0, 100.0),
    cuts=st.lists(st.sampled_from([0.0, 1e-7, 0.05, 0.1, 0.3]), min_size=1, max_size=3),
    states=st.lists(_STATE, min_size=4, max_size=4),
    at=st.floats(-0.2, 1.2),
)
def test_the_kernels_state_is_profile_value(t0: float, cuts: list[float], states: list, at: float) -> None:
    """SwingPath.state by the kernel is Profile.value of x and z in Python floats, bit for bit: inside a piece,
    at the joints of pieces (zero-length ones too), before the first and after the last (the value holds)."""
    times = [t0]
    for c in cuts:
        times.append(times[-1] + c)
    spans = list(zip(times, times[1:], states, states[1:], strict=False))
    x = Profile(tuple(Quintic.between(a, b, s, e) for a, b, s, e in spans))
    z = Profile(tuple(Quintic.between(a, b, e, s) for a, b, s, e in spans))
    for t in (t0 + at * (times[-1] - t0 + 1e-3), *times):
        got = _K.state(x.pieces, z.pieces, t)  # type: ignore[union-attr]
        assert _bits(got) == _bits((x.value(t), z.value(t)))
    with pytest.raises(IndexError):  # as Profile.value raises
        _K.state((), z.pieces, t0)  # type: ignore[union-attr]
    with pytest.raises(TypeError):
        _K.state(3.0, z.pieces, t0)  # type: ignore[union-attr]
    assert _bits(_K.state(list(x.pieces), z.pieces, t0)) == _bits((x.value(t0), z.value(t0)))  # type: ignore[union-attr]
    with pytest.raises(AttributeError):
        _K.state((1.0,), z.pieces, t0)  # type: ignore[union-attr]


def test_a_model_without_joint_bounds_walks_the_python_search(monkeypatch: pytest.MonkeyPatch) -> None:
    """Where the model's legs cannot be bounded (LegBounds._bounded False), the kernel could decide no joint
    limits: the swing legs take the Python search at once, and choose its paths."""
    counted = _Counted()
    _both(monkeypatch, counted)
    legs = _Legs(np.linspace(-0.3, 0.8, 300), np.zeros(300), 0.0)
    legs.model.__dict__["_bounded"] = False
    try:
        old = _support(0.0, 0.0, "left", ConstraintLine((-0.25, 0.25), (0.0, 0.25)), Orbit(0.0, 0.3, 0.2, 0.16))
        new = _support(0.25, 0.0, "right", ConstraintLine((0.0, 0.25), (0.25, 0.25)), Orbit(0.0, 0.3, 1.2, 0.16),
                       t_start=1.0)  # fmt: skip
        legs._lift(old, new)  # type: ignore[arg-type]
    finally:
        del legs.model.__dict__["_bounded"]
    assert counted.seen == {}
