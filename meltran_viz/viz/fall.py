"""How a fall is shown: the point-mass robot drawn tipping over its support sole, the full body as simulated.

The point-mass plant (§4 of the paper) stops where the robot fell: its log has
no motion after the fall. So the page draws one, and says it is a drawing: the
robot of the log's last frame is turned as a rigid body about the toe (or heel)
of the sole under its centre of mass, by an angle growing like a free fall's,
``FALL_TILT`` after ``FALL_DRAW``. This is a kinematic animation, not physics.
It lies on the timeline, ``FALL_DRAW`` past the walk's end (``timeline_end``):
its tilt is that of the playhead, so scrubbing, pausing and the speed act on it
as on the walk, and the same playhead always shows the same pose (the HTML
replay draws it the same way). The multibody plant simulates
``multibody.FALL_SHOW`` seconds of falling and logs them: those frames are
played as they are, nothing is added.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..log import Frame
from .robot_view import FALL_TILT, fallen_pose

FALL_DRAW = 0.5  # [s] of playback over which the point-mass robot is drawn tipping over
STEP_CAP = 0.025  # [s] the playhead moves through the drawing at most this much wall time per scene update
DRAWN_NOTE = "tipping drawn, not simulated"  # said next to a point-mass fall
SIMULATED_NOTE = "fall simulated (full body)"  # said next to a multibody fall


@dataclass(frozen=True)
class Tipping:
    """Where and which way the drawn robot tips: about ``pivot`` (x, z) [m], ``direction`` +1 forward, -1 back."""

    pivot: tuple[float, float]  # [m]
    direction: float  # [-] +1: over the toe, forward; -1: over the heel, backward


def tipping_of(frame: Frame, half_foot: float) -> Tipping:
    """The tipping of the last frame of a fall: over the toe of the sole nearest under the centre of mass if
    the CoM is ahead of that sole's centre, else over its heel. ``half_foot`` [m] is half the sole length."""
    com_x = frame.com[0]
    sole = min(frame.left, frame.right, key=lambda p: abs(p[0] - com_x))
    direction = 1.0 if com_x >= sole[0] else -1.0
    return Tipping(pivot=(sole[0] + direction * half_foot, sole[1]), direction=direction)


def tilt_at(elapsed: float, direction: float) -> float:
    """[rad] the drawn tilt ``elapsed`` [s] after the fall: growing as t^2 to ``FALL_TILT`` at ``FALL_DRAW``."""
    s = min(max(elapsed / FALL_DRAW, 0.0), 1.0)
    return direction * FALL_TILT * s * s


def timeline_end(t_end: float, fell: bool, plant: str) -> float:
    """[s] how far the playhead may go: ``FALL_DRAW`` past the end ``t_end`` [s] of a point-mass walk that fell
    (the drawn tipping), else the walk's end (a multibody fall is in the log)."""
    return t_end + FALL_DRAW if fell and plant != "multibody" else t_end


def playhead_step(dt_wall: float, t: float, t_end: float, until: float, speed: float) -> float:
    """[s] the wall time to advance a playing playhead at ``t`` [s] by, ``dt_wall`` [s] having passed: it stops
    at the fall (``t_end`` [s]) before the drawing, and moves at most ``STEP_CAP`` of wall time per scene
    update through the drawing (to ``until`` [s]), so a slow machine still shows the robot tipping in steps."""
    if until <= t_end or t >= until:
        return dt_wall
    if t < t_end - 1e-9:
        return min(dt_wall, (t_end - t) / max(speed, 1e-9))
    return min(dt_wall, STEP_CAP)


class FallDrawing:
    """The drawn tipping of one fall at the playhead, ``elapsed`` [s] of timeline past the walk's end."""

    def __init__(self) -> None:
        self._key: object = None  # the walk end being drawn
        self.elapsed = 0.0  # [s] of the drawing at the playhead
        self.tilts: list[float] = []  # [rad] every tilt drawn for this fall, in order (tests read it)

    def at(self, key: object, elapsed: float) -> float:
        """Draw the tipping ``elapsed`` [s] of playhead past the end of the walk ``key`` (clamped to the
        drawing's 0..``FALL_DRAW``); returns the fraction 0..1 to draw. Another key starts a new record."""
        if key != self._key:
            self._key, self.tilts = key, []
        self.elapsed = FALL_DRAW if elapsed >= FALL_DRAW - 1e-9 else max(elapsed, 0.0)
        return self.elapsed / FALL_DRAW

    def reset(self) -> None:
        """The playhead left the fall: the record of tilts starts again when it comes back."""
        self._key, self.elapsed = None, 0.0

    def pose(self, frame: Frame, half_foot: float) -> tuple[float, ...]:
        """The configuration drawn now: ``frame.q`` tipped by the current tilt (recorded in ``tilts``)."""
        tipping = tipping_of(frame, half_foot)
        tilt = tilt_at(self.elapsed, tipping.direction)
        if not self.tilts or self.tilts[-1] != tilt:
            self.tilts.append(tilt)
        return fallen_pose(frame.q, tipping.pivot, tilt)
