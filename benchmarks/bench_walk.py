"""Speed of the whole headless walk (sensing, maps, planner, LIPM control at 1 kHz, the full log).

Run from the checkout, by hand: ``python benchmarks/bench_walk.py`` (``--profile`` adds where the time goes,
``--repeats N`` changes the number of interleaved runs). Prints, for the point-mass plant:

- the real-time factor (simulated seconds per CPU second, ``time.process_time``, and per wall second),
  median and range over the repeats, on terrains/paper_stairs.json, a 20 m and a 100 m random course;
- the cost per simulated second on a 10 m and an 80 m course and their ratio (linear time: ratio ~ 1);
- the peak memory the log of each course needs (tracemalloc) per simulated second;
- the cost of one browser checkpoint (a copy of the walker) early and late in the 80 m walk;
- ``meltran-viz walk paper_stairs --out FILE`` as a whole process (imports included), CPU and wall;
- with ``--parts``: the CPU of each piece of the 20 m walk (the plant, sensing and the log, the swing paths,
  the planner, and the event loop with its decisions: the rest), per walk, median over the repeats, and each
  piece's share of the walk's budget at MIN_RATE x real time; the timing wrappers' own cost (calibrated,
  ``_wrapper_cost``) is taken out of the pieces and printed; ``--only-parts`` prints only these.

Every course must be walked to its goal (a course the robot stops on early measures nothing). It exits 1
(loudly) when a figure misses its threshold, the issue's targets: 20 m below MIN_RATE x real time, 100 m
above MAX_100M_CPU s, the 80 m / 10 m cost ratio above MAX_RATIO, memory per simulated second growing by more
than MAX_RATIO, the CLI above MAX_CLI_CPU s, or a walk that does not reach its goal.
"""

from __future__ import annotations

import argparse
import copy
import cProfile
import functools
import gc
import os
import pstats
import resource
import statistics
import subprocess
import sys
import tempfile
import time
import tracemalloc
from typing import Any

from meltran_viz import Terrain, WalkParams, native
from meltran_viz.resources import preset_path
from meltran_viz.walk import Walker, default_model

MIN_RATE = 1000.0  # [-] the 20 m course must run at least this many times real time (CPU)
MAX_100M_CPU = 3.0  # [s] CPU for the 100 m course
MAX_RATIO = 1.2  # [-] cost (and memory) per simulated second at 80 m over 10 m
MAX_CLI_CPU = 0.5  # [s] CPU of the whole `meltran-viz walk paper_stairs --out FILE` process
PARAMS = WalkParams(max_time=600.0)


def course(length: float) -> Terrain:
    """The random course of this benchmark: treads with room to walk, ditches the landing margin lets it cross
    (the robot walks every length of it to the goal: ``_walk`` checks)."""
    return Terrain.random(7, length=length, tread=(0.26, 0.40), ditch_width=(0.02, 0.04))


def _walk(terrain: Terrain) -> tuple[float, float, float, Walker]:
    """(simulated s, CPU s, wall s, the walker) of one whole walk."""
    gc.collect()
    cpu, wall = time.process_time(), time.perf_counter()
    walker = Walker(terrain, PARAMS, seed=1)
    walker.run()
    cpu, wall = time.process_time() - cpu, time.perf_counter() - wall
    if walker.outcome != "goal" and not any(terrain.name in f for f in FAILURES):
        FAILURES.append(f"{terrain.name} ({len(terrain.segments)} segments) ended {walker.outcome}: {walker.reason}")
    return walker.t, cpu, wall, walker


FAILURES: list[str] = []


def _spread(values: list[float]) -> str:
    digits = 1 if statistics.median(values) >= 10 else 2
    return f"{statistics.median(values):8.{digits}f} [{min(values):.{digits}f}, {max(values):.{digits}f}]"


def rates(courses: dict[str, Terrain], repeats: int) -> dict[str, tuple[list[float], list[float], float]]:
    """Interleaved runs: per course, (CPU real-time factors, wall real-time factors, CPU s per simulated s)."""
    out: dict[str, tuple[list[float], list[float], float]] = {name: ([], [], 0.0) for name in courses}
    for _ in range(repeats):
        for name, terrain in courses.items():
            sim, cpu, wall, w = _walk(terrain)
            out[name][0].append(sim / cpu)
            out[name][1].append(sim / wall)
            out[name] = (out[name][0], out[name][1], sim)
    for name, (cpu_rates, wall_rates, sim) in out.items():
        print(
            f"{name:14s} {sim:6.1f} s simulated  CPU {_spread(cpu_rates)}x  wall {_spread(wall_rates)}x"
            f"  (median [range] over {repeats})"
        )
    return out


def growth(short: Terrain, long_: Terrain, repeats: int) -> float:
    """The cost per simulated second of ``long_`` over that of ``short`` (medians), from interleaved walks (one
    of each per repeat, so that a machine whose load drifts weighs on both alike); prints both and each pair's
    ratio."""
    costs: dict[str, list[float]] = {"10 m": [], "80 m": []}
    for _ in range(repeats):
        for name, terrain in (("10 m", short), ("80 m", long_)):
            sim, cpu, _, _ = _walk(terrain)
            costs[name].append(cpu / sim)
    for name, values in costs.items():
        spread = _spread([c * 1e3 for c in values])
        print(f"{name} course: {statistics.median(values) * 1e3:.3f} ms CPU per simulated s ({spread} us/ms)")
    ratio = statistics.median(costs["80 m"]) / statistics.median(costs["10 m"])
    pairs = sorted(b / a for a, b in zip(costs["10 m"], costs["80 m"], strict=True))
    print(f"cost per simulated second, 80 m / 10 m: {ratio:.2f} (pair by pair {pairs[0]:.2f} to {pairs[-1]:.2f})")
    return ratio


def memory_per_second(terrain: Terrain) -> float:
    """[B per simulated s] peak traced memory of one walk (its log included)."""
    gc.collect()
    tracemalloc.start()
    walker = Walker(terrain, PARAMS, seed=1)
    walker.run()
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return peak / walker.t


def checkpoint_costs(terrain: Terrain) -> tuple[float, float]:
    """[s] CPU of one deep copy of the walker (a browser checkpoint) at t = 1 s and at the end of the walk."""
    walker = Walker(terrain, PARAMS, seed=1)
    walker.advance(1.0)
    early = _copy_cost(walker)
    walker.run()
    walker.done = False  # the copy of a finished walk costs the same; the browser copies running walks
    return early, _copy_cost(walker)


def _copy_cost(walker: Walker, n: int = 20) -> float:
    cpu = time.process_time()
    for _ in range(n):
        copy.deepcopy(walker)
    return (time.process_time() - cpu) / n


def cli_cost(repeats: int) -> tuple[list[float], list[float]]:
    """[s] CPU (the child's user + system) and wall of whole `meltran-viz walk paper_stairs --out FILE` processes."""
    cpus, walls = [], []
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "result.json")
        for _ in range(repeats):
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            wall = time.perf_counter()
            subprocess.run(
                [sys.executable, "-m", "meltran_viz", "walk", "paper_stairs", "--out", out],
                check=True,
                stderr=subprocess.DEVNULL,
            )
            walls.append(time.perf_counter() - wall)
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpus.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return cpus, walls


def parts(terrain: Terrain, repeats: int) -> None:
    """[ms per walk] process_time inside each piece's entry points (inclusive; they do not nest), the rest
    being the event loop, the decisions and the planning glue; and each piece's share of the budget of a walk
    at MIN_RATE x real time.

    The wrappers cost a microsecond or two a call (two process_time system calls and a frame; more inside
    the walk, where caches are cold, than in a loop of them): measured in the walk itself, from one more walk
    a repeat with EXTRA_WRAPPERS more wrappers around each (their cost over the plain timed walk's, per
    wrapper; at least what a loop of wrappers costs), and taken out, half of it from the piece (its timer
    reads after entering and before leaving it) and half from the rest, and printed with the number of
    calls, so that the pieces add up to the walk as it runs unwrapped."""
    from meltran_viz.point_mass import PointMassPlant
    from meltran_viz.recorder import Recorder
    from meltran_viz.swing_legs import SwingLegs

    spent: dict[str, float] = {}
    calls: dict[str, int] = {}  # wrapped calls per piece
    pieces = {
        "plant (point mass)": [(PointMassPlant, "advance"), (PointMassPlant, "exchange")],
        "sensing, maps, log": [(Recorder, "record")],
        "swing paths": [(SwingLegs, "_lift"), (SwingLegs, "_land")],
    }
    saved = [(owner, name, owner.__dict__[name]) for group in pieces.values() for owner, name in group]
    piece_of = {(owner, name): piece for piece, group in pieces.items() for owner, name in group}

    def timed_walk(layers: int) -> tuple[float, Walker]:
        """[s] CPU of one walk with each piece timed, inside ``layers`` more wrappers that only cost."""
        for owner, name, method in saved:
            setattr(owner, name, _layered(method, piece_of[owner, name], spent, calls, layers))
        spent.clear()
        calls.clear()
        gc.collect()
        cpu = time.process_time()
        walker = Walker(terrain, PARAMS, seed=1)
        walker._planner = _layered(walker._planner, "planner (paper)", spent, calls, layers)
        walker.run()
        return time.process_time() - cpu, walker

    rest, whole = "event loop, decisions, glue (the rest)", "whole walk"
    runs: list[tuple[float, dict[str, float], dict[str, int]]] = []  # (CPU, spent, calls) of each timed walk
    calibration: list[float] = []  # [s] CPU of each walk with EXTRA_WRAPPERS more wrappers a call
    try:
        for _ in range(repeats):
            total, walker = timed_walk(0)
            runs.append((total, dict(spent), dict(calls)))
            calibration.append(timed_walk(EXTRA_WRAPPERS)[0])
    finally:
        for owner, name, method in saved:
            setattr(owner, name, method)
    n, in_a_loop = sum(runs[0][2].values()), _wrapper_cost()
    in_walk = (min(calibration) - min(r[0] for r in runs)) / (EXTRA_WRAPPERS * n)  # [s] a wrapper, in the walk
    overhead = max(in_walk, in_a_loop)  # (a loaded machine's noise may take the walks' difference below it)
    totals: dict[str, list[float]] = {}
    for total, times, counts in runs:
        for piece in times:  # half of a wrapper's cost lies inside the piece's timing, half outside
            times[piece] -= 0.5 * overhead * counts[piece]
        total -= overhead * sum(counts.values())
        times[rest] = total - sum(times.values())
        times[whole] = total
        for piece, value in times.items():
            totals.setdefault(piece, []).append(value * 1e3)
    budget = 1e3 * walker.t / MIN_RATE  # [ms] CPU of the whole walk at MIN_RATE x real time
    for piece in (*pieces, "planner (paper)", rest, whole):
        values = totals.get(piece, [0.0])
        share = 100 * statistics.median(values) / budget
        print(f"  {piece:40s} {_spread(values)} ms CPU per walk  {share:5.1f} % of budget")
    print(
        f"  (budget: {budget:.1f} ms CPU for {walker.t:.1f} s simulated at {MIN_RATE:.0f}x; timing wrappers:"
        f" {n} calls x {overhead * 1e6:.2f} us (in the walk {in_walk * 1e6:.2f} us, in a loop of them"
        f" {in_a_loop * 1e6:.2f})"
        f" = {n * overhead * 1e3:.2f} ms per walk, taken out above)"
    )


EXTRA_WRAPPERS = 8  # [-] wrappers more around each timed call in the walks that measure the wrappers' cost


def _layered(function: Any, piece: str, spent: dict[str, float], calls: dict[str, int], layers: int) -> Any:
    """``function`` timed into ``spent[piece]`` (``_timed``) inside ``layers`` more wrappers that time nothing
    anyone reads (they only cost what a wrapper costs)."""
    wrapped = _timed(function, piece, spent, calls)
    for _ in range(layers):
        wrapped = _timed(wrapped, "unread", {}, {})
    return wrapped


def _timed(function: Any, piece: str, spent: dict[str, float], calls: dict[str, int] | None = None) -> Any:
    """``function`` adding its process_time to ``spent[piece]`` (and counting its calls in ``calls``)."""
    count = calls if calls is not None else {}
    clock = time.process_time

    @functools.wraps(function)
    def timed(*args: Any, **kwargs: Any) -> Any:
        cpu = clock()
        try:
            return function(*args, **kwargs)
        finally:
            spent[piece] = spent.get(piece, 0.0) + clock() - cpu
            count[piece] = count.get(piece, 0) + 1

    return timed


def _wrapper_cost(n: int = 20000) -> float:
    """[s] CPU one ``_timed`` wrapper adds to a call (the median of 5 runs of n wrapped calls of a function that
    does nothing, less as many plain calls)."""

    def nothing() -> None:
        return None

    wrapped = _timed(nothing, "nothing", {}, {})
    costs = []
    for _ in range(5):
        cpu = time.process_time()
        for _ in range(n):
            wrapped()
        mid = time.process_time()
        for _ in range(n):
            nothing()
        costs.append((mid - cpu - (time.process_time() - mid)) / n)
    return statistics.median(costs)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--profile", action="store_true", help="print the 25 costliest functions of the 20 m walk")
    parser.add_argument("--parts", action="store_true", help="print the CPU of each piece of the 20 m walk")
    parser.add_argument("--only-parts", action="store_true", help="print only the pieces of the 20 m walk")
    args = parser.parse_args()
    default_model()  # load the URDF once, outside the timing
    print(f"{native.status()}; load average {os.getloadavg()[0]:.1f} at the start")  # (MELTRAN_NATIVE=0: Python)
    if args.only_parts:
        Walker(course(20.0), PARAMS, seed=1).run()  # warm the caches (closed_loop's tables, imports)
        print(f"the pieces of the 20 m walk (median [range] over {args.repeats}):")
        parts(course(20.0), args.repeats)
        return 1 if FAILURES else 0
    courses = {
        "paper_stairs": Terrain.load(preset_path("paper_stairs")),
        "random 20 m": course(20.0),
        "random 100 m": course(100.0),
    }
    failures = FAILURES
    got = rates(courses, args.repeats)
    rate20 = statistics.median(got["random 20 m"][0])
    cpu100 = got["random 100 m"][2] / statistics.median(got["random 100 m"][0])
    print(f"100 m course: {cpu100:.2f} s CPU (median)")
    if rate20 < MIN_RATE:
        failures.append(f"20 m course at {rate20:.0f}x real time (CPU) < {MIN_RATE:.0f}x")
    if cpu100 > MAX_100M_CPU:
        failures.append(f"100 m course took {cpu100:.2f} s CPU > {MAX_100M_CPU} s")
    short, long_ = course(10.0), course(80.0)
    ratio = growth(short, long_, args.repeats)
    if ratio > MAX_RATIO:
        failures.append(f"cost per simulated second grows: 80 m / 10 m = {ratio:.2f} > {MAX_RATIO}")
    mem = {name: memory_per_second(t) for name, t in (("10 m", short), ("80 m", long_))}
    mem_ratio = mem["80 m"] / mem["10 m"]
    print(
        f"peak memory per simulated second: 10 m {mem['10 m'] / 1024:.0f} KiB, 80 m {mem['80 m'] / 1024:.0f} KiB"
        f" (ratio {mem_ratio:.2f})"
    )
    if mem_ratio > MAX_RATIO:
        failures.append(f"memory per simulated second grows: 80 m / 10 m = {mem_ratio:.2f} > {MAX_RATIO}")
    early, late = checkpoint_costs(long_)
    print(f"browser checkpoint (copy of the walker): {early * 1e3:.2f} ms at t = 1 s, {late * 1e3:.2f} ms at the end")
    cli_cpu, cli_wall = cli_cost(args.repeats)
    print(f"meltran-viz walk paper_stairs --out FILE: CPU {_spread(cli_cpu)} s, wall {_spread(cli_wall)} s")
    if statistics.median(cli_cpu) > MAX_CLI_CPU:
        failures.append(f"the CLI walk of paper_stairs took {statistics.median(cli_cpu):.2f} s CPU > {MAX_CLI_CPU} s")
    if args.parts:
        print(f"the pieces of the 20 m walk (median [range] over {args.repeats}):")
        parts(courses["random 20 m"], args.repeats)
    if args.profile:
        with cProfile.Profile() as prof:
            Walker(courses["random 20 m"], PARAMS, seed=1).run()
        pstats.Stats(prof).sort_stats("tottime").print_stats(25)
    for failure in failures:
        print(f"REGRESSION: {failure}", file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
