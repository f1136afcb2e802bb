"""The recorder's own cost in the 20 m walk of ``bench_walk.py``: placing the soles, the legs' reach, the
sensor's ray casts and eqs (7)-(10), the frame columns; and what its log costs when read.

Prints, per 20 m walk, median [range] over interleaved repeats, CPU (``time.process_time``) and wall:

- in whole walks: the time inside ``Recorder.record`` less the time inside ``GroundMap.add_readings`` (the
  map and its log, which are not the recorder's), and the whole walk;
- the recorder alone: every ``record`` call of one walk replayed on its own inputs, the map and the frame
  log stubbed out (no other work in between: the steadiest figure);
- reading the log afterwards: the joint angles q of every frame (computed when read, with the swing sole's
  rows they need: also made when read), all frames as ``Frame`` objects, the RNEA torques.

It exits 1 (loudly) when the recorder alone costs more than MAX_RECORDER_MS per walk, MAX_KERNEL_MS on the
compiled kernel (it cost about 45 ms before issue 9's work on it, 23-27 ms before the rec2 round and 20-24 ms
after it, on the 2 shared cores; 5-9 ms on the kernel: the bounds catch a return to the first rounds, or a
kernel that no longer takes the walk's stretches, on a loaded machine too).

    python benchmarks/bench_recorder.py [--repeats 5]   (from the checkout root)

``--replays N`` only replays the calls N times (no figures): the difference of the instructions counted
with N and with 0 (``valgrind --tool=callgrind``), over N, is the recorder alone's, independent of the load.
"""

from __future__ import annotations

import argparse
import gc
import statistics
import sys
import time
from typing import Any

from bench_walk import PARAMS, course

from meltran_viz import native
from meltran_viz import recorder as recorder_module
from meltran_viz.frame_log import FrameLog
from meltran_viz.ground_map import GroundMap
from meltran_viz.recorder import Recorder
from meltran_viz.walk import Walker, default_model

MAX_RECORDER_MS = 30.0  # [ms] CPU of the recorder alone per 20 m walk, pure Python
MAX_KERNEL_MS = 12.0  # [ms] the same on the compiled kernel (meltran_viz/_c/recorder.c)


def _spread(values: list[float]) -> str:
    return f"{statistics.median(values):7.2f} [{min(values):.2f}, {max(values):.2f}]"


def in_walk() -> tuple[float, float, float, float, Walker]:
    """(recorder CPU, recorder wall, walk CPU, walk wall) [ms] of one walk, and the walker."""
    record, add = Recorder.record, GroundMap.add_readings
    spent = {"record": [0.0, 0.0], "map": [0.0, 0.0]}

    def timed(function: Any, key: str) -> Any:
        def run(*args: Any) -> Any:
            cpu, wall = time.process_time(), time.perf_counter()
            try:
                return function(*args)
            finally:
                spent[key][0] += time.process_time() - cpu
                spent[key][1] += time.perf_counter() - wall

        return run

    Recorder.record = timed(record, "record")  # type: ignore[method-assign]
    GroundMap.add_readings = timed(add, "map")  # type: ignore[method-assign]
    try:
        gc.collect()
        cpu, wall = time.process_time(), time.perf_counter()
        walker = Walker(course(20.0), PARAMS, seed=1)
        walker.run()
        cpu, wall = time.process_time() - cpu, time.perf_counter() - wall
    finally:
        Recorder.record, GroundMap.add_readings = record, add  # type: ignore[method-assign]
    (r_cpu, r_wall), (m_cpu, m_wall) = spent["record"], spent["map"]
    return 1e3 * (r_cpu - m_cpu), 1e3 * (r_wall - m_wall), 1e3 * cpu, 1e3 * wall, walker


def calls() -> list[tuple[Any, ...]]:
    """Every ``record`` call of one 20 m walk: (recorder, motion, phase, rows, ending)."""
    seen: list[tuple[Any, ...]] = []
    record = Recorder.record

    def spy(self: Recorder, *args: Any) -> Any:
        seen.append((self, *args))
        return record(self, *args)

    Recorder.record = spy  # type: ignore[method-assign]
    try:
        Walker(course(20.0), PARAMS, seed=1).run()
    finally:
        Recorder.record = record  # type: ignore[method-assign]
    return seen


def alone(seen: list[tuple[Any, ...]], times: int = 1, collect: bool = True) -> tuple[float, float]:
    """(CPU, wall) [ms] of replaying the calls ``times`` times, the map and the frame log stubbed out (after a
    garbage collection unless not ``collect``)."""
    saved = GroundMap.add_readings, GroundMap.add_readings_one_by_one, FrameLog.add
    GroundMap.add_readings = GroundMap.add_readings_one_by_one = lambda *_: None  # type: ignore[method-assign]
    FrameLog.add = lambda *_: None  # type: ignore[method-assign]
    try:
        if collect:
            gc.collect()
        cpu, wall = time.process_time(), time.perf_counter()
        for _ in range(times):
            for recorder, *args in seen:
                recorder.record(*args)
        return 1e3 * (time.process_time() - cpu), 1e3 * (time.perf_counter() - wall)
    finally:
        GroundMap.add_readings, GroundMap.add_readings_one_by_one, FrameLog.add = saved  # type: ignore[method-assign]


def reading(walker: Walker) -> dict[str, float]:
    """CPU [ms] of reading a fresh walk's log: its q, its frames, its torques (each after the one before)."""
    out = {}
    frames = walker.log.frames
    for name, read in (
        ("q of every frame", lambda: frames.column("q")),
        ("every Frame", lambda: list(frames)),
        ("RNEA torques", lambda: walker.log.torques()),
    ):
        cpu = time.process_time()
        read()
        out[name] = 1e3 * (time.process_time() - cpu)
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--replays", type=int, default=None, help="only replay the calls this many times, quietly")
    args = parser.parse_args()
    default_model()
    seen = calls()
    if args.replays is not None:  # for instruction counts: (with N replays - with 0) / N is one replay's
        alone(seen, args.replays, collect=False)
        return 0
    print(native.status())
    figures: dict[str, list[float]] = {}
    for _ in range(args.repeats):
        r_cpu, r_wall, w_cpu, w_wall, walker = in_walk()
        a_cpu, a_wall = alone(seen)
        read = reading(walker)
        for key, value in (
            ("in the walk: recorder (record - add_readings) CPU", r_cpu),
            ("in the walk: recorder wall", r_wall),
            ("whole walk CPU", w_cpu),
            ("whole walk wall", w_wall),
            ("recorder alone CPU", a_cpu),
            ("recorder alone wall", a_wall),
            *((f"read afterwards: {name} CPU", ms) for name, ms in read.items()),
        ):
            figures.setdefault(key, []).append(value)
    print(f"20 m course, {len(seen)} record calls; ms per walk, median [range] over {args.repeats} interleaved runs")
    for key, values in figures.items():
        print(f"  {key:52s} {_spread(values)} ms")
    worst = statistics.median(figures["recorder alone CPU"])
    bound = MAX_RECORDER_MS if getattr(recorder_module, "_K", None) is None else MAX_KERNEL_MS
    if worst > bound:
        print(f"REGRESSION: the recorder alone costs {worst:.1f} ms > {bound} ms", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
