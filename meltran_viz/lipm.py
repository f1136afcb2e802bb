"""Linear Inverted Pendulum Mode: closed forms of eq (3), Table 1, eqs (4)-(6), Fig 10.

All positions are horizontal CoM positions relative to the support foothold, in
[m]; speeds in [m/s]; times in [s]. ``t_c`` is T_c = sqrt(y_c / g) in [s].
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

from .errors import ExchangeError
from .records import maker


class Pattern(enum.Enum):
    """The four support-phase patterns of Table 1 / Fig 3."""

    I = "I"  # x_bar > 0, v_bar = 0: turns ahead of the foot (start/end, stepping)  # noqa: E741
    II = "II"  # x_bar = 0, v_bar > 0: passes over the foot walking forward
    III = "III"  # x_bar < 0, v_bar = 0: turns behind the foot (start/end, stepping)
    IV = "IV"  # x_bar = 0, v_bar < 0: passes over the foot walking backward

    @property
    def turns(self) -> bool:
        """True for I and III, whose CoM comes to rest (v = 0) instead of passing over the foot."""
        return self is _TURN_AHEAD or self is _TURN_BEHIND


_TURN_AHEAD, _TURN_BEHIND = Pattern.I, Pattern.III  # (a module's globals: faster to read than the class's)


@dataclass(frozen=True)
class Orbit:
    """One support phase's motion (x_bar, v_bar) of Table 1, reached at time ``t_bar``."""

    x_bar: float  # [m]
    v_bar: float  # [m/s]
    t_bar: float  # [s] time at which the CoM is at (x_bar, v_bar)
    t_c: float  # [s] T_c

    def state(self, t: float) -> tuple[float, float]:
        """(x, v) at time ``t`` [s] by the closed-form solution of eq (3)."""
        tau = (t - self.t_bar) / self.t_c
        c, s = math.cosh(tau), math.sinh(tau)
        return (
            self.x_bar * c + self.t_c * self.v_bar * s,
            self.x_bar / self.t_c * s + self.v_bar * c,
        )

    @property
    def energy(self) -> float:
        """Orbital energy E of the phase, [m^2/s^2] (see ``orbital_energy``)."""
        return orbital_energy(self.x_bar, self.v_bar, self.t_c)


def orbital_energy(x: float, v: float, t_c: float) -> float:
    """Orbital energy E = -g/(2 y_c) x^2 + v^2/2, conserved by eq (3), in [m^2/s^2]."""
    return -0.5 * (x / t_c) ** 2 + 0.5 * v * v


def pattern_of(x_bar: float, v_bar: float) -> Pattern:
    """The Table 1 pattern of a pair (x_bar, v_bar)."""
    if v_bar == 0.0 and x_bar > 0:
        return Pattern.I
    if v_bar == 0.0 and x_bar < 0:
        return Pattern.III
    if x_bar == 0.0 and v_bar > 0:
        return Pattern.II
    if x_bar == 0.0 and v_bar < 0:
        return Pattern.IV
    raise ExchangeError(f"(x_bar, v_bar) = ({x_bar}, {v_bar}) is none of Table 1's patterns")


def pattern_parameters(pattern: Pattern, v_bar: float, x_turn: float) -> tuple[float, float]:
    """(x_bar, v_bar) of Table 1 for ``pattern``, from the nominal speed [m/s] and turning offset [m]."""
    if pattern is Pattern.II:
        return 0.0, v_bar
    if pattern is Pattern.I:
        return x_turn, 0.0
    if pattern is Pattern.III:
        return -x_turn, 0.0
    if pattern is Pattern.IV:
        return 0.0, -v_bar
    raise KeyError(pattern)


def next_pattern(current: Pattern, s2_forward: bool) -> Pattern:
    """Fig 10: the pattern of the next support phase from the current one and the sign of s2.

    While the CoM moves forward (I, II) the next phase passes over its foot (II)
    if the step after it goes forward, else it turns back behind the foot (III).
    While it moves backward (III, IV) the next phase turns forward ahead of its
    foot (I) if s2 > 0, else it keeps walking backward (IV).
    """
    if current in (Pattern.I, Pattern.II):
        return Pattern.II if s2_forward else Pattern.III
    return Pattern.I if s2_forward else Pattern.IV


@dataclass(frozen=True)
class Exchange:
    """A support exchange (Fig 4): where and how fast, relative to the old foothold."""

    x_f: float  # [m] eq (4), relative to the old foothold
    v_f: float  # [m/s] eq (5), signed
    tau: float  # [s] eq (6): time from (x_bar_1, v_bar_1) to the exchange


def support_exchange(x_bar_1: float, v_bar_1: float, x_bar_2: float, v_bar_2: float, s: float, t_c: float) -> Exchange:
    """Eqs (4)-(6): the exchange from the phase (x_bar_1, v_bar_1) to (x_bar_2, v_bar_2).

    ``s`` [m] is the signed step from the old to the new foothold. The CoM speed
    is continuous across the exchange. Raises ``ExchangeError`` when no real v_f
    exists, when x_f does not lie strictly between the two feet, or when the
    exchange would lie before (x_bar_1, v_bar_1) on the current orbit.
    """
    if s == 0.0:
        raise ExchangeError("step length s is zero: eq (4) is undefined")
    y_c_over_g = t_c * t_c
    e1 = orbital_energy(x_bar_1, v_bar_1, t_c)
    e2 = orbital_energy(x_bar_2, v_bar_2, t_c)
    x_f = y_c_over_g / s * (e2 - e1) + s / 2.0  # eq (4)
    if not 0.0 < x_f / s < 1.0:
        raise ExchangeError(f"exchange point x_f = {x_f:.4f} m lies outside the step s = {s:.4f} m (eq 4)")
    v_sq = 2.0 * e1 + (x_f / t_c) ** 2  # eq (5)
    if v_sq < 0.0:
        raise ExchangeError(f"no real exchange speed: v_f^2 = {v_sq:.3g} < 0 (eq 5)")
    v_f = math.copysign(math.sqrt(v_sq), s)
    return _new_exchange(x_f=x_f, v_f=v_f, tau=orbit_time(x_bar_1, v_bar_1, x_f, v_f, t_c))


def orbit_time(x0: float, v0: float, x1: float, v1: float, t_c: float) -> float:
    """Eq (6): time [s] from state (x0, v0) to (x1, v1) on one orbit of eq (3).

    Uses tau = T_c ln((x1 + T_c v1)/(x0 + T_c v0)), or its mirror with
    (x - T_c v) when that is better conditioned. Raises ``ExchangeError`` if the
    two states are not on one orbit in forward time.
    """
    a0, a1 = x0 + t_c * v0, x1 + t_c * v1
    b0, b1 = x0 - t_c * v0, x1 - t_c * v1
    if abs(a0 * a1) >= abs(b0 * b1):
        ratio, sign = a1 / a0 if a0 != 0.0 else -1.0, 1.0
    else:
        ratio, sign = b1 / b0, -1.0
    if ratio <= 0.0:
        raise ExchangeError(f"states ({x0:.4f}, {v0:.4f}) and ({x1:.4f}, {v1:.4f}) are not on one orbit (eq 6)")
    tau = sign * t_c * math.log(ratio)
    if tau < -1e-9:
        raise ExchangeError(f"the exchange would lie {-tau:.3f} s in the past on the orbit (eq 6)")
    return max(tau, 0.0)


def orbit_through(x_bar: float, v_bar: float, x: float, v: float, t: float, t_c: float) -> Orbit:
    """The orbit (x_bar, v_bar) that passes through state (x, v) at time ``t`` [s].

    Used after an exchange: the new phase's reference starts at the exchange
    state. (x, v) may lie before or after (x_bar, v_bar) on the orbit.
    """
    a, b = x + t_c * v, x_bar + t_c * v_bar
    c, e = x - t_c * v, x_bar - t_c * v_bar
    if abs(a * b) >= abs(c * e) and a * b > 0.0:
        elapsed = t_c * math.log(a / b)
    elif c * e > 0.0:
        elapsed = -t_c * math.log(c / e)
    else:
        raise ExchangeError(f"state ({x:.4f}, {v:.4f}) is not on the orbit of ({x_bar:.4f}, {v_bar:.4f})")
    return _new_orbit(x_bar=x_bar, v_bar=v_bar, t_bar=t - elapsed, t_c=t_c)


_new_orbit = maker(Orbit)  # Orbit(...) without the frozen __init__ (records.py)
_new_exchange = maker(Exchange)  # Exchange(...) without the frozen __init__ (records.py)
