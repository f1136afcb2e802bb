"""The typed functions of benchmarks/pxd/ one by one (``compiled_modules.py --kernels``): each over the calls one
20 m walk makes of it, plain Python vs compiled with its .pxd.

A fresh process walking the plain copy records the arguments of the functions in ``TARGETS`` (pickled at the call:
later changes to them are not seen), every call, or every ``_STRIDE``-th for those taking the ground map (its
pickle is large), after one warm walk; then fresh processes per variant and repeat (interleaved) call each function
on fresh unpickled copies of those arguments, timing only the calls (``time.process_time``, the best of 5 passes),
scaled to all of one walk's calls. Those taking the map (``_WARM``) are called once untimed first: an unpickled map
has lost its caches; ``take_run`` changes the map, so it is not looped (the walk's figures show it). Each figure
includes what the function calls (``profile_hull``: its ``poly_hull`` and ``piece_size`` calls). The plain figure
is not the walk's cProfile self time: no profiler runs. NaN: the recorded arguments hold objects of a class the
variant compiles as a cdef class (the map's ``HoleRule``, ``SortedPoints``): a plain class's pickle does not load
into it.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

TARGETS = {  # (leaves first: a module importing names of another gets the wrappers)
    "quintic": ["_horner", "_piece_position"],  # (minimum_jerk: typed, but the 20 m walk never calls it)
    "map_equations": ["step_indicator_of", "inhibited_band", "jump_bracket", "level_points"],
    "swing_bounds": ["poly_hull", "piece_size", "profile_hull", "lipm_range", "line_range", "value_at"],
    "map_batch": ["run_end", "frontier_limit", "_surely_quiet_after"],  # (take_run changes the map: not looped)
}
_WARM = ("run_end", "frontier_limit")  # called once untimed before: an unpickled map has lost its caches
_STRIDE = {"run_end": 8, "take_run": 8, "frontier_limit": 8}  # [-] every so many calls recorded
_RECORD = r"""
import functools, importlib, pickle, sys
sys.path.insert(0, {bench!r})
targets, stride = {targets!r}, {stride!r}
calls, counts = {{}}, {{}}
def wrap(mod, name, f):
    key = mod + "." + name
    calls[key], counts[key], every = [], 0, stride.get(name, 1)
    @functools.wraps(f)
    def recorded(*args, **kw):
        if recording and counts[key] % every == 0:
            calls[key].append(pickle.dumps((args, kw)))
        counts[key] += recording
        return f(*args, **kw)
    return recorded
recording = False
for mod, names in targets.items():  # before walk imports the rest: their ``from . import`` names get the wrappers
    m = importlib.import_module("meltran_viz." + mod)
    for name in names:
        setattr(m, name, wrap(mod, name, getattr(m, name)))
from bench_walk import course, PARAMS
from meltran_viz.walk import Walker
Walker(course(20.0), PARAMS, seed=1).run()
recording = True
Walker(course(20.0), PARAMS, seed=1).run()
with open({out!r}, "wb") as f:
    pickle.dump((calls, counts), f)
"""
_LOOP = r"""
import importlib, pickle, time
with open({calls!r}, "rb") as f:
    calls, counts = pickle.load(f)
for key, recorded in calls.items():
    mod, name = key.rsplit(".", 1)
    f = getattr(importlib.import_module("meltran_viz." + mod), name)
    best = float("inf")
    for _ in range(5):
        try:
            todo = [pickle.loads(c) for c in recorded]
        except Exception:  # a plain class's pickle does not load into a cdef class (map_points.pxd, ...)
            best = float("nan")
            break
        for args, kw in todo if name in {warm!r} else ():
            f(*args, **kw)
        cpu = time.process_time()
        for args, kw in todo:
            f(*args, **kw)
        best = min(best, time.process_time() - cpu)
    print(key, best * counts[key] / max(len(recorded), 1), counts[key], type(f).__name__)
"""


def _run(into: Path, code: str) -> str:
    out = subprocess.run([sys.executable, "-c", code], cwd=into, env={**os.environ, "PYTHONPATH": str(into)},
                         capture_output=True, text=True)  # fmt: skip
    if out.returncode != 0:
        raise SystemExit(f"kernels failed in {into.name}: {(out.stderr.strip().splitlines() or ['?'])[-1]}")
    return out.stdout


def kernels(ready: dict[str, Path], repeats: int) -> None:
    """Print, per function, its CPU per 20 m walk in each variant of ``ready`` (median [range] over ``repeats``)."""
    bench = str(Path(__file__).resolve().parent.parent)
    with tempfile.TemporaryDirectory() as tmp:
        calls = str(Path(tmp) / "calls.pkl")
        _run(ready["python"], _RECORD.format(bench=bench, targets=TARGETS, stride=_STRIDE, out=calls))
        cpu: dict[str, dict[str, list[float]]] = {}
        kinds: dict[tuple[str, str], str] = {}
        count: dict[str, int] = {}
        for _ in range(repeats):
            for name, into in ready.items():
                for line in _run(into, _LOOP.format(calls=calls, warm=_WARM)).splitlines():
                    key, seconds, n, kind = line.split()
                    cpu.setdefault(key, {}).setdefault(name, []).append(float(seconds))
                    kinds[key, name], count[key] = kind, int(n)
    print(f"typed functions, CPU of one 20 m walk's calls [ms] (median [range] over {repeats} fresh processes):")
    for key, by in cpu.items():
        figures = "  ".join(f"{n} {statistics.median(v) * 1e3:6.2f} [{min(v) * 1e3:.2f}, {max(v) * 1e3:.2f}]"
                            f" ({kinds[key, n]})" for n, v in by.items())  # fmt: skip
        last = statistics.median(by[list(by)[-1]])  # (NaN: the arguments' pickle did not load there)
        ratio = f"{statistics.median(by['python']) / last:5.2f}x" if last > 0 else "-"
        print(f"  {key:32s} {count[key]:6d} calls  {figures}  {ratio}")
