"""Real-time factor of the multibody plant (multibody.py): Pinocchio contacts + joint servo at 1 kHz.

Run from the checkout: ``python benchmarks/bench_multibody.py`` (``--profile`` adds where the time goes).
Prints, over repeats, the CPU time (``time.process_time``) and the wall time per simulated second as
median and range, and the real-time factors (simulated s / CPU s): for the plant alone (the robot
standing under the servo, 2 s) and, once the event loop drives it (``--set plant=multibody``), for a
whole walk on terrains/paper_stairs.json, with the point-mass walk's factor beside it.
"""

from __future__ import annotations

import argparse
import cProfile
import os
import pstats
import statistics
import time
from collections.abc import Callable

import numpy as np

from meltran_viz import Terrain, WalkParams, simulate
from meltran_viz import plant as plant_module
from meltran_viz.controller import ConstraintLine
from meltran_viz.errors import MeltranError
from meltran_viz.lipm import Orbit
from meltran_viz.multibody import MultibodyPlant
from meltran_viz.plant import Motion
from meltran_viz.resources import preset_path
from meltran_viz.terrain import Segment
from meltran_viz.walk import default_model


def _standing(seconds: float) -> Callable[[], float]:
    """The plant holding the robot on both feet for ``seconds``; returns the simulated time [s]."""
    params, robot = WalkParams(), default_model()
    line = ConstraintLine((0.0, params.y_c), (1.0, params.y_c))
    rest = Motion("left", (0.0, 0.0), Orbit(0.0, 0.0, 0.0, params.t_c), 0.0, line, None, 1e9, None, (0.0, 0.0))
    flat = Terrain(segments=(Segment(2.0, 0.0),), goal=1.0, x0=-0.3)

    def run() -> float:
        plant = MultibodyPlant(params, robot, rest, flat)
        plant.advance(seconds, rest, np.zeros(0))
        return seconds

    return run


def _walk(terrain: Terrain, plant: str) -> Callable[[], float]:
    def run() -> float:
        result = simulate(terrain, WalkParams(plant=plant))
        print(f"  ({plant} walk: {result.outcome}, {result.reason})")
        return result.sim_time

    return run


def _measure(name: str, run: Callable[[], float], repeats: int) -> float | None:
    """Print CPU and wall time per simulated second (median, range) and the median real-time factor."""
    cpu, wall, outcome_sim = [], [], 0.0
    for _ in range(repeats):
        c0, w0 = time.process_time(), time.perf_counter()
        try:
            outcome_sim = run()
        except MeltranError as exc:
            print(f"{name:28s} not available: {exc}")
            return None
        cpu.append((time.process_time() - c0) / outcome_sim)
        wall.append((time.perf_counter() - w0) / outcome_sim)
    med_c, med_w = statistics.median(cpu), statistics.median(wall)
    print(
        f"{name:28s} {outcome_sim:5.2f} s simulated; per simulated s: CPU {med_c:.3f} s"
        f" [{min(cpu):.3f}, {max(cpu):.3f}], wall {med_w:.3f} s [{min(wall):.3f}, {max(wall):.3f}];"
        f" real-time factor (CPU) {1.0 / med_c:.1f}x, {1e3 * med_c:.0f} us CPU per 1 ms servo tick"
    )
    return 1.0 / med_c


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--profile", action="store_true", help="print the 15 costliest functions of one walk")
    args = parser.parse_args()
    default_model()  # load the URDF once, outside the timing
    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f} (1 min) at the start")
    stairs = Terrain.load(preset_path("paper_stairs"))
    _measure("plant alone (standing 2 s)", _standing(2.0), args.repeats)
    if not hasattr(plant_module, "make_plant"):
        print("the event loop does not drive a Plant yet (no plant.make_plant): walks not measured")
        return
    point = _measure("paper_stairs point_mass", _walk(stairs, "point_mass"), args.repeats)
    multi = _measure("paper_stairs multibody", _walk(stairs, "multibody"), args.repeats)
    if point and multi:
        print(f"multibody / point_mass CPU cost ratio: {point / multi:.0f}x")
    print(f"load average {os.getloadavg()[0]:.1f} (1 min) at the end")
    if args.profile:
        with cProfile.Profile() as prof:
            _walk(stairs, "multibody")()
        pstats.Stats(prof).sort_stats("tottime").print_stats(15)


if __name__ == "__main__":
    main()
