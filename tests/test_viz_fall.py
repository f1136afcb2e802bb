"""How a fall is shown (viz/fall.py): the point-mass robot drawn tipping over its support sole."""

from __future__ import annotations

import dataclasses

import pytest

from meltran_viz import Terrain, WalkParams, simulate
from meltran_viz.resources import preset_path
from meltran_viz.viz.fall import FALL_DRAW, STEP_CAP, FallDrawing, tilt_at, tipping_of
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
    """Updates 1 s apart (a loaded machine) still draw the tipping in many steps, each tilt larger than the
    one before, ending at the full tilt with the hip lower than upright; a new walk's end starts again."""
    drawing, d = FallDrawing(), default_model().d
    poses = []
    for _ in range(100):
        drawing.advance("walk 1", dt=1.0, speed=1.0)
        poses.append(drawing.pose(fallen, d))
    tilts = drawing.tilts
    assert len(tilts) >= FALL_DRAW / STEP_CAP - 1
    assert all(abs(b) > abs(a) for a, b in zip(tilts, tilts[1:], strict=False))
    assert abs(tilts[-1]) == pytest.approx(FALL_TILT)
    assert poses[-1][1] < fallen.q[1] - 0.05
    drawing.advance("walk 2", dt=0.0, speed=1.0)
    assert drawing.elapsed == 0.0 and drawing.pose(fallen, d) == pytest.approx(fallen.q)
