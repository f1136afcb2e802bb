"""Cost of the ground map per sample, and of whole walks per simulated second, at 10 m and 80 m (issue 9).

The map must cost O(1) amortised per 10 ms sample however long the walk: this
scans random terrains of 10 m and 80 m (steps 12-40 mm, so every step is
detected) with the hip at 0.3 m/s and, per sample, adds the reading and reads
M, the inhibited areas and a height (as a walker that snapshots M would); then
it walks ``Terrain.random(seed, length=...)`` headless. CPU time
(``time.process_time``) and wall time over ``--repeat`` runs: median and range,
and the 80 m / 10 m ratio.

    python -m benchmarks.map_scaling [--repeat 5] [--no-walks]   (from the checkout root)
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable

from meltran_viz import WalkParams, simulate
from meltran_viz.ground_map import GroundMap
from meltran_viz.sensor import UltrasonicSensor, hip_pitch_pose
from meltran_viz.terrain import Terrain

S_X, S_Y = 0.30, 0.05  # [m] sensor head from the hip
D = 0.04  # [m] eq (12) half width
Y_C = 0.25  # [m]
SPEED = 0.3  # [m/s]
PERIOD = 0.01  # [s]


def scan_run(terrain: Terrain) -> Callable[[], int]:
    """A run that maps ``terrain`` sample by sample, reading M each time; returns the sample count."""
    sensor = UltrasonicSensor(terrain)
    n = int((terrain.x_end - S_X - terrain.start) / (SPEED * PERIOD))
    hips = [
        (terrain.start + SPEED * PERIOD * k, (terrain.height_at(terrain.start + SPEED * PERIOD * k) or 0.0) + Y_C)
        for k in range(n)
    ]
    readings = [sensor.read(hip_pitch_pose(h, 0.0, S_X, S_Y)) for h in hips]

    def run() -> int:
        gmap = GroundMap(D, 0.002, (terrain.start - D, terrain.start + S_X, 0.0), margin=0.01)
        version = -1
        for k, ((x_h, z_h), y) in enumerate(zip(hips, readings, strict=True)):
            gmap.add_reading(k * PERIOD, (terrain.start, 0.0), (x_h - terrain.start, z_h), y, 0.0, S_X, S_Y)
            if gmap.version != version:
                version = gmap.version
                gmap.landing_area_map()
                gmap.inhibited()
            gmap.height_at(x_h + 0.1)
        return n

    return run


def measure(run: Callable[[], float], repeat: int) -> tuple[list[float], list[float]]:
    """CPU and wall seconds per unit of what ``run`` returns, over ``repeat`` runs."""
    cpu, wall = [], []
    for _ in range(repeat):
        c0, w0 = time.process_time(), time.perf_counter()
        units = run()
        cpu.append((time.process_time() - c0) / units)
        wall.append((time.perf_counter() - w0) / units)
    return cpu, wall


def show(label: str, unit: str, scale: float, values: tuple[list[float], list[float]]) -> float:
    cpu, wall = values

    def text(xs: list[float]) -> str:
        return f"{statistics.median(xs) * scale:8.2f} {unit} ({min(xs) * scale:.2f}-{max(xs) * scale:.2f})"

    print(f"  {label:28s} CPU {text(cpu)}, wall {text(wall)}")
    return statistics.median(cpu)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5, help="runs per measurement")
    parser.add_argument("--no-walks", action="store_true", help="only the map, not whole walks")
    args = parser.parse_args()
    short, long = (Terrain.random(3, length=x, step=(0.012, 0.04)) for x in (10.0, 80.0))
    print("ground map: add_reading + M + inhibited + height_at, per sample")
    a = show("10 m", "us", 1e6, measure(scan_run(short), args.repeat))
    b = show("80 m", "us", 1e6, measure(scan_run(long), args.repeat))
    print(f"  ratio 80 m / 10 m: {b / a:.2f}")
    if args.no_walks:
        return
    print("whole walks (simulate), per simulated second")
    params = WalkParams(max_time=600.0)

    def walk(terrain: Terrain) -> Callable[[], float]:
        return lambda: simulate(terrain, params, seed=3).sim_time

    courses = [Terrain.random(5, length=x, tread=(0.28, 0.42), ditch_probability=0.0) for x in (10.0, 80.0)]
    a, b = (
        show(f"{x:g} m ({simulate(t, params, seed=3).outcome})", "ms", 1e3, measure(walk(t), args.repeat))
        for x, t in zip((10, 80), courses, strict=True)
    )
    print(f"  ratio 80 m / 10 m: {b / a:.2f}")


if __name__ == "__main__":
    main()
