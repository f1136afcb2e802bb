"""The walking engine against the paper's results (§7) and the safety properties of §6."""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from meltran_viz import Terrain, WalkParams, simulate
from meltran_viz.intervals import IntervalSet
from meltran_viz.lipm import Pattern, next_pattern
from meltran_viz.resources import preset_path
from meltran_viz.result import WalkResult
from meltran_viz.walk import Walker

SENSING_TOLERANCE = 0.005  # [m] how close to d a foothold may come to a true edge
TRACKING_BOUND = 0.003  # [m] largest |x_ref - x| with model errors and pitch (measured: about 1 mm)


@functools.cache
def walk(name: str, **changes: object) -> WalkResult:
    return simulate(Terrain.load(preset_path(name)), WalkParams().replace(**changes))


def edge_distances(result: WalkResult, terrain: Terrain) -> list[float]:
    """For every foothold, its distance to the nearest true vertical edge [m]."""
    xs = [e.x for e in terrain.edges()]
    return [min(abs(f.x - x) for x in xs) for f in result.log.footholds]


def assert_safe(result: WalkResult, terrain: Terrain) -> None:
    """Footholds keep d (less the sensing tolerance) from every edge; steps within Table 2; Fig 10 patterns."""
    p = result.params
    assert p.d is not None
    assert min(edge_distances(result, terrain)) >= p.d - SENSING_TOLERANCE
    xs = [f.x for f in result.log.footholds]
    for a, b in zip(xs, xs[1:], strict=False):
        assert p.s_min - 1e-6 <= abs(b - a) <= p.s_max + 1e-6
    patterns = [Pattern(f.pattern) for f in result.log.footholds]
    for cur, nxt in zip(patterns, patterns[1:], strict=False):
        assert nxt in (next_pattern(cur, True), next_pattern(cur, False))


def test_paper_stairs_climbs_descends_and_steps_twice() -> None:
    """§7: both 1.9 cm steps climbed, the 3.8 cm step descended, the stepping gait used twice, goal at rest."""
    terrain = Terrain.load(preset_path("paper_stairs"))
    r = walk("paper_stairs")
    assert r.outcome == "goal", r.reason
    heights = [round(f.z, 3) for f in r.log.footholds]
    assert 0.019 in heights and 0.038 in heights
    first_038 = heights.index(0.038)
    assert heights.index(0.019) < first_038
    assert any(h == 0.0 for h in heights[first_038:])
    assert r.stepping_gait_uses == 2
    assert_safe(r, terrain)
    assert r.log.footholds[-1].x >= terrain.goal
    assert abs(r.log.frames[-1].com_vx) < 0.01
    kinds = [d.kind for d in r.log.decisions]
    assert kinds.count("stepping") >= 2 and kinds[-1] == "goal"
    assert any("stepping gait" in d.reason for d in r.log.decisions)


def test_stepping_gait_uses_patterns_iii_then_i() -> None:
    """Fig 8: each stepping gait steps forward with pattern III, back with pattern I (s2 < 0)."""
    r = walk("paper_stairs")
    fh = r.log.footholds
    backs = [i for i in range(1, len(fh)) if fh[i].x < fh[i - 1].x]
    assert len(backs) == 2
    for i in backs:
        assert fh[i - 1].pattern == "III" and fh[i].pattern == "I"


def test_ditch_stop_comes_to_rest_before_the_ditch() -> None:
    """A ditch too wide to stride over: the robot stops safely on the near side."""
    terrain = Terrain.load(preset_path("ditch_stop"))
    r = walk("ditch_stop")
    assert r.outcome == "stopped", r.reason
    ditch = next(e.x for e in terrain.edges() if e.kind == "ditch")
    assert max(f.x for f in r.log.footholds) < ditch
    assert abs(r.log.frames[-1].com_vx) < 0.01
    assert_safe(r, terrain)


def test_ditch_cross_and_stepping_presets_reach_the_goal() -> None:
    """A narrow ditch is crossed; the stepping preset needs the stepping gait to get across."""
    for name in ("ditch_cross", "stepping"):
        terrain = Terrain.load(preset_path(name))
        r = walk(name)
        assert r.outcome == "goal", (name, r.reason)
        assert_safe(r, terrain)
    assert walk("stepping").stepping_gait_uses >= 1


def test_flat_walks_at_default_step_without_stepping() -> None:
    """On flat ground every step is s_d and no stepping gait is used."""
    r = walk("flat")
    assert r.outcome == "goal"
    assert r.stepping_gait_uses == 0
    xs = [f.x for f in r.log.footholds]
    assert all(b - a == pytest.approx(0.12) for a, b in zip(xs, xs[1:], strict=False))
    assert [f.pattern for f in r.log.footholds] == ["I"] + ["II"] * (len(xs) - 2) + ["III"]


def test_pid_tracks_with_model_errors_and_body_pitch() -> None:
    """Mass +10 %, y_c -5 %, pitch +-1 deg: the eq (2) PID keeps |x_ref - x| below TRACKING_BOUND."""
    r = walk("paper_stairs", mass_error=0.10, y_c_error=-0.05, pitch_error=math.radians(1.0))
    assert r.outcome == "goal", r.reason
    assert r.max_tracking_error < TRACKING_BOUND
    pitches = [abs(f.pitch) for f in r.log.frames]
    assert max(pitches) == pytest.approx(math.radians(1.0), rel=0.05)


def test_pitch_correction_off_misjudges_the_stairs() -> None:
    """Without the theta terms of eqs (7)-(8) the sensed heights are off by about S_x * theta."""
    on = walk("paper_stairs", pitch_error=math.radians(1.0))
    off = walk("paper_stairs", pitch_error=math.radians(1.0), pitch_correction=False)

    def height_error(r: WalkResult) -> float:
        terrain = Terrain.load(preset_path("paper_stairs"))
        errs = [abs(s.z - (terrain.height_at(s.x) or 0.0)) for s in r.log.profile if not s.step]
        return sorted(errs)[int(0.95 * len(errs))]

    assert height_error(on) < 0.001
    assert height_error(off) > 0.003


def test_double_support_option_keeps_both_feet_down_for_a_share_of_the_time() -> None:
    """§7: with double support about 15 % of the walking time has both feet on the ground."""
    r = walk("flat", double_support=True)
    assert r.outcome == "goal"
    frames = [f for f in r.log.frames if 0.5 < f.t < r.sim_time - 1.0]
    share = sum(f.double_support for f in frames) / len(frames)
    assert 0.08 < share < 0.25
    assert not any(f.double_support for f in walk("flat").log.frames)


def test_terrain_edit_changes_only_what_is_sensed_next() -> None:
    """Editing ground the sensor has not seen changes the walk; the past stays as it was."""
    terrain = Terrain.load(preset_path("flat"))
    base = Walker(terrain)
    base.run()
    edited = Walker(terrain)
    edited.advance(1.0)
    frames_before = len(edited.log.frames)
    segs = list(terrain.segments)
    wall = terrain.with_segments(
        [type(segs[0])(1.2, 0.0), type(segs[0])(0.3, None), type(segs[0])(segs[0].length - 1.5, 0.0)]
    )
    edited.set_terrain(wall)
    edited.run()
    assert edited.log.frames[:frames_before] == base.log.frames[:frames_before]
    assert edited.outcome == "stopped"
    assert base.outcome == "goal"


def _way_exists(terrain: Terrain, p: WalkParams) -> bool:
    """An omniscient search: can footholds within d - SENSING_TOLERANCE of no edge reach the goal,
    by forward and backward steps in [s_min, s_max]? (More than the robot can do: it sees 30 cm.)"""
    d = (p.d or 0.04) - SENSING_TOLERANCE
    land = IntervalSet((a + d, b - d) for a, b, h in terrain.tread_bounds() if h is not None)
    reach = IntervalSet.of(terrain.start, terrain.start)
    for _ in range(300):
        grown = reach | (land & (reach.reachable(p.s_min, p.s_max) | reach.reachable(p.s_min, p.s_max, True)))
        if grown.intervals[-1][1] >= terrain.goal:
            return True
        if grown == reach:
            return False
        reach = grown
    return False


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10_000), noise=st.floats(0.0, 0.0003))
def test_random_terrains_are_walked_safely(seed: int, noise: float) -> None:
    """Random HC terrains (treads 0.10-0.40 m, steps 5-40 mm, ditches 2-7 cm, range noise <= 0.3 mm): never a
    fall, footholds clear of edges, steps in limits, Fig 10 patterns; where no way exists at all, stopped."""
    terrain = Terrain.random(seed)
    r = simulate(terrain, WalkParams(sensor_noise=noise), seed=seed)
    assert r.outcome in ("goal", "stopped"), r.reason
    assert_safe(r, terrain)
    if not _way_exists(terrain, r.params):
        assert r.outcome == "stopped"


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10_000))
def test_random_terrains_with_room_reach_the_goal(seed: int) -> None:
    """Where a way clearly exists (treads >= s_max + 2 (d + landing_margin) + 2 cm, ditches <= 4 cm), the robot
    reaches the goal."""
    terrain = Terrain.random(seed, tread=(0.28, 0.42), ditch_width=(0.02, 0.04))
    r = simulate(terrain, seed=seed)
    assert r.outcome == "goal", r.reason
    assert _way_exists(terrain, r.params)
    assert_safe(r, terrain)


def test_push_is_rejected_by_the_pid_or_ends_in_a_fall() -> None:
    """A small push mid-walk is absorbed by the eq (2) PID; a large one makes the CoM leave its reference."""
    small = walk("flat", push_time=2.0, push_impulse=0.3)
    assert small.outcome == "goal"
    assert small.max_tracking_error > walk("flat").max_tracking_error
    big = walk("flat", push_time=2.0, push_impulse=3.0)
    assert big.outcome == "fell" and "reference" in big.reason


def test_swing_foot_lands_on_each_foothold_at_the_exchange() -> None:
    """§4(c): the swing leg reaches P_next exactly when the support is exchanged (timed by eq 6)."""
    for name, changes in (("paper_stairs", {}), ("flat", {"double_support": True})):
        r = walk(name, **changes)
        by_t = {round(f.t, 3): f for f in r.log.frames}
        for fh in r.log.footholds[1:]:
            frame = by_t.get(round(fh.t, 3)) or min(r.log.frames, key=lambda f, t=fh.t: abs(f.t - t))
            foot = frame.left if fh.foot == "left" else frame.right
            assert foot[0] == pytest.approx(fh.x, abs=2e-3), (name, fh)
            assert foot[1] == pytest.approx(fh.z, abs=2e-3), (name, fh)


def test_logged_reference_does_not_jump_at_an_exchange_on_a_sensing_instant() -> None:
    """Eq (3)'s x_ref in the log is world x: at an exchange that falls exactly on a 10 ms sample (the sample is
    logged after the exchange, against the new foothold) it stays within a few mm of the CoM, never a step away."""
    t = Terrain.random(0)
    r = simulate(t, WalkParams())
    on_sample = [e for e in r.log.exchanges[1:] if abs(round(e / 0.01) * 0.01 - e) < 1e-9]
    assert on_sample  # the case this test is about happens on this terrain
    x_ref, com = r.log.frames.column("x_ref"), r.log.frames.column("com")[:, 0]
    assert float(np.max(np.abs(x_ref - com))) < 0.01
    assert float(np.max(np.abs(np.diff(x_ref)))) < 0.01  # [m] per 10 ms: no jump by a step length


def test_com_height_follows_the_constraint_lines_without_jumps() -> None:
    """§4(a): the CoM stays about y_c over the footholds and its height never jumps, I/III phases included."""
    r = walk("paper_stairs")
    zs = [f.com[1] for f in r.log.frames]
    assert max(abs(b - a) for a, b in zip(zs, zs[1:], strict=False)) < 0.004  # [m] per 10 ms
    for f in r.log.frames:
        support = r.log.footholds[f.phase]
        assert abs(f.com[1] - support.z - r.params.y_c) < 0.04


def test_logged_configuration_places_the_feet_and_hip() -> None:
    """The Pinocchio configuration in each frame puts soles and hip where the frame says (IK then FK)."""
    r = walk("paper_stairs")
    model = Walker(Terrain.load(preset_path("flat"))).model
    for f in r.log.frames[::50]:
        pos = model.frame_positions(np.array(f.q))
        assert pos["left_sole"] == pytest.approx(f.left, abs=1e-6)
        assert pos["right_sole"] == pytest.approx(f.right, abs=1e-6)
        assert pos["hip"] == pytest.approx(f.com, abs=1e-6)
        assert all(math.isfinite(t) for t in f.tau)


def _terrain(*segments: tuple[float, float | None], goal: float) -> Terrain:
    return Terrain.from_dict(
        {
            "format": "meltran-terrain/1",
            "goal": goal,
            "segments": [{"length": length, "height": h} for length, h in segments],
        }
    )


def test_ground_below_the_map_resolution_is_walked_over() -> None:
    """Steps too low for eq (11) (3 mm) and a crack narrower than the sampling (5 mm) are stood on, not fallen on."""
    low_steps = _terrain((1.0, 0.0), (0.3, 0.003), (0.3, 0.006), (1.0, 0.009), goal=2.0)
    crack = _terrain((1.0, 0.0), (0.005, None), (1.0, 0.0), goal=1.6)
    for terrain in (low_steps, crack):
        r = simulate(terrain)
        assert r.outcome == "goal", r.reason


def test_steps_too_tall_for_the_legs_end_in_a_safe_stop() -> None:
    """A step higher than max_step_height (8 cm up, 7 cm down) is left out of the plan: the robot stops before it."""
    for height in (0.08, -0.07):
        r = simulate(_terrain((1.0, 0.0), (1.5, height), goal=1.6))
        assert r.outcome == "stopped", r.reason
        assert "left out" in r.reason
        assert max(f.x for f in r.log.footholds) < 0.70


def test_five_centimetre_steps_up_and_down_are_climbed() -> None:
    """Steps of max_step_height (5 cm) up, up and down again are within the legs' reach."""
    r = simulate(_terrain((1.0, 0.0), (0.4, 0.05), (0.4, 0.10), (1.0, 0.05), (1.0, 0.0), goal=2.6))
    assert r.outcome == "goal", r.reason
    assert {round(f.z, 2) for f in r.log.footholds} >= {0.0, 0.05, 0.10}


def test_planning_margin_smaller_than_the_foot_makes_it_stumble() -> None:
    """The real sole is the URDF's (d = 4 cm): planning with d = 1 cm puts it across an edge (the role of eq 12)."""
    r = walk("paper_stairs", d=0.01)
    assert r.outcome == "fell" and "straddles" in r.reason


@pytest.mark.parametrize(
    ("changes", "name"),
    [({"y_c": 0.1}, "y_c"), ({"y_c": 0.31}, "y_c"), ({"max_step_height": 0.07}, "max_step_height")],
)
def test_parameters_the_legs_cannot_carry_out_are_refused(changes: dict[str, float], name: str) -> None:
    """A pendulum height or step height beyond the leg's reach is a ParameterError before the walk starts."""
    from meltran_viz.errors import ParameterError

    with pytest.raises(ParameterError, match=name):
        Walker(Terrain.load(preset_path("flat")), WalkParams().replace(**changes))


def test_map_snapshots_carry_the_believed_tread_heights() -> None:
    """Each logged M interval comes with the height the robot believes its tread has (for drawing M on it)."""
    terrain = Terrain.load(preset_path("paper_stairs"))
    last = walk("paper_stairs").log.maps[-1]
    assert len(last.heights) == len(last.landing)
    for (a, b), h in zip(last.landing, last.heights, strict=True):
        assert h == pytest.approx(terrain.height_at(0.5 * (a + b)), abs=1e-3)


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.sampled_from([57925, 48085]) | st.integers(0, 100_000))
def test_random_terrains_with_tall_and_tiny_steps_never_fall(seed: int) -> None:
    """Steps from 0.5 mm (below eq 11's reach) to 7 cm (beyond the legs), with model errors, pitch and noise:
    the robot reaches the goal or stops safely, never falls (57925 and 48085 once fell at the 5 cm limit)."""
    terrain = Terrain.random(seed, step=(0.0005, 0.07))
    params = WalkParams(sensor_noise=0.0002, pitch_error=0.017, mass_error=0.1, y_c_error=-0.05)
    r = simulate(terrain, params, seed=seed)
    assert r.outcome in ("goal", "stopped"), r.reason


def test_walker_steps_to_each_support_exchange() -> None:
    """advance_to_exchange stops right at the next touchdown; the steppable walk equals simulate()'s."""
    terrain = Terrain.load(preset_path("paper_stairs"))
    w = Walker(terrain)
    for _ in range(5):
        n = len(w.log.exchanges)
        w.advance_to_exchange()
        assert len(w.log.exchanges) == n + 1
        assert w.t == pytest.approx(w.log.exchanges[-1], abs=1.5e-3)
    w.run()
    whole = walk("paper_stairs")
    assert [f.x for f in w.log.footholds] == [f.x for f in whole.log.footholds]
    assert w.outcome == whole.outcome


def test_parameters_are_checked_once_per_set_and_model(monkeypatch: pytest.MonkeyPatch) -> None:
    """check_params runs the nominal-step check once per parameter set and model (walkers of a study re-use the
    verdict); parameters that fail are refused every time, and a new model is checked again."""
    from meltran_viz import checks
    from meltran_viz.errors import ParameterError
    from meltran_viz.robot import MeltranModel

    calls: list[WalkParams] = []
    real = checks.nominal_step
    monkeypatch.setattr(checks, "nominal_step", lambda p, m: calls.append(p) or real(p, m))
    monkeypatch.setattr(checks, "_PASSED", {})
    terrain, params = Terrain.load(preset_path("flat")), WalkParams(v_bar=0.29)
    Walker(terrain, params)
    Walker(terrain, WalkParams(v_bar=0.29))  # equal, not the same object
    assert len(calls) == 1
    for _ in range(2):
        with pytest.raises(ParameterError, match="y_c"):
            checks.check_params(WalkParams(y_c=0.31), checks.default_model())
    checks.check_params(params.replace(d=0.03), checks.default_model())
    assert len(calls) == 2
    checks.check_params(params, MeltranModel())
    assert len(calls) == 3
