"""Terrains built from a few numbers, for studies and planner tests: one ditch, a regular staircase, and
seeded random HC terrain (``Terrain.random``).

The ditch and the staircase keep the start conditions of ``Terrain.check_start`` (a flat tread from
x0 = -0.30 m to 0.60 m past the start, so the first 30 cm the sensor cannot
see are known ground) and put the goal on a long last tread. Lengths in [m].
Random terrain is drawn from its own seed (numpy's default generator) alone.
"""

from __future__ import annotations

import math

import numpy as np

from .errors import ParameterError
from .terrain import Segment, Terrain
from .terrain_checks import MAX_SEGMENTS, START_DEFAULT, X0_DEFAULT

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


def feature(x: float, width: float, height: float) -> Terrain:
    """The flat tread from x = -0.30 to 2.50 m (goal 2.00 m) with one bump (``height`` > 0 [m]) or dip (< 0) of
    ``width`` [m] beginning at x [m] (benchmarks/narrow_features.py, tests/test_narrow.py)."""
    w = _positive("feature_width", width, 1.0)
    segments = (Segment(x + 0.30, 0.0), Segment(w, height), Segment(2.50 - x - w, 0.0))
    return Terrain(segments, goal=2.0, name="feature", description=f"a {w * 100:g} cm x {height * 100:+g} cm feature")


HEIGHT_LIMIT = 0.20  # [m] random_terrain keeps tread heights within [-HEIGHT_LIMIT, HEIGHT_LIMIT]
RANDOM_LAST_TREAD = 0.60  # [m] length of the last tread of random_terrain
RANDOM_GOAL_MARGIN = 0.30  # [m] random_terrain puts the goal this far before the end


def random_terrain(
    seed: int,
    *,
    length: float = 4.0,
    tread: tuple[float, float] = (0.10, 0.40),
    step: tuple[float, float] = (0.005, 0.04),
    ditch_width: tuple[float, float] = (0.02, 0.07),
    ditch_probability: float = 0.15,
    start_flat: float = 0.50,
    name: str = "random",
) -> Terrain:
    """A seeded random HC terrain of about ``length`` [m] from x0 = -0.30 m.

    The first tread, at height 0, runs from x0 to ``start_flat`` [m] past the
    start (so ``check_start`` passes for any reach <= start_flat and d <= 0.30 m).
    Then treads of length in ``tread`` [m], each a step of height in ``step``
    [m] up or down from the one before (heights kept in [-0.2, 0.2] m), are
    added until x0 + length - 0.60 m is passed; with ``ditch_probability`` a
    ditch of width in ``ditch_width`` [m] comes before a tread (never two
    ditches in a row). A last 0.60 m tread ends the terrain; the goal is
    0.30 m before its end.
    """
    _check_random_args(seed, length, tread, step, ditch_width, ditch_probability, start_flat)
    rng = np.random.default_rng(seed)
    x0, start = X0_DEFAULT, START_DEFAULT
    first = start + start_flat - x0
    segments, x, z = [Segment(first, 0.0)], x0 + first, 0.0
    while x < x0 + length - RANDOM_LAST_TREAD:
        if rng.random() < ditch_probability:
            segments.append(Segment(float(rng.uniform(*ditch_width)), None))
            x += segments[-1].length
        z = _next_height(rng, z, step)
        segments.append(Segment(float(rng.uniform(*tread)), z))
        x += segments[-1].length
        if len(segments) >= MAX_SEGMENTS:  # refused now, not after drawing millions (length 1e9)
            raise ParameterError("length", f"{length:g} m needs more than the {MAX_SEGMENTS} segments a terrain holds")
    segments.append(Segment(RANDOM_LAST_TREAD, _next_height(rng, z, step)))
    x_end = x + RANDOM_LAST_TREAD
    description = (
        f"Random HC terrain, seed {seed}: treads {tread[0]}-{tread[1]} m, steps {step[0]}-{step[1]} m, "
        f"ditches {ditch_width[0]}-{ditch_width[1]} m with probability {ditch_probability}."
    )
    goal = x_end - RANDOM_GOAL_MARGIN
    return Terrain(tuple(segments), goal=goal, x0=x0, start=start, name=name, description=description)


def _check_random_args(
    seed: int,
    length: float,
    tread: tuple[float, float],
    step: tuple[float, float],
    ditch_width: tuple[float, float],
    ditch_probability: float,
    start_flat: float,
) -> None:
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ParameterError("seed", f"must be an integer >= 0, got {seed!r}")
    for name, (lo, hi) in (("tread", tread), ("step", step), ("ditch_width", ditch_width)):
        if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo <= hi):
            raise ParameterError(name, f"must be a range 0 < lo <= hi [m], got ({lo}, {hi})")
    if step[1] > HEIGHT_LIMIT:
        raise ParameterError("step", f"must not exceed {HEIGHT_LIMIT} m, got {step[1]}")
    if not 0 <= ditch_probability <= 1:
        raise ParameterError("ditch_probability", f"must be in [0, 1], got {ditch_probability}")
    if not (math.isfinite(start_flat) and start_flat > 0):
        raise ParameterError("start_flat", f"must be > 0 [m], got {start_flat}")
    shortest = start_flat - X0_DEFAULT + RANDOM_LAST_TREAD
    if not (math.isfinite(length) and length >= shortest):
        raise ParameterError("length", f"must be >= {shortest:.3g} m (first and last treads), got {length}")


def _next_height(rng: np.random.Generator, z: float, step: tuple[float, float]) -> float:
    """A tread height one step (random size and sign) from z [m], kept within +-HEIGHT_LIMIT."""
    rise = float(rng.uniform(*step)) * (1.0 if rng.random() < 0.5 else -1.0)
    return z + rise if abs(z + rise) <= HEIGHT_LIMIT else z - rise


__all__ = ["HEIGHT_LIMIT", "ditch", "random_terrain", "stairs"]
