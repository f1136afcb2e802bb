"""How long expanding a large study spec takes (parse_spec: checks, grid, job keys), before any walk.

Run from the checkout: ``python benchmarks/bench_spec.py [--seeds 100] [--values 1000] [--repeats 3]``.
The spec is one preset x a parameter axis of VALUES values x SEEDS seeds (SEEDS x VALUES walks). Prints the
CPU time (``time.process_time``) and wall time of parse_spec over the repeats, median and range, and per
walk. To compare two trees, run it with each on PYTHONPATH and divide the medians.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from meltran_viz.study import parse_spec


def _doc(seeds: int, values: int) -> dict:
    return {
        "format": "meltran-study/1",
        "name": "bench_spec",
        "seeds": {"from": 0, "count": seeds},
        "terrains": {"presets": ["flat"]},
        "params": {"sensor_noise": {"from": 0.0, "to": 0.002, "count": values}},
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=100)
    parser.add_argument("--values", type=int, default=1000)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    cpu, wall = [], []
    for _ in range(args.repeats):
        c0, w0 = time.process_time(), time.perf_counter()
        spec = parse_spec(_doc(args.seeds, args.values), "<benchmark>", Path.cwd())
        cpu.append(time.process_time() - c0)
        wall.append(time.perf_counter() - w0)
    n = len(spec.jobs)
    for label, xs in (("CPU", cpu), ("wall", wall)):
        med = statistics.median(xs)
        print(
            f"parse_spec, {n} walks: {label} median {med:.3f} s (range {min(xs):.3f}-{max(xs):.3f}),"
            f" {med / n * 1e6:.1f} us per walk"
        )


if __name__ == "__main__":
    main()
