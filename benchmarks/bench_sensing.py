"""Sensing: ultrasonic readings per second and ground-map updates per second (§5).

A walk reads the sensor every 10 ms and feeds the ground map with each reading,
so both must be far cheaper than 10 ms. This times, along a hip path over the
paper's stairs (and over a long random terrain, where bisection matters):

- ``UltrasonicSensor.read`` with noise and dropout off and on;
- ``GroundMap.add_reading`` alone (eqs 7-11, coverage and eq 12);
- ``add_reading`` followed by ``landing_area_map()``, as a walker that snapshots M every sample.

    python -m benchmarks.bench_sensing [--repeat 5]   (from the checkout root)
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

from meltran_viz.ground_map import GroundMap
from meltran_viz.resources import preset_path
from meltran_viz.robot import SensorPose
from meltran_viz.sensor import SensorParams, UltrasonicSensor, hip_pitch_pose
from meltran_viz.terrain import Terrain

S_X, S_Y = 0.30, 0.05  # [m] sensor head from the hip
D = 0.04  # [m] eq (12) half width
THRESHOLD = 0.004  # [m] eq (11) threshold
Y_C = 0.25  # [m] hip height
SPEED = 0.3  # [m/s] hip speed
PERIOD = 0.01  # [s] sensor period


def hip_path(terrain: Terrain) -> list[tuple[float, float]]:
    """Hip (x, z) [m] every 10 ms at 0.3 m/s from the start until the head passes the end."""
    n = int((terrain.x_end - S_X - terrain.start) / (SPEED * PERIOD))
    return [(terrain.start + SPEED * PERIOD * k, Y_C) for k in range(n)]


def best_rate(run: Callable[[], int], repeat: int) -> float:
    """The best of ``repeat`` runs, in operations per second."""
    rates = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        count = run()
        rates.append(count / (time.perf_counter() - t0))
    return max(rates)


def bench(terrain: Terrain, repeat: int) -> None:
    path = hip_path(terrain)
    poses: list[SensorPose] = [hip_pitch_pose(hip, 0.005, S_X, S_Y) for hip in path]
    clean = UltrasonicSensor(terrain)
    faulty = UltrasonicSensor(terrain, SensorParams(noise=0.0005, dropout=0.02))
    readings = [clean.read(p) for p in poses]

    def reads(sensor: UltrasonicSensor) -> Callable[[], int]:
        def run() -> int:
            for pose in poses:
                sensor.read(pose)
            return len(poses)

        return run

    def updates(with_map: bool) -> Callable[[], int]:
        def run() -> int:
            gmap = GroundMap(D, THRESHOLD, (terrain.start - D, terrain.start + S_X, 0.0))
            foothold = (terrain.start, 0.0)
            for k, ((x_h, z_h), y) in enumerate(zip(path, readings, strict=True)):
                gmap.add_reading(k * PERIOD, foothold, (x_h - foothold[0], z_h), y, 0.005, S_X, S_Y)
                if with_map:
                    gmap.landing_area_map()
            return len(path)

        return run

    print(f"{terrain.name}: {len(poses)} samples, {len(terrain.segments)} segments")
    print(f"  sensor reads/s, clean            {best_rate(reads(clean), repeat):12,.0f}")
    print(f"  sensor reads/s, noise + dropout  {best_rate(reads(faulty), repeat):12,.0f}")
    print(f"  map add_reading/s                {best_rate(updates(False), repeat):12,.0f}")
    print(f"  map add_reading + M/s            {best_rate(updates(True), repeat):12,.0f}")
    print(f"  (real time needs {1 / PERIOD:,.0f}/s)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5, help="runs per measurement; the best is shown")
    args = parser.parse_args()
    bench(Terrain.load(preset_path("paper_stairs")), args.repeat)
    bench(Terrain.random(1, length=30.0, step=(0.012, 0.04)), args.repeat)


if __name__ == "__main__":
    main()
