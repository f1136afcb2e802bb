"""The ground-profile map and the landing-area map M of §5: eqs (7)-(12) and the map built from them."""

from __future__ import annotations

import bisect
import copy
import dataclasses
import math
from collections.abc import Callable

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from meltran_viz import chunked, ground_map, map_batch, map_points
from meltran_viz.chunked import Chunked
from meltran_viz.errors import ParameterError
from meltran_viz.ground_map import (
    GroundMap,
    Run,
    absolute_point,
    detection_point,
    inhibited_area,
    inhibited_band,
    step_indicator,
)
from meltran_viz.intervals import IntervalSet
from meltran_viz.log import ProfileSample, SensedProfile, WalkLog
from meltran_viz.map_equations import step_indicator_of
from meltran_viz.map_log import MapLog
from meltran_viz.map_points import SortedPoints
from meltran_viz.params import MAX_BRIDGE_GAP, WalkParams
from meltran_viz.referee import LANDING_GAP
from meltran_viz.resources import preset_path
from meltran_viz.sensor import SensorParams, UltrasonicSensor, hip_pitch_pose
from meltran_viz.terrain import Terrain
from meltran_viz.walk import Walker

S_X, S_Y = 0.30, 0.05  # [m] sensor head from the hip
D = 0.04  # [m] eq (12) half width
THRESHOLD = 0.004  # [m] on |dy| of eq (11)
Y_C = 0.25  # [m] hip height above the start tread
PERIOD = 0.01  # [s]
BEAM_RADIUS = 0.001  # [m]


# -- eqs (7)-(12) by hand ----------------------------------------------------------------------------


def test_detection_point_eqs_7_8() -> None:
    """Eqs (7)-(8) with x_h=0.02, y_h=0.25, y_sens=0.18, theta=0.01, S=(0.30, 0.05).

    x = 0.02 + 0.30 - (0.05 + 0.18) * 0.01 = 0.32 - 0.0023 = 0.3177
    y = 0.25 - 0.18 - 0.05 - 0.30 * 0.01 = 0.02 - 0.003 = 0.017
    """
    assert detection_point(0.02, 0.25, 0.18, 0.01, S_X, S_Y) == pytest.approx((0.3177, 0.017), abs=1e-12)
    assert detection_point(0.0, 0.25, 0.20, 0.0, S_X, S_Y) == pytest.approx((0.30, 0.0), abs=1e-12)


def test_absolute_point_eqs_9_10() -> None:
    """Eqs (9)-(10): foothold (0.52, 0.019) + relative (0.3177, 0.017) = (0.8377, 0.036)."""
    assert absolute_point((0.52, 0.019), (0.3177, 0.017)) == pytest.approx((0.8377, 0.036), abs=1e-12)


def test_step_indicator_eq_11() -> None:
    """Eq (11) on the last four heights.

    [0, 0, 0.019, 0.019]: (0.019 + 0.019 - 0 - 0) / 4 = 0.0095; an earlier 5.0 is ignored;
    [0, 0, 0, 0.02]: 0.02 / 4 = 0.005; a down step [0.038, 0.038, 0.038, 0]: -0.038 / 4 = -0.0095.
    """
    assert step_indicator([0.0, 0.0, 0.019, 0.019]) == pytest.approx(0.0095)
    assert step_indicator([5.0, 0.0, 0.0, 0.019, 0.019]) == pytest.approx(0.0095)
    assert step_indicator([0.0, 0.0, 0.0, 0.02]) == pytest.approx(0.005)
    assert step_indicator([0.038, 0.038, 0.038, 0.0]) == pytest.approx(-0.0095)
    with pytest.raises(ParameterError):
        step_indicator([0.0, 0.0, 0.0])


def test_inhibited_area_eq_12() -> None:
    """Eq (12): a step at 0.40 m with d = 0.04 m inhibits (0.36, 0.44); a step bracketed by samples at 0.39 and
    0.41 m inhibits the hull of their two areas, (0.35, 0.45)."""
    assert inhibited_area(0.40, 0.04) == pytest.approx((0.36, 0.44))
    assert inhibited_band(0.39, 0.41, 0.04) == pytest.approx((0.35, 0.45))


_REAL = st.floats(-1.0, 1.0, allow_nan=False)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(_REAL, _REAL, _REAL, _REAL), min_size=1, max_size=8), _REAL, _REAL)
def test_eqs_7_10_on_arrays_equal_each_reading_bit_for_bit(rows: list[tuple[float, ...]], fx: float, fz: float) -> None:
    """Eqs (7)-(10) on numpy arrays (the recorder's path, every row of a stretch at once) give, element by
    element, exactly the floats the one-reading form gives."""
    x_h, y_h, y, theta = (np.array(column) for column in zip(*rows, strict=True))
    xs, zs = absolute_point((fx, fz), detection_point(x_h, y_h, y, theta, S_X, S_Y))
    for k, row in enumerate(rows):
        assert (xs[k], zs[k]) == absolute_point((fx, fz), detection_point(*row, S_X, S_Y))


@given(st.lists(_REAL, min_size=4, max_size=8))
def test_step_indicator_is_its_four_height_form(y: list[float]) -> None:
    """Eq (11) on a list is, bit for bit, the four-height form the batch path calls on its newest heights."""
    assert step_indicator(y) == step_indicator_of(y[-1], y[-2], y[-3], y[-4])


# -- the map on hand-made samples --------------------------------------------------------------------


def same(got: IntervalSet, expected: tuple[tuple[float, float], ...], tol: float = 1e-9) -> bool:
    """True if ``got`` has the intervals ``expected``, each end within ``tol`` [m]."""
    return len(got) == len(expected) and all(
        abs(a - p) <= tol and abs(b - q) <= tol for (a, b), (p, q) in zip(got, expected, strict=True)
    )


def ramp(gmap: GroundMap, xs: list[float], height: Callable[[float], float], t0: float = 0.0) -> None:
    for k, x in enumerate(xs):
        gmap.add_echo(t0 + k * PERIOD, x, height(x))


def grid(a: float, b: float, step: float = 0.003) -> list[float]:
    """Sample x from a to b [m] (either way) every ``step`` [m], b included."""
    n = int(abs(b - a) / step + 1e-9)
    xs = [a + math.copysign(step, b - a) * k for k in range(n + 1)]
    return xs if abs(xs[-1] - b) < 1e-12 else [*xs, b]


def test_known_tread_is_scanned_and_its_eroded_part_landable() -> None:
    """Before any reading, the known tread [start-d, start+S_x] is scanned and M = [start, start+S_x-d]."""
    gmap = GroundMap(D, THRESHOLD, (-D, S_X, 0.0))
    assert gmap.scanned().to_list() == [[-D, S_X]]
    assert same(gmap.landing_area_map(), ((0.0, S_X - D),))
    assert gmap.height_at(0.0) == 0.0
    assert gmap.height_at(S_X + 0.01) is None


def test_step_detection_inhibits_d_either_side_of_the_jump() -> None:
    """Heights 0 up to x=0.40, then 0.019: eq (11) gives 0.019/4, /2, /4 -> detected (threshold 4 mm).

    Samples every 3 mm from 0.30: the jump is between 0.399 and 0.402, so the map inhibits
    (0.399 - 0.04, 0.402 + 0.04) = (0.359, 0.442); three samples are flagged with those dy.
    """
    gmap = GroundMap(D, THRESHOLD, (-D, S_X, 0.0))
    ramp(gmap, grid(0.30, 0.60), lambda x: 0.019 if x > 0.4 else 0.0)
    flagged = [s for s in gmap.profile if s.step]
    assert [s.dy for s in flagged] == pytest.approx([0.019 / 4, 0.019 / 2, 0.019 / 4])
    assert all(lo == pytest.approx(0.399) and hi == pytest.approx(0.402) for lo, hi in gmap.detections)
    assert same(gmap.inhibited(), ((0.359, 0.442),))
    assert same(gmap.landing_area_map(), ((0.0, 0.359), (0.442, 0.60 - D)))
    assert gmap.height_at(0.35) == 0.0 and gmap.height_at(0.45) == pytest.approx(0.019)


def test_small_height_changes_are_not_steps() -> None:
    """A 6 mm step gives dy at most 3 mm, under the 4 mm threshold: nothing is inhibited."""
    gmap = GroundMap(D, THRESHOLD, (-D, S_X, 0.0))
    ramp(gmap, grid(0.30, 0.60), lambda x: 0.006 if x > 0.4 else 0.0)
    assert not gmap.detections and not gmap.inhibited()
    assert same(gmap.landing_area_map(), ((0.0, 0.60 - D),))


def test_gaps_wider_than_max_gap_stay_unscanned() -> None:
    """Echoes 3 mm apart cover the ground, a 2.5 cm hole (wider than max_gap = 2.2 cm: a ditch) does not:
    M keeps d from it."""
    gmap = GroundMap(D, THRESHOLD, (-D, S_X, 0.0))
    for x in grid(0.30, 0.50):
        gmap.add_echo(0.0, x, 0.0)
    for _ in range(7):
        gmap.add_no_echo(0.0)
    for x in grid(0.525, 0.70):
        gmap.add_echo(0.0, x, 0.0)
    assert same(gmap.scanned(), ((-D, 0.50), (0.525, 0.70)))
    assert same(gmap.landing_area_map(), ((0.0, 0.46), (0.565, 0.66)))
    assert gmap.height_at(0.51) is None
    assert gmap.no_echoes == 7


def lossy(gmap: GroundMap, xs: list[float], height: Callable[[float], float], lost: Callable[[float], bool]) -> None:
    """Feed ``gmap`` the readings at xs [m]: an echo of ``height`` unless ``lost(x)``."""
    for x in xs:
        if lost(x):
            gmap.add_no_echo(0.0)
        else:
            gmap.add_echo(0.0, x, height(x))


def every_fifth(x: float) -> bool:
    """A reading lost in five (20 % dropouts, lone): samples 0.3 + 3 mm k for k = 2 mod 5, before 0.398."""
    k = round((x - 0.30) / 0.003)
    return x < 0.398 and k % 5 == 2


def test_a_hole_of_lost_readings_is_ground_when_dropouts_explain_it() -> None:
    """After lone losses at a 20 % rate, five lost readings in a row (1.8 cm between echoes, under
    max_gap = 2.2 cm) on level ground are bridged: 0.2**5 >= 1e-5; M runs across the hole. Without
    dropouts before, the same hole is a possible ditch: M keeps d from it."""
    hole = lambda x: 0.400 < x < 0.417  # noqa: E731 - 0.402 .. 0.414 lost: echoes at 0.399 and 0.417
    gmap = GroundMap(D, THRESHOLD, (-D, S_X, 0.0))
    lossy(gmap, grid(0.30, 0.60), lambda x: 0.0, lambda x: every_fifth(x) or hole(x))
    assert same(gmap.scanned(), ((-D, 0.60),))
    assert same(gmap.landing_area_map(), ((0.0, 0.56),))
    clean = GroundMap(D, THRESHOLD, (-D, S_X, 0.0))
    lossy(clean, grid(0.30, 0.60), lambda x: 0.0, hole)
    assert same(clean.landing_area_map(), ((0.0, 0.399 - D), (0.417 + D, 0.56)), tol=1e-6)
    narrow = GroundMap(D, THRESHOLD, (-D, S_X, 0.0), max_gap=0.01)
    lossy(narrow, grid(0.30, 0.60), lambda x: 0.0, lambda x: every_fifth(x) or hole(x))
    assert same(narrow.landing_area_map(), ((0.0, 0.399 - D), (0.417 + D, 0.56)), tol=1e-6)


def test_a_step_inside_a_bridged_hole_is_still_inhibited() -> None:
    """A 19 mm step hidden in a bridged hole of five lost readings is proposed from the jump across
    the hole and confirmed: the band (0.399 - d, 0.417 + d) keeps the feet off the hole and the step."""
    gmap = GroundMap(D, THRESHOLD, (-D, S_X, 0.0))
    lossy(gmap, grid(0.30, 0.60), lambda x: 0.019 if x > 0.408 else 0.0, lambda x: every_fifth(x) or 0.400 < x < 0.417)
    assert same(gmap.scanned(), ((-D, 0.60),))
    assert same(gmap.inhibited(), ((0.399 - D, 0.417 + D),), tol=1e-6)
    assert not gmap.landing_area_map().contains(0.41)


def test_the_widest_bridged_hole_hides_only_cracks_the_sole_spans() -> None:
    """A hole of max_gap between echoes hides at most max_gap plus the beam's width of missing ground,
    which stays under the crack the referee lets a sole stand across."""
    assert MAX_BRIDGE_GAP + SensorParams().beam_diameter < LANDING_GAP


def test_a_dropout_is_bridged_and_cannot_hide_a_step() -> None:
    """Two lost readings (9 mm between echoes < max_gap) leave the ground covered; a step there is found.

    The step at 0.40 lies between the echoes at 0.396 and 0.405 (0.399 and 0.402 dropped), so the map
    inhibits (0.396 - d, 0.405 + d) = (0.356, 0.445).
    """
    gmap = GroundMap(D, THRESHOLD, (-D, S_X, 0.0))
    for x in grid(0.30, 0.60):
        if abs(x - 0.399) < 1e-9 or abs(x - 0.402) < 1e-9:
            gmap.add_no_echo(0.0)
        else:
            gmap.add_echo(0.0, x, 0.019 if x > 0.4 else 0.0)
    assert same(gmap.scanned(), ((-D, 0.60),))
    assert same(gmap.inhibited(), ((0.356, 0.445),))


def test_backward_samples_cover_and_detect() -> None:
    """Scanning back over ground (as in a stepping gait) covers it; walking back down a step at 0.4005
    (samples 0.403, 0.400) inhibits (0.400 - d, 0.403 + d) = (0.36, 0.443).
    """
    flat = GroundMap(D, THRESHOLD, (-D, S_X, 0.0))
    ramp(flat, grid(0.30, 0.60) + grid(0.60, 0.20), lambda x: 0.0)  # forward, then back
    assert same(flat.scanned(), ((-D, 0.60),))
    assert not flat.detections
    step = GroundMap(D, THRESHOLD, (0.46, 0.70, 0.019))  # start on the high side, walk back down
    ramp(step, grid(0.70, 0.30), lambda x: 0.019 if x > 0.4005 else 0.0)  # jump between 0.403 and 0.400
    assert same(step.scanned(), ((0.30, 0.70),))
    assert same(step.inhibited(), ((0.36, 0.443),))
    assert same(step.landing_area_map(), ((0.34, 0.36), (0.443, 0.66)))


def test_version_and_cache_follow_changes_only() -> None:
    """version grows when the map may change and not otherwise; M is rebuilt only then."""
    gmap = GroundMap(D, THRESHOLD, (-D, S_X, 0.0))
    xs = grid(0.30, 0.45)
    ramp(gmap, xs, lambda x: 0.0)
    v, m = gmap.version, gmap.landing_area_map()
    ramp(gmap, xs[::-1] + xs, lambda x: 0.0)  # back and forth over the same ground: nothing new
    assert gmap.version == v and gmap.landing_area_map() is m
    gmap.add_echo(1.0, 0.452, 0.0)
    assert gmap.version > v and gmap.landing_area_map() != m


def test_height_at_takes_the_median_nearby() -> None:
    """height_at is the median within 5 mm (robust to an outlier), else the nearest sample within d."""
    gmap = GroundMap(D, THRESHOLD, (-D, S_X, 0.0))
    for x, z in ((0.300, 0.010), (0.302, 0.010), (0.304, 0.090), (0.306, 0.011), (0.308, 0.011)):
        gmap.add_echo(0.0, x, z)
    assert gmap.height_at(0.304) == pytest.approx(0.011)
    for x in grid(0.311, 0.33):
        gmap.add_echo(0.0, x, 0.020)
    gmap.add_echo(0.0, 0.322, 0.021)
    assert gmap.height_at(0.3205) == pytest.approx(0.020)


def test_bad_map_arguments_are_refused() -> None:
    """A non-positive d or threshold, or a reversed known tread, raises ParameterError."""
    for kwargs in ({"d": 0.0}, {"step_threshold": -1.0}, {"known": (0.3, 0.0, 0.0)}):
        args = {"d": D, "step_threshold": THRESHOLD, "known": (-D, S_X, 0.0), **kwargs}
        with pytest.raises(ParameterError):
            GroundMap(**args)  # type: ignore[arg-type]


# -- the map from the sensor along a hip path ---------------------------------------------------------


def scan(
    ground: Terrain,
    *,
    speed: float = 0.3,
    pitch: Callable[[float], float] = lambda t: 0.0,
    correct: bool = True,
    params: SensorParams | None = None,
    seed: int = 0,
    follow: bool = False,
) -> GroundMap:
    """Move the hip at ``speed`` [m/s] from the start till the head is 2 cm past the end; read every 10 ms.

    The hip is Y_C above the start tread (or above the ground under it, with ``follow``); the
    foothold is P0 = (start, z0) throughout, so eqs (9)-(10) add it back. With ``correct`` off,
    eqs (7)-(8) are given theta = 0.
    """
    sensor = UltrasonicSensor(ground, params, seed)
    z0 = ground.height_at(ground.start)
    assert z0 is not None
    gmap = GroundMap(D, THRESHOLD, (ground.start - D, ground.start + S_X, z0))
    foothold, z_ground = (ground.start, z0), z0
    steps = int((ground.x_end + 0.02 - S_X - ground.start) / (speed * PERIOD)) + 1
    for k in range(steps):
        t = k * PERIOD
        x_h = ground.start + speed * t
        if follow:
            under = ground.height_at(x_h)
            z_ground = under if under is not None else z_ground
        z_h = (z_ground if follow else z0) + Y_C
        theta = pitch(t)
        y = sensor.read(hip_pitch_pose((x_h, z_h), theta, S_X, S_Y))
        hip_rel = (x_h - foothold[0], z_h - foothold[1])
        gmap.add_reading(t, foothold, hip_rel, y, theta if correct else 0.0, S_X, S_Y)
    return gmap


def intrusion(m: IntervalSet, edge: float) -> float:
    """How far [m] M reaches into the open band (edge - d, edge + d) a foot must keep out of."""
    near = m.closest(edge)
    return 0.0 if near is None else max(0.0, D - abs(near - edge))


def shortfall(m: IntervalSet, lo: float, hi: float) -> float:
    """The smallest tol [m] with [lo + tol, hi - tol] inside one interval of M (inf if split or absent)."""
    piece = (m & IntervalSet.of(lo, hi)).intervals
    if len(piece) != 1:
        return math.inf
    return max(0.0, piece[0][0] - lo, hi - piece[0][1])


def flat_stretches(ground: Terrain) -> list[tuple[float, float]]:
    """Every tread's part farther than d from its ends, from the start on (M begins at the start)."""
    out = []
    for a, b, h in ground.tread_bounds():
        lo, hi = max(a + D, ground.start), b - D
        if h is not None and hi > lo:
            out.append((lo, hi))
    return out


def test_paper_stairs_scan_keeps_d_from_every_edge() -> None:
    """Scanning the paper's stairs at 0.3 m/s (3 mm a sample), M keeps d from every true edge within 1 mm
    (the beam's radius: the higher tread echoes 1 mm early) and covers every flat stretch farther than
    d from the edges within 4 mm (one sample spacing plus the beam radius). Both are inside 5 mm.
    """
    ground = Terrain.load(preset_path("paper_stairs"))
    gmap = scan(ground)
    m = gmap.landing_area_map()
    assert {e.kind for e in ground.edges()} >= {"step", "end"}
    assert max(intrusion(m, e.x) for e in ground.edges()) <= BEAM_RADIUS + 1e-9
    assert max(shortfall(m, lo, hi) for lo, hi in flat_stretches(ground)) <= 0.003 + BEAM_RADIUS + 1e-9
    assert len(m) == len(flat_stretches(ground))
    assert same(gmap.scanned(), ((ground.start - D, ground.x_end),), 0.003)


def test_paper_stairs_scan_sees_a_ditch_like_a_step() -> None:
    """A ditch on the stairs' floor (no echo) ends the scanned ground: M keeps d from both its edges."""
    ground = Terrain.load(preset_path("paper_stairs"))
    segments = list(ground.segments)
    floor = segments[-1]
    segments[-1:] = [type(floor)(0.40, 0.0), type(floor)(0.05, None), type(floor)(0.55, 0.0)]
    ditched = ground.with_segments(segments)
    m = scan(ditched).landing_area_map()
    assert {e.kind for e in ditched.edges()} >= {"step", "ditch", "end"}
    assert max(intrusion(m, e.x) for e in ditched.edges()) <= BEAM_RADIUS + 1e-9
    assert max(shortfall(m, lo, hi) for lo, hi in flat_stretches(ditched)) <= 0.003 + BEAM_RADIUS + 1e-9


def max_endpoint_error(a: IntervalSet, b: IntervalSet) -> float:
    """Largest distance [m] between matching ends of two maps with as many intervals (inf otherwise)."""
    if len(a) != len(b):
        return math.inf
    return max(max(abs(p - q), abs(r - s)) for (p, r), (q, s) in zip(a, b, strict=True))


ONE_DEGREE = math.radians(1.0)
PITCHES = {
    "+1 deg": lambda t: ONE_DEGREE,
    "-1 deg": lambda t: -ONE_DEGREE,
    "1 deg sine": lambda t: ONE_DEGREE * math.sin(2 * math.pi * t / 1.3),
}


@pytest.mark.parametrize("name", sorted(PITCHES))
def test_eqs_7_8_correct_the_body_pitch(name: str) -> None:
    """With the body pitched by up to 1 deg, eqs (7)-(8) give the unpitched M within 1 mm (0.85 mm
    measured); without the theta terms M is off by 3-4.5 mm ((S_y + y_sens) theta = 0.25 m * 17.5 mrad
    = 4.4 mm in x, S_x theta = 5.2 mm in height).

    The hip moves at 0.02 m/s here (0.2 mm between samples): at 0.3 m/s two scans whose samples fall
    differently can place an edge up to one spacing (3 mm) apart, which would swamp 1 mm. What remains
    is physical: the tilted beam meets the two treads of a step H apart in x by H tan(theta), 0.7 mm
    for the 3.8 cm step.
    """
    ground = Terrain.load(preset_path("paper_stairs"))
    reference = scan(ground, speed=0.02).landing_area_map()
    corrected = scan(ground, speed=0.02, pitch=PITCHES[name]).landing_area_map()
    uncorrected = scan(ground, speed=0.02, pitch=PITCHES[name], correct=False).landing_area_map()
    assert max_endpoint_error(corrected, reference) <= 0.001
    assert max_endpoint_error(uncorrected, reference) > 0.001
    if name != "1 deg sine":
        assert max_endpoint_error(uncorrected, reference) > 0.003


@settings(max_examples=80, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    noise=st.floats(0.0, 0.0005),
    dropout=st.sampled_from([0.0, 0.0, 0.02, 0.05]),
    pitch_deg=st.floats(-1.0, 1.0),
)
def test_random_terrain_maps_are_safe(seed: int, noise: float, dropout: float, pitch_deg: float) -> None:
    """Over random terrains (steps 12-40 mm, ditches 2-7 cm), range noise <= 0.5 mm, dropouts <= 5 % and a
    constant pitch <= 1 deg (corrected by eqs 7-8): M holds no point within d - 2 mm of a true edge, every
    detected step brackets a true edge within 2 mm, and without dropouts M covers every flat stretch
    farther than d + 5 mm from the edges. The 2 mm: the beam radius (1 mm) plus the tilted beam's shift
    between the two treads' planes (40 mm * tan 1 deg = 0.7 mm).

    Steps start at 12 mm because eq (11) answers a step H with at most H/2: with a 4 mm threshold a step
    under 8 mm is never detected (Terrain.random's default range starts at 5 mm).
    """
    ground = Terrain.random(seed, length=2.5, step=(0.012, 0.04))
    params = SensorParams(noise=noise, dropout=dropout)
    pitch = math.radians(pitch_deg)
    gmap = scan(ground, pitch=lambda t: pitch, params=params, seed=seed, follow=True)
    m = gmap.landing_area_map()
    tol = 0.002
    edges = [e.x for e in ground.edges()]
    assert max(intrusion(m, x) for x in edges) <= tol
    for lo, hi in gmap.detections:
        assert min(max(lo - x, x - hi, 0.0) for x in edges) <= tol
    if dropout == 0.0:
        assert max(shortfall(m, lo, hi) for lo, hi in flat_stretches(ground) if hi - lo > 0.01) <= 0.005


# -- readings in batches (``GroundMap.add_readings``) equal readings one by one ----------------------------------


def readings(seed: int, noise: float, dropout: float, back: float, n: int) -> list[tuple[float, float, float]]:
    """n readings (t [s], x [m], z [m]; NaN for no echo) along random ground: treads with steps of 0-40 mm,
    ditches of 1-6 cm (no echo), range noise, dropouts, and the head going back now and then (``back``)."""
    rng = np.random.default_rng(seed)
    edges = np.cumsum(rng.uniform(0.05, 0.4, 40)) + S_X
    heights = np.cumsum(rng.choice([0.0, 0.0, 0.003, 0.012, 0.04, -0.02], 40))
    ditches = [(a, a + w) for a, w in zip(edges, rng.uniform(0.01, 0.06, 40), strict=True) if rng.random() < 0.2]
    out, x, v = [], S_X, 0.003
    for k in range(n):
        if rng.random() < 0.02:
            v = -0.002 if rng.random() < back else float(rng.uniform(0.002, 0.0045))
        x += v + float(rng.normal(0.0, 0.0003))
        z = float(heights[np.searchsorted(edges, x)]) + float(rng.normal(0.0, noise))
        lost = rng.random() < dropout or any(a <= x <= b for a, b in ditches)
        out.append((k * PERIOD, math.nan if lost else x, math.nan if lost else z))
    return out


def fed(batches: list[list[tuple[float, float, float]]], batched: bool) -> tuple[object, ...]:
    """Everything a map and its log hold after the readings, taken in batches or one by one."""
    gmap = GroundMap(D, THRESHOLD, (-D, S_X, 0.0), max_gap=0.022, margin=0.005)
    log = WalkLog()
    maps = MapLog(log, gmap)
    for batch in batches:
        ts, xs, zs = ([r[i] for r in batch] for i in range(3))
        if batched:
            gmap.add_readings(ts, xs, zs, maps)
        else:
            gmap.add_readings_one_by_one(ts, xs, zs, maps)
        gmap.landing_area_map()  # read between batches, as the planner does
    return (
        [m.astuple() for m in log.maps],
        [dataclasses.astuple(s) for s in gmap.profile],
        gmap.landing_area_map(),
        gmap.inhibited(),
        gmap.scanned(),
        gmap.detections,
        gmap.profile_between(-1.0, 100.0),
        (gmap.noise.sigma, gmap.noise.room(), gmap.no_echoes, gmap.proposals, gmap.height_at(S_X + 0.5)),
    )


@settings(max_examples=60, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    noise=st.sampled_from([0.0, 0.0, 0.0002, 0.001, 0.002]),
    dropout=st.sampled_from([0.0, 0.0, 0.05, 0.2]),
    back=st.sampled_from([0.0, 0.3]),
    cuts=st.lists(st.integers(1, 60), min_size=1, max_size=40),
)
def test_readings_in_batches_equal_readings_one_by_one(
    seed: int, noise: float, dropout: float, back: float, cuts: list[int]
) -> None:
    """``add_readings`` over batches of any size (the recorder's stretches) leaves the map, the profile and
    the map log exactly as the same readings one at a time do (``add_echo``/``add_no_echo`` and
    ``MapLog.reading``): over steps, ditches, range noise up to 2 mm, dropouts up to 20 % and re-scans."""
    rows = readings(seed, noise, dropout, back, 600)
    batches, i = [], 0
    for size in cuts * 20:
        if i >= len(rows):
            break
        batches.append(rows[i : i + size])
        i += size
    batches.append(rows[i:])
    assert fed(batches, batched=True) == fed(batches, batched=False)


def test_plain_readings_go_at_once() -> None:
    """On a flat tread most readings of a batch go in one run, and the log still gets a snapshot whenever M's
    end moved more than SNAPSHOT_RESOLUTION: a run changes how readings are taken in, not what is logged."""
    rows = [(k * PERIOD, S_X + 0.003 * k, 0.0) for k in range(1, 200)]
    gmap = GroundMap(D, THRESHOLD, (-D, S_X, 0.0))
    log = WalkLog()
    maps = MapLog(log, gmap)
    taken: list[int] = []
    original = maps.run

    def run(r: Run) -> None:
        taken.append(len(r.t))
        original(r)

    maps.run = run  # type: ignore[method-assign]
    for k in range(0, len(rows), 20):
        batch = rows[k : k + 20]
        gmap.add_readings([r[0] for r in batch], [r[1] for r in batch], [r[2] for r in batch], maps)
    assert sum(taken) > 0.8 * len(rows)
    ends = [m.landing[-1][1] for m in log.maps]
    assert all(0.002 < b - a <= 0.0031 for a, b in zip(ends, ends[1:], strict=False))
    assert ends[-1] == pytest.approx(S_X + 0.003 * 199 - D)


def test_readings_near_a_proposal_go_at_once_while_the_judge_waits() -> None:
    """Readings near a proposed step (``StepJudge.watched``) go in runs while the judge surely waits
    (``StepJudge.patience``, then ``StepJudge.waits`` on the points it would read), and so do those where eq
    (11) fires again on the step already proposed (``map_batch.repeats``): over a 2 cm step only the reading
    that proposes it, the one the judge decides at and the one M's end reaches its band at go one by one, and
    the map, its log and the step found are those of the readings one by one."""
    rows = [(k * PERIOD, S_X + 0.003 * k, 0.02 if S_X + 0.003 * k > 0.6 else 0.0) for k in range(1, 300)]
    batches = [rows[k : k + 20] for k in range(0, len(rows), 20)]
    alone: list[float | None] = []
    gmap = GroundMap(D, THRESHOLD, (-D, S_X, 0.0), max_gap=0.022, margin=0.005)
    maps = MapLog(WalkLog(), gmap)
    reading = maps.reading

    def spied(t: float, x: float | None) -> None:
        alone.append(x)
        reading(t, x)

    maps.reading = spied  # type: ignore[method-assign]
    for batch in batches:
        gmap.add_readings(*([r[i] for r in batch] for i in range(3)), maps)
    assert len(gmap.detections) == 1 and gmap.proposals == 1
    near = [x for x in alone if x is not None and abs(x - 0.6) < 0.2]
    # the proposal, the verdict and M's end reaching the band: 5 with eq (11) firing again at the step going
    # one by one too (``map_batch.repeats``), 13 with patience alone (each reading from the sixth past the step)
    assert len(near) <= 3, near
    assert fed([list(b) for b in batches], batched=True) == fed([list(b) for b in batches], batched=False)


def test_runs_that_follow_on_share_one_frontier_record() -> None:
    """Runs of readings one after another on a flat tread, with nothing but M's end changing in between,
    log their snapshots against one ``Frontier`` record (``MapLog.can_run`` follows on from the last run
    instead of comparing M with the last snapshot again), and the log reads as the one-by-one log."""
    rows = [(k * PERIOD, S_X + 0.003 * k, 0.0) for k in range(1, 200)]
    batches = [rows[k : k + 20] for k in range(0, len(rows), 20)]
    gmap = GroundMap(D, THRESHOLD, (-D, S_X, 0.0))
    log = WalkLog()
    maps = MapLog(log, gmap)
    for batch in batches:
        gmap.add_readings(*([r[i] for r in batch] for i in range(3)), maps)
    records = {id(m._delta[0]) for m in log.maps if m._delta is not None}
    assert len(log.maps) > 100 and len(records) == 1
    assert fed([list(b) for b in batches], batched=True) == fed([list(b) for b in batches], batched=False)


def test_run_end_leaves_the_map_as_it_was_and_take_run_gets_what_it_found() -> None:
    """``map_batch.run_end`` only looks: it leaves every attribute of the map as it was, and what it found
    (``RunPlan``: the run's end, its frontier, eq 11, whether M moves, its height differences, the noise probe)
    goes to ``take_run``, which leaves the map as the same readings one by one do."""
    rows = [(k * PERIOD, S_X + 0.003 * k, 0.0001 * (k % 3)) for k in range(1, 120)]
    gmap = GroundMap(D, THRESHOLD, (-D, S_X, 0.0))
    gmap.add_readings_one_by_one(*([r[i] for r in rows[:10]] for i in range(3)))
    ts, xs, zs = ([r[i] for r in rows[10:]] for i in range(3))
    names = dict(vars(gmap))
    state = (gmap.landing_area_map(), len(gmap.profile), gmap.noise.sigma, list(gmap._chain_x))
    plan = map_batch.run_end(gmap, 0, xs, zs)
    assert plan.end > 50 and plan.moves and len(plan.ends) == len(plan.dy) == len(plan.diffs) == plan.end
    assert vars(gmap) == names and all(vars(gmap)[k] is v for k, v in names.items())
    assert (gmap.landing_area_map(), len(gmap.profile), gmap.noise.sigma, list(gmap._chain_x)) == state
    twin = copy.deepcopy(gmap)
    map_batch.take_run(gmap, ts[: plan.end], xs[: plan.end], zs[: plan.end], plan)
    twin.add_readings_one_by_one(ts[: plan.end], xs[: plan.end], zs[: plan.end])
    assert gmap.landing_area_map() == twin.landing_area_map() and list(gmap.profile) == list(twin.profile)
    assert (gmap.noise.sigma, gmap.scanned()) == (twin.noise.sigma, twin.scanned())


def test_profile_columns_read_as_samples_and_copy_cheaply() -> None:
    """``log.SensedProfile`` (samples appended one by one or as columns) reads exactly as the list of the same
    ``ProfileSample`` objects, each read giving the same object; a copy goes its own way and shares the full
    chunks (not their contents copied); columns are kept as one record for the run until read, not a record
    a sample."""
    run = SensedProfile()
    run.extend_columns([0.0, 0.01, 0.02], [1.0, 1.1, 1.2], [0.0] * 3, [0.0] * 3, [False] * 3)
    assert len({id(row) for row in run._chunks[0]}) == 1 and run[1] == ProfileSample(0.01, 1.1, 0.0, 0.0, False)
    profile, ref = SensedProfile(), []
    rng = np.random.default_rng(1)
    for k in range(3000):
        if rng.random() < 0.3:
            sample = ProfileSample(k, k * 0.1, 0.0, 0.0, False)
            profile.append(sample)
            ref.append(sample)
        else:
            ts = [float(t) for t in range(k, k + int(rng.integers(1, 50)))]
            n = len(ts)
            profile.extend_columns(ts, [t * 0.1 for t in ts], [0.01] * n, [0.0] * n, [True] * n)
            ref.extend(ProfileSample(t, t * 0.1, 0.01, 0.0, True) for t in ts)
    assert profile == ref and profile[-1] == ref[-1] and profile[3:17] == ref[3:17] and len(profile) == len(ref)
    assert profile[5] is profile[5] and list(profile)[5] is profile[5]
    twin = copy.deepcopy(profile)
    assert twin._chunks[0] is profile._chunks[0] and twin[0] is profile[0]
    twin.append(ProfileSample(-1.0, 0.0, 0.0, 0.0, False))
    assert len(twin) == len(profile) + 1 and profile == ref


def test_a_copied_map_goes_its_own_way() -> None:
    """A deep copy of a map (a checkpoint) holds its own scanned ground, read by its own step judge, and
    its own profile: readings into the copy leave the original as it was, and give what they give the original."""
    gmap = GroundMap(D, THRESHOLD, (-D, S_X, 0.0))
    ramp(gmap, grid(0.30, 0.45), lambda x: 0.0)
    twin = copy.deepcopy(gmap)
    assert twin._steps.scanned is twin._scanned and gmap._steps.scanned is gmap._scanned
    before = (gmap.landing_area_map(), len(gmap.profile), gmap.scanned())
    ramp(twin, grid(0.453, 0.60), lambda x: 0.019 if x > 0.5 else 0.0)
    assert (gmap.landing_area_map(), len(gmap.profile), gmap.scanned()) == before
    ramp(gmap, grid(0.453, 0.60), lambda x: 0.019 if x > 0.5 else 0.0)
    assert twin.landing_area_map() == gmap.landing_area_map() and twin.detections == gmap.detections


def test_sorted_points_equal_a_sorted_list_through_freezing_and_thawing(monkeypatch: pytest.MonkeyPatch) -> None:
    """``SortedPoints`` (old points frozen in chunks, a live tail) holds exactly the list a bisect_right insert
    of each point builds, equal x in the order they came, whatever the inserts (forward runs, runs out of
    order or reaching behind the newest points, re-scans behind the frozen chunks); ``view``/``read`` give
    that list's suffix from any x; a copy shares the frozen chunks and goes its own way."""
    monkeypatch.setattr(map_points, "CHUNK", 8)
    points, ref_x, ref_z = SortedPoints(), [], []
    rng = np.random.default_rng(3)
    front = 0.0
    for k in range(400):
        if rng.random() < 0.7:  # a run forward, sometimes with x repeated, sometimes going back a little
            xl = sorted(float(v) for v in np.round(front + rng.uniform(-0.02, 0.05, int(rng.integers(1, 12))), 2))
            front = max(front, xl[-1])
            if rng.random() < 0.3:
                xl = [float(v) for v in rng.permutation(xl)]
        else:  # single points, some behind everything frozen
            xl = [float(np.round(front - rng.uniform(0.0, 0.6 if rng.random() < 0.9 else 3.0), 2))]
        zl = [float(k) + i / 100 for i in range(len(xl))]
        if len(xl) == 1 and rng.random() < 0.5:
            points.insert(xl[0], zl[0])
        else:
            points.insert_many(xl, zl)
        for x, z in zip(xl, zl, strict=True):
            i = bisect.bisect_right(ref_x, x)
            ref_x.insert(i, x)
            ref_z.insert(i, z)
        points.freeze(front - 0.3)
        lo = front - float(rng.uniform(0.0, 1.0))
        for xs, zs in (points.read(lo), points.view(lo)):
            cut = len(ref_x) - len(xs)
            assert xs == ref_x[cut:] and zs == ref_z[cut:] and (cut == 0 or ref_x[cut - 1] < lo)
        points.freeze(front - 0.3)
    assert len(points._chunks_x) > 3 and points.read(-math.inf) == (ref_x, ref_z) and len(points) == len(ref_x)
    twin = copy.deepcopy(points)
    assert twin._chunks_x[0] is points._chunks_x[0]
    twin.insert(front + 1.0, -1.0)
    twin.insert(-10.0, -2.0)
    assert points.read(-math.inf) == (ref_x, ref_z) and len(twin) == len(ref_x) + 2


@settings(max_examples=25, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    noise=st.sampled_from([0.0, 0.001, 0.002]),
    dropout=st.sampled_from([0.0, 0.2]),
    back=st.sampled_from([0.0, 0.3]),
    size=st.integers(1, 40),
)
def test_frozen_points_change_nothing_the_map_does(
    seed: int, noise: float, dropout: float, back: float, size: int
) -> None:
    """A map whose sorted points freeze after a few readings (chunks of 8 points, 5 cm behind the newest)
    gives exactly what one that never freezes gives: profile, M, inhibited areas, detections and the map log,
    in batches as one by one, over steps, noise, dropouts and re-scans (the judge and height_at read across
    the frozen chunks)."""
    rows = readings(seed, noise, dropout, back, 900)
    batches = [rows[i : i + size] for i in range(0, len(rows), size)]
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(map_points, "CHUNK", 10**9)
        never = fed(batches, batched=True)
        patch.setattr(map_points, "CHUNK", 8)
        patch.setattr(ground_map, "KEEP", 0.05)
        assert fed(batches, batched=True) == never
        assert fed(batches, batched=False) == never


def test_chunked_reads_as_a_list_and_copies_share_full_chunks() -> None:
    """``Chunked`` (the log's record lists) reads like the list of the same records (index, slice, iterate,
    compare, bisect); a copy shares the full chunks, and the copy and the original then append apart."""
    records, ref = Chunked[tuple[int, int]](), []
    for k in range(3 * chunked.CHUNK + 17):
        record = (k, -k)
        records.append(record)
        ref.append(record)
    assert records == ref and list(records) == ref and records[-1] == ref[-1] and len(records) == len(ref)
    n = len(ref)
    assert records[n // 3 : n - 5] == ref[n // 3 : n - 5] and records[::7] == ref[::7] and records[3] is ref[3]
    assert bisect.bisect_right(records, n // 2, key=lambda r: r[0]) == n // 2 + 1
    twin = copy.deepcopy(records)
    assert twin._chunks[0] is records._chunks[0] and twin == records
    twin.append((-1, -1))
    records.append((-2, -2))
    assert twin[-1] == (-1, -1) and records[-1] == (-2, -2) and twin[:-1] == records[:-1] == ref
    with pytest.raises(IndexError):
        records[len(records)]


def test_a_checkpoint_copy_of_a_walker_and_its_original_walk_apart() -> None:
    """A walker copied late in a walk (the browser's checkpoint, its map points partly frozen and its log
    chunked) and the original, then walked on different ground (an edit in the copy), do not touch each other:
    the original ends exactly as a walker never copied, and the copy as one given the same edit at that time."""
    course = Terrain.random(7, length=8.0, tread=(0.26, 0.40), ditch_width=(0.02, 0.04))
    edited = Terrain.random(8, length=8.0, tread=(0.26, 0.40), ditch_width=(0.02, 0.04))
    params = WalkParams(max_time=60.0)
    w = Walker(course, params, seed=1)
    w.advance(15.0)
    assert w.map._points._chunks_x and len(w.log.maps) > chunked.CHUNK  # the shared parts are in play
    twin = copy.deepcopy(w)
    assert twin.map._points._chunks_x[0] is w.map._points._chunks_x[0]
    assert twin.log.maps._chunks[0] is w.log.maps._chunks[0]
    twin.set_terrain(edited)
    twin.run()
    w.run()
    alone = Walker(course, params, seed=1)
    alone.run()
    again = Walker(course, params, seed=1)
    again.advance(15.0)
    again.set_terrain(edited)
    again.run()
    for a, b in ((w, alone), (twin, again)):
        assert (a.outcome, list(a.log.footholds), [m.astuple() for m in a.log.maps]) == (
            b.outcome,
            list(b.log.footholds),
            [m.astuple() for m in b.log.maps],
        )
        assert a.map.landing_area_map() == b.map.landing_area_map() and a.log.profile == b.log.profile


def test_the_inhibited_areas_keep_their_object_while_they_stay_the_same() -> None:
    """``GroundMap.inhibited`` rebuilt after the judge's state changed returns the object it returned before
    when the areas are the same (a proposal inside another's band), so the map log, which looks again only
    at a new object or a changed M, does not compare the map for nothing; new areas give a new object."""
    gmap = GroundMap(0.04, 0.002, (-0.04, 0.3, 0.0), margin=0.01)
    for k in range(100):
        gmap.add_echo(0.01 * k, 0.3 + 0.003 * k, 0.0)
    gmap._steps.propose(0.40, 0.403)
    first = gmap.inhibited()
    gmap._steps.propose(0.401, 0.402)  # its band lies inside the first one's
    again = gmap.inhibited()
    assert again is first and gmap._steps.changes == 2
    gmap._steps.propose(0.6, 0.603)
    other = gmap.inhibited()
    assert other is not first and len(other) == 2
