"""Where the scene's text labels go so that they neither collide nor sit on the robot.

* Foothold numbers (Fig 11): footholds the stepping gait comes back to share
  one label ("4·6"); labels whose text would overlap move one row down; every
  row stays on the front face of the ground under the tread (never below it).
* The constraint-line points Q1, Q2, Q3 and R (Fig 2): written just under the
  line, except where the robot's body hides the point, where the label goes
  above the body.
Pure geometry [m] in the x-z plane; nothing here draws.
"""

from __future__ import annotations

from collections.abc import Sequence

from ..log import Foothold

LABEL_GAP = 0.03  # [m] footholds closer than this share one label
CHAR_WIDTH = 0.013  # [m] width of one label character at the default camera distance (screen-sized text)
LABEL_PAD = 0.012  # [m] space kept between two labels of one row
TOP_DROP = 0.029  # [m] the first row starts this far under the tread top
ROW_HEIGHT = 0.017  # [m] between rows
MAX_ROWS = 5  # rows under a tread; the ground is drawn deep enough for them (scene.GROUND_DEPTH)
BODY_HALF_WIDTH = 0.06  # [m] half the body box of the URDF (0.10 m) and a margin
BODY_TOP = 0.16  # [m] top of the body box above the hip (URDF: 0.17 m box, CoM a little above the hip)
Q_DROP = 0.012  # [m] constraint-point labels sit this far under their point
LABEL_HEIGHT = 0.017  # [m] height of one line of label text at the default camera distance
GOAL_POST_Y = 0.12  # [m] the goal post stands at the back edge of the treads: the robot's body hides it
GOAL_POST_HEIGHT = 0.56  # [m] above the highest tread: taller than the robot (hip y_c 0.25 m + body 0.16 m)


def goal_label_z(top: float) -> float:
    """[m] bottom of the "goal" label: on the post's top, above a label written over the body (Q1, Q2)."""
    return top + GOAL_POST_HEIGHT + 0.005


def foothold_labels(footholds: Sequence[Foothold]) -> list[tuple[str, float, float]]:
    """(text, x, z_top) of each foothold label; z_top [m] is where the label's top edge goes."""
    groups: list[list[Foothold]] = []
    for f in footholds:
        same = next((g for g in groups if abs(g[0].x - f.x) < LABEL_GAP and abs(g[0].z - f.z) < 0.005), None)
        if same is None:
            groups.append([f])
        else:
            same.append(f)
    placed: list[tuple[str, float, float, int]] = []  # text, x, tread z, row
    for g in sorted(groups, key=lambda g: g[0].x):
        text = "·".join(str(f.index) for f in g)
        x, z = g[0].x, g[0].z
        row = 0
        while row < MAX_ROWS - 1 and any(
            _overlap(text, x, t, a) for t, a, b, r in placed if r == row and abs(b - z) < 0.01
        ):
            row += 1
        placed.append((text, x, z, row))
    return [(text, x, z - TOP_DROP - ROW_HEIGHT * row) for text, x, z, row in placed]


def _overlap(text: str, x: float, other: str, x_other: float) -> bool:
    half = CHAR_WIDTH * (len(text) + len(other)) / 2  # [m] the two half widths
    return abs(x - x_other) < half + LABEL_PAD


Placed = dict[str, tuple[float, float, str]]  # name -> (x, z, anchor)


def point_labels(points: dict[str, tuple[float, float]], hip: tuple[float, float]) -> Placed:
    """(x, z, anchor) of each constraint-point label: under its point, or above the body that hides it."""
    out: Placed = {}
    for name, (x, z) in points.items():
        if abs(x - hip[0]) < BODY_HALF_WIDTH and hip[1] - 0.05 < z < hip[1] + BODY_TOP:
            out[name] = (x, hip[1] + BODY_TOP + 0.01, "bottom-center")
        else:
            out[name] = (x, z - Q_DROP, "top-center")
    # two labels at one spot (Q1 and Q3 of a stepping gait): the later one moves one row down
    seen: list[tuple[float, float]] = []
    for name, (x, z, anchor) in out.items():
        while any(abs(x - a) < 0.035 and abs(z - b) < 0.016 for a, b in seen):
            z += -0.016 if anchor == "top-center" else 0.016
        out[name] = (x, z, anchor)
        seen.append((x, z))
    return out
