"""The plant's Motion and its landing check, as the event loop reads them in batches."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from meltran_viz import Terrain
from meltran_viz.controller import ConstraintLine
from meltran_viz.lipm import Orbit
from meltran_viz.plant import Motion
from meltran_viz.referee import (
    LANDING_GAP,
    LANDING_HEIGHT_TOLERANCE,
    LANDING_OVERHANG,
    LANDING_STEP,
    _grooves,
    landing_problem,
)

LINE_IN = ConstraintLine((-0.1, 0.25), (0.2, 0.27))
LINE_OUT = ConstraintLine((0.05, 0.26), (0.35, 0.31))


def _motion(line_out: ConstraintLine | None, blend: float) -> Motion:
    orbit = Orbit(0.0, 0.3, 1.0, 0.16)
    return Motion("left", (0.1, 0.02), orbit, None, LINE_IN, line_out, 1.0, None, (0.0, 0.0), blend=blend)


@pytest.mark.parametrize("line_out", [None, LINE_OUT])
@pytest.mark.parametrize("blend", [0.0, 0.1])
@pytest.mark.parametrize("start", [0.7, 0.95, 1.02, 1.2])
def test_hips_in_place_are_the_hips_one_at_a_time(line_out: ConstraintLine | None, blend: float, start: float) -> None:
    """Motion.hips filling the caller's (n, 2) array gives bit for bit what it returns without one and what
    Motion.hip gives sample by sample: before, inside and after the blend of the lines at mid-stance."""
    motion = _motion(line_out, blend)
    t = start + 0.01 * np.arange(20)
    x_rel = np.linspace(-0.06, 0.07, 20)
    out = np.full((20, 2), np.nan)
    x, z = motion.hips(t, x_rel, out=out)
    assert x.base is out or x.base is out.base  # the columns of the caller's array
    x2, z2 = motion.hips(t, x_rel)
    assert np.array_equal(out[:, 0], x2) and np.array_equal(out[:, 1], z2)
    for i in range(20):
        assert motion.hip(float(t[i]), float(x_rel[i])) == (out[i, 0], out[i, 1])


def _landing_problem_in_full(terrain: Terrain, half_sole: float, x: float, z_expected: float) -> str:
    """The landing check without its fast path (the general rule it takes a short cut through)."""
    half = half_sole - LANDING_OVERHANG
    lo, hi = x - half, x + half
    grooves = _grooves(terrain, x - half_sole, x + half_sole)
    under = [(max(a, lo), min(b, hi), None if (a, b) in grooves else h) for a, b, h in terrain.tread_bounds(lo, hi)]
    under = [p for p in under if p[1] - p[0] > 1e-9]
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


@settings(max_examples=300, deadline=None)
@given(
    seed=st.integers(0, 30),
    where=st.floats(0.0, 1.0),
    dz=st.sampled_from([0.0, 0.003, -0.004, 0.006, -0.02]),
)
def test_the_landing_checks_short_cut_gives_the_full_rules_verdict(seed: int, where: float, dz: float) -> None:
    """A sole wholly on one tread is judged at once; every landing (on a tread, across an edge or a ditch,
    off the end, at the expected height or not) gets the full rule's reason, word for word."""
    terrain = Terrain.random(seed, ditch_width=(0.02, 0.06))
    bounds = terrain.tread_bounds()
    x = bounds[0][0] - 0.05 + where * (bounds[-1][1] - bounds[0][0] + 0.1)
    z = terrain.height_at(x)
    z_expected = (0.0 if z is None else z) + dz
    assert landing_problem(terrain, 0.04, x, z_expected) == _landing_problem_in_full(terrain, 0.04, x, z_expected)
