"""The landing margin (issue 12): every sole keeps 5 mm from every true edge, on top of d (eq 12)."""

from __future__ import annotations

import functools
import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from meltran_viz import Terrain, WalkParams, simulate
from meltran_viz.errors import ParameterError
from meltran_viz.ground_map import GroundMap
from meltran_viz.resources import preset_path
from meltran_viz.result import WalkResult
from meltran_viz.testing import edge_clearance, paper_like, way_to_goal

CLEARANCE = 0.005  # [m] the least distance from a sole's end to a true edge the issue asks for
D = 0.04  # [m] eq (12) half width
S_X = 0.30  # [m] the sensor's look-ahead


def clearance(result: WalkResult, terrain: Terrain) -> float:
    """testing.edge_clearance [m], +inf when no sole landed (P1 on) or the terrain has no edge."""
    gap = edge_clearance(result, terrain)
    return math.inf if gap is None else gap


def test_margin_widens_each_inhibited_band_and_trims_the_ends_of_m() -> None:
    """With margin 1 cm a step bracketed by samples 0.399 and 0.402 inhibits (0.399 - 5 cm, 0.402 + 5 cm),
    M starts 5 cm past the known tread's start (-d) and ends 5 cm short of the scan frontier (0.60)."""
    gmap = GroundMap(D, 0.004, (-D, S_X, 0.0), margin=0.01)
    n = 100
    for k in range(n + 1):
        x = 0.30 + 0.003 * k
        gmap.add_echo(0.01 * k, x, 0.019 if x > 0.4 else 0.0)
    (lo, hi), *_ = gmap.inhibited().intervals
    assert lo == pytest.approx(0.349) and hi == pytest.approx(0.452)
    m = gmap.landing_area_map().intervals
    assert m[0][0] == pytest.approx(0.01) and m[0][1] == pytest.approx(0.349)
    assert m[-1][0] == pytest.approx(0.452) and m[-1][1] == pytest.approx(0.60 - 0.05)


@pytest.mark.parametrize("value", [-0.001, 0.031, math.nan])
def test_landing_margin_out_of_range_is_refused(value: float) -> None:
    """landing_margin must be a finite number in [0, 3 cm]; otherwise a ParameterError naming it."""
    with pytest.raises(ParameterError, match="landing_margin"):
        WalkParams(landing_margin=value)


@functools.cache
def preset_walk(name: str, seed: int, errors: bool) -> tuple[WalkResult, Terrain]:
    terrain = Terrain.load(preset_path(name))
    return simulate(terrain, paper_like(seed) if errors else WalkParams(), seed=seed), terrain


@pytest.mark.parametrize(
    ("name", "outcome"),
    [
        ("paper_stairs", "goal"),
        ("ditch_stop", "stopped"),
        ("ditch_cross", "goal"),
        ("stepping", "goal"),
        ("flat", "goal"),
    ],
)
def test_presets_keep_their_outcomes_and_5_mm_from_every_edge(name: str, outcome: str) -> None:
    """Each preset reaches its outcome with the default 1 cm margin, nominal and with paper-like errors, and
    no sole comes within 5 mm of a true edge; the paper's stairs still take exactly two stepping gaits."""
    for errors in (False, True):
        result, terrain = preset_walk(name, 1, errors)
        assert result.outcome == outcome, result.reason
        assert clearance(result, terrain) >= CLEARANCE
        if name == "paper_stairs" and not errors:
            assert result.stepping_gait_uses == 2


def test_without_the_margin_soles_land_flush_with_edges() -> None:
    """The margin is what keeps the 5 mm: with landing_margin = 0, some random staircases put a sole's end
    within 5 mm of a true edge (M's ends are exactly d from each sensed edge)."""
    closest = min(clearance(simulate(t, WalkParams(landing_margin=0.0)), t) for t in map(Terrain.random, range(6)))
    assert closest < CLEARANCE


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 100_000), errors=st.booleans())
def test_random_staircases_keep_5_mm_from_every_true_edge(seed: int, errors: bool) -> None:
    """On random staircases (steps 5-40 mm, ditches 2-7 cm), nominal or with paper-like errors (pitch 1 deg,
    mass and y_c a few %, a small push; eqs 7-8 on), the walk never falls and every sole that lands keeps
    at least 5 mm from every true edge (checked against the true terrain)."""
    terrain = Terrain.random(seed)
    result = simulate(terrain, paper_like(seed) if errors else WalkParams(), seed=seed)
    assert result.outcome in ("goal", "stopped"), result.reason
    if len(result.log.footholds) > 1:
        assert clearance(result, terrain) >= CLEARANCE


def test_way_to_goal_tells_a_ditch_too_wide_from_ground_with_a_way() -> None:
    """testing.way_to_goal is an upper bound no planner beats: flat ground and the crossable ditch have a
    way, the 25 cm ditch has none; and on random staircases every walk that reached the goal had one."""
    assert way_to_goal(Terrain.load(preset_path("flat")), WalkParams())
    assert way_to_goal(Terrain.load(preset_path("ditch_cross")), WalkParams())
    assert not way_to_goal(Terrain.load(preset_path("ditch_stop")), WalkParams())
    for seed in range(8):
        terrain = Terrain.random(seed)
        if simulate(terrain, WalkParams(), seed=seed).outcome == "goal":
            assert way_to_goal(terrain, WalkParams()), seed
    wide = Terrain.load(preset_path("ditch_cross"))
    assert not way_to_goal(wide, WalkParams(s_max=0.11, s_d=0.105))
