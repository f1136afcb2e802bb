"""How a fall is shown: the point-mass robot drawn tipping over its support sole, the full body as simulated.

The point-mass plant (§4 of the paper) stops where the robot fell: its log has
no motion after the fall. So the page draws one, and says it is a drawing: the
robot is turned as a rigid body about the toe (or heel) of the sole under its
centre of mass, by an angle growing like a free fall's, ``FALL_TILT`` after
``FALL_DRAW``. This is a kinematic animation, not physics. The multibody plant
simulates ``multibody.FALL_SHOW`` seconds of falling and logs them: those
frames are played as they are, nothing is added.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..log import Frame
from .robot_view import FALL_TILT, fallen_pose

FALL_DRAW = 0.5  # [s] of playback over which the point-mass robot is drawn tipping over
STEP_CAP = 0.025  # [s] the drawing advances at most this much per scene update: seen in motion on a slow machine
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


class FallDrawing:
    """The drawn tipping of one fall, advanced by the session's loop once the playhead is at the fall."""

    def __init__(self) -> None:
        self._key: object = None  # the walk end being drawn
        self.elapsed = 0.0  # [s] of the drawing shown so far
        self.tilts: list[float] = []  # [rad] every tilt drawn for this fall, in order (tests read it)

    def advance(self, key: object, dt: float, speed: float, cap: float = STEP_CAP) -> float:
        """Advance by ``dt`` [s] of wall time (at most ``cap``) times ``speed``; returns the tilt
        fraction 0..1 to draw. A new ``key`` (another walk's end) starts the drawing again."""
        if key != self._key:
            self._key, self.elapsed, self.tilts = key, 0.0, []
        self.elapsed = min(self.elapsed + min(max(dt, 0.0), cap) * speed, FALL_DRAW)
        return self.elapsed / FALL_DRAW

    def reset(self) -> None:
        """The playhead left the fall: the next time it reaches it, the drawing starts again."""
        self._key, self.elapsed = None, 0.0

    def pose(self, frame: Frame, half_foot: float) -> tuple[float, ...]:
        """The configuration drawn now: ``frame.q`` tipped by the current tilt (recorded in ``tilts``)."""
        tipping = tipping_of(frame, half_foot)
        tilt = tilt_at(self.elapsed, tipping.direction)
        if not self.tilts or self.tilts[-1] != tilt:
            self.tilts.append(tilt)
        return fallen_pose(frame.q, tipping.pivot, tilt)
