"""The swing leg and the constraint-line blend of §4 (swing.py, controller.py): smooth and collision-aware."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from meltran_viz import Terrain, WalkParams, simulate
from meltran_viz.controller import ConstraintLine, hip_height
from meltran_viz.resources import preset_path
from meltran_viz.swing import Ground, Quintic, land_path, lift_path

D = 0.04  # [m] half sole
FLAT = Ground(np.arange(-0.5, 1.0, 0.005), np.zeros(300), D)


def _derivatives(path_xz: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    v = np.diff(path_xz, axis=0) / dt
    return v, np.diff(v, axis=0) / dt


def test_quintic_meets_its_boundary_states() -> None:
    """Quintic.between reaches the given position, speed and acceleration at both ends."""
    q = Quintic.between(1.0, 1.3, (0.1, 0.5, -2.0), (0.4, -0.2, 3.0))
    for t, want in ((1.0, (0.1, 0.5, -2.0)), (1.3, (0.4, -0.2, 3.0))):
        assert q.value(t) == pytest.approx(want, abs=1e-9)


def test_a_whole_swing_is_continuous_in_position_speed_and_acceleration() -> None:
    """Lift-off at rest, through R, to touchdown at rest: no jump in position, velocity or acceleration."""
    dt = 1e-4
    first = lift_path((0.0, 0.0), 0.12, 0.0, 0.17, FLAT, 0.0, 0.015, 0.03)
    t_plan = 0.1705
    second = land_path(first.state(t_plan), (0.24, 0.0), t_plan, 0.34, FLAT, 0.0, 0.015, 0.03)
    t = np.arange(-0.01, 0.36, dt)
    xz = np.where((t < t_plan)[:, None], first.sample(t), second.sample(t))
    v, a = _derivatives(xz, dt)
    assert np.abs(np.diff(xz, axis=0)).max() < 2.0 * dt  # no position jump: speed < 2 m/s
    assert np.abs(np.diff(v, axis=0)).max() < 100.0 * dt  # no speed jump: acceleration < 100 m/s^2
    assert np.abs(np.diff(a, axis=0)).max() < 5000.0 * dt  # no acceleration jump: jerk < 5000 m/s^3
    assert xz[0] == pytest.approx((0.0, 0.0)) and xz[-1] == pytest.approx((0.24, 0.0), abs=1e-9)
    assert first.at(0.17) == pytest.approx((0.12, first.apex))
    assert np.linalg.norm(v[:5], axis=1).max() < 1e-3 and np.linalg.norm(v[-5:], axis=1).max() < 1e-3


@settings(max_examples=40, deadline=None)
@given(
    height=st.floats(0.005, 0.05),
    start=st.floats(0.03, 0.09),
    length=st.floats(0.02, 0.10),
)
def test_the_sole_clears_sensed_obstacles_by_the_margin(height: float, start: float, length: float) -> None:
    """A sensed block between the footholds (at least d from each): the swing keeps the margin above it."""
    xs = np.arange(-0.2, 0.6, 0.005)
    zs = np.where((xs >= 0.12 + D + start) & (xs <= 0.12 + D + start + length), height, 0.0)
    if 0.12 + D + start + length > 0.24 - D:
        return
    ground = Ground(xs, zs, D)
    top = float(zs.max())
    first = lift_path((0.0, 0.0), 0.12, 0.0, 0.17, ground, top, 0.015, 0.03)
    second = land_path(first.state(0.1705), (0.24, 0.0), 0.1705, 0.34, ground, top, 0.015, 0.03)
    sole = np.concatenate([first.sample(np.linspace(0, 0.17, 400)), second.sample(np.linspace(0.1705, 0.34, 400))])
    block = zs > 0
    under = np.abs(xs[block][None, :] - sole[:, 0:1]) <= D
    over = under.any(axis=1)
    assert over.any()
    assert (sole[over, 1] - height).min() >= 0.015 - 1e-6


def test_an_unsensed_block_is_not_avoided() -> None:
    """The swing knows only the sensed profile: with the block absent from it, the sole keeps just its apex."""
    first = lift_path((0.0, 0.0), 0.12, 0.0, 0.17, FLAT, 0.0, 0.015, 0.03)
    assert first.apex == pytest.approx(0.03)


def test_blend_makes_the_hip_vertical_speed_continuous() -> None:
    """At the mid-stance corner (a 3.8 cm step down) the blended hip's vertical speed is continuous, a sharp one not."""
    line_in = ConstraintLine((-0.12, 0.288), (0.0, 0.288))
    line_out = ConstraintLine((0.0, 0.288), (0.12, 0.25))
    dt, v = 1e-4, 0.3
    t = np.arange(-0.05, 0.15, dt)
    jumps = {}
    for blend in (0.0, 0.1):
        z = np.array([hip_height(line_in, line_out, 0.0, blend, a, v * a) for a in t])
        vz = np.diff(z) / dt
        jumps[blend] = np.abs(np.diff(vz)).max()
    assert jumps[0.0] > 0.09  # 0.095 m/s at once, as the issue measured
    assert jumps[0.1] < 0.005


def test_blend_leaves_the_point_mass_tracking_unchanged() -> None:
    """The blend is vertical only: eq (1)'s horizontal tracking error is the same with and without it."""
    terrain = Terrain.load(preset_path("paper_stairs"))
    sharp = simulate(terrain, WalkParams(line_blend=0.0))
    smooth = simulate(terrain)
    assert smooth.max_tracking_error == pytest.approx(sharp.max_tracking_error, abs=1e-9)
    assert smooth.outcome == sharp.outcome == "goal"
