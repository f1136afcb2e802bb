"""Real-time factor of the whole walk pipeline (sensing, maps, planner, LIPM control at 1 kHz).

Run from the checkout: ``python benchmarks/bench_walk.py`` (``--profile`` adds where the time goes).
Prints simulated seconds per wall-clock second on terrains/paper_stairs.json and on a 20 m random course.
"""

from __future__ import annotations

import argparse
import cProfile
import pstats
import time

from meltran_viz import Terrain, WalkParams, simulate
from meltran_viz.resources import preset_path
from meltran_viz.walk import default_model


def _rate(terrain: Terrain, repeats: int) -> tuple[float, str]:
    best = 0.0
    outcome = ""
    for _ in range(repeats):
        r = simulate(terrain, WalkParams(max_time=300.0), seed=1)
        best = max(best, r.sim_time / r.wall_time)
        outcome = f"{r.outcome}, {r.sim_time:.1f} s simulated, {len(r.log.footholds)} footholds"
    return best, outcome


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--profile", action="store_true", help="print the 15 costliest functions")
    args = parser.parse_args()
    default_model()  # load the URDF once, outside the timing
    courses = {
        "paper_stairs": Terrain.load(preset_path("paper_stairs")),
        "random 20 m": Terrain.random(7, length=20.0, tread=(0.26, 0.40), ditch_width=(0.02, 0.06)),
    }
    for name, terrain in courses.items():
        rate, outcome = _rate(terrain, args.repeats)
        print(f"{name:14s} real-time factor {rate:7.1f}x  ({outcome})")
    if args.profile:
        start = time.perf_counter()
        with cProfile.Profile() as prof:
            simulate(courses["random 20 m"], WalkParams(max_time=300.0), seed=1)
        print(f"profiled run: {time.perf_counter() - start:.2f} s wall")
        pstats.Stats(prof).sort_stats("tottime").print_stats(15)


if __name__ == "__main__":
    main()
