"""Where the side camera looks, so that the robot and the ground ahead of its beam are not under the panel.

viser's control panel floats over the right of the canvas (about ``PANEL_PX``
wide); on a narrow (phone) canvas it sits at the bottom instead, covering all
but the top ``NARROW_FREE`` of the canvas. The camera looks along +y at the
followed hip from ``DISTANCE`` (``NARROW_DISTANCE`` on a phone: the whole robot
fits above the panel); ``framing`` gives the point to look at relative to the
hip so that the hip sits in the left third of the uncovered part, leaving the
ground the sensor is about to see (S_x = 0.30 m ahead of the hip, §5.1) and
more in view. Pure geometry of the view.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

PANEL_PX = 340.0  # [px] viser's floating control panel (medium width) with its margins
NARROW_PX = 700.0  # [px] below this canvas width the panel is laid out under the view
FOV = 0.6  # [rad] vertical field of view
DISTANCE = 2.1  # [m] camera to the plane of the walk
RISE = 0.30  # [m] the camera sits this much above the point it looks at (a slightly raised side view)
HIP_AT = 0.35  # [-] the hip is placed at this fraction of the uncovered width, from its left edge
LOOK_Z = 0.10  # [m] height looked at on a wide canvas
NARROW_DISTANCE = 3.6  # [m] camera to the plane of the walk on a narrow canvas
NARROW_FREE = 0.40  # [-] top fraction of a narrow canvas above viser's bottom panel
NARROW_GROUND_AT = 0.37  # [-] the ground (z = 0) is shown this fraction of the height from the top
INITIAL_CANVAS = (1280, 800)  # [px] the canvas the server's initial camera is framed for (before a tab reports)


@dataclass(frozen=True)
class Framing:
    """The look-at point relative to the followed hip (x ahead [m], z absolute [m]) and what is visible."""

    ahead: float  # [m] look this far ahead of the hip
    z: float  # [m] height looked at
    half_width: float  # [m] half the visible width at the plane of the walk
    uncovered_right: float  # [m] right edge of the canvas not under the panel, relative to the hip
    distance: float = DISTANCE  # [m] camera to the plane of the walk


def framing(width_px: float, height_px: float, fov: float = FOV, distance: float | None = None) -> Framing:
    """The framing for a canvas of ``width_px`` x ``height_px`` [px]."""
    width_px, height_px = max(width_px, 1.0), max(height_px, 1.0)
    narrow = width_px < NARROW_PX
    distance = distance if distance is not None else (NARROW_DISTANCE if narrow else DISTANCE)
    half_height = distance * math.tan(fov / 2)  # [m]
    half_width = half_height * width_px / height_px  # [m]
    free = width_px if narrow else max(width_px - PANEL_PX, 0.3 * width_px)  # [px] not under the panel
    hip_px = HIP_AT * free  # [px] from the left edge
    ahead = half_width * (1.0 - 2.0 * hip_px / width_px)  # [m] look-at point minus hip
    # On a narrow canvas the panel covers the bottom: look lower so that the ground and the robot on it
    # sit in the top part (the canvas centre is 1 - 2 * NARROW_GROUND_AT half heights below the ground).
    z = -(1.0 - 2.0 * NARROW_GROUND_AT) * half_height if narrow else LOOK_Z
    uncovered_right = ahead + half_width * (2.0 * free / width_px - 1.0)
    return Framing(ahead=ahead, z=z, half_width=half_width, uncovered_right=uncovered_right, distance=distance)


def camera_pose(hip_x: float, f: Framing) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
    """(position, look_at) [m] of the side camera for a hip shown at ``hip_x`` [m] (level when narrow)."""
    look = (hip_x + f.ahead, 0.0, f.z)
    rise = RISE if f.distance == DISTANCE else 0.0  # a level view keeps the ground where NARROW_GROUND_AT says
    return (look[0], -f.distance, f.z + rise), look


def initial_pose(start_x: float) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
    """(position, look_at) [m] of the server's initial camera: framed for ``INITIAL_CANVAS`` with the hip at
    ``start_x`` [m]. viser's client goes back to it whenever it resets its view (its Reset View button, or a
    late re-render after connecting), so a tab of another size must then be framed again (session.py)."""
    return camera_pose(start_x, framing(*INITIAL_CANVAS))
