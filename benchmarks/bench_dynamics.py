"""The cost of the full-body verdict (dynamics.judge) on top of a point-mass walk.

Run from the checkout: ``python benchmarks/bench_dynamics.py [--repeats 5]``. For each course it times, over
repeats, the point-mass walk (``simulate``) and then the verdict computed from its log (the result's lazy
``dynamics``), in CPU time (``time.process_time``) and wall time, and prints median and range, the verdict's
CPU and wall time per simulated second, the ratio verdict / walk, and the verdict's CPU per simulated second
as a share of a walk running 1,000x faster than real time (1 ms of CPU per simulated second; issue 8's aim:
at most 20 %). The verdict is computed when the result is read, so bench_walk.py does not include it.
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


def _stats(values: list[float], unit: str = "ms", scale: float = 1e3) -> str:
    return f"{statistics.median(values) * scale:7.2f} {unit} [{min(values) * scale:.2f}, {max(values) * scale:.2f}]"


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
        sim = result.sim_time  # type: ignore[attr-defined]
        per_cpu, per_wall = [c / sim for c in verdict_cpu], [w / sim for w in verdict_wall]
        print(f"{name}: {summary}")
        print(f"  walk    CPU {_stats(walk_cpu)}   wall {_stats(walk_wall)}")
        print(f"  verdict CPU {_stats(verdict_cpu)}   wall {_stats(verdict_wall)}")
        print(f"  verdict per simulated second: CPU {_stats(per_cpu)}   wall {_stats(per_wall)}")
        print(f"  verdict / walk (CPU): {_stats(ratios, '%', 100.0)}")
        print(f"  verdict / a 1,000x-real-time walk (CPU): {_stats(per_cpu, '%', 1e5)}")


if __name__ == "__main__":
    main()
