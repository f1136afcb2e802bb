"""The layout of the 3D view without a browser: camera framing (camera.py) and label placement (labels.py)."""

from __future__ import annotations

import pytest

from meltran_viz import Terrain, simulate
from meltran_viz.log import Foothold
from meltran_viz.resources import preset_path
from meltran_viz.viz.camera import PANEL_PX, framing
from meltran_viz.viz.labels import (
    BODY_HALF_WIDTH,
    BODY_TOP,
    CHAR_WIDTH,
    MAX_ROWS,
    ROW_HEIGHT,
    TOP_DROP,
    foothold_labels,
    point_labels,
)
from meltran_viz.viz.scene import GROUND_DEPTH

S_X = 0.30  # [m] the sensor looks this far ahead of the hip (§5.1)


@pytest.mark.parametrize("size", [(1280, 800), (1024, 640)])
def test_the_robot_and_the_ground_ahead_of_the_beam_are_left_of_the_panel(size: tuple[int, int]) -> None:
    """The hip projects into the left part of the canvas the panel leaves free, and the ground 0.6 m ahead
    (twice the beam's reach) is still left of the panel."""
    w, h = size
    f = framing(w, h)

    def px(dx: float) -> float:  # canvas x [px] of a point dx [m] ahead of the hip
        return w * (0.5 + (dx - f.ahead) / (2 * f.half_width))

    free = w - PANEL_PX
    assert 0.15 * free < px(-0.1) and px(0.1) < 0.5 * free  # the body (±0.05 m) well inside, on the left
    assert px(2 * S_X) < free - 10
    assert f.uncovered_right > 2 * S_X


def test_a_phone_canvas_keeps_the_robot_in_view() -> None:
    """On a narrow canvas (panel below the view) the hip and the beam's spot are both on the canvas."""
    w, h = 390, 844
    f = framing(w, h)
    for dx in (-0.05, S_X):
        assert 0 < w * (0.5 + (dx - f.ahead) / (2 * f.half_width)) < w


def _label_boxes(labels: list[tuple[str, float, float]]) -> list[tuple[float, float, float, float]]:
    """(left, right, top, bottom) [m] of each label's text."""
    return [(x - CHAR_WIDTH * len(t) / 2, x + CHAR_WIDTH * len(t) / 2, z, z - ROW_HEIGHT) for t, x, z in labels]


@pytest.mark.parametrize("preset", ["ditch_stop", "paper_stairs", "stepping"])
def test_foothold_numbers_never_overlap_and_stay_on_the_ground(preset: str) -> None:
    """Every foothold is numbered once; no two labels overlap; each sits on the ground's front face,
    under its tread and above the bottom of the drawn ground (never floating below it)."""
    footholds = simulate(Terrain.load(preset_path(preset))).log.footholds
    labels = foothold_labels(footholds)
    numbers = sorted(int(n) for text, _, _ in labels for n in text.split("·"))
    assert numbers == [f.index for f in footholds]
    boxes = _label_boxes(labels)
    for i, a in enumerate(boxes):
        for b in boxes[i + 1 :]:
            tol = 1e-3  # [m] treads that differ by sensing noise
            assert a[1] <= b[0] or b[1] <= a[0] or a[3] >= b[2] - tol or b[3] >= a[2] - tol, (a, b)
    bottom = min(f.z for f in footholds) - GROUND_DEPTH  # [m] the drawn ground's lowest edge
    for text, _, z in labels:
        tread = footholds[int(text.split("·")[0])].z
        assert tread - TOP_DROP - ROW_HEIGHT * (MAX_ROWS - 1) - 1e-9 <= z <= tread - TOP_DROP + 1e-9
        assert z - ROW_HEIGHT > bottom


def test_footholds_at_one_spot_share_a_label() -> None:
    """The stepping gait's return to a foothold ("4·6") is one label, not two stacked ones."""
    fs = [Foothold(4, 0.50, 0.0, 1.0, "II", "left"), Foothold(5, 0.62, 0.0, 1.5, "III", "right"),
          Foothold(6, 0.505, 0.0, 2.0, "I", "left")]  # fmt: skip
    texts = [t for t, _, _ in foothold_labels(fs)]
    assert texts == ["4·6", "5"]


def test_constraint_point_labels_leave_the_body_free() -> None:
    """No Q1/Q2/Q3/R label lies inside the robot's body box; one hidden by the body goes above it."""
    hip = (0.50, 0.25)
    points = {"Q1": (0.38, 0.25), "Q2": (0.50, 0.25), "Q3": (0.62, 0.25), "R": (0.55, 0.29)}
    placed = point_labels(points, hip)
    for name, (x, z, _) in placed.items():
        inside = abs(x - hip[0]) < BODY_HALF_WIDTH and hip[1] - 0.05 < z < hip[1] + BODY_TOP
        assert not inside, name
    assert placed["Q2"][2] == "bottom-center" and placed["Q2"][1] > hip[1] + BODY_TOP
    assert placed["Q1"] == (0.38, 0.25 - 0.012, "top-center")


def test_a_fall_is_drawn_tipped_over_about_the_sole() -> None:
    """At the end of a walk that fell the robot is drawn turned about its foremost sole: the hip keeps its
    distance to the sole but drops below its upright height, and the body pitch grows by the tilt."""
    import math

    from meltran_viz import WalkParams
    from meltran_viz.viz.robot_view import FALL_TILT, fallen_pose

    result = simulate(Terrain.load(preset_path("paper_stairs")), WalkParams(pitch_error=0.02, pitch_correction=False))
    assert result.outcome == "fell"
    frame = result.log.frames[-1]
    sole = max(frame.left, frame.right, key=lambda p: p[0])
    q = fallen_pose(frame.q, sole)
    before = math.dist(frame.q[:2], sole)
    assert math.dist(q[:2], sole) == pytest.approx(before)
    assert q[1] < frame.q[1] - 0.05 and q[2] == pytest.approx(frame.q[2] + FALL_TILT)
    assert q[3:] == frame.q[3:]


def test_compared_footholds_stay_clear_of_the_foothold_numbers() -> None:
    """The Compare tab's markers (a planner's footholds, drawn under the walk's own) touch no foothold number
    of the walk on paper_stairs: each marker lies below the label rows above it, with a gap."""
    from meltran_viz.viz.gui_planners import COMPARE_DEPTH, MARK

    footholds = simulate(Terrain.load(preset_path("paper_stairs"))).log.footholds
    boxes = _label_boxes(foothold_labels(footholds))
    gap = 0.004  # [m] between a marker and a label
    for depth in COMPARE_DEPTH.values():
        for f in footholds:
            left, right = f.x - MARK[0] / 2, f.x + MARK[0] / 2
            top, bottom = f.z - depth + MARK[2] / 2, f.z - depth - MARK[2] / 2
            for a in boxes:
                apart = right <= a[0] or a[1] <= left or top <= a[3] - gap or bottom >= a[2] + gap
                assert apart, (f.index, depth, a)


def test_the_goal_post_stands_behind_the_robot_and_its_label_above_the_body_labels() -> None:
    """At the end of a walk the robot stands at the goal: the post is behind its body (farther from the
    side camera than the body's half width, so the body hides it) and the "goal" label is higher than a
    constraint-point label written above the body (Q2 over the hip), so the two never overlap."""
    from meltran_viz import WalkParams
    from meltran_viz.viz.labels import GOAL_POST_Y, LABEL_HEIGHT, goal_label_z

    top = 0.06  # [m] highest tread
    hip = (1.5, top + WalkParams().y_c)
    placed = point_labels({"Q2": hip}, hip)
    x, z, anchor = placed["Q2"]
    assert anchor == "bottom-center"
    assert GOAL_POST_Y > BODY_HALF_WIDTH
    assert goal_label_z(top) > z + LABEL_HEIGHT
