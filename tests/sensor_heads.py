"""Heads around a tread's edge: the sensor tests' shared fixture (random ground, a stretch's hips whose beams
fall near one edge), and the robot model they read poses from, built once."""

from __future__ import annotations

import functools

import numpy as np

from meltran_viz.robot import MeltranModel
from meltran_viz.terrain import Terrain

S_X = 0.30  # [m] sensor head ahead of the hip


@functools.cache
def model() -> MeltranModel:
    """One robot model for all the sensor tests (building it costs more than the tests' checks)."""
    return MeltranModel()


def heads_near_edge(
    seed: int, edge: int, offset: float, span: float, height: float, n: int, broken: float | None = None
) -> tuple[Terrain, np.ndarray, np.random.Generator]:
    """(a random ground, n hips (n, 2) [m] within ``span`` [m] of each other whose beams fall ``offset`` [m]
    around tread edge number ``edge``, at ``height`` [m] plus up to 1 cm, one coordinate ``broken`` (NaN or
    inf) if given, the generator for what else the test draws)."""
    ground = Terrain.random(seed % 50, length=2.0, step=(0.02, 0.08))
    edges = [a for a, _, _ in ground.tread_bounds()]
    start = edges[edge % len(edges)] - S_X + offset  # the heads' beams fall around the edge
    rng = np.random.default_rng(seed)
    hips = np.column_stack((start + span * rng.random(n), height + 0.01 * rng.random(n)))
    if broken is not None:
        hips[rng.integers(n), rng.integers(2)] = broken
    return ground, hips, rng
