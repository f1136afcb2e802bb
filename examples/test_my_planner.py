"""Tests of the example planner, written with the harness a planner's own suite would use."""

from meltran_viz import Terrain, WalkParams, simulate
from meltran_viz.resources import preset_path
from meltran_viz.testing import assert_safe_walk, race, staircases

PLANNER = "examples.my_planner:plan"


def test_reaches_the_goal_safely_on_the_papers_stairs() -> None:
    """The middle-of-the-area planner climbs and descends the paper's stairs safely to the goal."""
    terrain = Terrain.load(preset_path("paper_stairs"))
    result = simulate(terrain, WalkParams(planner=PLANNER))
    assert result.outcome == "goal", result.reason
    assert_safe_walk(result, terrain)


def test_safe_on_random_staircases() -> None:
    """On five random staircases every walk is safe (no fall, footholds off the edges, Fig 10)."""
    for terrain in staircases(5, seed=10):
        assert_safe_walk(simulate(terrain, WalkParams(planner=PLANNER)), terrain)


def test_never_falls_in_a_race_against_the_paper() -> None:
    """Raced against the paper over the same staircases, it never falls and every walk is safe."""
    row = race(["paper", PLANNER], n=3, seed=20).row(PLANNER)
    assert row.fell == 0 and row.error == 0 and row.unsafe == 0
