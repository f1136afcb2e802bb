"""The public planner harness (meltran_viz.testing): staircases, assert_safe_walk and race."""

from __future__ import annotations

import dataclasses

import pytest

from meltran_viz import WalkParams, simulate, testing
from meltran_viz.errors import PlannerError
from meltran_viz.log import Foothold
from meltran_viz.result import WalkResult
from meltran_viz.testing import assert_safe_walk, edge_clearance, race, random_staircase, staircases, walk_problems


def test_random_staircases_are_seeded_and_within_their_ranges() -> None:
    """The same seed gives the same staircase; treads and rises stay in the asked ranges; no ditch by default."""
    a, b = (
        random_staircase(4, tread=(0.15, 0.25), rise=(0.01, 0.02)),
        random_staircase(4, tread=(0.15, 0.25), rise=(0.01, 0.02)),
    )
    assert a == b and a != random_staircase(5)
    inner = a.segments[1:-1]
    assert all(s.height is not None and 0.15 <= s.length <= 0.25 for s in inner)
    heights = [s.height for s in a.segments]
    assert all(0.01 - 1e-12 <= abs(y - x) <= 0.02 + 1e-12 for x, y in zip(heights, heights[1:], strict=False))  # type: ignore[operator]
    assert [t.name for t in staircases(3, seed=7)] == ["staircase-7", "staircase-8", "staircase-9"]


def _moved(result: WalkResult, index: int, **changes: object) -> WalkResult:
    footholds = list(result.log.footholds)
    footholds[index] = dataclasses.replace(footholds[index], **changes)  # type: ignore[arg-type]
    log = dataclasses.replace(result.log, footholds=footholds)
    return dataclasses.replace(result, log=log)


def test_assert_safe_walk_passes_a_safe_walk_and_names_each_problem() -> None:
    """A real walk passes; a foothold in a ditch, past an edge, a too long step, a wrong Fig 10 pattern or a
    fall are each reported by name."""
    terrain = random_staircase(1, ditch_probability=0.5)
    result = simulate(terrain)
    assert_safe_walk(result, terrain)
    ditch = next(
        (a + b) / 2 for a, b, h in terrain.tread_bounds() if h is None and (a + b) / 2 > result.log.footholds[2].x
    )
    edge = next(e.x for e in terrain.edges() if e.kind == "step")
    f3 = result.log.footholds[3]
    cases = {
        "stands on no ground": _moved(result, 3, x=ditch),
        "past the step edge": _moved(result, 3, x=edge + 0.01, z=terrain.height_at(edge + 0.01)),
        "outside [s_min, s_max]": _moved(result, 3, x=f3.x + 0.1, z=terrain.height_at(f3.x + 0.1)),
        "Fig 10 allows": _moved(result, 3, pattern="IV"),
        "outcome fell": dataclasses.replace(result, outcome="fell", reason="boom"),
    }
    for words, bad in cases.items():
        with pytest.raises(AssertionError, match=words.replace("[", r"\[")):
            assert_safe_walk(bad, terrain)
    assert isinstance(result.log.footholds[0], Foothold)
    clearance = edge_clearance(result, terrain)
    assert clearance is not None and clearance >= -0.002
    on_edge = edge_clearance(_moved(result, 3, x=edge), terrain)
    assert on_edge == pytest.approx(-result.params.d)


def test_race_counts_every_walk_of_every_planner() -> None:
    """race: one row per planner in order; outcomes sum to n; longest_step needs fewer footholds than paper."""
    table = race(["paper", "longest_step"], n=3, seed=2)
    assert [r.planner for r in table.rows] == ["paper", "longest_step"]
    for r in table.rows:
        assert r.goal + r.stopped + r.fell + r.timeout + r.error == r.walks == 3
        assert r.unsafe == 0 and r.cpu_time > 0
    paper, longest = table.row("paper"), table.row("longest_step")
    assert paper.mean_footholds is not None and longest.mean_footholds is not None
    assert longest.mean_footholds < paper.mean_footholds
    text = table.to_markdown()
    assert text.count("\n") == 3 and "| longest_step | " in text


def test_race_counts_planner_failures_and_refuses_unknown_planners() -> None:
    """A planner that raises in every walk counts as errors; one that cannot be loaded raises at once."""
    table = race(["tests.planner_samples:raises"], n=2, params=WalkParams(max_time=5.0))
    assert table.rows[0].error == 2
    with pytest.raises(PlannerError, match="not found"):
        race(["no_such_pkg:plan"], n=1)
    with pytest.raises(ValueError, match="n must be"):
        race(["paper"], n=0)
    assert walk_problems(simulate(random_staircase(0)), random_staircase(0)) == []


def test_the_fatal_landing_counts_in_the_edge_clearance() -> None:
    """A planner that always steps s_d falls on a step edge ("straddles a step edge"): its landing there,
    which the log keeps as no foothold, counts in edge_clearance and in the race's min edge clearance (the
    sole past the edge: below zero), and a walk that did not fall has no fatal landing."""
    terrain = random_staircase(0)
    result = simulate(terrain, WalkParams(planner="tests.planner_samples:blind"))
    assert result.outcome == "fell" and "straddles a step edge" in result.reason
    fatal = testing.fatal_landing(result)
    assert fatal is not None and f"x={fatal:.3f} m" in result.reason
    assert testing.landings(result) == [f.x for f in result.log.footholds[1:]] + [fatal]
    gap = edge_clearance(result, terrain)
    assert gap is not None and gap < 0
    row = race(["tests.planner_samples:blind"], n=2).rows[0]
    assert row.fell == 2 and row.min_clearance is not None and row.min_clearance < 0
    safe = simulate(terrain)
    assert safe.outcome == "goal" and testing.fatal_landing(safe) is None
