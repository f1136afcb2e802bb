"""The map's batch path alone: what each of its pieces costs per 20 m walk, and how often each runs.

Records the readings of the 20 m course of ``bench_walk.py`` as the recorder hands them over (one batch a
stretch, ``bench_readings.record``), then replays them into a fresh ``GroundMap`` and ``MapLog`` (M read after
each batch, as the planner does), ``--repeats`` times, timing (``time.process_time``, inclusive) each entry
point of the batch path: ``map_batch.run_end`` (which readings may go at once), ``map_batch.take_run`` (taking
them in), ``MapLog.can_run`` + ``MapLog.run`` (their snapshots), and for reference the readings that go one by
one (``GroundMap._add_alone``, the map log's ``reading`` with them). Prints CPU median [range] per walk, the
counts per walk (calls, runs, readings in runs, snapshots made when read), and exits 1 if the batched map or
log differ from the readings one by one.

    python benchmarks/bench_map_batch.py [--repeats 5]   (from the checkout root)
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from collections.abc import Callable
from typing import Any

from bench_readings import _state, record, replay

from meltran_viz import map_batch, native
from meltran_viz.ground_map import GroundMap
from meltran_viz.map_log import MapLog
from meltran_viz.walk import default_model

PIECES: list[tuple[Any, str, str]] = [
    (map_batch, "run_end", "run_end"),
    (map_batch, "take_run", "take_run"),
    (MapLog, "can_run", "MapLog.can_run + run"),
    (MapLog, "run", "MapLog.can_run + run"),
    (GroundMap, "_add_alone", "readings alone (_add_alone)"),
]


def _timed(function: Callable[..., Any], label: str, spent: dict[str, float], calls: dict[str, int]) -> Any:
    def timed(*args: Any) -> Any:
        cpu = time.process_time()
        try:
            return function(*args)
        finally:
            spent[label] = spent.get(label, 0.0) + time.process_time() - cpu
            calls[f"{function.__name__} calls"] = calls.get(f"{function.__name__} calls", 0) + 1

    return timed


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    print(f"{native.status()}; load average {os.getloadavg()[0]:.1f} at the start")  # (MELTRAN_NATIVE=0: Python)
    default_model()
    map_args, batches, _, _ = record()
    n = sum(len(b[0]) for b in batches)
    spent: dict[str, float] = {}
    calls: dict[str, int] = {}
    totals: dict[str, list[float]] = {}
    saved = [(owner, name, getattr(owner, name)) for owner, name, _ in PIECES]
    for (owner, name, function), (_, _, label) in zip(saved, PIECES, strict=True):
        setattr(owner, name, _timed(function, label, spent, calls))
    try:
        for _ in range(args.repeats):
            spent.clear()
            calls.clear()
            cpu = time.process_time()
            _, log, taken = replay(map_args, batches, True)
            spent["whole replay"] = time.process_time() - cpu
            for label, value in spent.items():
                totals.setdefault(label, []).append(value)
    finally:
        for owner, name, function in saved:
            setattr(owner, name, function)
    records = sum(1 for chunk in log.maps._chunks for s in chunk if not hasattr(s, "t"))
    print(f"20 m course: {n} readings in {len(batches)} batches, {taken} in runs; {len(log.maps)} snapshots")
    print("per walk: " + ", ".join(f"{v} {k}" for k, v in sorted(calls.items())) + f", {records} snapshots unread")
    for label, values in totals.items():
        v = [x * 1e3 for x in values]
        print(f"  {label:30s} CPU {statistics.median(v):6.2f} [{min(v):.2f}, {max(v):.2f}] ms a walk")
    print(f"(median [range] over {args.repeats} replays, inclusive, timers' own cost in; shared machine: compare A/B)")
    one, one_log, _ = replay(map_args, batches, False)
    many, many_log, _ = replay(map_args, batches, True)
    if _state(one, one_log) != _state(many, many_log):
        print("REGRESSION: the batched readings left a different map or log", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
