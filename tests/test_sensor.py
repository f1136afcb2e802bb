"""The ultrasonic sensor of §5.1: geometry of the beam, echoes, quantisation, window, faults."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from meltran_viz.errors import ParameterError
from meltran_viz.robot import MeltranModel, SensorPose
from meltran_viz.sensor import SensorParams, UltrasonicSensor, beam_point, hip_pitch_pose
from meltran_viz.terrain import Segment, Terrain
from tests.sensor_heads import heads_near_edge
from tests.sensor_heads import model as robot_model

S_X, S_Y = 0.30, 0.05  # [m] sensor head from the hip
RES = 0.0003  # [m] default resolution


def terrain(*segments: tuple[float, float | None]) -> Terrain:
    """Segments (length, height) from x0 = -0.30 m, start 0, goal at the start."""
    return Terrain(tuple(Segment(length, h) for length, h in segments), goal=0.0)


FLAT = terrain((2.0, 0.0))  # floor from -0.30 to 1.70 m


def test_hip_pitch_pose_is_the_exact_rotation() -> None:
    """At 30 deg the head is at hip + R(p)(S_x, -S_y) and the beam along R(p)(0, -1).

    cos 30 = 0.8660254, sin 30 = 0.5; hip (0, 0.25):
    x = 0.30 * 0.8660254 - 0.05 * 0.5 = 0.2348076; z = 0.25 - 0.30 * 0.5 - 0.05 * 0.8660254 = 0.0566987;
    beam (-0.5, -0.8660254): leaning the body forward tilts the beam back.
    """
    pose = hip_pitch_pose((0.0, 0.25), math.radians(30.0), S_X, S_Y)
    assert pose.origin == pytest.approx((0.2348076, 0.0566987), abs=1e-7)
    assert pose.down == pytest.approx((-0.5, -0.8660254), abs=1e-7)
    level = hip_pitch_pose((0.1, 0.25), 0.0, S_X, S_Y)
    assert level.origin == pytest.approx((0.40, 0.20))
    assert level.down == pytest.approx((0.0, -1.0))


def test_hip_pitch_pose_agrees_with_the_robot_model() -> None:
    """The closed form and MeltranModel.sensor_pose (from the URDF) give the same pose."""
    model = MeltranModel()
    s_x, s_y = model.sensor_offset
    for pitch in (-0.2, -0.017, 0.0, 0.017, 0.2):
        ours = hip_pitch_pose((0.3, 0.26), pitch, s_x, s_y)
        theirs = model.sensor_pose((0.3, 0.26), pitch)
        assert ours.origin == pytest.approx(theirs.origin, abs=1e-12)
        assert ours.down == pytest.approx(theirs.down, abs=1e-12)


def test_flat_ground_reads_the_head_height() -> None:
    """Hip 0.25 m above flat ground, S_y = 0.05 m, level body: y_sens = 0.20 m to the resolution."""
    y = UltrasonicSensor(FLAT).read(hip_pitch_pose((0.0, 0.25), 0.0, S_X, S_Y))
    assert y is not None
    assert abs(y - 0.20) <= RES / 2


def test_ditch_and_terrain_end_give_no_echo() -> None:
    """Over a ditch, past the end of the terrain and before its start there is nothing to echo."""
    ground = terrain((0.5, 0.0), (0.1, None), (0.3, 0.0))  # ditch [0.2, 0.3], end at 0.6
    sensor = UltrasonicSensor(ground)
    assert sensor.read(hip_pitch_pose((-0.05, 0.25), 0.0, S_X, S_Y)) is None  # head over x = 0.25
    assert sensor.read(hip_pitch_pose((0.35, 0.25), 0.0, S_X, S_Y)) is None  # head over x = 0.65
    assert sensor.read(hip_pitch_pose((-0.65, 0.25), 0.0, S_X, S_Y)) is None  # head over x = -0.35
    assert sensor.read(hip_pitch_pose((-0.15, 0.25), 0.0, S_X, S_Y)) is not None  # x = 0.15: floor


def test_beam_half_over_a_higher_tread_gives_the_nearer_distance() -> None:
    """The 2 mm beam straddling a riser echoes from the higher tread, whichever side it is on.

    Up step at x = 0.40 (0 -> 0.019 m): head at 0.3995 covers [0.3985, 0.4005] -> 0.20 - 0.019 = 0.181 m;
    head at 0.3985 covers [0.3975, 0.3995] -> only the floor, 0.20 m. Down step at x = 0.60 (0.019 -> 0):
    head at 0.6005 still covers the higher tread -> 0.181 m; at 0.6015 -> 0.20 m.
    """
    ground = terrain((0.70, 0.0), (0.20, 0.019), (0.5, 0.0))
    sensor = UltrasonicSensor(ground)

    def at(x: float) -> float | None:
        return sensor.read(hip_pitch_pose((x - S_X, 0.25), 0.0, S_X, S_Y))

    for x, expected in ((0.3995, 0.181), (0.3985, 0.200), (0.6005, 0.181), (0.6015, 0.200)):
        y = at(x)
        assert y is not None and abs(y - expected) <= RES / 2, (x, y)


def test_readings_are_quantised_to_the_resolution() -> None:
    """Every reading is a multiple of 0.3 mm and within half of it of the true range."""
    sensor = UltrasonicSensor(FLAT)
    for k in range(30):
        z_hip = 0.25 + 0.00007 * k
        y = sensor.read(hip_pitch_pose((0.0, z_hip), 0.0, S_X, S_Y))
        assert y is not None
        assert abs(y / RES - round(y / RES)) < 1e-6
        assert abs(y - (z_hip - S_Y)) <= RES / 2 + 1e-12


def test_range_window() -> None:
    """Ranges below 0.02 m or above 0.50 m give no echo; inside the window they do."""
    sensor = UltrasonicSensor(FLAT)
    for head_height, echoes in ((0.015, False), (0.025, True), (0.49, True), (0.55, False)):
        y = sensor.read(hip_pitch_pose((0.0, head_height + S_Y), 0.0, S_X, S_Y))
        assert (y is not None) == echoes, head_height


def test_tilted_beam_reads_along_the_ray_and_stops_past_9_degrees() -> None:
    """A beam tilted by p reads z_head / cos p on flat ground; beyond 9 deg the tread gives no echo.

    At 8.5 deg: z_head = 0.25 - 0.30 sin p - 0.05 cos p, range = z_head / cos p.
    """
    sensor = UltrasonicSensor(FLAT)
    for deg in (-8.5, 5.0, 8.5):
        p = math.radians(deg)
        pose = hip_pitch_pose((0.0, 0.25), p, S_X, S_Y)
        y = sensor.read(pose)
        assert y is not None and abs(y - pose.origin[1] / math.cos(p)) <= RES / 2
        assert beam_point(pose, pose.origin[1] / math.cos(p))[1] == pytest.approx(0.0, abs=1e-12)
    for deg in (-9.5, 9.5, 30.0):
        assert sensor.read(hip_pitch_pose((0.0, 0.25), math.radians(deg), S_X, S_Y)) is None


def test_tilted_beam_meets_the_tread_where_the_ray_lands() -> None:
    """Tilted by 5 deg, the beam lands behind the head by z tan p: it sees the step there, not below."""
    p = math.radians(5.0)
    pose = hip_pitch_pose((0.0, 0.25), p, S_X, S_Y)
    land = pose.origin[0] - pose.origin[1] * math.tan(p)  # where the ray meets z = 0
    ground = terrain((0.30 + land + 0.005, 0.0), (0.5, 0.019))  # step 5 mm past the landing point
    y = UltrasonicSensor(ground).read(pose)
    assert y is not None and abs(y - pose.origin[1] / math.cos(p)) <= RES / 2


def test_noise_and_dropout_are_off_by_default() -> None:
    """With default parameters a reading is exact up to quantisation and never drops."""
    sensor = UltrasonicSensor(FLAT)
    pose = hip_pitch_pose((0.0, 0.25), 0.0, S_X, S_Y)
    readings = {sensor.read(pose) for _ in range(200)}
    assert len(readings) == 1 and None not in readings


def test_noise_and_dropout_are_seeded_and_reproducible() -> None:
    """Same seed, same readings; another seed, others; their spread and dropout rate match the params."""
    params = SensorParams(noise=0.001, dropout=0.2)
    pose = hip_pitch_pose((0.0, 0.25), 0.0, S_X, S_Y)

    def run(seed: int) -> list[float | None]:
        sensor = UltrasonicSensor(FLAT, params, seed=seed)
        return [sensor.read(pose) for _ in range(3000)]

    a, b, c = run(1), run(1), run(2)
    assert a == b
    assert a != c
    echoes = np.array([y for y in a if y is not None])
    assert 0.17 < 1 - len(echoes) / len(a) < 0.23
    assert 0.0009 < echoes.std() < 0.0011
    assert abs(echoes.mean() - 0.20) < 0.0001


def test_terrain_can_be_replaced_during_a_walk() -> None:
    """Assigning a new terrain changes what the next reading sees."""
    sensor = UltrasonicSensor(FLAT)
    pose = hip_pitch_pose((0.0, 0.25), 0.0, S_X, S_Y)
    assert sensor.read(pose) is not None
    sensor.terrain = terrain((0.5, 0.0), (0.2, None), (0.5, 0.0))  # a ditch under the head
    assert sensor.read(pose) is None


@pytest.mark.parametrize(
    "field, value",
    [("beam_diameter", 0.0), ("resolution", -1e-4), ("range_min", 0.6), ("noise", -0.1), ("dropout", 1.5)],
)
def test_bad_sensor_params_are_refused(field: str, value: float) -> None:
    """Impossible sensor parameters raise ParameterError naming the field."""
    with pytest.raises(ParameterError, match=field):
        SensorParams(**{field: value})


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    seed=st.integers(0, 10_000),
    noise=st.sampled_from([0.0, 0.0005, 0.003]),
    dropout=st.sampled_from([0.0, 0.2]),
    pitch=st.floats(-0.25, 0.25),
    n=st.integers(0, 40),
)
def test_batch_readings_equal_one_reading_at_a_time(
    seed: int, noise: float, dropout: float, pitch: float, n: int
) -> None:
    """read_many over N poses returns exactly (bit for bit) the N readings read() gives one at a time, noise
    and dropouts included (the same generator draws in the same order), over steps, ditches and the end."""
    ground = Terrain.random(seed % 50, length=2.0, step=(0.02, 0.08))
    rng = np.random.default_rng(seed)
    hips = np.column_stack((rng.uniform(-0.4, 2.0, n), rng.uniform(0.2, 0.5, n)))
    pitches = np.where(rng.random(n) < 0.5, 0.0, rng.uniform(-abs(pitch), abs(pitch) + 1e-9, n))
    model = robot_model()
    params = SensorParams(noise=noise, dropout=dropout)
    one, many = UltrasonicSensor(ground, params, seed=seed), UltrasonicSensor(ground, params, seed=seed)
    expected = []
    for hip, p in zip(hips.tolist(), pitches.tolist(), strict=True):
        y = one.read(model.sensor_pose((hip[0], hip[1]), p))
        expected.append(math.nan if y is None else y)
    origins, downs = model.sensor_poses(hips, pitches)
    for i, (hip, p) in enumerate(zip(hips.tolist(), pitches.tolist(), strict=True)):
        pose = model.sensor_pose((hip[0], hip[1]), p)
        assert (tuple(origins[i]), tuple(downs[i])) == (pose.origin, pose.down)
    got = many.read_many(origins, downs)
    assert np.array_equal(got, np.array(expected), equal_nan=True)


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    seed=st.integers(0, 10_000),
    edge=st.integers(0, 100),
    offset=st.floats(-0.01, 0.01),
    span=st.sampled_from([0.0, 0.002, 0.03, 0.3]),
    height=st.floats(-0.02, 0.5),
    pitch=st.floats(-0.25, 0.25),
    n=st.integers(1, 40),
)
def test_echo_ranges_equal_echo_range_on_short_stretches(
    seed: int, edge: int, offset: float, span: float, height: float, pitch: float, n: int
) -> None:
    """echo_ranges over N heads close together near a tread's edge (one stretch's readings: the treads are
    looked up once for all) gives bit for bit echo_range's exact range of each, heads below some treads and
    beams past 9 degrees included."""
    ground, hips, rng = heads_near_edge(seed, edge, offset, span, height, n)
    pitches = rng.uniform(-abs(pitch), abs(pitch) + 1e-9, n)
    model = robot_model()
    sensor = UltrasonicSensor(ground)
    origins, downs = model.sensor_poses(hips, pitches)
    expected = []
    for hip, p in zip(hips.tolist(), pitches.tolist(), strict=True):
        y = sensor.echo_range(model.sensor_pose((hip[0], hip[1]), p))
        expected.append(math.nan if y is None else y)
    assert np.array_equal(sensor.echo_ranges(origins, downs), np.array(expected), equal_nan=True)


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    seed=st.integers(0, 10_000),
    edge=st.integers(0, 100),
    offset=st.floats(-0.01, 0.01),
    span=st.sampled_from([0.0, 0.002, 0.03, 0.3]),
    height=st.floats(-0.02, 0.5),
    tilt=st.sampled_from([0.0, 0.05, 0.3]),
    n=st.integers(1, 40),
    broken=st.sampled_from([None, math.nan, math.inf]),
)
def test_beams_along_one_direction_read_as_one_at_a_time(
    seed: int, edge: int, offset: float, span: float, height: float, tilt: float, n: int, broken: float | None
) -> None:
    """Beams all pointing one way (an upright body: sensor_poses gives one direction broadcast to every row,
    worked out once) give bit for bit echo_range's range of each head, and the same as the same directions
    given row by row: heads around a tread's edge, below some treads, one direction tilted (past 9 degrees
    too); with a head at NaN or infinity, what the directions given row by row give."""
    ground, hips, rng = heads_near_edge(seed, edge, offset, span, height, n, broken)
    model = robot_model()
    sensor = UltrasonicSensor(ground)
    if tilt == 0.0:
        origins, downs = model.sensor_poses(hips, np.zeros(n))
        assert downs.strides[0] == 0  # one direction for all: the path under test
    else:
        origins = hips + (S_X, -0.05)
        downs = np.broadcast_to(np.array((-math.sin(tilt), -math.cos(tilt))), (n, 2))
    expected = []
    for o, d in zip(origins.tolist(), downs.tolist(), strict=True):
        y = sensor.echo_range(SensorPose((o[0], o[1]), (d[0], d[1])))
        expected.append(math.nan if y is None else y)
    with np.errstate(invalid="ignore"):  # (an infinite head: inf * 0 on the way, as in echo_ranges row by row)
        got = sensor.echo_ranges(origins, downs)
        by_row = sensor.echo_ranges(origins, np.array(downs))
    if broken is None:
        assert np.array_equal(got, np.array(expected), equal_nan=True)
    assert np.array_equal(got, by_row, equal_nan=True)
