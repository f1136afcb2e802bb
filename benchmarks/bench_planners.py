"""Race the built-in planners over random staircases, and time one planner call and one whole race.

Run from the checkout: ``python benchmarks/bench_planners.py [--n 50] [--repeats 3]``.
Prints the race table (the README's), then per planner the CPU time (``time.process_time``) and wall time
of the race over ``--repeats`` repeats (median and range), and the ratio to ``paper``.
"""

from __future__ import annotations

import argparse
import statistics
import time

from meltran_viz.testing import race
from meltran_viz.walk import default_model

PLANNERS = ("paper", "longest_step", "examples.my_planner:plan")


def _timed(planner: str, n: int, seed: int) -> tuple[float, float]:
    cpu, wall = time.process_time(), time.perf_counter()
    race([planner], n=n, seed=seed)
    return time.process_time() - cpu, time.perf_counter() - wall


def _spread(values: list[float]) -> str:
    return f"median {statistics.median(values):6.2f} s (range {min(values):.2f}-{max(values):.2f})"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--n", type=int, default=50, help="random staircases")
    parser.add_argument("--seed", type=int, default=0, help="first staircase seed")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    default_model()  # load the URDF once, outside the timing
    print(f"race over {args.n} random staircases (seeds {args.seed}..{args.seed + args.n - 1}):\n")
    print(race(list(PLANNERS), n=args.n, seed=args.seed).to_markdown())
    print()
    medians: dict[str, float] = {}
    for planner in PLANNERS:
        runs = [_timed(planner, args.n, args.seed) for _ in range(args.repeats)]
        cpu, wall = [c for c, _ in runs], [w for _, w in runs]
        medians[planner] = statistics.median(cpu)
        ratio = medians[planner] / medians[PLANNERS[0]]
        print(f"{planner:26s} CPU {_spread(cpu)}  wall {_spread(wall)}  CPU ratio to paper {ratio:.2f}")


if __name__ == "__main__":
    main()
