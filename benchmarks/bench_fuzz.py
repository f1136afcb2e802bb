"""The fuzz tests at full strength: 10,000 examples each (terrain files, command lines, GUI values, study
specs, planners' answers).

Run from the checkout: ``python benchmarks/bench_fuzz.py`` (``--examples N`` for another budget,
``--only terrain cli gui study planner`` to pick). Each fuzz module of ``tests/`` runs in its own pytest process
with ``MELTRAN_FUZZ_EXAMPLES=N`` (the GUI test draws a third of that: each example waits for the
tab's session); prints, per module, pass/fail, CPU time (``time.process_time`` of the child) and
wall time, and examples per wall second.
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MODULES = {
    "terrain": "tests/test_fuzz_terrain.py",
    "cli": "tests/test_fuzz_cli.py",
    "gui": "tests/test_fuzz_gui.py",
    "study": "tests/test_fuzz_study.py",  # study specs
    "planner": "tests/test_fuzz_planner.py",  # what a planner of one's own returns
}


def _child_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def run(module: str, examples: int) -> tuple[bool, float, float, str]:
    """(passed, CPU [s], wall [s], last line of pytest's output) of one fuzz module."""
    env = {**os.environ, "MELTRAN_FUZZ_EXAMPLES": str(examples), "PYTHONPATH": str(ROOT)}
    cpu, wall = _child_cpu(), time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-m", "pytest", MODULES[module], "-q", "-x", "-p", "no:cacheprovider", "-k", "fuzzed"],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
    )
    tail = (done.stdout.strip().splitlines() or [""])[-1]
    return done.returncode == 0, _child_cpu() - cpu, time.perf_counter() - wall, tail


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--examples", type=int, default=10_000)
    parser.add_argument("--only", nargs="*", choices=list(MODULES), default=list(MODULES))
    args = parser.parse_args()
    print(f"fuzz profile: {args.examples} examples per test (GUI: {max(args.examples // 3, 10)})")
    print(f"{'module':8} {'result':6} {'CPU [s]':>9} {'wall [s]':>9} {'examples/s':>11}  pytest")
    for module in args.only:
        passed, cpu, wall, tail = run(module, args.examples)
        drawn = max(args.examples // 3, 10) if module == "gui" else args.examples
        print(f"{module:8} {'pass' if passed else 'FAIL':6} {cpu:9.1f} {wall:9.1f} {drawn / wall:11.1f}  {tail}")


if __name__ == "__main__":
    main()
