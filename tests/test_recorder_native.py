"""The recorder's compiled kernel (meltran_viz/_c/recorder.c, ``Recorder._record_native``) against the Python
code it mirrors: each piece on many inputs (the swing rows, the readings straight down, eqs (7)-(10), the reach
bounds' box check), compared with ``==``/``np.array_equal``, and whole walks logged by both paths compared
byte for byte (``test_log._walk_bits``: every frame column, the sensed profile, the map log, the footholds,
the outcome). Skipped where the kernel is not built (``MELTRAN_NATIVE=0``: the walks are the Python code's)."""

from __future__ import annotations

import collections
import itertools
import math

import ik_reference
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from test_log import _walk_bits

from meltran_viz import Terrain, WalkParams, recorder
from meltran_viz.map_equations import absolute_point, detection_point, level_points
from meltran_viz.quintic import Profile, Quintic
from meltran_viz.resources import preset_path
from meltran_viz.sensor import SensorParams, UltrasonicSensor
from meltran_viz.swing import SwingPath
from meltran_viz.walk import default_model

K = recorder._K
pytestmark = pytest.mark.skipif(K is None, reason="the recorder's kernel is not built here (or MELTRAN_NATIVE=0)")


def _kernel_use(monkeypatch: pytest.MonkeyPatch) -> collections.Counter[bool]:
    """Counts the stretches the kernel recorded (True) and those it left to the Python code (False)."""
    seen: collections.Counter[bool] = collections.Counter()
    native = recorder.Recorder._record_native

    def counted(self: recorder.Recorder, *args: object) -> bool:
        done = native(self, *args)  # type: ignore[arg-type]
        seen[done] += 1
        return done

    monkeypatch.setattr(recorder.Recorder, "_record_native", counted)
    return seen


WALKS = [
    ("paper_stairs", {}),
    ("paper_stairs", {"double_support": True}),
    ("stepping", {}),
    ("ditch_cross", {"d": 0.01}),
    ("ditch_stop", {"push_time": 2.0, "push_impulse": 3.0}),  # the CoM is lost: the walk ends early
    ("random:7", {"max_time": 600.0}),  # bench_walk.py's course, shorter
    ("random:11", {}),
    ("random:12", {}),
    ("paper_stairs", {"pitch_error": 0.017}),  # a pitched body
    ("stepping", {"pitch_error": 0.03, "pitch_correction": False}),  # eqs (7)-(8) without the pitch: it falls
    ("random:9", {"pitch_error": 0.017, "mass_error": 0.1, "y_c_error": -0.05, "double_support": True}),
    ("paper_stairs", {"sensor_noise": 0.0002}),  # noise: drawn in Python between two kernel calls
    ("random:13", {"sensor_noise": 0.0005, "pitch_error": 0.017}),
    ("stepping", {"sensor_noise": 0.0002, "double_support": True}),
]


def _terrain(name: str) -> Terrain:
    if name == "random:7":
        return Terrain.random(7, length=6.0, tread=(0.26, 0.40), ditch_width=(0.02, 0.04))
    if name.startswith("random:"):
        seed = int(name.split(":")[1])
        return Terrain.random(seed, **({"step": (0.0005, 0.07)} if seed % 2 else {}))  # type: ignore[arg-type]
    return Terrain.load(preset_path(name))


@pytest.mark.parametrize(("name", "changes"), WALKS, ids=[f"{n}-{'-'.join(c) or 'default'}" for n, c in WALKS])
def test_a_walk_on_the_kernel_is_the_walk_on_the_python_code(
    monkeypatch: pytest.MonkeyPatch, name: str, changes: dict[str, object]
) -> None:
    """Every logged number of a walk, the kernel on and off (``_K`` None: the Python code), bit for bit; the
    kernel records nearly every stretch, upright or pitched, with and without sensor noise."""
    terrain, params = _terrain(name), WalkParams().replace(**changes)
    seen = _kernel_use(monkeypatch)
    on = _walk_bits(terrain, params)
    used = dict(seen)
    monkeypatch.setattr(recorder, "_K", None)
    seen.clear()
    off = _walk_bits(terrain, params)
    assert not seen  # (the Python code's walk: the kernel was not asked)
    assert on == off
    assert used.get(True, 0) >= 0.9 * (used.get(True, 0) + used.get(False, 0)) > 0


# -- the pieces, on many inputs --------------------------------------------------------------------------


def _profile(rng: np.random.Generator, cuts: list[float], centre: float, spread: float) -> Profile:
    """Consecutive random quintic pieces between the times ``cuts`` [s] (a repeated cut: a zero-length piece),
    positions around ``centre`` [m], speeds and accelerations of about ``spread`` [m/s], [m/s^2]."""
    state = (centre + spread * float(rng.normal()), spread * float(rng.normal()), 0.0)
    pieces = []
    for t0, t1 in itertools.pairwise(cuts):
        end = (centre + spread * float(rng.normal()), spread * float(rng.normal()), spread * float(rng.normal()))
        pieces.append(Quintic.between(t0, t1, state, end))
        state = end
    return Profile(tuple(pieces))


def _stretch(
    sensor: UltrasonicSensor,
    t: np.ndarray,
    hip: np.ndarray,
    swing: tuple[Profile, Profile] | tuple[float, float],
    support: tuple[float, float],
    swinging: int,
    foothold: tuple[float, float],
    head: tuple[float, float, float, float],
    bounded: bool = True,
) -> tuple[object, np.ndarray, np.ndarray]:
    """The kernel's answer, its swing rows and its readings for these rows (an upright body; not ``bounded``:
    the reach taken as proved)."""
    down = sensor.kernel_view()
    assert down is not None and K is not None
    legs = recorder._kernel_legs(default_model()) if bounded else None
    n = len(t)
    y = np.full(n, -1.0)
    moving = isinstance(swing[0], Profile)
    rows = np.full((n, 2), -1.0)
    pieces = (swing[0].pieces, swing[1].pieces) if moving else swing  # type: ignore[union-attr]
    out = K.stretch(t, hip, np.zeros(n), pieces, support, swinging, legs, down[0], down[1] + head, foothold,
                    rows if moving else None, y, None, False)  # fmt: skip
    return out, rows, y


def _check_stretch(seed: int, n: int, start: float, step: float, height: float, moving: bool,
                   offsets: tuple[float, float], resolution: float, tilt: float = 0.0) -> bool:  # fmt: skip
    """One random stretch through the kernel, checked against the Python code where the kernel takes it
    (``test_a_stretch_is_the_python_codes_numbers_bit_for_bit``); whether it took it. ``tilt`` [rad]: the
    body's pitch, about that much (with a little noise row to row, and now and then rows of 0; 0: upright)."""
    rng = np.random.default_rng(seed)
    terrain = Terrain.random(seed, step=(0.0005, 0.07)) if seed % 2 else Terrain.random(seed)
    sensor = UltrasonicSensor(terrain, SensorParams(resolution=resolution))
    t = start + step * np.arange(n)
    base = rng.uniform(terrain.start, terrain.x_end)
    foot = (base + float(rng.normal(0.0, 0.05)), float(rng.normal(0.0, 0.02)))
    hip = np.column_stack([base + np.cumsum(rng.uniform(0.0, 0.004, n)), height + rng.normal(0.0, 0.004, n)])
    hip[:, 1] += foot[1]
    t0 = start + float(rng.uniform(-0.05, 0.1))  # the path may start after the first rows
    x = _profile(rng, [t0, t0 + 0.1, t0 + 0.1, t0 + 0.25], foot[0], 0.08)
    z_cuts = [t0, t0 + 0.12, t0 + 0.3] if seed % 2 else [t0, t0 + 0.3]
    path = SwingPath((0.0, 0.0), (0.1, 0.0), t0, t0 + 0.3, 0.02, x, _profile(rng, z_cuts, foot[1] + 0.02, 0.01))
    rest = (foot[0] + float(rng.normal(0.0, 0.05)), foot[1])
    swinging = seed % 2
    head = (0.3 * float(rng.uniform()), -0.05 - 0.1 * float(rng.uniform()), *offsets)
    if tilt:
        return _check_tilted(sensor, t, hip, tilt, rng, (path.x, path.z) if moving else rest, foot, swinging, head)
    swing = (path.x, path.z) if moving else rest
    out, rows, y = _stretch(sensor, t, hip, swing, foot, swinging, foot, head)
    soles = [np.tile(foot, (n, 1)), np.tile(foot, (n, 1))]
    if moving:
        assert np.array_equal(rows, path.sample(t))  # (written before the reach is decided)
        soles[swinging] = rows
    else:
        soles[swinging] = np.tile(rest, (n, 1))
    reached = ik_reference.configurations(default_model(), hip, np.zeros(n), *soles)[1] == n
    if out == "reach" and reached:  # the bounds could not say, the exact IK could: record's second call
        out, rows, y = _stretch(sensor, t, hip, swing, foot, swinging, foot, head, bounded=False)
    if not isinstance(out, tuple):
        assert out is None or (out == "reach" and not reached)
        return False
    times, xs, zs = out
    assert times == t.tolist()
    assert reached
    box = (hip[:, 0].min(), hip[:, 0].max(), hip[:, 1].min(), hip[:, 1].max())
    box = (box[0] + head[0], box[1] + head[0], box[2] + head[1], box[3] + head[1])
    expected = sensor.read_down(hip, (head[0], head[1]), box)
    assert expected is not None
    assert repr(y.tolist()) == repr(expected.tolist())  # (repr: NaN where NaN, the sign of a zero)
    assert repr((xs, zs)) == repr(level_points(foot, hip, expected, head[2], head[3]))
    return True


def _check_tilted(
    sensor: UltrasonicSensor,
    t: np.ndarray,
    hip: np.ndarray,
    tilt: float,
    rng: np.random.Generator,
    swing: tuple[Profile, Profile] | tuple[float, float],
    foot: tuple[float, float],
    swinging: int,
    head: tuple[float, float, float, float],
) -> bool:
    """``_check_stretch`` for a pitched body: the kernel's poses (``poses``) against
    ``MeltranModel.sensor_poses``, its readings against ``UltrasonicSensor.read_many`` (beams past the
    largest incidence included), its points against ``detection_point`` and ``absolute_point`` with theta
    the pitch (corrected) or ``level_points`` (not), and the reach against the exact IK."""
    model = default_model()
    n = len(t)
    pitch = tilt + rng.normal(0.0, 0.002, n)
    if rng.uniform() < 0.2:
        pitch[: n // 2] = 0.0  # some rows upright
    corrected = bool(rng.uniform() < 0.7)
    down, legs = sensor.kernel_view(), recorder._kernel_legs(model)
    assert down is not None and K is not None
    origins, downs = np.full((n, 2), -1.0), np.full((n, 2), -1.0)
    pose = (*model._sensor_in_hip, *model._beam_in_hip)
    K.poses(hip, pitch, pose, origins, downs)
    ref_origins, ref_downs = model.sensor_poses(hip, pitch, False)
    assert np.array_equal(origins, ref_origins) and np.array_equal(downs, ref_downs)
    norms = list(map(math.hypot, downs[:, 0].tolist(), downs[:, 1].tolist()))
    moving = isinstance(swing[0], Profile)
    rows, y = np.full((n, 2), -1.0), np.full(n, -1.0)
    pieces = (swing[0].pieces, swing[1].pieces) if moving else swing  # type: ignore[union-attr]
    args = (pieces, foot, swinging, legs, down[0], down[1] + head, foot, rows if moving else None, y)
    if not pitch.any():
        return False
    assert K.stretch(t, hip, pitch, *args, None, False) == "tilted"  # (pitched: it asks for the poses)
    out = K.stretch(t, hip, pitch, *args, (origins, downs, norms, corrected), False)
    if not isinstance(out, tuple):
        assert out in (None, "reach")
        return False
    times, xs, zs = out
    assert times == t.tolist()
    soles = [np.tile(foot, (n, 1)), np.tile(foot, (n, 1))]
    if moving:
        path = SwingPath((0.0, 0.0), (0.1, 0.0), 0.0, 1.0, 0.02, *swing)  # type: ignore[arg-type]
        assert np.array_equal(rows, path.sample(t))
        soles[swinging] = rows
    else:
        soles[swinging] = np.tile(swing, (n, 1))
    assert ik_reference.configurations(model, hip, pitch, *soles)[1] == n
    expected = sensor.read_many(ref_origins, ref_downs)
    assert repr(y.tolist()) == repr(expected.tolist())
    s_x, s_y = head[2], head[3]
    if corrected:
        rel = detection_point(hip[:, 0] - foot[0], hip[:, 1] - foot[1], expected, pitch, s_x, s_y)
        ref = tuple(a.tolist() for a in absolute_point(foot, rel))
    else:
        ref = level_points(foot, hip, expected, s_x, s_y)
    assert repr((xs, zs)) == repr(ref)
    return True


_OFFSETS = [(0.3, 0.05), (0.12, 0.0), (0.0, 0.04), (0.0, 0.0), (0.07, -0.02)]  # (S_x, S_y) [m]: level_points' forms
_RESOLUTIONS = [0.0003, 0.001, 0.01]  # [m]


@settings(max_examples=300, deadline=None)
@given(
    seed=st.integers(0, 100_000),
    n=st.integers(1, 40),
    start=st.floats(0.01, 2.0),
    step=st.sampled_from([0.0, 0.01, 0.003]),
    height=st.floats(0.16, 0.32),
    moving=st.booleans(),
    offsets=st.sampled_from(_OFFSETS),
    resolution=st.sampled_from(_RESOLUTIONS),
)
def test_a_stretch_is_the_python_codes_numbers_bit_for_bit(
    seed: int,
    n: int,
    start: float,
    step: float,
    height: float,
    moving: bool,
    offsets: tuple[float, float],
    resolution: float,
) -> None:
    """The kernel's stretch against the Python functions it mirrors, where it takes the rows: the swing rows
    (``SwingPath.sample``: windows inside a piece, across pieces and a zero-length one, before and past the
    path), the readings (``UltrasonicSensor.read_down`` on the hips' box: ditches, steps, heads near the
    treads' ends, readings outside the range window), eqs (7)-(10) (``level_points``, its short and general
    forms), the rows' times; and where it says the legs reach, the exact IK agrees for every row (it must
    never say so wrongly). Hips wander over the terrain at heights from crouched to stretched."""
    _check_stretch(seed, n, start, step, height, moving, offsets, resolution)


@settings(max_examples=300, deadline=None)
@given(
    seed=st.integers(0, 100_000),
    n=st.integers(1, 40),
    start=st.floats(0.01, 2.0),
    height=st.floats(0.16, 0.32),
    moving=st.booleans(),
    offsets=st.sampled_from(_OFFSETS),
    resolution=st.sampled_from(_RESOLUTIONS),
    tilt=st.sampled_from([0.001, -0.02, 0.05, 0.15, -0.16, 0.3]),
)
def test_a_pitched_stretch_is_the_python_codes_numbers_bit_for_bit(
    seed: int,
    n: int,
    start: float,
    height: float,
    moving: bool,
    offsets: tuple[float, float],
    resolution: float,
    tilt: float,
) -> None:
    """The same for a pitched body (``_check_tilted``): pitches from a hair to past the sensor's largest
    incidence (9 degrees: no echo), with and without eqs (7)-(8)'s correction."""
    _check_stretch(seed, n, start, 0.01, height, moving, offsets, resolution, tilt)


@settings(max_examples=200, deadline=None)
@given(
    seed=st.integers(0, 100_000),
    n=st.integers(1, 40),
    height=st.floats(0.16, 0.32),
    tilt=st.sampled_from([0.0, 0.0, 0.01, -0.05, 0.2]),
    corrected=st.booleans(),
    noise=st.sampled_from([0.0, 0.0005, 0.01]),
    dropout=st.sampled_from([0.0, 0.1, 0.9]),
)
def test_a_noisy_sensors_readings_are_drawn_as_read_many_draws_them(
    seed: int, n: int, height: float, tilt: float, corrected: bool, noise: float, dropout: float
) -> None:
    """With noise or dropouts the kernel gives the exact ranges (``exact``) and ``UltrasonicSensor.faults``
    draws them: the readings and the generator's state after them are ``read_many``'s on the reference
    poses (a twin sensor of the same seed), and ``points`` gives eqs (7)-(10) as the Python code."""
    model = default_model()
    rng = np.random.default_rng(seed)
    terrain = Terrain.random(seed, step=(0.0005, 0.07)) if seed % 2 else Terrain.random(seed)
    params = SensorParams(noise=noise, dropout=dropout if noise or dropout else 0.1)
    sensor, twin = UltrasonicSensor(terrain, params, seed=seed), UltrasonicSensor(terrain, params, seed=seed)
    base = rng.uniform(terrain.start, terrain.x_end)
    foot = (base, float(rng.normal(0.0, 0.02)))
    t = 1.0 + 0.01 * np.arange(n)
    hip = np.column_stack([base + np.cumsum(rng.uniform(0.0, 0.004, n)), foot[1] + height + rng.normal(0, 0.004, n)])
    pitch = tilt + rng.normal(0.0, 0.002, n) if tilt else np.zeros(n)
    treads, beam, noisy = sensor.kernel_view()
    legs, head = recorder._kernel_legs(model), (*model.upright_head, *model.sensor_offset)
    assert noisy and K is not None
    y = np.full(n, -1.0)
    args = (foot, foot, 0, legs, treads, beam + head, foot, None, y)
    upright = not pitch.any()
    pose = None
    if not upright:
        origins, downs = np.empty((n, 2)), np.empty((n, 2))
        K.poses(hip, pitch, (*model._sensor_in_hip, *model._beam_in_hip), origins, downs)
        pose = (origins, downs, list(map(math.hypot, downs[:, 0].tolist(), downs[:, 1].tolist())), corrected)
    out = K.stretch(t, hip, pitch, *args, pose, True)
    if not isinstance(out, tuple):
        return
    assert isinstance(out, tuple) and out[0] == t.tolist() and out[1:] == (None, None)
    readings = sensor.faults(y)
    ref_origins, ref_downs = model.sensor_poses(hip, pitch, upright)
    expected = twin.read_many(ref_origins, ref_downs)
    assert repr(readings.tolist()) == repr(expected.tolist())
    assert repr(sensor._rng.random()) == repr(twin._rng.random())  # (as many draws)
    turned = corrected and not upright
    xs, zs = K.points(hip, pitch, readings, foot, head[2:], turned)
    if turned:
        rel = detection_point(hip[:, 0] - foot[0], hip[:, 1] - foot[1], expected, pitch, head[2], head[3])
        ref = tuple(a.tolist() for a in absolute_point(foot, rel))
    else:
        ref = level_points(foot, hip, expected, head[2], head[3])
    assert repr((xs, zs)) == repr(ref)


def test_the_kernel_takes_most_stretches_within_reach() -> None:
    """The cases of the test above with hips the legs reach: the kernel takes most (so that test compares)."""
    rng = np.random.default_rng(5)
    taken = 0
    for seed in range(200):
        n, start = int(rng.integers(1, 40)), float(rng.uniform(0.01, 2.0))
        offsets, resolution = _OFFSETS[seed % len(_OFFSETS)], _RESOLUTIONS[seed % len(_RESOLUTIONS)]
        tilt = (0.0, 0.01, -0.03)[seed % 3]
        taken += _check_stretch(seed, n, start, 0.01, 0.25, seed % 3 > 0, offsets, resolution, tilt)
    assert taken >= 150


def test_a_stretch_the_kernel_takes_and_those_it_leaves() -> None:
    """An upright stretch over a tread is taken (the example the hypothesis test's taken cases are like); a
    pitched body asks for its poses ("tilted"), a leg out of reach for the exact IK ("reach"); a NaN hip, a
    time -0.0, a head below the lowest tread are left to the Python code (None), as are profiles of too many
    pieces or decreasing starts."""
    sensor = UltrasonicSensor(Terrain.load(preset_path("paper_stairs")))
    n = 12
    t = 1.0 + 0.01 * np.arange(n)
    hip = np.column_stack([np.linspace(0.2, 0.23, n), np.full(n, 0.25)])
    foot = (0.2, 0.0)
    head = (0.3, -0.05, 0.3, 0.05)
    out, _, y = _stretch(sensor, t, hip, foot, foot, 0, foot, head)
    assert out is not None and np.isfinite(y).all()
    legs, down = recorder._kernel_legs(default_model()), sensor.kernel_view()
    assert K is not None and down is not None

    def taken(**change: object) -> object:
        args = {"t": t, "hip": hip, "pitch": np.zeros(n), "swing": foot, "legs": legs}
        args.update(change)
        out = K.stretch(args["t"], args["hip"], args["pitch"], args["swing"], foot, 0, args["legs"], down[0],
                        down[1] + head, foot, args.get("rows"), np.empty(n), None, False)  # fmt: skip
        return isinstance(out, tuple) or out

    assert taken() is True
    assert taken(pitch=np.full(n, -0.0)) is True  # (np.count_nonzero: -0.0 is a zero)
    assert taken(pitch=np.array([0.0] * (n - 1) + [1e-300])) == "tilted"  # pitched: ask with its poses
    assert taken(pitch=np.array([math.nan] + [0.0] * (n - 1))) is None
    assert taken(pitch=np.array([0.0, math.inf] + [0.01] * (n - 2))) is None
    for bad in (math.nan, math.inf):
        h = hip.copy()
        h[3, 1] = bad
        assert taken(hip=h) is None
    assert taken(t=np.array([-0.0] + t[1:].tolist())) is None
    h = hip.copy()
    h[5, 1] += 0.2  # out of reach
    assert taken(hip=h) == "reach"  # (the caller asks the exact IK)
    assert taken(hip=h, legs=None) is True  # (the caller has proved the reach)
    assert taken(hip=hip - (0.0, 0.3)) == "reach"  # a leg bent past its limits
    assert taken(hip=hip - (0.0, 0.3), legs=None) is None  # the heads below the ground
    piece = Quintic(0.5, 1.5, (0.2, 0.0, 0.0, 0.0, 0.0, 0.0))
    assert taken(swing=((piece,), (Quintic(0.5, 1.5, (0.0,) * 6),)), rows=np.empty((n, 2))) is True
    assert taken(swing=((piece,) * 9, (piece,)), rows=np.empty((n, 2))) is None
    late = Quintic(0.9, 1.5, piece.c)
    assert taken(swing=((late, piece), (piece,)), rows=np.empty((n, 2))) is None


def test_the_kernel_refuses_wrong_arguments_with_an_exception() -> None:
    """Wrong lengths, types and shapes raise (TypeError, ValueError), never crash."""
    assert K is not None
    sensor = UltrasonicSensor(Terrain.load(preset_path("paper_stairs")))
    down = sensor.kernel_view()
    assert down is not None
    legs = recorder._kernel_legs(default_model())
    n = 5
    t, hip, foot = 1.0 + 0.01 * np.arange(n), np.column_stack([np.full(n, 0.2), np.full(n, 0.25)]), (0.2, 0.0)
    sensing = down[1] + (0.3, -0.05, 0.3, 0.05)
    good = [t, hip, np.zeros(n), foot, foot, 0, legs, down[0], sensing, foot, None, np.empty(n), None, False]
    assert K.stretch(*good) is not None
    origins, downs = np.empty((n, 2)), np.empty((n, 2))
    pose = (0.3, -0.05, 0.0, -1.0)
    K.poses(hip, np.full(n, 0.01), pose, origins, downs)
    tilted = list(good)
    tilted[2], tilted[12] = np.full(n, 0.01), (origins, downs, [1.0] * n, True)
    assert isinstance(K.stretch(*tilted), tuple)
    for value in ((origins, downs, [1.0] * n), (origins[:3], downs, [1.0] * n, True), (origins, downs.T, [1.0] * n, 1),
                  (origins, downs, [1.0] * (n - 1), True), (origins, downs, ["1"] * n, True), 3.0):  # fmt: skip
        args = list(tilted)
        args[12] = value
        with pytest.raises((TypeError, ValueError)):
            K.stretch(*args)
    for index, value in ((0, hip[:3]), (1, np.zeros(n + 1)), (2, pose[:3]), (3, origins[:3]), (4, downs.T)):
        args = [hip, np.full(n, 0.01), pose, origins, downs]
        args[index] = value
        with pytest.raises((TypeError, ValueError)):
            K.poses(*args)
    piece = Quintic(0.5, 1.5, (0.2, 0.0, 0.0, 0.0, 0.0, 0.0))
    wrong = {
        0: [t.astype(np.float32), t[:3], t.reshape(1, n), "t", None],
        1: [hip[:, 0], hip[:3], np.ones((n, 3)), hip.astype(int)],
        2: [np.zeros(n + 1), np.zeros(n, dtype=int)],
        3: [(0.2,), (0.2, "z"), None],
        4: [(0.2, 0.0, 0.0), "ab"],
        5: [2, -1, "0", 0.5],
        6: [legs[:-1], (*legs[:-1], "x")],
        7: [down[0][:3], (down[0][0], down[0][1][:-1], down[0][2], down[0][3]), (down[0][0], ["x"], ["y"], [1.0], 0.0)],
        8: [sensing[:-1]],
        9: [(0.2,)],
        11: [np.empty(n + 1), np.empty(n, dtype=np.float32), np.empty(n)[::-1], np.empty(0)],
    }  # fmt: skip
    for index, values in wrong.items():
        for value in values:
            args = list(good)
            args[index] = value
            with pytest.raises((TypeError, ValueError)):
                K.stretch(*args)
    readonly = np.empty(n)
    readonly.flags.writeable = False
    moving = list(good)
    flat = Quintic(0.5, 1.5, (0.0,) * 6)  # the swing sole on the ground
    moving[3], moving[10] = ((piece,), (flat,)), np.empty((n, 2))
    assert K.stretch(*moving) is not None
    for value in (readonly, np.empty((n, 3)), np.empty((n + 1, 2))):
        args = list(moving)
        args[10] = value
        with pytest.raises((TypeError, ValueError)):
            K.stretch(*args)
    for swing in (((),), ((), ()), ((piece,), ("piece",)), ((Quintic(0.5, 1.5, (0.0,) * 5),), (flat,)), 3.0):  # type: ignore[arg-type]
        args = list(moving)
        args[3] = swing
        with pytest.raises((TypeError, ValueError, AttributeError)):
            K.stretch(*args)
    with pytest.raises(TypeError):
        K.stretch(*good[:-1])
    with pytest.raises(ValueError):
        K.reach_box(legs[:3], 0.0, 0.1, 0.2, 0.3, 0.0, 0.0)
    with pytest.raises(TypeError):
        K.reach_box(legs, 0.0, 0.1, 0.2, 0.3)


@settings(max_examples=500, deadline=None)
@given(
    x=st.floats(-0.3, 0.3),
    width=st.floats(0.0, 0.2),
    z=st.floats(0.0, 0.45),
    height=st.floats(0.0, 0.1),
    pitch=st.floats(-0.3, 0.3),
    spread=st.sampled_from([0.0, 0.0, 0.01, 0.1]),
)
def test_the_kernels_reach_box_is_leg_bounds_box_check(
    x: float, width: float, z: float, height: float, pitch: float, spread: float
) -> None:
    """recorder.c's ``box_surely`` gives ``LegBounds._offsets_within``'s verdict on boxes of hip-minus-sole
    offsets around the legs' reach (crouched past the knee's limit, stretched out of it, leaning far
    forward and back) and ranges of body pitch; True only where the exact IK reaches the box's corners and
    centre at the pitch range's ends."""
    model = default_model()
    legs = recorder._kernel_legs(model)
    assert K is not None and legs is not None
    box, tilt = (x, x + width, z, z + height), (pitch, pitch + spread)
    verdict = K.reach_box(legs, *box, *tilt)
    assert verdict == model._offsets_within(box, tilt)
    if verdict:
        hx = np.array([box[0], box[1], box[0], box[1], 0.5 * (box[0] + box[1])] * 2)
        hz = np.array([box[2], box[2], box[3], box[3], 0.5 * (box[2] + box[3])] * 2)
        hip = np.column_stack([hx, hz])
        zero = np.zeros((10, 2))
        assert ik_reference.configurations(model, hip, np.repeat(tilt, 5), zero, zero)[1] == 10
