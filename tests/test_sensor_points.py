"""The sensing of a stretch as the recorder does it, against the general forms, bit for bit: eqs (7)-(10) of a
level body (``map_equations.level_points``), an upright body's readings given the heads' box
(``UltrasonicSensor.read_many``), the box from the reach bounds (``LegBounds.surely_reach_over``)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from meltran_viz.map_equations import absolute_point, detection_point, level_points
from meltran_viz.robot import SensorPose
from meltran_viz.sensor import UltrasonicSensor
from tests.sensor_heads import heads_near_edge
from tests.sensor_heads import model as robot_model

_ZERO = np.zeros(())  # [rad] theta 0 for every row


def _general(
    foothold: tuple[float, float], hip: np.ndarray, y: np.ndarray, s_x: float, s_y: float
) -> tuple[list[float], list[float]]:
    fx, fz = foothold
    x, z = absolute_point(foothold, detection_point(hip[:, 0] - fx, hip[:, 1] - fz, y, _ZERO, s_x, s_y))
    return x.tolist(), z.tolist()


def _bits(values: list[float]) -> list[bytes]:
    return [np.float64(v).tobytes() for v in values]  # NaN == NaN and -0.0 != 0.0 here


_readings = st.one_of(st.floats(0.02, 0.5), st.just(float("nan")), st.just(float("inf")), st.just(0.0), st.just(-0.0))
_coordinate = st.one_of(st.floats(-5.0, 5.0), st.just(0.0), st.just(-0.0), st.just(float("nan")))


@settings(max_examples=300, deadline=None)
@given(
    st.lists(st.tuples(_coordinate, _coordinate, _readings), min_size=1, max_size=30),
    st.tuples(st.floats(-5.0, 5.0), st.floats(-0.5, 0.5)),
    st.sampled_from([(0.30, 0.05), (-0.2, 0.07), (0.0, 0.05), (0.3, 0.0), (-0.0, -0.0)]),
)
def test_level_points_are_the_general_equations_bit_for_bit(
    rows: list[tuple[float, float, float]], foothold: tuple[float, float], offset: tuple[float, float]
) -> None:
    """For theta 0 the short form gives the very numbers (signs of zeros and NaN included) of eqs (7)-(10)
    written out, on any hips, footholds and readings (no echo: NaN; zeros of either sign; a non-finite range),
    and for sensor offsets that are zeros too."""
    hip = np.array([(x, z) for x, z, _ in rows])
    y = np.array([r for _, _, r in rows])
    s_x, s_y = offset
    with np.errstate(invalid="ignore"):  # a non-finite range times theta's 0 is NaN in both forms, as meant
        ours = level_points(foothold, hip, y, s_x, s_y)
        theirs = _general(foothold, hip, y, s_x, s_y)
    assert _bits(ours[0]) == _bits(theirs[0])
    assert _bits(ours[1]) == _bits(theirs[1])


def test_level_points_mark_no_echo_in_x_only_where_there_is_none() -> None:
    """A reading without an echo (NaN) makes that row's point NaN in x and z; the other rows keep theirs."""
    hip = np.array([(0.0, 0.25), (0.01, 0.25), (0.02, 0.25)])
    y = np.array([0.2, np.nan, 0.2])
    xs, zs = level_points((0.0, 0.0), hip, y, 0.30, 0.05)
    assert np.isnan(xs[1]) and np.isnan(zs[1])
    assert xs[0] == pytest.approx(0.30) and zs[0] == pytest.approx(0.0, abs=1e-12)
    assert xs[2] == pytest.approx(0.32) and zs[2] == pytest.approx(0.0, abs=1e-12)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    seed=st.integers(0, 10_000),
    edge=st.integers(0, 100),
    offset=st.floats(-0.01, 0.01),
    span=st.sampled_from([0.0, 0.0005, 0.002, 0.03, 0.3]),
    height=st.floats(-0.02, 0.6),
    n=st.integers(1, 40),
    broken=st.sampled_from([None, math.nan, math.inf]),
)
def test_upright_readings_with_the_heads_box_are_read_one_at_a_time(
    seed: int, edge: int, offset: float, span: float, height: float, n: int, broken: float | None
) -> None:
    """An upright body's readings with the heads' box given (the recorder's: from the reach bounds' hip box,
    moved by the head's offset), through read_many or read_down from the hips, are bit for bit ``read``'s
    one at a time, and read_many's without the box:
    heads over one tread, around a tread's edge (treads under only some footprints), below some treads,
    out of the range window, and a head at NaN or infinity."""
    ground, hips, _ = heads_near_edge(seed, edge, offset, span, height, n, broken)
    model = robot_model()
    origins, downs = model.sensor_poses(hips, np.zeros(n), True)
    assert downs.strides[0] == 0
    hx, hz = model.upright_head
    lo, hi = np.fmin.reduce(hips, axis=0).tolist(), np.fmax.reduce(hips, axis=0).tolist()
    if broken is not None and math.isnan(broken):
        lo = hi = [math.nan, math.nan]  # (the reach bounds' box of a NaN hip is NaN)
    box = (lo[0] + hx, hi[0] + hx, lo[1] + hz, hi[1] + hz)
    sensor = UltrasonicSensor(ground)
    expected = []
    for o, d in zip(origins.tolist(), downs.tolist(), strict=True):
        y = sensor.read(SensorPose((o[0], o[1]), (d[0], d[1])))
        expected.append(math.nan if y is None else y)
    with np.errstate(invalid="ignore"):
        got = sensor.read_many(origins, downs, box)
        without = sensor.read_many(origins, downs)
        direct = sensor.read_down(hips, (hx, hz), box)  # (the recorder's: from the hips, None: read_many)
    if broken is None:
        assert np.array_equal(got, np.array(expected), equal_nan=True)
    assert np.array_equal(got, without, equal_nan=True)
    assert direct is None or np.array_equal(direct, without, equal_nan=True)
    if broken is None and height > 0.15:  # (heads above every tread of these terrains: read from the hips)
        assert direct is not None


def test_the_reach_bounds_give_the_hips_box() -> None:
    """surely_reach_over's verdict is surely_reach's, and its box is the hips' extremes (x_min, x_max, z_min,
    z_max), which the recorder hands the sensor."""
    model = robot_model()
    t = np.linspace(0.0, 0.3, 31)
    hip = np.column_stack((0.1 * t, 0.25 + 0.002 * np.sin(20 * t)))
    swing = np.column_stack((-0.1 + 0.6 * t, 0.02 * np.sin(np.pi * t / 0.3)))
    sure, box = model.surely_reach_over(hip, (0.0, 0.0), swing, (0.0, 0.0))
    assert sure and sure == model.surely_reach(hip, (0.0, 0.0), swing, (0.0, 0.0))
    assert box == (hip[:, 0].min(), hip[:, 0].max(), hip[:, 1].min(), hip[:, 1].max())
    high = hip + (0.0, 0.5)  # out of reach: no, and still the box
    sure, box = model.surely_reach_over(high, (0.0, 0.0), swing, (0.0, 0.0))
    assert not sure and box == (high[:, 0].min(), high[:, 0].max(), high[:, 1].min(), high[:, 1].max())
