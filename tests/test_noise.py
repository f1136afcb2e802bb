"""Noise degrades to a safe stop, never a fall (issue 12): the step judge and re-planning (§5 eq 11, §6.1)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from meltran_viz import Terrain, WalkParams, simulate
from meltran_viz.ground_map import GroundMap
from meltran_viz.intervals import IntervalSet
from meltran_viz.map_cover import Cover
from meltran_viz.noise_gauge import NOISE_EVERY, NOISE_SAMPLES, NoiseGauge
from meltran_viz.sensor import SensorParams, UltrasonicSensor, hip_pitch_pose
from meltran_viz.step_judge import StepJudge
from meltran_viz.terrain import Segment
from meltran_viz.walk import Walker

D = 0.04  # [m] eq (12) half width
THRESHOLD = 0.002  # [m] eq (11) threshold (the WalkParams default)
S_X, S_Y = 0.30, 0.05  # [m] sensor head from the hip
Y_C = 0.25  # [m]
SPEED = 0.3  # [m/s] hip speed: 3 mm between samples
PHYSICS = ("centre of mass left its reference", "leg cannot reach")


def scan(ground: Terrain, noise: float, dropout: float, seed: int, passes: int = 1) -> GroundMap:
    """Scan ``ground`` from the start to its end (and back, for ``passes`` > 1), the hip Y_C above it."""
    sensor = UltrasonicSensor(ground, SensorParams(noise=noise, dropout=dropout), seed)
    gmap = GroundMap(D, THRESHOLD, (ground.start - D, ground.start + S_X, 0.0), margin=0.01)
    n = int((ground.x_end - S_X - ground.start) / (SPEED * 0.01))
    order = [k if p % 2 == 0 else n - 1 - k for p in range(passes) for k in range(n)]
    for t, k in enumerate(order):
        x_h = ground.start + SPEED * 0.01 * k
        z_h = (ground.height_at(x_h) or 0.0) + Y_C
        y = sensor.read(hip_pitch_pose((x_h, z_h), 0.0, S_X, S_Y))
        gmap.add_reading(0.01 * t, (ground.start, 0.0), (x_h - ground.start, z_h), y, 0.0, S_X, S_Y)
    return gmap


def flat(length: float = 6.0) -> Terrain:
    """One flat tread from x0 = -0.3 m, ``length`` [m] past the start."""
    return Terrain((Segment(length + 0.3, 0.0),), goal=length - 0.3)


@pytest.mark.parametrize("noise", [0.001, 0.0015, 0.002])
def test_noise_on_flat_ground_inhibits_almost_nothing(noise: float) -> None:
    """On 6 m of flat ground, range noise sigma 1-2 mm makes eq (11) alone flag samples (about 13 per
    metre at 2 mm) but the judged detections stay under 0.4 per metre (none at 1 mm); M loses under 5 %."""
    ground = flat()
    gmap = scan(ground, noise, 0.0, seed=3)
    metres = ground.x_end - S_X - ground.start
    assert len(gmap.detections) / metres <= (0.0 if noise <= 0.001 else 0.4)
    judged = IntervalSet.of(ground.start, ground.start + metres - 0.1)  # the last 10 cm may still be pending
    assert (gmap.inhibited() & judged).total_length() <= 0.05 * metres
    if noise == 0.002:
        assert sum(s.step for s in gmap.profile) / metres > 5  # eq (11) on its own would be fooled


def test_the_robot_measures_its_range_noise_on_the_profile() -> None:
    """noise_gauge.NoiseGauge: on flat ground scanned with sigma = 1 or 2 mm the map's estimate is within 15 %
    of it; on a noise-free random staircase (steps every 10-40 cm) it is 0, so noise-free maps are unchanged."""
    for noise in (0.001, 0.002):
        gmap = scan(flat(), noise, 0.0, seed=5)
        assert abs(gmap.noise.sigma - noise) <= 0.15 * noise, (noise, gmap.noise.sigma)
    assert scan(Terrain.random(4), 0.0, 0.0, seed=5).noise.sigma == 0.0


def _eager_sigmas(diffs: list[float]) -> list[float]:
    """The gauge's sigma [m] after each difference, the median taken at every re-estimate (the reference)."""
    kept: list[float] = []
    sigma, out = 0.0, []
    for k, d in enumerate(diffs, 1):
        kept = [*kept, abs(d)][-NOISE_SAMPLES:]
        if k % NOISE_EVERY == 0:
            sigma = float(np.median(kept)) / (0.6745 * math.sqrt(2.0))
        out.append(sigma)
    return out


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10_000), chunks=st.lists(st.integers(1, 70), min_size=1, max_size=30))
def test_the_noise_gauge_reads_as_if_it_re_estimated_every_time(seed: int, chunks: list[int]) -> None:
    """``NoiseGauge`` takes the median only when sigma is read, on the differences its last re-estimate had:
    after any mix of ``add`` and ``add_many`` (and on a ``peek``) sigma is what a median at every re-estimate
    gives, and ``quiet(floor)`` (decided by counting the differences over a cut where that is conclusive) is
    ``propose_level(floor) == floor``, with the medians near the cut."""
    rng = np.random.default_rng(seed)
    floor = 0.001  # [m] PROPOSE_LEVEL of a 2 mm threshold
    cut = floor / 1.5 * (0.6745 * math.sqrt(2.0))  # [m] about the median where the level starts to rise
    diffs = [float(v) for v in rng.choice([-1.0, 1.0], 2000) * rng.uniform(0.9, 1.1, 2000) * cut]
    sigmas = _eager_sigmas(diffs)
    gauge, done = NoiseGauge(floor), 0
    for size in chunks:
        part = diffs[done : done + size]
        if not part:
            break
        twin = gauge.peek(part)
        if size % 3 == 0:
            for d in part:
                gauge.add(d)
        else:
            gauge.add_many(part)
        done += len(part)
        quiet = (twin.quiet(floor), gauge.quiet(floor))  # before sigma is read: by the count where it tells
        assert twin.sigma == gauge.sigma == pytest.approx(sigmas[done - 1], rel=1e-15, abs=0.0)
        assert quiet == (not gauge.propose_level(floor) > floor,) * 2


@pytest.mark.parametrize("noise", [0.001, 0.0015, 0.002])
def test_proposals_are_rare_under_the_noise_the_robot_measured(noise: float) -> None:
    """With the proposal level at 3 sigma of eq (11) under the measured noise (and a 6|6 window for small
    steps), 6 m of flat ground with 1-2 mm noise gives under 10 proposals a metre (at half eq 11's
    threshold alone: about 14, 52 and 92), each of which bands the ground until it is judged."""
    ground = flat()
    gmap = scan(ground, noise, 0.0, seed=3)
    assert gmap.proposals / (ground.x_end - S_X - ground.start) < 10


@pytest.mark.parametrize("height", [0.005, 0.007])
def test_a_small_step_under_noise_is_located_within_the_margin(height: float) -> None:
    """Under 2 mm noise the judge's best split can miss a 5-7 mm step's edge by up to 16 mm (2 of 60
    seeds), more than the 1 cm landing margin; the confirmed bracket spans the splits the noise cannot
    tell apart, so on 60 seeds the true edge lies within the margin of the brackets confirmed near it."""
    edge = 0.7  # [m]
    ground = Terrain((Segment(1.0, 0.0), Segment(1.0, height)), goal=1.4)
    for seed in range(60):
        gmap = scan(ground, 0.002, 0.0, seed=seed)
        near = [(a, b) for a, b in gmap.detections if abs(0.5 * (a + b) - edge) < 0.06]
        assert near, seed
        lo, hi = min(a for a, _ in near), max(b for _, b in near)  # their bands overlap: one inhibited area
        assert lo - 0.01 <= edge <= hi + 0.01, (seed, near)


def test_a_proposal_at_the_known_treads_end_is_judged_against_its_height() -> None:
    """The known starting tread has no sensed heights, so a proposal that noise makes at its far end
    used to wait forever, its band cutting M there (Terrain.random(11) stopped on it under 2 mm noise);
    judged against the known height, on flat ground no band is left at that end (20 seeds)."""
    ground = flat(1.0)
    end = ground.start + S_X  # [m] the known tread's far end in ``scan``
    for seed in range(20):
        gmap = scan(ground, 0.002, 0.0, seed=seed)
        assert not gmap.inhibited() & IntervalSet.of(end - 0.005, end + 0.005), seed


def test_one_outlier_or_a_rescan_cannot_make_a_step() -> None:
    """A single reading 1.5 cm off on flat ground fires eq (11) but is judged no step; scanning the same
    noisy ground back and forth three times inhibits nothing more than once."""
    gmap = GroundMap(D, THRESHOLD, (-D, S_X, 0.0), margin=0.01)
    for k in range(200):
        x = S_X + 0.003 * k
        gmap.add_echo(0.01 * k, x, 0.015 if k == 60 else 0.0)
    assert any(s.step for s in gmap.profile)
    assert not gmap.detections and not gmap.inhibited()
    ground = flat(3.0)
    once = scan(ground, 0.0015, 0.0, seed=5)
    thrice = scan(ground, 0.0015, 0.0, seed=5, passes=3)
    assert len(thrice.detections) <= len(once.detections)


@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10_000), noise=st.sampled_from([0.0, 0.001, 0.002]), dropout=st.sampled_from([0.0, 0.2]))
def test_every_step_of_5_mm_or_more_is_inhibited_under_noise(seed: int, noise: float, dropout: float) -> None:
    """On random staircases scanned with sigma up to 1 mm and 20 % dropouts, every true step of 5 mm or
    more (what a sole cannot rest across) scanned on both sides lies inside an inhibited area; at sigma 2 mm
    every step of 6 mm or more. (At 2 mm the judge is statistical for the smallest steps:
    `python -m benchmarks.step_detection --terrains 500` misses 1 of 5,108 steps of 5 mm or more, 5.47 mm,
    and with 20 % dropouts 2 of 5,107, 5.11 and 5.27 mm.)"""
    ground = Terrain.random(seed, length=3.0)
    gmap = scan(ground, noise, dropout, seed)
    inhibited, scanned = gmap.inhibited(), gmap.scanned()
    least = 0.005 if noise <= 0.001 else 0.006  # [m]
    for e in ground.edges():
        if e.kind == "step" and abs((e.z_right or 0.0) - (e.z_left or 0.0)) >= least and e.x < ground.x_end - S_X:
            seen = scanned.contains(e.x - 0.002) and scanned.contains(e.x + 0.002)  # beyond the beam's radius
            assert inhibited.contains(e.x) or not seen, e


def test_incremental_m_equals_the_full_rebuild_after_every_sample() -> None:
    """M kept locally equals scanned().erode(d + margin) - inhibited() after every sample, on a noisy scan
    with dropouts going forward and back over steps and ditches."""
    ground = Terrain.random(7, length=2.0)
    sensor = UltrasonicSensor(ground, SensorParams(noise=0.0015, dropout=0.1), 7)
    gmap = GroundMap(D, THRESHOLD, (ground.start - D, ground.start + S_X, 0.0), margin=0.01)
    n = int((ground.x_end - S_X - ground.start) / 0.004)
    for t, k in enumerate([*range(n), *range(n - 1, n // 2, -1), *range(n // 2, n)]):
        x_h = ground.start + 0.004 * k
        z_h = (ground.height_at(x_h) or 0.0) + Y_C
        y = sensor.read(hip_pitch_pose((x_h, z_h), 0.0, S_X, S_Y))
        gmap.add_reading(0.01 * t, (ground.start, 0.0), (x_h - ground.start, z_h), y, 0.0, S_X, S_Y)
        assert gmap.landing_area_map() == gmap.scanned().erode(D + 0.01) - gmap.inhibited()


def test_a_committed_foothold_that_new_data_inhibit_is_not_stepped_on() -> None:
    """In a stepping gait P2 is committed with P1; when samples sensed after that show a step at P2, the
    robot does not step back onto it: it stops safely at its turning point (speed zero), never falls."""
    walker = Walker(Terrain.load("terrains/paper_stairs.json"))
    while not walker.done and not (walker.log.decisions and walker.log.decisions[-1].kind == "stepping"):
        walker.advance(walker.t + 0.01)
    walker.advance_to_exchange()
    committed = walker._support.committed
    assert committed is not None
    x2 = committed[0]
    z = walker.map.height_at(x2)
    assert z is not None
    for k in [*range(241), *range(240, -1, -1)]:  # a 2 cm step at x2 sensed now, twice, densely
        x = x2 - 0.06 + 0.0005 * k  # (the true ground stays flat: as if it was edited after it was sensed)
        walker.map.add_echo(walker.t, x, z + (0.02 if x > x2 else 0.0))
    assert not walker.map.landing_area_map().contains(x2)
    t_sensed = walker.t
    walker.run()
    assert walker.outcome != "fell", walker.reason
    later = [f.x for f in walker.log.footholds if f.t > t_sensed]
    assert all(abs(x - x2) > D for x in later)
    assert walker.outcome == "stopped" and "left the landing-area map" in walker.reason


CONDITIONS = {
    "noise 2 mm": WalkParams(sensor_noise=0.002),
    "dropout 20 %": WalkParams(sensor_dropout=0.2),
    "noise 2 mm, dropout 20 %": WalkParams(sensor_noise=0.002, sensor_dropout=0.2),
    "paper-like, noise 1.5 mm": WalkParams(
        sensor_noise=0.0015, pitch_error=math.radians(1.0), mass_error=0.04, y_c_error=-0.02
    ),
}


@pytest.mark.parametrize("condition", sorted(CONDITIONS))
def test_noise_and_dropouts_never_make_a_planning_fall(condition: str) -> None:
    """A bounded copy of benchmarks/reliability_walks.py: on 10 random staircases per condition, no walk
    falls from a planning decision (only a push or model error may make it fall, and its reason says so)."""
    rng = np.random.default_rng(1)
    for seed in rng.integers(0, 10_000, size=10):
        result = simulate(Terrain.random(int(seed)), CONDITIONS[condition], seed=int(seed))
        if result.outcome == "fell":
            assert any(key in result.reason for key in PHYSICS), (int(seed), result.reason)


@pytest.mark.parametrize("dropout", [0.1, 0.2])
def test_dropouts_cost_few_goals(dropout: float) -> None:
    """Holes of lost readings that the dropout rate explains are bridged (hole_rule.HoleRule), so with
    10-20 % dropouts the robot reaches the goal on 30 random staircases nearly as often as without
    (15 goals; 14 and 11 with dropouts, where the old 1 cm bridge gave 0 at 20 %): a bounded copy of
    benchmarks/reliability_walks.py."""
    goals = {
        q: sum(simulate(Terrain.random(s), WalkParams(sensor_dropout=q), seed=s).outcome == "goal" for s in range(30))
        for q in (0.0, dropout)
    }
    assert goals[dropout] >= goals[0.0] - 4, goals


def test_2_mm_noise_costs_few_goals() -> None:
    """Proposals tied to the measured noise leave M nearly as long as without noise, so with sigma = 2 mm
    the robot reaches the goal on 30 random staircases nearly as often as without (15 goals; 13 with
    noise, where proposals at half eq 11's threshold gave 6): a bounded copy of benchmarks/reliability_walks.py."""
    goals = {
        n: sum(simulate(Terrain.random(s), WalkParams(sensor_noise=n), seed=s).outcome == "goal" for s in range(30))
        for n in (0.0, 0.002)
    }
    assert goals[0.002] >= goals[0.0] - 3, goals


def test_every_sole_lands_in_m_as_it_is_at_touchdown_or_on_a_declared_last_step() -> None:
    """Under 2 mm noise, data sensed between a plan and its touchdown never leave a foothold outside M
    unnoticed: every foothold is in M as it was just before touchdown, except a last step the walker
    took because newer samples emptied M one step ahead (its reason says so), after which it rests."""
    for seed in range(10):
        result = simulate(Terrain.random(seed), WalkParams(sensor_noise=0.002), seed=seed)
        for f in result.log.footholds[1:]:
            snapshot = result.log.map_at(f.t - 1e-6)
            assert snapshot is not None
            if any(a - 1e-6 <= f.x <= b + 1e-6 for a, b in snapshot.landing):
                continue
            chose = [d for d in result.log.decisions if d.t < f.t][-1]
            assert chose.kind == "stop" and "no foothold one step ahead" in chose.reason, (seed, f.x, chose)
            assert f is result.log.footholds[-1] and result.outcome == "stopped"


def _judge_two_steps(dropout: float) -> tuple[list, list]:
    """A StepJudge on heights 6 mm apart (what 20-30 % lost readings leave at 4.4 mm a reading): a 8 mm step
    at 0.5 m, then on the upper tread a 4 mm dip (noise) at 0.53-0.556 m and 9 mm past it."""

    def height(x: float) -> float:
        return 0.0 if x < 0.5 else 0.008 if x < 0.53 else 0.004 if x < 0.556 else 0.009

    xs = [round(0.302 + 0.006 * i, 6) for i in range(80)]
    zs = [height(x) for x in xs]
    judge = StepJudge(THRESHOLD)
    judge.dropout = dropout
    judge.propose(0.494, 0.5)
    first = judge.judge(0.58, xs, zs)  # the sensor is past the plain 7 cm window
    judge.propose(0.554, 0.56)
    return first, judge.judge(0.64, xs, zs)


def test_the_judged_window_widens_with_the_dropout_rate_the_robot_measured() -> None:
    """Without dropouts the judge takes heights within 7 cm of a proposal; at 25 % lost readings 7 cm holds
    12 heights 6 mm apart, under the 14 a verdict needs, so the proposal waited forever (and stayed
    inhibited); over the share of readings that echo (9.3 cm) it is judged, and the step is found."""
    assert StepJudge(THRESHOLD).window == pytest.approx(0.07)
    assert _judge_two_steps(0.0)[0] == []  # not enough heights: still waiting
    assert _judge_two_steps(0.25)[0] == [((0.494, 0.5), (0.494, 0.5))]


def test_a_proposal_next_to_a_confirmed_step_is_judged_on_its_own_tread() -> None:
    """A proposal 5 cm past a confirmed 8 mm step, whose 12 heights behind reach back past that step, is no
    second step when the heights of its own tread (from the confirmed step on) differ by under 1.5 eq (11)
    thresholds: the step judged on both treads used to be confirmed (with 20 % dropouts and 2 mm noise,
    such doubles cost the landing area past true steps)."""
    first, second = _judge_two_steps(0.25)
    assert first == [((0.494, 0.5), (0.494, 0.5))]
    assert second == [((0.554, 0.56), None)]


def _judge_next_to_a_ditch(rise: float) -> list:
    """A proposal 2.4 cm before a 4 cm ditch (heights 4 mm apart, the far tread 30 mm lower, both scanned),
    its 7 heights up to the ditch ``rise`` [m] above the tread behind it."""
    near = [round(0.302 + 0.004 * i, 6) for i in range(43)]  # up to the ditch at 0.47 m
    far = [round(0.51 + 0.004 * i, 6) for i in range(23)]
    xs = near + far
    zs = [0.0 if x < 0.446 else rise for x in near] + [-0.03] * len(far)
    scanned = Cover()
    scanned.add(0.30, 0.47)
    scanned.add(0.51, 0.60)
    judge = StepJudge(THRESHOLD)
    judge.scanned = scanned
    judge.propose(0.442, 0.446)
    return judge.judge(0.5, xs, zs)


def test_a_proposal_next_to_a_ditch_is_judged_on_the_heights_before_the_ditch() -> None:
    """Heights across a hole in the scanned ground lie on another tread: with them a proposal 2.4 cm before
    a ditch waited forever, its band cutting M (11 of 35 stops under 2 mm + 20 % dropouts). Judged on the
    7 heights before the ditch: no step on flat ground, a step where they rise 8 mm."""
    assert _judge_next_to_a_ditch(0.0) == [((0.442, 0.446), None)]
    assert _judge_next_to_a_ditch(0.008) == [((0.442, 0.446), (0.442, 0.446))]


def _judge_a_plateau(sigma: float, height: float = 0.0032) -> list:
    """A proposal before 12 heights (4 mm apart) ``height`` [m] (3.2 mm) above flat ground on both sides: on
    12 heights a side just over the 3 mm level, on 24 heights half of it; ``sigma`` [m] the noise the robot
    measured."""
    xs = [round(0.2 + 0.004 * i, 6) for i in range(150)]
    zs = [height if 0.504 <= x < 0.552 else 0.0 for x in xs]
    judge = StepJudge(THRESHOLD)
    judge.sigma = sigma
    judge.propose(0.5, 0.504)
    return judge.judge(0.56, xs, zs)


def test_a_step_within_the_noise_of_the_level_is_judged_again_on_twice_the_heights() -> None:
    """Under 2 mm measured noise, sides differing by 3.2 mm on 12 heights (under 4 spreads, 3.4 mm: the
    proposals come where noise made the means differ) are judged again on 24 heights a side, where the
    difference is 1.6 mm: no step. Without noise 3.2 mm over the level is a step, as before, and the plateau
    (4.8 cm, narrower than a sole) is bracketed whole, both its edges (``StepJudge._narrow``)."""
    assert _judge_a_plateau(0.002) == [((0.5, 0.504), None)]
    assert _judge_a_plateau(0.0) == [((0.5, 0.504), (0.5, 0.552))]


def test_sides_within_4_5_spreads_are_judged_again_and_a_step_is_located_on_1_5_spreads() -> None:
    """Under 2 mm measured noise: sides differing by 3.6 mm on 12 heights (over 4 spreads, 3.4 mm, under
    4.5, 3.9 mm) are judged again on 24 heights (1.8 mm there: no step), as false steps took the ground
    in 4 stops under 2 mm + 20 % dropouts; a clean 8 mm step's bracket spans the splits within 1.5 spreads
    of the best (one sample either side, 12 mm), not 2 (two a side, 20 mm): 2 mm + 20 % dropouts 86 goals
    of 200 (80 with 4 and 2 spreads), 2 mm noise 105 (101)."""
    assert _judge_a_plateau(0.002, 0.0036) == [((0.5, 0.504), None)]
    xs = [round(0.2 + 0.004 * i, 6) for i in range(150)]
    zs = [0.008 if x >= 0.504 else 0.0 for x in xs]
    judge = StepJudge(THRESHOLD)
    judge.sigma = 0.002
    judge.propose(0.5, 0.504)
    [(_, found)] = judge.judge(0.56, xs, zs)
    assert found == pytest.approx((0.496, 0.508))


def _judge_beside_a_hole(
    heights: list[float], proposal: tuple[float, float], sigma: float = 0.0, at: float = 0.5
) -> list:
    """A StepJudge on heights 4 mm apart from 0.302 m, one per entry of ``heights`` [m], up to a hole in the
    scanned ground (to 0.51 m; a far tread 30 mm lower after it), judging ``proposal`` [m] after a sample
    at ``at`` [m]; ``sigma`` [m] the noise the robot measured."""
    near = [round(0.302 + 0.004 * i, 6) for i in range(len(heights))]
    far = [round(0.51 + 0.004 * i, 6) for i in range(23)]
    scanned = Cover()
    scanned.add(0.30, near[-1])
    scanned.add(0.51, 0.60)
    judge = StepJudge(THRESHOLD)
    judge.scanned, judge.sigma = scanned, sigma
    judge.propose(*proposal)
    return judge.judge(at, near + far, heights + [-0.03] * len(far))


def test_a_step_found_next_to_a_hole_is_placed_where_the_heights_change() -> None:
    """A proposal 8 mm before an 8 mm rise that lies 2.4 cm before a hole was confirmed where it was
    proposed, not at the rise: each proposal of a cluster around a true step near a hole became a step of
    its own, their bands up to 2.6 cm past the true edge (2 mm noise, 20 % dropouts). It is placed at the
    rise (the samples either side of it), as the full verdict places steps."""
    heights = [0.0 if 0.302 + 0.004 * i < 0.446 else 0.008 for i in range(43)]
    assert _judge_beside_a_hole(heights, (0.438, 0.442)) == [((0.438, 0.442), (0.442, 0.446))]


def test_a_proposal_with_few_heights_beside_a_hole_is_judged_on_them() -> None:
    """A proposal on the last two heights before a hole never got the 6 a side a verdict needs, so it
    waited forever, its band cutting M beside the hole (11 of 29 stops, 2 mm + 20 % dropouts, seeds
    200-399). Judged on those two against the 12 before them: no step on flat ground; where they lie 8
    mm up it still waits (avoided like a step); and under 2 mm noise the bound shrinks by two spreads
    of the difference, so 2.5 mm (under the 3 mm level) is no longer enough to free it."""
    flat_end = [0.0] * 43
    assert _judge_beside_a_hole(flat_end, (0.462, 0.466)) == [((0.462, 0.466), None)]
    raised = [0.0] * 41 + [0.008] * 2
    assert _judge_beside_a_hole(raised, (0.462, 0.466)) == []
    near_level = [0.0] * 41 + [0.0025] * 2
    assert _judge_beside_a_hole(near_level, (0.462, 0.466)) == [((0.462, 0.466), None)]
    assert _judge_beside_a_hole(near_level, (0.462, 0.466), sigma=0.002) == []


def test_a_proposal_beside_a_hole_within_the_noise_is_judged_again_on_more_heights() -> None:
    """Under 2 mm measured noise, the 6 heights between a proposal and a hole 3.5 mm above the 6 behind it
    (over the 3 mm level, under the 5.5 mm that makes a step sure on 6) used to wait forever; judged
    again on 24 heights behind (the 18 farther ones 1.5 mm up, a trimmed mean of 1.1 mm) the difference
    is 2.4 mm: no step. Without noise 3.5 mm is a step, as before."""
    heights = [0.0015] * 19 + [0.0] * 6 + [0.0035] * 6  # up to 0.422 m, then the hole
    proposal = (0.398, 0.402)  # the 25th and 26th heights
    assert _judge_beside_a_hole(heights, proposal, sigma=0.002) == [(proposal, None)]
    assert _judge_beside_a_hole(heights, proposal, sigma=0.0, at=0.42) == [(proposal, proposal)]


def _proposals_after_a_ditch(noise: float, jump: float) -> int:
    """Proposals [-] the second echo after a 5 cm ditch makes, ``jump`` [m] above the first, on a map that
    measured range noise ``noise`` [m] on the 60 cm of flat ground before the ditch."""
    rng = np.random.default_rng(4)
    gmap = GroundMap(D, THRESHOLD, (-D, S_X, 0.0), margin=0.01)
    xs = [S_X + 0.003 * k for k in range(200)]
    for k, x in enumerate(xs):
        gmap.add_echo(0.01 * k, x, float(rng.normal(0.0, noise)))
    for k in range(17):
        gmap.add_no_echo(2.0 + 0.01 * k)
    gmap.add_echo(2.2, xs[-1] + 0.053, 0.0)
    before = gmap.proposals
    gmap.add_echo(2.21, xs[-1] + 0.056, jump)
    return gmap.proposals - before


def test_a_jump_on_a_short_chain_proposes_above_three_spreads_of_the_noise() -> None:
    """Where a chain of echoes restarts (after a ditch or lost readings) it is too short for eq (11), and
    a jump over twice eq 11's threshold (4 mm) between its first echoes proposed a step: under 2 mm noise
    (a difference of two heights has a 2.8 mm spread) 16 % of them did, a band beside every sixth ditch
    edge that its few heights there could not judge. Under the measured noise a jump proposes above 3 of
    its spreads (8.5 mm at 2 mm): 5 mm does not, 10 mm does; without noise 5 mm still does."""
    assert _proposals_after_a_ditch(0.002, 0.005) == 0
    assert _proposals_after_a_ditch(0.002, 0.010) == 1
    assert _proposals_after_a_ditch(0.0, 0.005) == 1


def _rescan_a_hole(every: int, rise: float = 0.0) -> tuple[bool, bool, GroundMap]:
    """Echoes 4 mm apart from 0.30 m, one reading in ``every`` lost up to 0.58 m (none if 0; at 3, the
    robot measures 16 % lost over the scan), five lost in a row at 0.60 m (a 24 mm hole, wider than the 22
    mm bridge), the ground ``rise`` [m] higher past it; then a re-scan back from 0.748 m to 0.616 m, 8 mm
    into the hole: (the hole's middle scanned before the re-scan, after it, the map)."""
    gmap = GroundMap(D, THRESHOLD, (-D, S_X, 0.0), margin=0.01)
    t = 0.0
    for k in range(113):  # x from 0.30 m to 0.748 m
        x, t = 0.30 + 0.004 * k, t + 0.01
        if (every and k % every == every - 1 and x < 0.58) or 0.600 < x < 0.624:
            gmap.add_no_echo(t)
        else:
            gmap.add_echo(t, x, rise if x > 0.61 else 0.0)
    before = gmap.scanned().contains(0.61)
    for k in range(34):  # back from 0.748 m to 0.616 m
        x, t = 0.748 - 0.004 * k, t + 0.01
        gmap.add_echo(t, x, rise)
    return before, gmap.scanned().contains(0.61), gmap


def test_a_hole_a_rescan_shrinks_within_the_bridge_is_ground() -> None:
    """A pass over a hole wider than the bridge left it open; a re-scan from the far side found ground in
    part of it, but the echoes either side of what was left were never consecutive, so it stayed open
    for good (15 mm holes cost M 10 cm, dropout 20 %). With the robot's dropout rate at 16 % the 16 mm
    left counts as scanned (0.16**5 >= 1e-5 for the five lost in the whole hole); without dropouts (rate
    0) it stays a hole (a ditch stays a ditch); if the heights either side differ by 8 mm the bridged gap
    is a proposed step, so the feet stay off it."""
    before, after, gmap = _rescan_a_hole(every=3)
    assert not before and after
    assert not gmap.inhibited().contains(0.61)
    before, after, _ = _rescan_a_hole(every=0)
    assert not before and not after
    _, after, gmap = _rescan_a_hole(every=3, rise=0.008)
    assert after and gmap.inhibited().contains(0.61) and not gmap.landing_area_map().contains(0.61)


def test_a_step_just_past_the_heights_ahead_waits_for_more_of_them() -> None:
    """A proposal 1 cm before a 5 mm step, with only 15 heights ahead of it so far: the best split lies at
    the end of the range the heights allow, which used to reject the proposal (a change "farther off",
    never proposed again: under 2 mm noise a 5.1 mm step was missed and a sole stood across it, a
    planning fall on Terrain.random(490)). It waits while the sensor is within 7 cm, and once more
    heights came the step is found where it is."""

    def heights(n: int) -> tuple[list[float], list[float]]:
        xs = [round(0.30 + 0.003 * i, 6) for i in range(n)]
        return xs, [0.005 if x > 0.5145 else 0.0 for x in xs]  # the step between 0.513 and 0.516 m

    judge = StepJudge(THRESHOLD)
    judge.propose(0.5, 0.503)
    assert judge.judge(0.545, *heights(83)) == []  # up to 0.546 m: 15 heights from 0.503 m
    assert judge.judge(0.56, *heights(88)) == [((0.5, 0.503), (0.513, 0.516))]


@settings(max_examples=200, deadline=None)
@given(values=st.lists(st.sampled_from([0.0, 5e-324, 1e-6, 2e-6, 0.003]), min_size=1, max_size=40))
def test_a_lazy_sigma_tells_whether_it_is_above_zero_as_its_median_does(values: list[float]) -> None:
    """``LazySigma.positive`` (the count of zero differences, the median taken only when one middle value is
    0) is ``value() > 0``, and ``value()`` is what ``NoiseGauge.sigma`` takes on the same differences; odd and
    even counts, zeros, the smallest subnormal (its half rounds to 0)."""
    from meltran_viz.noise_gauge import LazySigma

    assert LazySigma(list(values)).positive() == (LazySigma(list(values)).value() > 0)
    gauge = NoiseGauge()
    for v in values * NOISE_EVERY:  # re-estimated on len(values) * NOISE_EVERY differences, the last 256 kept
        gauge.add(v)
    window = (values * NOISE_EVERY)[-NOISE_SAMPLES:]
    assert LazySigma(window).value() == gauge.sigma


def test_the_step_judge_takes_the_noise_median_only_when_a_verdict_reads_it() -> None:
    """A fresh proposal on flat ground measured with noise: the judge looks at it (not enough heights ahead)
    without taking the re-estimate's median (``NoiseGauge.later``); a verdict that reads sigma takes it, the
    value the gauge itself gives."""
    rng = np.random.default_rng(3)
    gmap = GroundMap(D, THRESHOLD, (-D, S_X, 0.0), margin=0.01)
    k = 0
    for k in range(4 * NOISE_EVERY + 5):
        gmap.add_echo(0.01 * k, S_X + 0.003 * k, float(rng.normal(0.0, 0.0002)))
    gmap.add_echo(0.01 * (k + 1), S_X + 0.003 * (k + 1), 0.02)  # a step: eq (11) proposes it
    judge = gmap._steps
    assert judge.pending and judge._sigma is None  # measured, not yet taken
    assert judge._noisy()
    gauge = gmap.noise
    assert judge.sigma == gauge.sigma > 0.0


@settings(max_examples=300, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    height=st.floats(0.0, 0.008),
    noise=st.sampled_from([0.0, 0.0003, 0.001, 0.002]),
    slack=st.floats(1.0, 4.0),
)
def test_a_verdict_on_a_bound_of_sigma_is_the_verdict_on_sigma(
    seed: int, height: float, noise: float, slack: float
) -> None:
    """The step judge's full verdict reads sigma's median only where a bound on it (``LazySigma.bound``) does
    not conclude (``sure_level``, ``_near``): with sigma handed over lazily, bounded by ``slack`` times it, the
    verdict (reject, wait or the step's bracket) is the one on sigma itself, on noisy steps of any height."""
    from meltran_viz.noise_gauge import LazySigma

    rng = np.random.default_rng(seed)
    xs = [0.003 * k for k in range(200)]
    zs = [(height if x > 0.3 else 0.0) + float(rng.normal(0.0, noise)) if noise else (height if x > 0.3 else 0.0)
          for x in xs]  # fmt: skip
    window = [abs(float(v)) for v in np.diff(zs[:100])]
    sigma = LazySigma(list(window)).value()
    lo, hi = max(x for x in xs if x <= 0.3), min(x for x in xs if x > 0.3)
    verdicts = []
    for lazy in (False, True):
        judge = StepJudge(THRESHOLD)  # no slack: the bracket spans every split the noise cannot tell
        if lazy:
            judge.measured(LazySigma(list(window), sigma * slack))
        else:
            judge.sigma = sigma
        verdicts.append(judge._verdict(lo, hi, xs[-1], xs, zs))
    assert verdicts[0] == verdicts[1]


def test_the_judge_takes_the_verdict_waits_found_on_the_same_state_and_only_then(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """``StepJudge.waits`` (the batch path asking whether the judge decides after a reading) keeps the verdict
    it found; ``judge`` on that same state (heights, noise, dropout rate) takes it without judging again, on
    any other state (here another dropout rate) judges afresh, and either way decides as a fresh judge does."""
    xs = [0.003 * k for k in range(81)]  # the newest 6 cm past the step: within the judged window
    zs = [0.01 if x > 0.18 else 0.0 for x in xs]
    lo, hi = max(x for x in xs if x <= 0.18), min(x for x in xs if x > 0.18)
    fresh = StepJudge(THRESHOLD)
    fresh.propose(lo, hi)
    expected = fresh.judge(xs[-1], xs, zs)
    assert expected and expected[0][1] is not None  # a step: decided
    calls: list[object] = []
    verdict = StepJudge._verdict

    def counted(judge: StepJudge, *args: Any) -> Any:
        calls.append(args)
        return verdict(judge, *args)

    for dropout, judged_again in ((0.0, 0), (0.1, 1)):
        judge = StepJudge(THRESHOLD)
        judge.propose(lo, hi)
        assert not judge.waits(xs[-1], xs, zs, 0.0, 0.0)
        calls.clear()
        monkeypatch.setattr(StepJudge, "_verdict", counted)
        judge.sigma, judge.dropout = 0.0, dropout
        assert judge.judge(xs[-1], xs, zs) == expected
        assert len(calls) == judged_again
        monkeypatch.undo()


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10_000), first=st.integers(0, 300), size=st.integers(1, 700))
def test_many_differences_at_once_leave_the_gauge_as_one_by_one(seed: int, first: int, size: int) -> None:
    """``add_many`` and ``peek`` (one copy of the kept differences, the counts over the cut in C) leave the
    gauge as ``add`` one difference at a time does: the differences kept, the counts over the cut, sigma and
    ``quiet``, also when more arrive at once than the gauge keeps."""
    rng = np.random.default_rng(seed)
    floor = 0.001  # [m]
    cut = floor / 1.5 * (0.6745 * math.sqrt(2.0))  # [m] about where the median makes the level rise
    diffs = [float(v) for v in rng.uniform(0.5, 1.5, first + size) * cut * rng.choice([-1.0, 1.0], first + size)]
    one, many = NoiseGauge(floor), NoiseGauge(floor)
    for d in diffs[:first]:
        one.add(d)
        many.add(d)
    twin = many.peek(diffs[first:])
    many.add_many(diffs[first:])
    for d in diffs[first:]:
        one.add(d)
    for gauge in (many, twin):
        assert (gauge._diffs, gauge._new, gauge._over, gauge._over_new) == (
            one._diffs,
            one._new,
            one._over,
            one._over_new,
        )
        assert (gauge.quiet(floor), gauge.sigma) == (one.quiet(floor), one.sigma)
