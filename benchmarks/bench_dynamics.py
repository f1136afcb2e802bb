"""The cost of the full-body verdict (dynamics.judge) on top of a point-mass walk.

Run from the checkout: ``python benchmarks/bench_dynamics.py [--repeats 5]``. For each course it times, over
repeats, the point-mass walk (``simulate``) and then the verdict computed from its log (the result's lazy
``dynamics``), in CPU time (``time.process_time``) and wall time, and prints median, range and the ratio
verdict / walk. The verdict is computed when the result is read, so the walk's own speed benchmark
(bench_walk.py) does not include it.
"""

from __future__ import annotations

import argparse
import statistics
import time

from meltran_viz import Terrain, WalkParams, simulate
from meltran_viz.dynamics import judge
from meltran_viz.resources import preset_path
from meltran_viz.walk import default_model


def _timed(run: object) -> tuple[float, float, object]:
    cpu, wall = time.process_time(), time.perf_counter()
    value = run()  # type: ignore[operator]
    return time.process_time() - cpu, time.perf_counter() - wall, value


def _stats(values: list[float]) -> str:
    return f"{statistics.median(values) * 1e3:7.1f} ms [{min(values) * 1e3:.1f}, {max(values) * 1e3:.1f}]"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    model = default_model()  # load the URDF once, outside the timing
    courses = {
        "paper_stairs": Terrain.load(preset_path("paper_stairs")),
        "flat": Terrain.load(preset_path("flat")),
        "random 20 m": Terrain.random(7, length=20.0, tread=(0.26, 0.40), ditch_width=(0.02, 0.06)),
    }
    params = WalkParams(max_time=300.0)
    for name, terrain in courses.items():
        walk_cpu, walk_wall, verdict_cpu, verdict_wall = [], [], [], []
        summary = ""
        for _ in range(args.repeats):
            c, w, result = _timed(lambda terrain=terrain: simulate(terrain, params, seed=1))
            walk_cpu.append(c)
            walk_wall.append(w)
            c, w, verdict = _timed(lambda r=result: judge(r.log, r.params, model, r.truth))  # type: ignore[attr-defined]
            verdict_cpu.append(c)
            verdict_wall.append(w)
            summary = f"{result.sim_time:.1f} s simulated, {len(verdict.t)} ticks, {verdict.summary()}"  # type: ignore[attr-defined]
        ratios = [v / w for v, w in zip(verdict_cpu, walk_cpu, strict=True)]
        print(f"{name}: {summary}")
        print(f"  walk    CPU {_stats(walk_cpu)}   wall {_stats(walk_wall)}")
        print(f"  verdict CPU {_stats(verdict_cpu)}   wall {_stats(verdict_wall)}")
        print(
            f"  verdict / walk (CPU): median {statistics.median(ratios) * 100:.0f} %"
            f" [{min(ratios) * 100:.0f}, {max(ratios) * 100:.0f}]"
        )


if __name__ == "__main__":
    main()
