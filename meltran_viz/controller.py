"""Body and swing-leg control of §4: constraint lines, the eq (2) PID, the swing leg.

World coordinates: x forward, z up, in [m]; times in [s].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .params import GRAVITY
from .swing import SwingPath, minimum_jerk

__all__ = ["AnklePID", "ConstraintLine", "Plant", "SwingPath", "hip_height"]

Point = tuple[float, float]


@dataclass(frozen=True)
class ConstraintLine:
    """A constraint line of §4(a) through two points at height y_c over footholds.

    Its slope is k1 or k2 of §4(a). For II/IV phases the line of the latter half
    starts at Q (y_c over the foothold). For I/III phases the CoM never passes
    over the foot, so the latter-half line starts at the CoM's turning point on
    the first-half line instead: the height stays continuous at the switch.
    """

    a: Point  # [m] first point
    b: Point  # [m] second point

    @property
    def slope(self) -> float:
        """k = (z_b - z_a) / (x_b - x_a) of §4(a), [-]."""
        dx = self.b[0] - self.a[0]
        return 0.0 if dx == 0.0 else (self.b[1] - self.a[1]) / dx

    def height(self, x: float) -> float:
        """Height [m] of the line at world x [m]."""
        return self.a[1] + self.slope * (x - self.a[0])


def hip_height(
    line_in: ConstraintLine, line_out: ConstraintLine | None, t_mid: float, blend: float, t: float, x: float
) -> float:
    """Hip height [m] at time t [s] and world x [m] on the constraint lines of §4(a).

    Before mid-stance ``t_mid`` the hip is on ``line_in``; after it, it moves to
    ``line_out`` with a minimum-jerk weight over ``blend`` [s], so the vertical
    speed changes smoothly from k1 xdot to k2 xdot instead of jumping at the
    corner (the lines meet at the hip's x at t_mid). The blend starts at t_mid
    because ``line_out`` is planned then.
    """
    z_in = line_in.height(x)
    if line_out is None or t <= t_mid:
        return z_in
    w = 1.0 if blend <= 0.0 else minimum_jerk((t - t_mid) / blend)
    return z_in + w * (line_out.height(x) - z_in)


class AnklePID:
    """Eq (2): u1 = kP (x_ref - x) + kD (v_ref - v) + kI sum (x_ref - x) dt.

    The torque is limited to |u1| <= m g d so the ZMP stays inside the foot.
    """

    def __init__(self, k_p: float, k_d: float, k_i: float, dt: float, mass: float, d: float) -> None:
        self.k_p, self.k_d, self.k_i, self.dt = k_p, k_d, k_i, dt
        self.u_max = mass * GRAVITY * d  # [N m]
        self.integral = 0.0  # [m s]

    def reset(self) -> None:
        """Clear the integral (each support phase measures x from its own foothold)."""
        self.integral = 0.0

    def torque(self, x_ref: float, v_ref: float, x: float, v: float) -> float:
        """Ankle torque u1 [N m] for one servo cycle."""
        e = x_ref - x
        self.integral += e * self.dt
        u = self.k_p * e + self.k_d * (v_ref - v) + self.k_i * self.integral
        return max(-self.u_max, min(self.u_max, u))


class Plant:
    """Eq (1) with the true mass [kg] and pendulum height [m], integrated exactly per step dt [s]."""

    def __init__(self, mass: float, y_c: float, dt: float) -> None:
        self.mass, self.y_c, self.dt = mass, y_c, dt
        self._w = math.sqrt(GRAVITY / y_c)  # [1/s]
        self._c, self._s = math.cosh(self._w * dt), math.sinh(self._w * dt)

    def step(self, x: float, v: float, u1: float) -> tuple[float, float]:
        """(x, v) after one step with constant ankle torque u1 [N m] (zero-order hold, exact)."""
        x_eq = -u1 / (self.mass * GRAVITY)  # equilibrium: g x + u1 / m = 0
        dx, w = x - x_eq, self._w
        return x_eq + dx * self._c + v / w * self._s, dx * w * self._s + v * self._c
