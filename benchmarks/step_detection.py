"""False and missed step detections per metre under range noise (issue 12, §5 eq 11).

The hip moves at 0.3 m/s (3 mm between samples) over random staircases
(steps 5-40 mm) and the map's detections are compared with the true edges:
a *false* detection brackets no true step within 5 mm, a *missed* step is a
true step of 5 mm or more, scanned on both sides, that no inhibited area (confirmed
or pending) covers. Eq (11) alone (every
sample it flags, as the paper's rule would inhibit) is shown beside the
judged detections the map keeps.

    python -m benchmarks.step_detection [--terrains 20]   (from the checkout root)
"""

from __future__ import annotations

import argparse
import time

from meltran_viz.ground_map import GroundMap
from meltran_viz.sensor import SensorParams, UltrasonicSensor, hip_pitch_pose
from meltran_viz.terrain import Terrain

S_X, S_Y = 0.30, 0.05  # [m] sensor head from the hip (the URDF's)
D = 0.04  # [m] eq (12) half width
THRESHOLD = 0.002  # [m] eq (11) threshold (WalkParams default)
Y_C = 0.25  # [m] hip height above the ground under it
SPEED = 0.3  # [m/s]
PERIOD = 0.01  # [s]
NEAR = 0.005  # [m] a detection within this of a true step brackets it
BEAM = 0.002  # [m] a step is seen when the ground this far either side of it was scanned (beam radius + 1 mm)


def scan(ground: Terrain, noise: float, dropout: float, seed: int) -> GroundMap:
    """Scan ``ground`` once from the start to its end, the hip Y_C above the ground under it."""
    sensor = UltrasonicSensor(ground, SensorParams(noise=noise, dropout=dropout), seed)
    gmap = GroundMap(D, THRESHOLD, (ground.start - D, ground.start + S_X, 0.0), margin=0.01)
    z_ground = 0.0
    for k in range(int((ground.x_end - S_X - ground.start) / (SPEED * PERIOD))):
        x_h = ground.start + SPEED * PERIOD * k
        under = ground.height_at(x_h)
        z_ground = under if under is not None else z_ground
        y = sensor.read(hip_pitch_pose((x_h, z_ground + Y_C), 0.0, S_X, S_Y))
        gmap.add_reading(k * PERIOD, (ground.start, 0.0), (x_h - ground.start, z_ground + Y_C), y, 0.0, S_X, S_Y)
    return gmap


def count(ground: Terrain, gmap: GroundMap) -> tuple[int, list[float], int, float, int]:
    """(false judged detections, heights [m] of the missed steps >= 5 mm, false eq-11 flags, metres scanned,
    steps >= 5 mm seen)."""
    steps = [e for e in ground.edges() if e.kind == "step"]
    real = [e.x for e in steps]
    rise = {e.x: abs((e.z_right or 0.0) - (e.z_left or 0.0)) for e in steps}
    big = [x for x in real if rise[x] >= 0.005]

    def near(lo: float, hi: float, xs: list[float]) -> bool:
        return any(lo - NEAR <= x <= hi + NEAR for x in xs)

    false = sum(not near(lo, hi, real) for lo, hi in gmap.detections)
    inhibited = gmap.inhibited()  # confirmed and still-pending steps: what the planner avoids
    scanned = gmap.scanned()
    seen = [x for x in big if x < ground.x_end - S_X and scanned.contains(x - BEAM) and scanned.contains(x + BEAM)]
    missed = [rise[x] for x in seen if not inhibited.contains(x)]
    flags = sum(s.step and not near(s.x - 0.012, s.x, real) for s in gmap.profile)
    return false, missed, flags, ground.x_end - ground.start, len(seen)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--terrains", type=int, default=20, help="random staircases per noise level")
    args = parser.parse_args()
    wall, cpu = time.perf_counter(), time.process_time()
    print(
        "| range noise | dropout | eq (11) false flags / m | judged false detections / m "
        "| missed steps >= 5 mm (of those seen) | heights missed [mm] |"
    )
    print("|---|---|---|---|---|---|")
    for noise, dropout in ((0.0, 0.0), (0.001, 0.0), (0.0015, 0.0), (0.002, 0.0), (0.002, 0.2)):
        false, flags, metres, seen, missed = 0, 0, 0.0, 0, []
        for seed in range(args.terrains):
            ground = Terrain.random(seed, length=4.0)
            f, m, fl, mt, sn = count(ground, scan(ground, noise, dropout, seed))
            false, flags, metres, seen, missed = false + f, flags + fl, metres + mt, seen + sn, missed + m
        heights = ", ".join(f"{h * 1000:.2f}" for h in sorted(missed)) or "-"
        print(
            f"| {noise * 1000:g} mm | {dropout:.0%} | {flags / metres:.2f} | {false / metres:.3f} "
            f"| {len(missed)} ({seen}) | {heights} |"
        )
    print(
        f"\n{args.terrains} staircases of 4 m per row: wall {time.perf_counter() - wall:.1f} s, "
        f"CPU {time.process_time() - cpu:.1f} s"
    )


if __name__ == "__main__":
    main()
