"""How a fall is shown (viz/fall.py): the point-mass robot drawn tipping over its support sole."""

from __future__ import annotations

import dataclasses

import pytest

from meltran_viz import Terrain, WalkParams, simulate
from meltran_viz.resources import preset_path
from meltran_viz.viz.fall import FALL_DRAW, STEP_CAP, FallDrawing, playhead_step, tilt_at, timeline_end, tipping_of
from meltran_viz.viz.playback import Playback
from meltran_viz.viz.robot_view import FALL_TILT
from meltran_viz.walk import default_model


@pytest.fixture(scope="module")
def fallen() -> object:
    """The last frame of the paper's stairs walked with a pitch error and no pitch correction (it falls)."""
    result = simulate(Terrain.load(preset_path("paper_stairs")), WalkParams(pitch_error=0.02, pitch_correction=False))
    assert result.outcome == "fell"
    return result.log.frames[-1]


def test_the_robot_tips_over_the_toe_or_heel_of_the_sole_under_its_centre_of_mass(fallen: object) -> None:
    """CoM ahead of the nearest sole: pivot at its toe, forward; CoM behind it: pivot at its heel, backward."""
    frame = fallen
    d = default_model().d
    sole = min(frame.left, frame.right, key=lambda p: abs(p[0] - frame.com[0]))
    ahead = dataclasses.replace(frame, com=(sole[0] + 0.03, frame.com[1]))
    behind = dataclasses.replace(frame, com=(sole[0] - 0.03, frame.com[1]))
    assert tipping_of(ahead, d).pivot == pytest.approx((sole[0] + d, sole[1]))
    assert tipping_of(ahead, d).direction == 1.0
    assert tipping_of(behind, d).pivot == pytest.approx((sole[0] - d, sole[1]))
    assert tipping_of(behind, d).direction == -1.0


def test_the_tilt_grows_like_a_fall_to_the_full_tilt() -> None:
    """0 at the fall, a quarter at half time (t^2), FALL_TILT at FALL_DRAW and after; signed by direction."""
    assert tilt_at(0.0, 1.0) == 0.0
    assert tilt_at(FALL_DRAW / 2, 1.0) == pytest.approx(FALL_TILT / 4)
    assert tilt_at(FALL_DRAW, -1.0) == pytest.approx(-FALL_TILT)
    assert tilt_at(10.0, 1.0) == pytest.approx(FALL_TILT)


def test_a_slow_machine_still_sees_the_robot_falling(fallen: object) -> None:
    """Scene updates 1 s apart (a loaded machine): the playhead stops at the fall, then moves through the drawn
    tipping in many steps (playhead_step), each tilt larger than the one before, ending paused at the full tilt
    with the hip lower than upright."""
    drawing, d, t_end = FallDrawing(), default_model().d, 3.0
    end = timeline_end(t_end, fell=True, plant="point_mass")
    playback, poses = Playback(t=2.0, playing=True), []
    for _ in range(100):
        dt = playhead_step(1.0, playback.t, t_end, end, playback.speed)
        playback.tick(dt, end, True, lambda t: None)
        if playback.t >= t_end:
            drawing.at("walk 1", playback.t - t_end)
            poses.append(drawing.pose(fallen, d))
    tilts = drawing.tilts
    assert tilts[0] == 0.0  # the playhead stopped at the fall first: the drawing starts upright
    assert len(tilts) >= FALL_DRAW / STEP_CAP
    assert all(abs(b) > abs(a) for a, b in zip(tilts, tilts[1:], strict=False))
    assert abs(tilts[-1]) == FALL_TILT and not playback.playing and playback.t == end
    assert poses[-1][1] < fallen.q[1] - 0.05


def test_the_drawing_is_the_playheads_and_scrubbing_does_not_restart_it(fallen: object) -> None:
    """The tipping lies on the timeline FALL_DRAW past a point-mass fall: the same playhead shows the same pose
    whatever was shown before (scrubbing away and back, or within the drawing, does not start it again), and
    pausing holds it. A multibody fall (in the log) and a walk that did not fall add nothing to the timeline."""
    d = default_model().d
    assert timeline_end(3.0, fell=True, plant="point_mass") == 3.0 + FALL_DRAW
    assert timeline_end(3.0, fell=True, plant="multibody") == 3.0
    assert timeline_end(3.0, fell=False, plant="point_mass") == 3.0
    drawing = FallDrawing()
    shown = {}
    for elapsed in (0.5, 0.25, 0.1, 0.4, 0.25, 0.5, 0.1):  # scrubbing back and forth over the drawing
        drawing.at("walk 1", elapsed)
        pose = drawing.pose(fallen, d)
        assert shown.setdefault(elapsed, pose) == pose
        assert drawing.elapsed == elapsed
    assert shown[0.25] != pytest.approx(fallen.q) and shown[0.5] != shown[0.25]
    drawing.at("walk 1", 10.0)
    assert drawing.elapsed == FALL_DRAW  # beyond the drawing: the full tilt
    playback = Playback(t=3.2, playing=False)
    playback.tick(playhead_step(1.0, 3.2, 3.0, 3.5, 1.0), 3.5, True, lambda t: None)
    assert playback.t == 3.2  # paused: the drawing holds
    drawing.at("walk 2", 0.0)
    assert drawing.tilts == [] and drawing.pose(fallen, d) == pytest.approx(fallen.q)


def test_the_playhead_is_not_held_back_outside_a_drawn_fall() -> None:
    """playhead_step leaves the wall time as it is for a walk without a drawn fall and after the drawing, stops
    the playhead exactly at the fall before the drawing, and caps the step to STEP_CAP within it."""
    assert playhead_step(0.7, 1.0, 3.0, 3.0, 1.0) == 0.7  # no drawn fall: until == t_end
    assert playhead_step(0.7, 3.5, 3.0, 3.5, 1.0) == 0.7  # the drawing is over
    assert playhead_step(0.7, 2.9, 3.0, 3.5, 2.0) == pytest.approx(0.05)  # to the fall: 0.1 s at 2x
    assert playhead_step(0.01, 2.9, 3.0, 3.5, 1.0) == 0.01  # not there yet
    assert playhead_step(0.7, 3.0, 3.0, 3.5, 1.0) == STEP_CAP
