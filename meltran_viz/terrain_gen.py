"""Terrains built from a few numbers, for studies and planner tests: one ditch, a regular staircase.

Both keep the start conditions of ``Terrain.check_start`` (a flat tread from
x0 = -0.30 m to 0.60 m past the start, so the first 30 cm the sensor cannot
see are known ground) and put the goal on a long last tread. Lengths in [m].
"""

from __future__ import annotations

from .errors import ParameterError
from .terrain import Segment, Terrain

APPROACH = 0.90  # [m] the first tread: from x0 = -0.30 m to x = 0.60 m
LAST_TREAD = 1.20  # [m] the tread after the obstacle; the goal is at its middle


def _positive(name: str, value: float, upper: float) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not 0 < value <= upper:
        raise ParameterError(name, f"must be a number in (0, {upper:g}] m, got {value!r}")
    return float(value)


def ditch(width: float) -> Terrain:
    """Flat ground with one ditch of ``width`` [m] beginning at x = 0.60 m (like the ditch presets)."""
    w = _positive("ditch_width", width, 1.0)
    segments = (Segment(APPROACH, 0.0), Segment(w, None), Segment(LAST_TREAD, 0.0))
    goal = -0.30 + APPROACH + w + LAST_TREAD / 2
    return Terrain(
        segments, goal=round(goal, 9), name=f"ditch_{w * 100:.1f}cm", description=f"one {w * 100:.1f} cm ditch"
    )


def stairs(height: float, tread: float, count: int = 3) -> Terrain:
    """``count`` steps of ``height`` [m] (negative: down) with treads ``tread`` [m] long, from x = 0.60 m."""
    if isinstance(height, bool) or not isinstance(height, int | float) or not 0 < abs(height) <= 0.10:
        raise ParameterError("stair_height", f"must be a number with 0 < |height| <= 0.1 m, got {height!r}")
    t = _positive("stair_tread", tread, 2.0)
    if isinstance(count, bool) or not isinstance(count, int) or not 1 <= count <= 50:
        raise ParameterError("stair_count", f"must be a whole number in [1, 50], got {count!r}")
    segments = [Segment(APPROACH, 0.0)]
    segments += [Segment(t, round((i + 1) * height, 9)) for i in range(count - 1)]
    segments.append(Segment(LAST_TREAD, round(count * height, 9)))
    goal = -0.30 + APPROACH + (count - 1) * t + LAST_TREAD / 2
    name = f"stairs_{height * 100:+.1f}cm_x{count}_{t * 100:.0f}cm"
    return Terrain(
        tuple(segments), goal=round(goal, 9), name=name, description=f"{count} steps of {height * 100:+.1f} cm"
    )


__all__ = ["ditch", "stairs"]
