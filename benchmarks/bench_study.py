"""What Dask costs a study, and what a second worker buys.

Run from the checkout: ``python benchmarks/bench_study.py [--walks 60] [--repeats 3]``.

1. Scheduler overhead: tasks per second through a LocalCluster when each task is
   a batch of walks that do nothing (so only Dask's cost is left), against the
   time one real walk takes (CPU, in-process).
2. Speedup: the same study of real walks (random staircases) on 1 and on 2
   worker processes, wall time, median and range over repeats.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from meltran_viz.study import parse_spec, run_study
from meltran_viz.study.walks import simulate_job


def _no_walk(job):
    return {"outcome": "goal", "reason": "benchmark: no walk", "params": {}}


def _spec(walks: int, name: str):
    doc = {
        "format": "meltran-study/1",
        "name": name,
        "terrains": {"random": {"seeds": {"from": 0, "count": walks}, "length": 3.0}},
    }
    return parse_spec(doc, "<benchmark>", Path.cwd())


def _spread(values: list[float]) -> str:
    return f"median {statistics.median(values):.3f} (range {min(values):.3f}-{max(values):.3f})"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--walks", type=int, default=60, help="walks in the speedup study")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()

    spec = _spec(args.walks, "bench")
    cpu = []
    for job in spec.jobs[:10]:
        start = time.process_time()
        simulate_job(job)
        cpu.append(time.process_time() - start)
    walk_ms = 1000 * statistics.median(cpu)
    print(f"one walk (3 m random staircase, in-process): CPU {_spread([1000 * c for c in cpu])} ms")

    empty = _spec(2000, "bench_empty")
    rates = []
    for _ in range(args.repeats):
        with tempfile.TemporaryDirectory() as tmp:
            start = time.perf_counter()
            run = run_study(empty, Path(tmp), workers=2, walk=_no_walk, progress=False, figures=False)
            rates.append(run.ran / (time.perf_counter() - start))
    print(f"scheduler, 2000 empty walks in batches on 2 workers: walks/s {_spread(rates)} (cluster start included)")
    per_walk_ms = 1000 / statistics.median(rates)
    print(f"  -> Dask and the tables cost {per_walk_ms:.2f} ms per walk = {per_walk_ms / walk_ms:.1%} of a walk")

    walls: dict[int, list[float]] = {1: [], 2: []}
    for _ in range(args.repeats):
        for workers in (1, 2):
            with tempfile.TemporaryDirectory() as tmp:
                start = time.perf_counter()
                run_study(spec, Path(tmp), workers=workers, progress=False, figures=False)
                walls[workers].append(time.perf_counter() - start)
    for workers, values in walls.items():
        print(f"{args.walks} real walks on {workers} worker(s): wall {_spread(values)} s")
    speedups = [a / b for a, b in zip(walls[1], walls[2], strict=True)]
    print(f"speedup 1 -> 2 workers: {_spread(speedups)}x")


if __name__ == "__main__":
    main()
