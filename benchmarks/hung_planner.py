"""What a user planner that never returns costs the rest of the process (README, "Write your own planner").

Run from the checkout, by hand: ``python benchmarks/hung_planner.py [--repeats 5]``. In one process it walks
``paper_stairs`` with the paper's planner (``--repeats`` walks), then once with a planner that spins forever
(``while True: pass``: ``simulate`` raises ``PlannerError`` after ``planner_time_limit`` and stops the planner's
thread, ``planning._Worker.stop``), then the same walks again. ``--no-stop`` leaves the planner spinning, as the
simulator did before it stopped planners (e1da6a8). It prints each batch's median and range of wall time per walk and of
the process's CPU per walk (``time.process_time``: it includes the spinning thread's), and the ratio of the
wall medians. The planner is written to a temporary module on ``sys.path``, as a user's would be.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

from meltran_viz import Terrain, WalkParams, planning
from meltran_viz.errors import PlannerError
from meltran_viz.resources import preset_path
from meltran_viz.walk import simulate

_PLANNER = "def hang(view):\n    while True:\n        pass\n"


def _walks(terrain: Terrain, repeats: int) -> tuple[list[float], list[float]]:
    """(wall s, process CPU s) of each of ``repeats`` walks with the paper's planner."""
    wall, cpu = [], []
    for _ in range(repeats):
        c, w = time.process_time(), time.perf_counter()
        simulate(terrain)
        wall.append(time.perf_counter() - w)
        cpu.append(time.process_time() - c)
    return wall, cpu


def _spread(values: list[float]) -> str:
    ms = [v * 1e3 for v in values]
    return f"{statistics.median(ms):7.1f} ms [{min(ms):.1f}, {max(ms):.1f}]"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--no-stop", action="store_true", help="leave the spinning planner running (as before)")
    args = parser.parse_args()
    if args.no_stop:
        planning._Worker.stop = lambda self, box: None  # type: ignore[method-assign]
    terrain = Terrain.load(preset_path("paper_stairs"))
    simulate(terrain)  # imports and caches warmed
    before = _walks(terrain, args.repeats)
    with tempfile.TemporaryDirectory() as folder:
        Path(folder, "hung_user_planner.py").write_text(_PLANNER)
        sys.path.insert(0, folder)
        try:
            simulate(terrain, WalkParams(planner="hung_user_planner:hang"))
            ended = "without an error (the planner returned?)"
        except PlannerError as err:
            ended = f"with: {err}"
    after = _walks(terrain, args.repeats)
    print(f"the spinning planner's walk ended {ended}")
    print(f"paper_stairs before: wall {_spread(before[0])}, process CPU {_spread(before[1])} per walk")
    print(f"paper_stairs after:  wall {_spread(after[0])}, process CPU {_spread(after[1])} per walk")
    print(f"wall after / before: {statistics.median(after[0]) / statistics.median(before[0]):.1f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
