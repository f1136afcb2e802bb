"""The swing path search made cheap (issue 9) chooses what the search before it chose, bit for bit.

``tests/swing_reference.py`` keeps the search as it was; each test runs both on the same input.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import meltran_viz.swing_legs as swing_legs
from meltran_viz import Terrain, WalkParams
from meltran_viz.resources import preset_path
from meltran_viz.robot import MeltranModel
from meltran_viz.swing import Ground, Profile, Quintic, Reach, SwingPath, _run_under, land_path, lift_path, sample_times
from meltran_viz.swing_legs import SwingLegs
from meltran_viz.walk import Walker, default_model
from tests import ik_reference
from tests import swing_reference as ref


def _same_path(new: SwingPath | None, old: ref.SwingPath | None) -> None:
    """Two half swings are equal in every number (ends, times, apex and every quintic coefficient)."""
    assert (new is None) == (old is None)
    if new is None or old is None:
        return
    assert (new.start, new.end, new.t0, new.t1, new.apex) == (old.start, old.end, old.t0, old.t1, old.apex)
    for a, b in ((new.x, old.x), (new.z, old.z)):
        assert [(q.t0, q.t1, q.c) for q in a.pieces] == [(q.t0, q.t1, q.c) for q in b.pieces]
    ts = np.linspace(new.t0 - 0.05, new.t1 + 0.05, 157)
    assert np.array_equal(new.sample(ts), old.sample(ts))  # what the recorder logs, bit for bit


def test_profile_position_is_the_position_of_state_bit_for_bit() -> None:
    """Profile.position equals Profile.state's position exactly, on sorted times (the slice path), unsorted
    times (the mask path), times outside the pieces and a zero-length piece (the later piece wins)."""
    rng = np.random.default_rng(3)
    a = Quintic.between(0.0, 0.3, (0.1, 0.0, 0.0), (0.4, 1.2, 0.0))
    b = Quintic.between(0.3, 0.3, (0.4, 1.2, 0.0), (0.4, 0.0, 0.0))
    c = Quintic.between(0.3, 0.55, (0.4, 1.2, 0.0), (0.6, 0.0, 0.0))
    for profile in (Profile((a,)), Profile((a, c)), Profile((a, b, c))):
        for t in (np.linspace(-0.1, 0.7, 61), rng.uniform(-0.1, 0.7, 40), np.array([0.3, 0.3, 0.3]), np.array([])):
            assert np.array_equal(profile.position(t), profile.state(t)[0])


@settings(max_examples=300, deadline=None)
@given(
    f=st.floats(-50.0, 50.0),
    d=st.sampled_from([0.001, 0.04, 0.05, 0.1]),
    offsets=st.lists(st.floats(-0.2, 0.2), max_size=30),
    ulps=st.lists(st.integers(-3, 3), max_size=12),
)
def test_run_under_the_sole_is_the_tests_run(f: float, d: float, offsets: list[float], ulps: list[int]) -> None:
    """swing._run_under gives the run [i, j) of the sorted points that the tests x - f >= -d and x - f > d bound
    (i the first point passing the first, j the first after it passing the second), on points scattered around
    the sole and on points within a few ulps of f - d and f + d, where rounding decides."""
    edges = []
    for e in (f - d, f + d):
        for k in ulps:  # e moved by k ulps
            for _ in range(abs(k)):
                e = float(np.nextafter(e, np.inf if k > 0 else -np.inf))
            edges.append(e)
    xs = sorted([f + o for o in offsets] + edges + [f - d, f + d])
    i, j = _run_under(xs, f, d)
    first = next((k for k, v in enumerate(xs) if v - f >= -d), len(xs))
    assert i == first
    assert j == next((k for k in range(first, len(xs)) if xs[k] - f > d), len(xs))


_FLOATS = st.one_of(st.floats(-1e3, 1e3), st.sampled_from([0.0, -0.0, 1e-300, -5e-324]))


@settings(max_examples=200, deadline=None)
@given(
    t0=st.floats(-10.0, 100.0),
    h=st.one_of(st.floats(-1.0, 2.0), st.sampled_from([0.0, 1e-9, 1e-300])),
    a=st.tuples(_FLOATS, _FLOATS, _FLOATS),
    b=st.tuples(_FLOATS, _FLOATS, _FLOATS),
)
def test_quintic_between_is_the_references_bit_for_bit(t0: float, h: float, a: tuple, b: tuple) -> None:
    """Quintic.between (float literals in its arithmetic) gives the reference's times and coefficients exactly,
    the signs of zeros and any inf or NaN alike (or the same error: a duration whose cube underflows), for
    states at rest, moving and extreme, and any duration."""

    def made(f):  # type: ignore[no-untyped-def]
        try:
            q = f(t0, t0 + h, a, b)
        except ArithmeticError as err:
            return type(err)
        return q.t0, q.t1, [repr(c) for c in q.c]

    assert made(Quintic.between) == made(ref.Quintic.between)


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(0, 300), spread=st.sampled_from([0.02, 0.15, 0.6]))
def test_configurations_equal_the_reference_bit_for_bit(seed: int, n: int, spread: float) -> None:
    """MeltranModel.configurations returns exactly the reference's q and first unreachable index, on soles
    within reach, at the edge of it and far out of it (past the knee limits, out of reach), any body pitch."""
    model = default_model()
    rng = np.random.default_rng(seed)
    hip = np.column_stack([rng.uniform(-0.1, 0.1, n), rng.uniform(0.2, 0.35, n)])
    pitch = rng.uniform(-0.3, 0.3, n) * (rng.uniform(size=n) < 0.7)
    left = np.column_stack([rng.normal(0.0, spread, n), rng.normal(0.0, spread / 4, n)])
    right = np.column_stack([rng.normal(0.0, spread, n), rng.normal(0.0, spread / 4, n)])
    q, bad = model.configurations(hip, pitch, left, right)
    q_ref, bad_ref = ik_reference.configurations(model, hip, pitch, left, right)
    assert bad == bad_ref
    assert np.array_equal(q, q_ref)


def _reach(model_joints: bool, height: float = 0.48, x0: float = 0.1) -> tuple[Reach, ref.Reach]:
    """The same leg reach for both searches: a hip gliding forward from x0 at ``height`` [m] (0.48: out of the
    leg's reach; 0.26 from 0: within it or not, by the sole's place), the model's joint limits (and for the new
    search the hip's boxes, so that its bounds decide where they can)."""
    model = default_model()

    def hip(t: np.ndarray) -> np.ndarray:
        return np.stack([x0 + 0.3 * t, height + 0.01 * np.sin(4 * t)], axis=1)

    def joints(hips: np.ndarray, soles: np.ndarray) -> bool:
        support = np.tile((0.1, 0.0), (len(soles), 1))
        return model.configurations(hips, np.zeros(len(soles)), soles, support)[1] == len(soles)

    def hip_box(a: float, b: float) -> tuple[float, float, float, float]:  # holds hip() over [a, b]
        return x0 + 0.3 * a - 1e-9, x0 + 0.3 * b + 1e-9, height - 0.01 - 1e-9, height + 0.01 + 1e-9

    r_min, r_max = model.reach
    j = joints if model_joints else None
    return (
        Reach(hip, r_min + 0.004, r_max - 0.004, model.ankle_height, j, hip_box=hip_box),
        ref.Reach(hip, r_min + 0.004, r_max - 0.004, model.ankle_height, j),
    )


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    seed=st.integers(0, 10_000),
    blocks=st.integers(0, 4),
    step=st.floats(0.05, 0.35),
    rise=st.floats(-0.06, 0.06),
    reach=st.sampled_from([None, "distance", "joints", "low", "low joints"]),
)
def test_search_chooses_the_reference_paths_on_random_sensed_ground(
    seed: int, blocks: int, step: float, rise: float, reach: str | None
) -> None:
    """On random sensed profiles (blocks of random height, width and place between and beyond the footholds),
    lift_path (strict or not) and land_path return exactly the reference's path, whichever candidate fits
    (the first, a later one or none), with and without the leg's reach and joint limits."""
    rng = np.random.default_rng(seed)
    x = np.sort(rng.uniform(-0.2, step + 0.3, 400))
    z = np.zeros_like(x) + np.where(x > step / 2, rise, 0.0)
    for _ in range(blocks):
        lo = rng.uniform(-0.05, step + 0.1)
        z = np.where((x > lo) & (x < lo + rng.uniform(0.01, 0.1)), rng.uniform(0.0, 0.09), z)
    z = np.round(z, 3)  # sensed heights come in steps: ties between points are common
    new_g, old_g = Ground(x, z, 0.05), ref.Ground(x, z, 0.05)
    height, x0 = (0.26, 0.0) if reach is not None and reach.startswith("low") else (0.48, 0.1)
    new_r, old_r = _reach(reach is not None and reach.endswith("joints"), height, x0) if reach else (None, None)
    top = float(z.max())
    for strict in (True, False):
        args = ((0.0, 0.0), step / 2, 0.0, 0.4)
        new = lift_path(*args, new_g, top, 0.02, 0.03, new_r, strict)  # type: ignore[arg-type]
        old = ref.lift_path(*args, old_g, top, 0.02, 0.03, old_r, strict)  # type: ignore[arg-type]
        _same_path(new, old)
    start = new.state(0.4) if new is not None else ((step / 2, 0.5, 0.0), (top + 0.03, 0.0, 0.0))
    for end_z in (rise, top):
        end = (step, end_z)
        _same_path(
            land_path(start, end, 0.4, 0.8, new_g, top, 0.02, 0.03, new_r),  # type: ignore[arg-type]
            ref.land_path(start, end, 0.4, 0.8, old_g, top, 0.02, 0.03, old_r),  # type: ignore[arg-type]
        )
    grounded = ((0.0, 0.0, 0.0), (float(z[np.searchsorted(x, 0.0)]), 0.0, 0.0))  # a sole at rest, stepping
    _same_path(
        land_path(grounded, (step, rise), 0.1, 0.6, new_g, top, 0.02, 0.03, new_r),  # type: ignore[arg-type]
        ref.land_path(grounded, (step, rise), 0.1, 0.6, old_g, top, 0.02, 0.03, old_r),  # type: ignore[arg-type]
    )


def _checked(fast, slow, calls: list[int]):  # type: ignore[no-untyped-def]
    """fast, asserting on each call that it returns what slow returns."""

    def both(*args, **kwargs):  # type: ignore[no-untyped-def]
        # the reference gets its own Ground (arrays, its own look-ups) of the same points, not the walker's
        theirs = [
            ref.Ground(np.asarray(a.x, dtype=float), a.z_array, a.d) if isinstance(a, Ground) else a for a in args
        ]
        new, old = fast(*args, **kwargs), slow(*theirs, **kwargs)
        _same_path(new, old)
        calls.append(1)
        return new

    return both


@pytest.mark.parametrize("name", ["paper_stairs", "stepping", "ditch_cross", "random"])
def test_walks_choose_the_reference_paths_at_every_step(name: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """On the presets and a random course, every half swing the walker asks for (with its real sensed ground,
    reach and joint-limit checks) is exactly the reference search's path."""
    calls: list[int] = []
    monkeypatch.setattr(swing_legs, "_K", None)  # the Python search (tests/test_swing_compiled.py: the kernel's)
    monkeypatch.setattr(swing_legs, "lift_path", _checked(lift_path, ref.lift_path, calls))
    monkeypatch.setattr(swing_legs, "land_path", _checked(land_path, ref.land_path, calls))
    if name == "random":
        terrain = Terrain.random(11, length=6.0, tread=(0.26, 0.40), ditch_width=(0.02, 0.04))
    else:
        terrain = Terrain.load(preset_path(name))
    walker = Walker(terrain, WalkParams(), seed=1)
    walker.run()
    assert len(calls) > 10


@settings(max_examples=80, deadline=None)
@given(i=st.integers(0, 59), delta=st.sampled_from([-2e-3, -1e-9, -5e-10, 0.0, 5e-10, 1e-9, 2e-9, 1e-3]))
def test_search_agrees_with_the_reference_at_the_clearance_boundary(i: int, delta: float) -> None:
    """A sensed point placed right at the height the first candidate's sample i clears by (delta [m] off the
    boundary, both sides of the 1e-9 m slack): both searches reject or keep that candidate alike and choose the
    same path."""
    x = np.linspace(-0.1, 0.4, 101)
    new_g = Ground(x, np.zeros_like(x), 0.001)
    first = lift_path((0.0, 0.0), 0.15, 0.0, 0.4, new_g, 0.0, 0.02, 0.03)
    assert first is not None
    ts = np.linspace(0.0, 0.4, 60)
    sx, sz = first.sample(ts)[i]
    if abs(sx) <= 0.001 + 1e-6:
        return  # under the lift-off sole: left out by both
    need = sz + delta  # the sole height the new point asks for: its own height + margin (it is an obstacle)
    z = need - 0.02 if need - 0.02 > 0.0021 else need + 0.001  # an obstacle asks 20 mm more, the tread 1 mm less
    if 0.0019 < z < 0.0021:
        return  # at the obstacle threshold itself: which of the two it asks is not this test's question
    order = np.argsort(np.append(x, sx), kind="stable")
    gx, gz = np.append(x, sx)[order], np.append(np.zeros_like(x), z)[order]
    for strict in (True, False):
        _same_path(
            lift_path((0.0, 0.0), 0.15, 0.0, 0.4, Ground(gx, gz, 0.001), 0.0, 0.02, 0.03, None, strict),
            ref.lift_path((0.0, 0.0), 0.15, 0.0, 0.4, ref.Ground(gx, gz, 0.001), 0.0, 0.02, 0.03, None, strict),
        )


@settings(max_examples=200, deadline=None)
@given(
    t0=st.floats(-5.0, 100.0),
    span=st.one_of(st.floats(-1.0, 2.0), st.sampled_from([0.0, 1e-300, 5e-324, -1e-12, 1e-15])),
)
def test_sample_times_are_linspace_bit_for_bit(t0: float, span: float) -> None:
    """swing.sample_times(t0, t1) is np.linspace(t0, t1, 60) exactly (steps > 0, = 0, < 0, denormal) and says
    rightly whether the times are sorted."""
    t1 = t0 + span
    ts, ordered = sample_times(t0, t1)
    assert np.array_equal(ts, np.linspace(t0, t1, 60))
    assert ordered == (not bool((ts[1:] < ts[:-1]).any()))


def test_swing_sample_equals_the_reference_on_few_unsorted_and_outside_times() -> None:
    """SwingPath.sample equals the reference's on one to three times (the Python-float path), unsorted times
    (the mask path), times before and after the half swing, and an empty array."""
    rng = np.random.default_rng(5)
    ground = Ground(np.linspace(-0.2, 0.6, 300), np.zeros(300), 0.04)
    old_g = ref.Ground(ground.x, ground.z, 0.04)
    new = lift_path((0.0, 0.0), 0.15, 0.0, 0.4, ground, 0.0, 0.02, 0.03)
    old = ref.lift_path((0.0, 0.0), 0.15, 0.0, 0.4, old_g, 0.0, 0.02, 0.03)
    assert new is not None and old is not None
    land_new = land_path(new.state(0.4), (0.3, 0.0), 0.4, 0.8, ground, 0.0, 0.02, 0.03)
    land_old = ref.land_path(old.state(0.4), (0.3, 0.0), 0.4, 0.8, old_g, 0.0, 0.02, 0.03)
    for a, b in ((new, old), (land_new, land_old)):
        for n in (0, 1, 2, 3, 4, 17):
            for t in (np.sort(rng.uniform(-0.1, 0.9, n)), rng.uniform(-0.1, 0.9, n), np.full(n, 0.4)):
                assert np.array_equal(a.sample(t), b.sample(t))


class _CheckedReach:
    """``SwingLegs._reach`` asserting, on every call of its hip and joint check, that the reference's
    (tests/swing_reference.py) answers the same; the joint check also on soles moved off the searched ones."""

    def __init__(self, rng: np.random.Generator) -> None:
        self.rng, self.hips, self.verdicts = rng, 0, {True: 0, False: 0}
        self.fast = SwingLegs._reach

    def __call__(self, legs: SwingLegs, sp):  # type: ignore[no-untyped-def]
        new, old = self.fast(legs, sp), ref.reach(legs, sp)
        assert (new.r_min, new.r_max, new.ankle) == (old.r_min, old.r_max, old.ankle)
        assert new.joints is not None and old.joints is not None

        def hip(t: np.ndarray) -> np.ndarray:
            a = new.hip(t)
            assert np.array_equal(a, old.hip(t))
            self.hips += 1
            return a

        def joints(hips: np.ndarray, soles: np.ndarray) -> bool:
            for moved in (soles, soles + self.rng.normal(0.0, 0.08, soles.shape)):
                verdict = new.joints(hips, moved)  # type: ignore[misc]
                assert verdict == old.joints(hips, moved)  # type: ignore[misc]
                self.verdicts[verdict] += 1
            return new.joints(hips, soles)  # type: ignore[misc]

        return Reach(hip, new.r_min, new.r_max, new.ankle, joints)


@pytest.mark.parametrize(
    ("name", "pitch_error"), [("paper_stairs", 0.0), ("stepping", 0.02), ("random", 0.0), ("random", 0.05)]
)
def test_walks_reach_equals_the_reference(name: str, pitch_error: float, monkeypatch: pytest.MonkeyPatch) -> None:
    """In walks (with and without a body-pitch error), the planned hip the swing checks its reach against is
    the reference's bit for bit, and the joint-limit verdict is the reference's, on the searched soles and on
    soles moved off them (both verdicts occur)."""
    checked = _CheckedReach(np.random.default_rng(2))
    monkeypatch.setattr(swing_legs, "_K", None)  # the Python search asks the reach at every search
    monkeypatch.setattr(SwingLegs, "_reach", lambda legs, sp: checked(legs, sp))
    if name == "random":
        terrain = Terrain.random(11, length=6.0, tread=(0.26, 0.40), ditch_width=(0.02, 0.04))
    else:
        terrain = Terrain.load(preset_path(name))
    Walker(terrain, WalkParams(pitch_error=pitch_error), seed=1).run()
    assert checked.hips > 10 and checked.verdicts[True] > 10 and checked.verdicts[False] > 0


def _generic(model: MeltranModel) -> MeltranModel:
    """The model with its IK's general paths forced: hip offsets treated as nonzero, limits as per leg."""
    model.__dict__["_offsets_zero"] = False
    model.__dict__["_limits_alike"] = None
    return model


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(1, 120), spread=st.sampled_from([0.02, 0.15, 0.6]))
def test_ik_general_paths_equal_the_reference(seed: int, n: int, spread: float) -> None:
    """With the shortcuts for zero hip offsets and legs of equal limits switched off, configurations still
    returns the reference's q and first bad index, and within_limits (in the swing's (cases, 2, N) layout) its
    verdict; with them on, within_limits is the reference's verdict too."""
    rng = np.random.default_rng(seed)
    hip = np.column_stack([rng.uniform(-0.1, 0.1, n), rng.uniform(0.2, 0.35, n)])
    pitch = rng.uniform(-0.3, 0.3, n) * (rng.uniform(size=n) < 0.7)
    left = np.column_stack([rng.normal(0.0, spread, n), rng.normal(0.0, spread / 4, n)])
    right = np.column_stack([rng.normal(0.0, spread, n), rng.normal(0.0, spread / 4, n)])
    q_ref, bad_ref = ik_reference.configurations(default_model(), hip, pitch, left, right)
    generic = _generic(MeltranModel())
    q, bad = generic.configurations(hip, pitch, left, right)
    assert bad == bad_ref and np.array_equal(q, q_ref)
    cases = np.array([-0.02, 0.0, 0.02])[:, None, None]
    many = np.tile(hip, (3, 1))
    expected = ik_reference.configurations(default_model(), many, np.repeat(cases[:, 0, 0], n), np.tile(left, (3, 1)),
                                           np.tile(right, (3, 1)))[1] == 3 * n  # fmt: skip
    sx, sz = np.stack([left[:, 0], right[:, 0]]), np.stack([left[:, 1], right[:, 1]])
    for model in (generic, default_model()):
        assert model.within_limits(hip[:, 0] + 0.0 * cases, hip[:, 1], cases, sx, sz) == expected


def _soles_at_angles(model: MeltranModel, hip: np.ndarray, pitch: np.ndarray, thigh: np.ndarray, knee: np.ndarray):  # type: ignore[no-untyped-def]
    """Flat soles (N, 2) [m] putting one leg at world thigh angle ``thigh`` and knee angle ``knee`` [rad]
    (forward kinematics: ankle = hip + l1 u(thigh) + l2 u(thigh + knee), u(phi) = (-sin phi, -cos phi))."""
    ax = hip[:, 0] - model.thigh * np.sin(thigh) - model.shank * np.sin(thigh + knee)
    az = hip[:, 1] - model.thigh * np.cos(thigh) - model.shank * np.cos(thigh + knee)
    return np.column_stack([ax, az - model.ankle_height])


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(1, 90), generic=st.booleans())
def test_ik_verdicts_at_the_joint_limits(seed: int, n: int, generic: bool) -> None:
    """Soles placed by forward kinematics at joint angles around every limit (hip, knee and ankle, each side,
    within 0.05 rad; about half the instants are past one): configurations' first bad index and q, and
    within_limits' verdict, are the reference's, with the shortcuts (zero hip offsets, equal limits) on and off."""
    model = _generic(MeltranModel()) if generic else default_model()
    rng = np.random.default_rng(seed)
    leg = model.legs["left"]
    hip = np.column_stack([rng.uniform(-0.1, 0.1, n), rng.uniform(0.2, 0.35, n)])
    pitch = rng.uniform(-0.1, 0.1, n) * (rng.uniform(size=n) < 0.5)
    which = rng.integers(0, 6, n)  # the limit each instant sits near: hip, knee, ankle x lower, upper
    near = np.array([leg.lower[j // 2] if j % 2 == 0 else leg.upper[j // 2] for j in which])
    off = rng.uniform(-0.05, 0.05, n)
    knee = np.where(which // 2 == 1, near + off, rng.uniform(0.3, 1.5, n))
    hip_angle = np.where(which // 2 == 0, near + off, rng.uniform(-0.5, 0.3, n))
    thigh = np.where(which // 2 == 2, -(near + off) - knee, hip_angle + pitch)  # ankle = -(thigh + knee)
    left = _soles_at_angles(model, hip, pitch, thigh, knee)
    right = _soles_at_angles(model, hip, pitch, pitch - 0.4, np.full(n, 0.8))  # well within its limits
    q, bad = model.configurations(hip, pitch, left, right)
    q_ref, bad_ref = ik_reference.configurations(default_model(), hip, pitch, left, right)
    assert bad == bad_ref and np.array_equal(q, q_ref)
    sx, sz = np.stack([left[:, 0], right[:, 0]]), np.stack([left[:, 1], right[:, 1]])
    for k in range(n):  # each instant alone: its own verdict
        one = ik_reference.configurations(default_model(), hip[k : k + 1], pitch[k : k + 1], left[k : k + 1],
                                          right[k : k + 1])[1] == 1  # fmt: skip
        assert model.within_limits(hip[k : k + 1, 0], hip[k : k + 1, 1], pitch[k : k + 1], sx[:, k : k + 1],
                                   sz[:, k : k + 1]) == one  # fmt: skip


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(20, 60), tilt=st.sampled_from([0.0, 0.02, 0.08]))
def test_surely_within_never_says_true_where_the_exact_check_says_false(seed: int, n: int, tilt: float) -> None:
    """MeltranModel.surely_within (bounds) is a sufficient condition for within_limits: on one leg's soles placed
    around every joint limit (within 0.05 rad), and on soles within the limits, for the hips shifted by +-4 mm
    and pitched by +-tilt, it says True only where the exact check (the other leg well within) says True, for
    all instants and for each alone; and it says True for some instants well within."""
    model = default_model()
    rng = np.random.default_rng(seed)
    leg = model.legs["left"]
    hip = np.column_stack([rng.uniform(-0.1, 0.1, n), rng.uniform(0.2, 0.35, n)])
    which = rng.integers(0, 6, n)
    near = np.array([leg.lower[j // 2] if j % 2 == 0 else leg.upper[j // 2] for j in which])
    off = rng.uniform(-0.05, 0.05, n) * (rng.uniform(size=n) < 0.7)
    knee = np.where(which // 2 == 1, near + off, rng.uniform(0.3, 1.5, n))
    hip_angle = np.where(which // 2 == 0, near + off, rng.uniform(-0.5, 0.3, n))
    thigh = np.where(which // 2 == 2, -(near + off) - knee, hip_angle)
    calm = _soles_at_angles(model, hip, np.zeros(n), rng.uniform(-0.3, 0.3, n), rng.uniform(0.6, 1.2, n))
    pitch = np.array(sorted({-tilt, tilt}))[:, None, None]
    shift = np.array([-0.004, 0.004])[:, None, None]
    cases_pitch = np.repeat(pitch, 2, axis=0)
    cases_shift = np.tile(shift, (len(pitch), 1, 1))
    said_true, exact_false = 0, 0
    for soles in (_soles_at_angles(model, hip, np.zeros(n), thigh, knee), calm):
        sx, sz = np.stack([soles[:, 0], hip[:, 0]]), np.stack([soles[:, 1], hip[:, 1] - 0.2])  # right: bent
        for k in [slice(0, n), *(slice(i, i + 1) for i in range(n))]:
            surely = model.surely_within(hip[k, 0], hip[k, 1], soles[k, 0], soles[k, 1], 0.004, (-tilt, tilt))
            exact = model.within_limits(hip[k, 0] + cases_shift, hip[k, 1], cases_pitch, sx[:, k], sz[:, k])
            assert exact or not surely
            said_true, exact_false = said_true + surely, exact_false + (not exact)
    assert said_true > 0 and exact_false > 0


def test_the_walks_joint_checks_are_decided_by_bounds() -> None:
    """In a walk, the swing's joint-limit checks are answered by bounds (LegIK.bounds_within, for the swing
    leg's samples or boxes and the support leg's box of hips): the exact angles (``within_limits``) are
    computed for few of the half-swing searches."""
    calls = {True: 0, False: 0}
    exact, searches = [0], [0]
    fast, limits = MeltranModel.bounds_within, MeltranModel.within_limits

    def counted(self: MeltranModel, *args):  # type: ignore[no-untyped-def]
        verdict = fast(self, *args)
        calls[verdict] += 1
        return verdict

    def counted_exact(self: MeltranModel, *args):  # type: ignore[no-untyped-def]
        exact[0] += 1
        return limits(self, *args)

    def searched(f):  # type: ignore[no-untyped-def]
        def g(*args, **kwargs):  # type: ignore[no-untyped-def]
            searches[0] += 1
            return f(*args, **kwargs)

        return g

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(swing_legs, "_K", None)  # the Python search
        patch.setattr(MeltranModel, "bounds_within", counted)
        patch.setattr(MeltranModel, "within_limits", counted_exact)
        patch.setattr(swing_legs, "lift_path", searched(lift_path))
        patch.setattr(swing_legs, "land_path", searched(land_path))
        Walker(Terrain.load(preset_path("paper_stairs")), WalkParams(), seed=1).run()
    assert calls[True] > 20 and searches[0] > 20 and exact[0] <= searches[0] // 10


@settings(max_examples=80, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    width=st.sampled_from([0.001, 0.05, 0.2]),
    height=st.floats(0.13, 0.33),
    tilt=st.sampled_from([0.0, 0.05]),
)
def test_box_within_never_says_true_where_the_exact_check_says_false(
    seed: int, width: float, height: float, tilt: float
) -> None:
    """MeltranModel.box_within (hips anywhere in a box over one sole) is a sufficient condition: where it says
    True, the exact check on hips spread over the box (its corners included), shifted by +-4 mm and pitched by
    +-tilt, says True; it says True for a box of comfortable hips."""
    model = default_model()
    rng = np.random.default_rng(seed)
    x0 = rng.uniform(-0.2, 0.2)
    hx = np.concatenate([[x0, x0 + width, x0, x0 + width], rng.uniform(x0, x0 + width, 60)])
    hz = np.concatenate([[height, height, height + 0.02, height + 0.02], rng.uniform(height, height + 0.02, 60)])
    sole = (rng.uniform(-0.15, 0.15), rng.uniform(-0.01, 0.01))
    pitch = np.repeat(np.array(sorted({-tilt, tilt})), 2)[:, None, None]
    shift = np.tile(np.array([-0.004, 0.004]), len(pitch) // 2)[:, None, None]
    other = np.stack([hx, hz - 0.2])  # the other leg bent, well within its limits
    sx, sz = np.stack([np.full_like(hx, sole[0]), other[0]]), np.stack([np.full_like(hx, sole[1]), other[1] - 0.03])
    box = ((x0, x0 + width), (height, height + 0.02))
    if model.box_within(*box, sole, 0.004, (-tilt, tilt)):
        assert model.within_limits(hx + shift, hz, pitch, sx, sz)
    assert model.box_within((-0.03, 0.03), (0.24, 0.25), (0.0, 0.0), 0.004, (-tilt, tilt))


@settings(max_examples=60, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    width=st.sampled_from([0.001, 0.02, 0.1]),
    height=st.floats(0.13, 0.33),
    tilt=st.sampled_from([0.0, 0.05]),
)
def test_sure_stance_never_says_true_where_the_exact_check_says_false(
    seed: int, width: float, height: float, tilt: float
) -> None:
    """SureStance (the support leg's bounds, answered from the boxes of offsets they passed before) is a
    sufficient condition: after a run of boxes around (kept grown ones among them), wherever it says True, the
    exact check on hips spread over the box (its corners included), shifted by +-4 mm and pitched by +-tilt,
    says True; and it says what box_bounds and bounds_within say on the box itself or True."""
    model = default_model()
    rng = np.random.default_rng(seed)
    sure = swing_legs.SureStance(model, (-tilt, tilt))
    pitch = np.repeat(np.array(sorted({-tilt, tilt})), 2)[:, None, None]
    shift = np.tile(np.array([-0.004, 0.004]), len(pitch) // 2)[:, None, None]
    for _ in range(12):
        x0, z0 = rng.uniform(-0.25, 0.25), height + rng.uniform(-0.05, 0.05)
        foot = (rng.uniform(-0.1, 0.1), rng.uniform(-0.02, 0.02))
        hips = (x0, x0 + width, z0, z0 + 0.02)
        hx = np.concatenate([[x0, x0 + width, x0, x0 + width], rng.uniform(x0, x0 + width, 60)])
        hz = np.concatenate([[z0, z0, z0 + 0.02, z0 + 0.02], rng.uniform(z0, z0 + 0.02, 60)])
        other = np.stack([hx, hz - 0.2])  # the other leg bent, well within its limits
        sx = np.stack([np.full_like(hx, foot[0]), other[0]])
        sz = np.stack([np.full_like(hx, foot[1]), other[1] - 0.03])
        said = sure(hips, foot)
        box = model.box_bounds((hips[0], hips[1]), (hips[2], hips[3]), foot)
        direct = box is not None and model.bounds_within(*box, 0.004, (-tilt, tilt))
        assert said or not direct  # the kept boxes add what they cover, never take away
        if said:
            assert model.within_limits(hx + shift, hz, pitch, sx, sz)


def test_sure_stance_answers_from_the_boxes_it_kept() -> None:
    """SureStance computes the bounds once for a box of hips it has not seen and answers a box inside the
    (grown) kept one without computing them again; a box whose bounds fail, one out of order and one over a
    NaN foot say False and are not kept."""
    model = default_model()
    sure = swing_legs.SureStance(model, (0.0, 0.0))
    calls = [0]
    within = model.bounds_within

    def counted(*args):  # type: ignore[no-untyped-def]
        calls[0] += 1
        return within(*args)

    model.bounds_within = counted  # type: ignore[method-assign]
    try:
        assert sure((-0.03, 0.03, 0.24, 0.25), (0.0, 0.0))
        first = calls[0]
        assert sure((-0.032, 0.031, 0.242, 0.251), (0.001, 0.0)) and calls[0] == first  # inside the grown box
        assert not sure((0.5, 0.6, 0.24, 0.25), (0.0, 0.0))  # far out of reach
        assert not sure((0.03, -0.03, 0.24, 0.25), (0.0, 0.0))  # out of order, as box_bounds says: no box
        assert not sure((-0.03, 0.03, 0.24, 0.25), (0.0, float("nan")))
        assert len(sure.sure) == 1
    finally:
        del model.bounds_within


@pytest.mark.parametrize("k", range(20))
def test_lift_candidate_k_is_the_path_lift_path_takes_at_k(k: int, monkeypatch: pytest.MonkeyPatch) -> None:
    """swing.lift_candidate(k) (what the compiled search's caller builds) is the path lift_path returns when
    its candidate k is the first that fits, for every k (the verdicts forced)."""
    from meltran_viz import swing_search
    from meltran_viz.swing import lift_candidate

    calls = [0]

    def fits(self: object, x: object, heights: object) -> bool:
        calls[0] += 1
        return calls[0] == k + 1

    monkeypatch.setattr(swing_search._Search, "fits", fits)
    ground = Ground(np.linspace(-0.2, 0.6, 100), np.zeros(100), 0.04)
    path = lift_path((0.0, 0.01), 0.15, 0.3, 0.7, ground, 0.02, 0.015, 0.03, None, True)
    _same_path(lift_candidate((0.0, 0.01), 0.15, 0.3, 0.7, 0.02 + 0.03, k), path)  # type: ignore[arg-type]


@pytest.mark.parametrize(("k", "grounded"), [(k, False) for k in range(25)] + [(k, True) for k in range(15)])
def test_land_candidate_k_is_the_path_land_path_takes_at_k(
    k: int, grounded: bool, monkeypatch: pytest.MonkeyPatch
) -> None:
    """swing.land_candidate(k) is the path land_path returns when its candidate k is the first that fits, in
    the air and from a sole at rest on its tread (the other falls), for every k."""
    from meltran_viz import swing_search
    from meltran_viz.swing import land_candidate

    calls = [0]

    def fits(self: object, x: object, heights: object) -> bool:
        calls[0] += 1
        return calls[0] == k + 1

    monkeypatch.setattr(swing_search._Search, "fits", fits)
    ground = Ground(np.linspace(-0.2, 0.6, 100), np.zeros(100), 0.04)
    start = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0)) if grounded else ((0.1, 0.6, -0.2), (0.05, 0.01, 0.0))
    path = land_path(start, (0.3, 0.01), 0.4, 0.8, ground, 0.02, 0.015, 0.03)  # type: ignore[arg-type]
    apex = max(start[1][0], 0.02 + 0.03)
    _same_path(land_candidate(start, (0.3, 0.01), 0.4, 0.8, apex, grounded, k), path)  # type: ignore[arg-type]
