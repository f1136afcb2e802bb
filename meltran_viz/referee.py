"""The referee: can a foot put down where the plan says really stand there? (the true ground decides)

The planner chose the foothold from what the robot sensed (§6.3); the landing
is judged on the true terrain, which only the plant and the sensor see.
"""

from __future__ import annotations

from .terrain import Terrain

LANDING_HEIGHT_TOLERANCE = 0.005  # [m] a foot finding the ground this far from where it expected it stumbles
LANDING_OVERHANG = 0.005  # [m] a sole may overhang an edge by this much (the sensing tolerance) and still stand
LANDING_STEP = 0.005  # [m] a sole rests across a step lower than this (eq 11 may not see it)
LANDING_GAP = 0.025  # [m] and bridges a crack narrower than this (under a third of the 8 cm sole; the map's
# bridge_gap plus the beam's 2 mm stays below it, so a hole the map bridges never hides a crack the sole cannot span)
_TOUCH = 1e-9  # [m] a tread under the sole for less than this (rounding at its end) is not under it


def landing_problem(terrain: Terrain, half_sole: float, x: float, z_expected: float) -> str:
    """Why a sole of half length ``half_sole`` [m] put down at x [m] cannot stand there ('' if it can).

    The sole is the model's (half length d of the URDF, not the planner's eq 12
    d). It may overhang an edge by the sensing tolerance, rest across a step
    lower than ``LANDING_STEP`` and bridge a crack narrower than ``LANDING_GAP``
    (a groove too: ground lower than both its neighbours under the sole, which it
    never touches); it must meet the ground within ``LANDING_HEIGHT_TOLERANCE`` of
    the height ``z_expected`` [m] the robot believed.
    """
    half = half_sole - LANDING_OVERHANG
    lo, hi = x - half, x + half
    bounds = terrain.tread_bounds(lo, hi)
    if len(bounds) == 1 and bounds[0][2] is not None and bounds[0][0] <= lo and hi <= bounds[0][1]:
        met = bounds[0][2]  # the usual landing: the whole sole on one tread (the checks below, at once)
        if abs(met - z_expected) > LANDING_HEIGHT_TOLERANCE:
            return f"the foot landing at x={x:.3f} m expected ground at z={z_expected:.3f} m but met z={met:.3f} m"
        return ""
    grooves = _grooves(terrain, x - half_sole, x + half_sole)  # within the whole sole: it spans them
    pieces = [(max(a, lo), min(b, hi), None if (a, b) in grooves else h) for a, b, h in bounds]
    under = [p for p in pieces if p[1] - p[0] > _TOUCH]  # (a tread the sole's end only touches: not under it)
    covered = sum(b - a for a, b, h in under if h is not None)
    heights = [h for _, _, h in under if h is not None]
    gaps = [b - a for a, b, h in under if h is None]
    if not heights or covered < (hi - lo) - 2 * LANDING_GAP or any(g >= LANDING_GAP for g in gaps):
        return f"the foot landing at x={x:.3f} m found no ground under it (a ditch or the end of the terrain)"
    if max(heights) - min(heights) >= LANDING_STEP:
        return f"the foot landing at x={x:.3f} m straddles a step edge"
    if abs(max(heights) - z_expected) > LANDING_HEIGHT_TOLERANCE:
        met = max(heights)
        return f"the foot landing at x={x:.3f} m expected ground at z={z_expected:.3f} m but met z={met:.3f} m"
    return ""


def _grooves(terrain: Terrain, lo: float, hi: float) -> set[tuple[float, float]]:
    """The treads (a, b) [m] under the sole [lo, hi] [m] it spans without touching: each narrower than
    ``LANDING_GAP``, ``LANDING_STEP`` or more below the ground on both its sides, within the sole (a 5 mm groove
    1 cm deep under a sole was "a step edge" and a fall)."""
    bounds = terrain.tread_bounds(lo, hi)
    out = set()
    for i in range(1, len(bounds) - 1):
        (a, b, h), before, after = bounds[i], bounds[i - 1][2], bounds[i + 1][2]
        if h is None or before is None or after is None or b - a >= LANDING_GAP:
            continue
        if lo < a and b < hi and min(before, after) - h >= LANDING_STEP:
            out.add((a, b))
    return out
