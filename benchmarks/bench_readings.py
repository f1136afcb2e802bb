"""The sensing path alone: a walk's ray casts, and its readings into the ground map and the map log.

Records the readings of the 20 m course of ``bench_walk.py`` (each stretch's batch, as the recorder hands
them over) and the sensor poses they were read from, then replays them: the ray casts of every stretch
(``UltrasonicSensor.read_many``), and the readings into a fresh ``GroundMap`` and ``MapLog`` once one
reading at a time (``add_echo``/``add_no_echo`` and ``MapLog.reading``, the reference walker's path) and
once per batch (``GroundMap.add_readings``). Prints CPU (``time.process_time``) and wall time per walk and
per reading, median [range] over interleaved repeats, the ratio, and how many readings went in runs; exits 1
if the two replays leave different maps or logs.

With ``--in-walk`` it also times the pieces inside whole 20 m walks (process_time around each entry point,
inclusive): ``Recorder._sense`` (poses, ray casts, eqs 7-10, maps, map log), ``UltrasonicSensor.read_many``,
``UltrasonicSensor.read_down`` (an upright body's ray casts, straight down), ``GroundMap.add_readings`` and
of it the readings taken alone (``GroundMap._add_alone``), with their calls, median [range] over the repeats.
(An upright body's readings, read by ``read_down``, are replayed by ``read_many`` from the poses they stand
for.)

    python benchmarks/bench_readings.py [--repeats 5] [--in-walk]   (from the checkout root)
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import statistics
import sys
import time
from collections.abc import Sequence
from typing import Any

import numpy as np
from bench_walk import PARAMS, _timed, _wrapper_cost, course

from meltran_viz import native
from meltran_viz.ground_map import GroundMap, ReadingObserver, Run
from meltran_viz.log import WalkLog
from meltran_viz.map_log import MapLog
from meltran_viz.sensor import UltrasonicSensor
from meltran_viz.walk import Walker, default_model

Batch = tuple[list[float], list[float], list[float]]


def record() -> tuple[tuple[Any, ...], list[Batch], list[tuple[np.ndarray, np.ndarray]], UltrasonicSensor]:
    """(the map's arguments, every batch of readings (t [s], x [m], z [m]; NaN: no echo), every stretch's
    sensor poses (origins, beam directions (n, 2)), the sensor) of the 20 m walk."""
    batches: list[Batch] = []
    poses: list[tuple[np.ndarray, np.ndarray]] = []
    original = GroundMap.add_readings
    read_many, read_down = UltrasonicSensor.read_many, UltrasonicSensor.read_down

    def seen(self: UltrasonicSensor, origins: np.ndarray, downs: np.ndarray, box: Any = None) -> np.ndarray:
        poses.append((origins.copy(), downs if downs.strides[0] == 0 else downs.copy()))  # (one beam: read-only)
        return read_many(self, origins, downs, box)

    def seen_down(self: UltrasonicSensor, hip: np.ndarray, head: Any, box: Any) -> np.ndarray | None:
        y = read_down(self, hip, head, box)  # (an upright body's beams, straight down; None: read_many reads)
        if y is not None:
            poses.append((hip + (head or (0.0, 0.0)), np.broadcast_to(np.array((0.0, -1.0)), (len(hip), 2))))
        return y

    def spy(
        self: GroundMap, ts: Sequence[float], xs: Sequence[float], zs: Sequence[float], obs: ReadingObserver | None
    ) -> None:
        batches.append((list(ts), list(xs), list(zs)))
        original(self, ts, xs, zs, obs)

    GroundMap.add_readings = spy  # type: ignore[method-assign]
    UltrasonicSensor.read_many = seen  # type: ignore[method-assign]
    UltrasonicSensor.read_down = seen_down  # type: ignore[method-assign]
    try:
        walker = Walker(course(20.0), PARAMS, seed=1)
        walker.run()
    finally:
        GroundMap.add_readings = original  # type: ignore[method-assign]
        UltrasonicSensor.read_many, UltrasonicSensor.read_down = read_many, read_down  # type: ignore[method-assign]
    g = walker.map
    return (g.d, g.step_threshold, g.known, g.max_gap, g.margin), batches, poses, UltrasonicSensor(course(20.0))


def replay(args: tuple[Any, ...], batches: list[Batch], batched: bool) -> tuple[GroundMap, WalkLog, int]:
    """Feed the batches to a fresh map and log (M read after each, as the planner does); readings in runs."""
    d, threshold, known, max_gap, margin = args
    gmap = GroundMap(d, threshold, known, max_gap=max_gap, margin=margin)
    log = WalkLog()
    maps = MapLog(log, gmap)
    taken = [0]
    if batched:
        run = maps.run

        def counted(r: Run) -> None:
            taken[0] += len(r.t)
            run(r)

        maps.run = counted  # type: ignore[method-assign]
    for ts, xs, zs in batches:
        if batched:
            gmap.add_readings(ts, xs, zs, maps)
        else:
            gmap.add_readings_one_by_one(ts, xs, zs, maps)
        gmap.landing_area_map()
    return gmap, log, taken[0]


def _state(gmap: GroundMap, log: WalkLog) -> tuple[Any, ...]:
    return (
        [m.astuple() for m in log.maps],
        [dataclasses.astuple(s) for s in gmap.profile],
        gmap.landing_area_map(),
        gmap.inhibited(),
        gmap.scanned(),
        gmap.detections,
    )


def in_walk(repeats: int) -> None:
    """Print the CPU [ms] inside ``Recorder._sense``, ``read_many``, ``read_down`` (an upright body's readings),
    ``add_readings`` and, of those, the readings taken alone (``GroundMap._add_alone``: ``add_echo`` /
    ``add_no_echo`` and the map log's ``reading``) per 20 m walk, with their calls; the timing wrappers' own
    cost (``bench_walk._wrapper_cost``) taken out."""
    from meltran_viz.recorder import Recorder

    spent: dict[str, float] = {}
    calls: dict[str, int] = {}
    pieces = [
        (Recorder, "_sense"),
        (UltrasonicSensor, "read_many"),
        (UltrasonicSensor, "read_down"),
        (GroundMap, "add_readings"),
        (GroundMap, "_add_alone"),
    ]
    saved = [(owner, name, owner.__dict__[name]) for owner, name in pieces]
    inside = {  # the wrapped pieces each one calls: their wrappers' whole cost lies inside its timing
        "Recorder._sense": (
            "UltrasonicSensor.read_many",
            "UltrasonicSensor.read_down",
            "GroundMap.add_readings",
            "GroundMap._add_alone",
        ),
        "GroundMap.add_readings": ("GroundMap._add_alone",),
    }
    overhead = _wrapper_cost()
    for owner, name, function in saved:
        setattr(owner, name, _timed(function, f"{owner.__name__}.{name}", spent, calls))
    totals: dict[str, list[float]] = {}
    try:
        for _ in range(repeats):
            spent.clear()
            calls.clear()
            cpu = time.process_time()
            Walker(course(20.0), PARAMS, seed=1).run()
            spent["whole walk"] = time.process_time() - cpu - overhead * sum(calls.values())
            for label in calls:  # its own timer's half, and the whole cost of every wrapped call inside it
                nested = sum(calls.get(k, 0) for k in inside.get(label, ()))
                spent[label] -= overhead * (0.5 * calls[label] + nested)
            for label, value in spent.items():
                totals.setdefault(label, []).append(value)
    finally:
        for owner, name, function in saved:
            setattr(owner, name, function)
    for label, values in totals.items():
        count = f"  ({calls[label]} calls)" if label in calls else ""
        print(f"  in the walk: {label:30s} {_spread(values, 1e3)} ms CPU{count}")


def _spread(values: list[float], scale: float) -> str:
    v = [x * scale for x in values]
    return f"{statistics.median(v):.2f} [{min(v):.2f}, {max(v):.2f}]"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--in-walk", action="store_true", help="also time the pieces inside whole walks")
    args = parser.parse_args()
    print(f"{native.status()}; load average {os.getloadavg()[0]:.1f} at the start")  # (MELTRAN_NATIVE=0: Python)
    default_model()
    map_args, batches, poses, sensor = record()
    n = sum(len(b[0]) for b in batches)
    times: dict[bool, tuple[list[float], list[float]]] = {False: ([], []), True: ([], [])}
    casts: tuple[list[float], list[float]] = ([], [])
    for _ in range(args.repeats):
        for batched in (False, True):
            cpu, wall = time.process_time(), time.perf_counter()
            replay(map_args, batches, batched)
            times[batched][0].append(time.process_time() - cpu)
            times[batched][1].append(time.perf_counter() - wall)
        cpu, wall = time.process_time(), time.perf_counter()
        for origins, downs in poses:
            sensor.read_many(origins, downs)
        casts[0].append(time.process_time() - cpu)
        casts[1].append(time.perf_counter() - wall)
    one, one_log, _ = replay(map_args, batches, False)
    many, many_log, taken = replay(map_args, batches, True)
    print(f"20 m course: {n} readings in {len(batches)} batches; {taken} ({100 * taken / n:.0f} %) went in runs")
    print(
        f"ray casts   CPU {_spread(casts[0], 1e3)} ms ({_spread(casts[0], 1e6 / n)} us a reading),"
        f" wall {_spread(casts[1], 1e3)} ms  (read_many, {len(poses)} stretches)"
    )
    for batched, name in ((False, "one by one"), (True, "batched")):
        cpu, wall = times[batched]
        print(
            f"{name:11s} CPU {_spread(cpu, 1e3)} ms ({_spread(cpu, 1e6 / n)} us a reading),"
            f" wall {_spread(wall, 1e3)} ms  (median [range] over {args.repeats})"
        )
    print(f"CPU one by one / batched: {statistics.median(times[False][0]) / statistics.median(times[True][0]):.2f}")
    if args.in_walk:
        in_walk(args.repeats)
    if _state(one, one_log) != _state(many, many_log):
        print("REGRESSION: the batched readings left a different map or log", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
