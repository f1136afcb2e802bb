"""Body and swing-leg control of §4: constraint lines, the eq (2) PID, the swing leg.

World coordinates: x forward, z up, in [m]; times in [s].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .params import GRAVITY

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


def _smooth(s: float) -> float:
    """Smoothstep on [0, 1], clamped."""
    s = min(1.0, max(0.0, s))
    return s * s * (3.0 - 2.0 * s)


@dataclass(frozen=True)
class SwingPath:
    """The swing-leg tip from ``start`` to ``end`` between times t0 and t1 [s] (§4(c)).

    The first half P_prev -> R rises before it moves forward; the latter half
    R -> P_next moves at the apex height and descends onto the foothold last.
    ``lift`` says which of the two halves this is.
    """

    start: Point  # [m]
    end: Point  # [m]
    t0: float  # [s]
    t1: float  # [s]
    apex: float  # [m] world z the tip keeps while it moves horizontally
    lift: bool  # True: the first half (leaves the ground), False: the latter half (lands)

    def at(self, t: float) -> Point:
        """Tip position [m] at time t [s]."""
        span = self.t1 - self.t0
        s = 1.0 if span <= 0.0 else min(1.0, max(0.0, (t - self.t0) / span))
        (x0, z0), (x1, z1) = self.start, self.end
        if self.lift:
            x = x0 + (x1 - x0) * _smooth((s - 0.2) / 0.8)
            z = z0 + (self.apex - z0) * _smooth(s / 0.4)
            if s > 0.4:
                z = self.apex + (z1 - self.apex) * _smooth((s - 0.4) / 0.6)
        else:
            x = x0 + (x1 - x0) * _smooth(s / 0.8)
            z = z0 + (self.apex - z0) * _smooth(s / 0.3)
            if s > 0.75:
                z = self.apex + (z1 - self.apex) * _smooth((s - 0.75) / 0.25)
        return x, z
