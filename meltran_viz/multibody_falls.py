"""The falls of the multibody plant: physical failures, each with its kind (``Fall.kind``).

``tip_over`` (the support sole rotates past ``TIP_ANGLE`` about its toe or heel,
still turning away from flat: a sole that lands tilted and settles flat has not
tipped), ``slip`` (the support sole slides more than ``SLIP_DISTANCE``),
``pitch`` (the body pitches past ``PITCH_LIMIT``), ``strike`` (a swing-foot
point hits a riser), ``collapse`` (the hip drops ``COLLAPSE`` below the
constraint line). ``FallWatch`` is a part of ``multibody.MultibodyPlant`` (a
mixin) reading the plant's measurements of the tick.
"""

from __future__ import annotations

import math

from .contacts import TREAD, StepResult
from .multibody_servo import other_leg
from .plant import Fall, Motion
from .robot import MeltranModel

TIP_ANGLE = math.radians(5.0)  # [rad] support-sole rotation that counts as tipping over
SLIP_DISTANCE = 0.005  # [m] support-sole sliding that counts as a slip
PITCH_LIMIT = math.radians(25.0)  # [rad] body pitch that counts as a fall
COLLAPSE = 0.06  # [m] hip this far below the constraint line counts as a collapse
STRIKE_IMPULSE = 2e-4  # [N s] a riser impulse on a swing-foot point above this is a strike (0.2 N over 1 ms)


class FallWatch:
    """The fall checks of ``MultibodyPlant`` (module docstring)."""

    # the plant's (multibody.py): its model, servo cycle, and the measurements of the tick
    robot: MeltranModel
    dt: float  # [s]
    k: int  # servo ticks so far
    _v: list[float]
    _pitch: float  # [rad]
    _hip_x: float  # [m]
    _hip_z: float  # [m]
    _soles: dict[str, tuple[float, float, float]]
    _anchor: float  # [m] support-sole x when it became the support

    def _check_fall(self, motion: Motion, step: StepResult) -> Fall | None:
        """The first physical failure of this tick, if any (module docstring)."""
        leg = motion.support_foot
        sx, sz, angle = self._soles[leg]
        hip, v = (self._hip_x, self._hip_z), self._v
        hip_i, knee_i, ankle_i = self.robot.legs[leg].q_index
        spin = v[2] + v[hip_i] + v[knee_i] + v[ankle_i]  # [rad/s] the sole's pitch rate
        if abs(angle) > TIP_ANGLE and angle * spin > 0.0:  # past the limit and still turning away from flat
            edge = "toe" if angle > 0 else "heel"
            return self._fall("tip_over", f"the {leg} sole tipped over its {edge} ({math.degrees(angle):+.1f} deg)", sx)
        if abs(sx - self._anchor) > SLIP_DISTANCE:
            return self._fall("slip", f"the {leg} sole slipped {1000 * (sx - self._anchor):+.1f} mm", sx)
        if abs(self._pitch) > PITCH_LIMIT:
            return self._fall("pitch", f"the body pitched {math.degrees(self._pitch):+.1f} deg", hip[0])
        swing_points = (2, 3) if leg == "left" else (0, 1)
        for c, impulse in zip(step.contacts, step.normal_impulses.tolist(), strict=True):
            if c.kind != TREAD and c.point in swing_points and impulse > STRIKE_IMPULSE:
                where = "toe" if c.point % 2 else "heel"
                return self._fall(
                    "strike", f"the {other_leg(leg)} {where} struck a riser ({impulse / self.dt:.1f} N)", sx
                )
        line = motion.line(self.k * self.dt)
        drop = line.height(hip[0]) + sz - motion.support[1] - hip[1]
        if drop > COLLAPSE:
            return self._fall("collapse", f"the hip dropped {100 * drop:.1f} cm below its constraint line", hip[0])
        return None

    def _fall(self, kind: str, what: str, x: float) -> Fall:
        return Fall(t=(self.k * self.dt), kind=kind, reason=f"{what} at t={(self.k * self.dt):.3f} s, x={x:.3f} m", x=x)
