"""The walk of one session (meltran_viz.viz.runner): edits change only the future."""

from __future__ import annotations

import pytest

from meltran_viz.errors import ParameterError
from meltran_viz.params import WalkParams
from meltran_viz.resources import preset_path
from meltran_viz.terrain import Segment, Terrain
from meltran_viz.viz import editing
from meltran_viz.viz.runner import WalkRunner
from meltran_viz.viz.timeline import LogIndex
from meltran_viz.walk import Walker, default_model

STAIRS = Terrain(
    segments=(Segment(1.0, 0.0), Segment(0.16, 0.019), Segment(0.22, 0.038), Segment(1.0, 0.0)),
    goal=1.48,
    name="stairs",
)
NOISY = WalkParams(sensor_noise=0.0003, pitch_error=0.01)  # randomness must be replayed too


def frames_until(walker: Walker, t: float) -> list:
    return [f for f in walker.log.frames if f.t <= t + 1e-9]


@pytest.mark.parametrize("t_edit", [0.37, 1.0, 2.26])
def test_terrain_edit_keeps_the_past_and_matches_a_fresh_walk(t_edit: float) -> None:
    """After an edit at t the log up to t is unchanged, and the walk equals one edited at t from scratch."""
    model = default_model()
    runner = WalkRunner(STAIRS, NOISY, model, seed=4)
    runner.extend(float("inf"), budget=10.0)
    before = frames_until(runner.walker, t_edit)
    ground = editing.set_segment(STAIRS, 2, "0.30", "0.030")
    runner.edit_terrain(ground, t_edit)
    runner.extend(float("inf"), budget=10.0)
    assert frames_until(runner.walker, t_edit) == before
    fresh = Walker(STAIRS, NOISY, seed=4, model=model)
    fresh.advance(t_edit)
    fresh.set_terrain(ground)
    fresh.run()
    assert fresh.log.frames == runner.walker.log.frames
    assert (fresh.outcome, fresh.reason) == (runner.walker.outcome, runner.walker.reason)


def test_a_second_edit_starts_from_the_first() -> None:
    """Two edits in a row: the second walk has the first edit in its past."""
    model = default_model()
    runner = WalkRunner(STAIRS, WalkParams(), model)
    first = editing.set_segment(STAIRS, 3, "1.0", "0.01")
    second = editing.set_segment(first, 1, "0.2", "0.019")
    runner.extend(float("inf"), 10.0)
    runner.edit_terrain(first, 0.5)
    runner.extend(float("inf"), 10.0)
    runner.edit_terrain(second, 0.8)
    runner.extend(float("inf"), 10.0)
    fresh = Walker(STAIRS, model=model)
    fresh.advance(0.5)
    fresh.set_terrain(first)
    fresh.advance(0.8)
    fresh.set_terrain(second)
    fresh.run()
    assert fresh.log.frames == runner.walker.log.frames


def test_restart_with_bad_values_keeps_the_walk() -> None:
    """A refused parameter raises and leaves walker, parameters and generation as they were."""
    runner = WalkRunner(STAIRS, WalkParams(), default_model())
    walker, generation = runner.walker, runner.generation
    with pytest.raises(ParameterError):
        runner.restart(STAIRS, runner.params.with_text("s_min", "0.5"))
    assert runner.walker is walker and runner.generation == generation
    runner.restart(STAIRS, runner.params.with_text("s_d", "0.13"))
    assert runner.params.s_d == 0.13 and runner.walker.t == 0.0 and runner.generation == generation + 1


def test_extend_respects_its_target() -> None:
    """extend(until) simulates up to until (and not beyond it, give or take a servo cycle)."""
    runner = WalkRunner(STAIRS, WalkParams(), default_model())
    runner.extend(1.2, budget=10.0)
    assert runner.walker.t == pytest.approx(1.2, abs=1e-3)


def test_log_index_agrees_with_filters_of_the_log() -> None:
    """LogIndex's 'as of t' answers equal plain filters of a real walk log, at many times."""
    walker = Walker(STAIRS, model=default_model())
    walker.run()
    index = LogIndex(walker.log)
    log = walker.log
    for k in range(0, 400):
        t = k * walker.t / 399
        assert index.footholds(t) == [f for f in log.footholds if f.t <= t + 1e-9]
        assert index.profile(t) == [s for s in log.profile if s.t <= t + 1e-9]
        frame = index.frame(t)
        assert frame is not None and frame.t <= t + 1e-9
        decisions = [d for d in log.decisions if d.t <= t + 1e-9]
        assert index.decision(t) == (decisions[-1] if decisions else None)
        maps = [m for m in log.maps if m.t <= t + 1e-9]
        assert index.map(t) == (maps[-1] if maps else None)
        later = [e for e in log.exchanges if e > t + 1e-9]
        assert index.next_exchange(t) == (later[0] if later else None)
    for k, t_ex in enumerate(log.exchanges):
        assert index.exchange_number(t_ex) == (k if k > 0 else None)


@pytest.mark.parametrize("name", ["paper_stairs", "ditch_stop", "stepping"])
def test_stepping_uses_as_of_the_end_match_the_walker(name: str) -> None:
    """The status's stepping-gait count at the end of a walk equals the walker's own count."""
    walker = Walker(Terrain.load(preset_path(name)), model=default_model())
    walker.run()
    index = LogIndex(walker.log)
    assert index.stepping_uses(walker.t) == walker.stepping_uses
    assert index.stepping_uses(0.0) == 0


def test_ground_at_gives_the_ground_in_force_at_each_time() -> None:
    """Before an edit the playhead sees the old ground, from the edit on the new one; a restart forgets edits."""
    runner = WalkRunner(STAIRS, WalkParams(), default_model())
    first = editing.set_segment(STAIRS, 3, "1.0", "0.01")
    second = editing.set_segment(first, 1, "0.2", "0.019")
    runner.extend(1.0, 10.0)
    runner.edit_terrain(first, 0.5)
    runner.extend(1.0, 10.0)
    runner.edit_terrain(second, 0.8)
    assert runner.ground_at(0.0) is STAIRS and runner.ground_at(0.49) is STAIRS
    assert runner.ground_at(0.6) is first and runner.ground_at(0.79) is first
    assert runner.ground_at(0.9) is second and runner.ground_at(0.9) is runner.terrain
    runner.extend(2.5, 10.0)
    third = editing.set_segment(second, 3, "1.2", "0.0")
    runner.edit_terrain(third, 2.0005)  # the walker steps past the playhead: the edit still shows there
    assert runner.ground_at(2.0005) is third and runner.ground_at(1.99) is second
    runner.restart(second, WalkParams())
    assert runner.ground_at(0.6) is second


def test_ground_changes_list_the_edits_the_replay_draws() -> None:
    """The start ground and the edits with their times, as the page's replay export receives them: the
    replay's ground at every frame is the page's ground_at; a restart leaves the new ground, no edits."""
    from meltran_viz.viz.export import ground_in_force

    runner = WalkRunner(STAIRS, WalkParams(), default_model())
    first = editing.set_segment(STAIRS, 3, "1.0", "0.01")
    runner.extend(1.0, 10.0)
    runner.edit_terrain(first, 0.5)
    changes = runner.ground_changes()
    assert runner.start_ground is STAIRS and [g for _, g in changes] == [first]
    grounds = [(0.0, runner.start_ground), *changes]
    assert all(ground_in_force(grounds, t) is runner.ground_at(t) for t in (0.0, 0.3, 0.49, 0.6, 0.9))
    runner.restart(first, WalkParams())
    assert runner.start_ground is first and runner.ground_changes() == []
