"""Bumps and dips narrower than the step judge's two sides (StepJudge._narrow): a 1 cm x 1 cm bump left
CONFIRM_SAMPLES heights either side of each edge mostly level, both proposals were rejected and a sole landed
across it (103 falls in 336 walks over such features on flat ground, benchmarks/narrow_features.py; 4 now, every
one on a 5 mm wide bump that one sample sees at most). The referee lets a sole span a narrow groove."""

from __future__ import annotations

import pytest

from meltran_viz import WalkParams, simulate
from meltran_viz.step_judge import StepJudge
from meltran_viz.terrain_gen import feature

THRESHOLD = 0.002  # [m] eq (11)'s (WalkParams default)


XS = [round(0.3 + 0.0035 * i, 6) for i in range(120)]  # [m] heights 3.5 mm apart (the walk's spacing)
FIRST = 58  # the first height on the bump, at x = 0.503 m


def _judge(zs_bump: list[float], sigma: float = 0.0) -> list:
    """Heights on flat ground with ``zs_bump`` from XS[FIRST] on, both edges proposed, judged once 16 level
    heights follow the bump."""
    xs, first = XS, FIRST
    zs = [0.0] * len(xs)
    for k, z in enumerate(zs_bump):
        zs[first + k] = z
    judge = StepJudge(THRESHOLD)
    judge.sigma = sigma
    judge.propose(xs[first - 1], xs[first])
    judge.propose(xs[first + len(zs_bump) - 1], xs[first + len(zs_bump)])
    last = first + len(zs_bump) + 16  # the newest sample, 16 level heights past the bump
    return judge.judge(xs[last - 1], xs[:last], zs[:last])


def test_both_edges_of_a_narrow_bump_are_one_step_spanning_it() -> None:
    decided = _judge([0.01, 0.01, 0.01])
    assert [found for _, found in decided] == [(XS[FIRST - 1], XS[FIRST + 3])] * 2  # with the level heights beside


def test_a_narrow_dip_too() -> None:
    assert [found for _, found in _judge([-0.01] * 4)] == [(XS[FIRST - 1], XS[FIRST + 4])] * 2


def test_one_height_off_is_not_a_bump_and_noise_asks_for_more() -> None:
    """One height off may be an outlier; under 2 mm measured noise three heights each 3 sigmas off (and their
    mean a step the sole cannot rest across) are needed: two are not enough, three are."""
    assert all(found is None for _, found in _judge([0.01]))
    assert all(found is None for _, found in _judge([0.012, 0.012], sigma=0.002))
    assert all(found is not None for _, found in _judge([0.012, 0.012, 0.012], sigma=0.002))


@pytest.mark.parametrize("x", [0.5, 0.8, 1.1])
@pytest.mark.parametrize(("width", "height"), [(0.01, 0.01), (0.01, 0.005), (0.02, 0.01), (0.02, -0.01)])
def test_the_robot_does_not_land_across_a_narrow_bump_or_dip(x: float, width: float, height: float) -> None:
    """Every one of these was a fall ("straddles a step edge") or a stop at most before; now a walk to the goal
    or a safe stop, never a fall."""
    result = simulate(feature(x, width, height), WalkParams())
    assert result.outcome in ("goal", "stopped"), result.reason


def test_a_sole_spans_a_narrow_groove_but_not_a_post() -> None:
    """The referee: a groove narrower than LANDING_GAP under a sole is a crack it spans (it never touches the
    bottom), wherever in the sole; a post is a step edge under it; a groove as wide as LANDING_GAP is not spanned."""
    from meltran_viz.referee import LANDING_GAP, landing_problem

    for x in (0.8, 0.82, 0.84 - 0.035, 0.84 + 0.03):  # the groove at the sole's middle, near and at its ends
        assert landing_problem(feature(x, 0.005, -0.01), 0.04, 0.84, 0.0) == ""
    assert "straddles a step edge" in landing_problem(feature(0.82, 0.005, 0.01), 0.04, 0.84, 0.0)
    assert "straddles a step edge" in landing_problem(feature(0.82, LANDING_GAP, -0.01), 0.04, 0.84, 0.0)
