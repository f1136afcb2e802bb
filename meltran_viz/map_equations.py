"""The map's equations (§5): the detection point (eqs 7-8), the absolute point (eqs 9-10), the step
indicator (eq 11) and the landing-inhibited area (eq 12), as pure functions [m], [rad].

Each equation is written here once; the running code (``recorder.Recorder._sense``, ``map_batch``,
``GroundMap``) calls these. Eqs (7)-(10) take floats or numpy arrays alike (one reading, or every row
of a stretch at once): the same operations in the same order, so the same bits.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TypeVar

import numpy as np

from .errors import ParameterError

Num = TypeVar("Num", float, np.ndarray)  # one value [m], [rad], or an array (n,) of them
_LEVEL = np.zeros(())  # [rad] theta 0 for every row of a level body (``level_points``)


def detection_point(x_h: Num, y_h: Num, y_sens: Num, theta: Num, s_x: float, s_y: float) -> tuple[Num, Num]:
    """The detection point (x, y) [m] relative to the current foothold P_n, eqs (7)-(8).

    x = x_h + S_x - (S_y + y_sens) theta and y = y_h - y_sens - S_y - S_x theta,
    for the hip at (x_h, y_h) [m] from P_n, the range y_sens [m], the body
    inclination theta [rad] (clockwise, i.e. leaning forward, positive) and the
    sensor head at (S_x, S_y) [m] from the hip (S_y downwards).
    """
    x = x_h + s_x - (s_y + y_sens) * theta
    y = y_h - y_sens - s_y - s_x * theta
    return (x, y)


def absolute_point(foothold: tuple[float, float], rel: tuple[Num, Num]) -> tuple[Num, Num]:
    """The absolute point (0x_p, 0y_p) [m], eqs (9)-(10): foothold (0x_n, 0y_n) plus (nx_p, ny_p)."""
    return (foothold[0] + rel[0], foothold[1] + rel[1])


def level_points(
    foothold: tuple[float, float], hip: np.ndarray, y_sens: np.ndarray, s_x: float, s_y: float
) -> tuple[list[float], list[float]]:
    """Eqs (7)-(10) for the rows of a level body (theta = 0): hips (n, 2) world (x, z) [m], ranges (n,) [m];
    the absolute points' x and z [m] as lists, bit for bit
    ``absolute_point(foothold, detection_point(x_h, y_h, y_sens, 0, s_x, s_y))`` on the hips less the foothold.

    With theta 0 the pitch terms are zeros: (S_y + y_sens) 0 is +-0 for a finite range and NaN otherwise,
    S_x 0 is +-0; subtracting a zero changes no number but the sign of a zero, and neither sum it is taken
    from can be -0 when S_x, S_y are not zeros. So x is x_h + S_x (NaN where the range is not finite) and z
    is y_h - y_sens - S_y."""
    fx, fz = foothold
    if s_x == 0.0 or s_y == 0.0:  # (a zero offset: the sign of a zero could differ; the general form)
        x, z = absolute_point(foothold, detection_point(hip[:, 0] - fx, hip[:, 1] - fz, y_sens, _LEVEL, s_x, s_y))
        return x.tolist(), z.tolist()
    z = hip[:, 1] - fz  # y_h
    z -= y_sens
    z -= s_y
    z += fz
    zs = z.tolist()
    x = hip[:, 0] - fx  # x_h
    x += s_x
    x += fx  # (x_h + S_x) + x_f is x_f + (x_h + S_x): a sum does not depend on the order of its terms
    if not math.isfinite(sum(zs)) and not np.isfinite(y_sens).all():
        bad = ~np.isfinite(y_sens)  # (S_y + y_sens) 0 is NaN there: the whole of eqs (7), (9) on those rows
        x[bad] = fx + ((hip[bad, 0] - fx + s_x) - (s_y + y_sens[bad]) * 0.0)
    return x.tolist(), zs


def step_indicator(y: Sequence[float]) -> float:
    """Eq (11) on the last four heights [m] of ``y`` (``step_indicator_of`` on them)."""
    if len(y) < 4:
        raise ParameterError("step_indicator.y", f"eq (11) needs at least 4 heights, got {len(y)}")
    return step_indicator_of(y[-1], y[-2], y[-3], y[-4])


def step_indicator_of(y_i: float, y_i1: float, y_i2: float, y_i3: float) -> float:
    """Eq (11): dy = (y[i] + y[i-1] - y[i-2] - y[i-3]) / 4 [m], newest height first."""
    return (y_i + y_i1 - y_i2 - y_i3) / 4.0


def inhibited_area(x_p: float, d: float) -> tuple[float, float]:
    """The landing-inhibited area of eq (12): x_p - d < x < x_p + d [m] (returned as its ends)."""
    return (x_p - d, x_p + d)


def inhibited_band(lo: float, hi: float, r: float) -> tuple[float, float]:
    """The hull [m] of the eq (12) areas, half width r, of the samples lo and hi bracketing a step."""
    return (inhibited_area(lo, r)[0], inhibited_area(hi, r)[1])


def jump_bracket(x: Sequence[float], y: Sequence[float]) -> tuple[float, float]:
    """The x [m] of the two samples either side of the largest height jump among the last four (x, y) [m]
    (eq 11's window; the first of equal jumps), sorted: where eq (12) is applied to a step eq (11) found."""
    x4, y4 = x[-4:], y[-4:]
    j = max(range(1, 4), key=lambda k: abs(y4[k] - y4[k - 1]))
    return (min(x4[j - 1], x4[j]), max(x4[j - 1], x4[j]))
