"""Speed of the swing path search and the leg IK (issue 9), against the versions kept in tests/ as references.

Run from the checkout, by hand: ``python benchmarks/bench_swing.py [--repeats N]``. It

- walks the 20 m course of ``bench_walk.py`` (the planner called inline, as it costs the same in its thread)
  and times what the swing and the IK cost inside it: the walker's two half-swing searches with their glue
  (``SwingLegs._lift``/``_land``: the sensed ground, the reach, the search), and the recorder's leg IK
  (``MeltranModel.configurations``) and swing soles (``SwingPath.sample``), walks on the compiled search
  (``_c/swing.c``, where it is built) and on the Python one interleaved; and counts how the candidates were
  decided (the Python search's by bounds or samples, the compiled one's answers); ``--in-walk`` prints only this;
- replays every half-swing search of that walk (its sensed ground, reach and joint checks) with the Python
  ``swing.lift_path``/``land_path`` and with the reference search (tests/swing_reference.py), interleaved;
- times ``MeltranModel.configurations`` against the reference (tests/ik_reference.py) on 240 rows, and the
  joint-limit check of a search (``within_limits`` in the swing's layout) against the reference's.

Prints CPU (``time.process_time``) and wall time, median and range over the repeats, and the ratios; exits 1 if
a replayed search chooses another path than the reference.

``--paths`` prints only the replayed searches' CPU by kind (lift or land, the bounds deciding every candidate
or some candidate sampled): where the search's time goes, per search.

``--twice PART`` (``none``, ``search``: the half-swing searches with their glue, ``ik``: the recorder's IK and
swing soles) walks the 20 m course once with that part done twice (the same results) and prints nothing: under
an instruction counter, the difference to ``--twice none`` is what the part costs, whatever the machine's load:
``valgrind --tool=callgrind --callgrind-out-file=/dev/null python benchmarks/bench_swing.py --twice search``
(``--python``: with the Python search; else the compiled one where it is built).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from bench_walk import PARAMS, course  # noqa: E402

import meltran_viz.swing_legs as swing_legs  # noqa: E402
from meltran_viz import native, swing  # noqa: E402
from meltran_viz.walk import Walker, default_model  # noqa: E402
from tests import ik_reference  # noqa: E402
from tests import swing_reference as ref  # noqa: E402

Call = tuple[str, tuple, dict]


def _python_search(on: bool) -> None:
    """Walk on the Python search (``on``) or on the compiled one where it is built (``_c/swing.c``)."""
    kernel = None if on else native.load("swing")
    swing_legs._K = swing._K = kernel  # type: ignore[attr-defined]


def record() -> list[Call]:
    """Every lift_path/land_path call of the 20 m walk (walked on the Python search), with its arguments."""
    calls: list[Call] = []

    def keep(name: str, f: Callable) -> Callable:
        def g(*a: object, **k: object) -> object:
            calls.append((name, a, k))
            return f(*a, **k)

        return g

    lift, land = swing_legs.lift_path, swing_legs.land_path
    swing_legs.lift_path, swing_legs.land_path = keep("lift", lift), keep("land", land)  # type: ignore[assignment]
    _python_search(True)
    try:
        Walker(course(20.0), PARAMS, seed=1).run()
    finally:
        swing_legs.lift_path, swing_legs.land_path = lift, land  # type: ignore[assignment]
        _python_search(False)
    return calls


def replay(calls: list[Call], module: object) -> tuple[float, float, list[object]]:
    """(CPU s, wall s, the paths) of all the searches with ``module``'s lift_path and land_path."""
    fns = {"lift": module.lift_path, "land": module.land_path}  # type: ignore[attr-defined]
    cpu, wall = time.process_time(), time.perf_counter()
    out = [fns[name](*a, **k) for name, a, k in calls]
    return time.process_time() - cpu, time.perf_counter() - wall, out


def _key(p: object) -> object:
    if p is None:
        return None
    return (p.start, p.end, p.t0, p.t1, p.apex, [(q.t0, q.t1, q.c) for q in p.x.pieces + p.z.pieces])  # type: ignore[attr-defined]


def _spread(values: list[float], unit: float, fmt: str) -> str:
    v = [x * unit for x in values]
    return f"{statistics.median(v):{fmt}} [{min(v):{fmt}}, {max(v):{fmt}}]"


def in_walk(repeats: int) -> None:
    """Print the CPU the swing and the IK take inside the 20 m walk, and the walk's, median [range]."""
    import meltran_viz.decisions as decisions
    from meltran_viz import robot

    parts: dict[str, list[float]] = {}
    spent: dict[str, float] = {}
    inside = [0]

    def timed(owner: object, name: str, key: str) -> Callable[[], None]:
        f = getattr(owner, name)

        def g(*a: object, **k: object) -> object:
            if inside[0]:  # the reach check's IK inside a search counts as the search's
                return f(*a, **k)
            inside[0] += 1
            cpu = time.process_time()
            try:
                return f(*a, **k)
            finally:
                spent[key] = spent.get(key, 0.0) + time.process_time() - cpu
                inside[0] -= 1

        setattr(owner, name, g)
        return lambda: setattr(owner, name, f)

    call_planner = decisions.call_planner
    decisions.call_planner = lambda planner, name, view, limit: planner(view)  # type: ignore[assignment]
    undo = [
        timed(swing_legs.SwingLegs, "_lift", "search + glue (lift)"),
        timed(swing_legs.SwingLegs, "_land", "search + glue (land)"),
        timed(robot.MeltranModel, "configurations", "recorder IK"),
        timed(swing.SwingPath, "sample", "recorder soles"),
    ]
    modes = ("compiled", "python") if native.load("swing") is not None else ("python",)
    try:
        terrain = course(20.0)
        for _ in range(repeats):
            for mode in modes:  # interleaved: the compiled search, then the Python one, in the same process
                _python_search(mode == "python")
                spent.clear()
                cpu = time.process_time()
                walker = Walker(terrain, PARAMS, seed=1)
                walker.run()
                walk = time.process_time() - cpu
                spent["swing and IK, all"] = sum(spent.values())
                spent["the whole walk"] = walk
                for key, value in spent.items():
                    parts.setdefault(f"{key} ({mode})", []).append(value)
    finally:
        decisions.call_planner = call_planner  # type: ignore[assignment]
        _python_search(False)
        for f in undo:
            f()
    print(f"inside the 20 m walk ({walker.t:.1f} s simulated, {len(walker.log.footholds)} footholds), CPU:")
    for key, values in sorted(parts.items(), key=lambda kv: kv[0].endswith("(python)")):
        print(f"  {key:33}: {_spread(values, 1e3, '.1f')} ms")
    decided(terrain)


def decided(terrain: object) -> None:
    """Print how many candidate half swings of the walk the bounds decided (no sample computed for them)."""
    from meltran_viz import swing_search

    counts = {"bounds": 0, "samples": 0}
    fits, times = swing_search._Search.fits, swing_search._Search.times
    sampled = [False]

    def counted_fits(self: swing_search._Search, *a: object) -> bool:
        sampled[0] = False
        verdict = fits(self, *a)  # type: ignore[arg-type]
        counts["samples" if sampled[0] else "bounds"] += 1
        return verdict

    def counted_times(self: swing_search._Search) -> tuple:
        sampled[0] = True
        return times(self)

    swing_search._Search.fits, swing_search._Search.times = counted_fits, counted_times  # type: ignore[method-assign]
    _python_search(True)
    try:
        Walker(terrain, PARAMS, seed=1).run()  # type: ignore[arg-type]
    finally:
        swing_search._Search.fits, swing_search._Search.times = fits, times  # type: ignore[method-assign]
        _python_search(False)
    total = counts["bounds"] + counts["samples"]
    print(f"  the Python search's candidates decided by bounds alone: {counts['bounds']} of {total}")
    kernel = native.load("swing")
    if kernel is None:
        return
    answers: dict[str, int] = {}

    def counted(name: str) -> Callable:
        f = getattr(kernel, name)

        def g(*a: object) -> object:
            out = f(*a)
            key = f"{name} {'declined' if out is None else ('undecided', 'fits', 'none fits')[out[0]]}"
            answers[key] = answers.get(key, 0) + 1
            return out

        return g

    swing_legs._K = type("Counted", (), {"lift": staticmethod(counted("lift")), "land": staticmethod(counted("land"))})
    try:
        Walker(terrain, PARAMS, seed=1).run()  # type: ignore[arg-type]
    finally:
        _python_search(False)
    print(f"  the compiled searches' answers: {dict(sorted(answers.items()))}")


def by_kind(repeats: int) -> None:
    """Print what the walk's half-swing searches cost replayed (CPU, the best of ``repeats`` per search), by
    kind and by whether the bounds decided all their candidates or some were sampled."""
    from meltran_viz import swing_search

    calls, sampled = record(), [False]
    times = swing_search._Search.times

    def counted_times(self: swing_search._Search) -> tuple:
        sampled[0] = True
        return times(self)

    fns = {"lift": swing.lift_path, "land": swing.land_path}
    best: list[float] = [float("inf")] * len(calls)
    kinds: list[str] = [""] * len(calls)
    swing_search._Search.times = counted_times  # type: ignore[method-assign]
    try:
        for _ in range(repeats):
            for i, (name, a, k) in enumerate(calls):
                sampled[0] = False
                cpu = time.process_time()
                fns[name](*a, **k)
                best[i] = min(best[i], time.process_time() - cpu)
                kinds[i] = f"{name}, {'sampled' if sampled[0] else 'bounds only'}"
    finally:
        swing_search._Search.times = times  # type: ignore[method-assign]
    print(f"{len(calls)} searches replayed, CPU (best of {repeats} per search):")
    for kind in sorted(set(kinds)):
        v = [b for b, k in zip(best, kinds, strict=True) if k == kind]
        print(f"  {kind:20}: {len(v):4} searches, median {statistics.median(v) * 1e6:6.1f} us, {sum(v) * 1e3:5.2f} ms")
    print(f"  {'all':20}: {len(best):4} searches, {sum(best) * 1e3:.2f} ms")


def twice(part: str, python: bool) -> None:
    """Walk the 20 m course (after a short one, so that both runs load the same) with ``part`` done twice, on
    the Python search if ``python`` (else on the compiled one where it is built)."""
    import meltran_viz.decisions as decisions
    from meltran_viz.robot import MeltranModel

    def doubled(owner: object, name: str) -> None:
        f = getattr(owner, name)

        def g(*a: object, **k: object) -> object:
            f(*a, **k)
            return f(*a, **k)

        setattr(owner, name, g)

    decisions.call_planner = lambda planner, name, view, limit: planner(view)  # type: ignore[assignment]
    Walker(course(2.0), PARAMS, seed=1).run()
    _python_search(python)
    if part == "search":
        doubled(swing_legs.SwingLegs, "_lift")
        doubled(swing_legs.SwingLegs, "_land")
    elif part == "ik":
        doubled(MeltranModel, "configurations")
        doubled(swing.SwingPath, "sample")
    Walker(course(20.0), PARAMS, seed=1).run()


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--in-walk", action="store_true", help="only the CPU of the swing and IK inside the walk")
    parser.add_argument("--twice", choices=("none", "search", "ik"), help="one walk with PART done twice")
    parser.add_argument("--paths", action="store_true", help="only the replayed searches' CPU by kind")
    parser.add_argument("--python", action="store_true", help="--twice on the Python search, not the compiled one")
    args = parser.parse_args()
    if args.paths:
        by_kind(args.repeats)
        return 0
    if args.twice:
        twice(args.twice, args.python)
        return 0
    in_walk(args.repeats)
    if args.in_walk:
        return 0
    calls = record()
    times: dict[str, tuple[list[float], list[float]]] = {"new": ([], []), "reference": ([], [])}
    same = True
    for _ in range(args.repeats):
        for name, module in (("new", swing), ("reference", ref)):
            cpu, wall, paths = replay(calls, module)
            times[name][0].append(cpu)
            times[name][1].append(wall)
            if name == "new":
                new_paths = paths
            else:
                same = same and [_key(p) for p in new_paths] == [_key(p) for p in paths]
    for name, (cpu, wall) in times.items():
        print(
            f"{len(calls)} searches, {name:9}: CPU {_spread(cpu, 1e3, '.0f')} ms, wall {_spread(wall, 1e3, '.0f')} ms"
        )
    ratio = statistics.median(times["reference"][0]) / statistics.median(times["new"][0])
    print(f"search CPU, reference / new: {ratio:.2f}")
    model, rng, n = default_model(), np.random.default_rng(0), 240
    hip = np.column_stack([rng.uniform(-0.05, 0.05, n), np.full(n, 0.30)])
    pitch, sole = (
        np.repeat([-0.01, 0.01], n // 2),
        np.column_stack([rng.uniform(-0.1, 0.1, n), rng.uniform(0, 0.05, n)]),
    )
    support = np.tile((0.0, 0.0), (n, 1))
    ik: dict[str, list[float]] = {"new": [], "reference": []}
    for _ in range(args.repeats * 3):
        for name, f in (
            ("new", model.configurations),
            ("reference", lambda *a: ik_reference.configurations(model, *a)),
        ):
            cpu = time.process_time()
            for _ in range(300):
                f(hip, pitch, sole, support)
            ik[name].append((time.process_time() - cpu) / 300)
    for name, cpu in ik.items():
        print(f"configurations on {n} rows, {name:9}: CPU {_spread(cpu, 1e6, '.1f')} us")
    print(
        f"configurations CPU, reference / new: {statistics.median(ik['reference']) / statistics.median(ik['new']):.2f}"
    )
    limits(args.repeats)
    if not same:
        print("REGRESSION: a search chose another path than the reference")
    return 0 if same else 1


def limits(repeats: int) -> None:
    """Time the joint-limit check of the walker's searches (the reach's ``joints``) against the reference's
    (tests/swing_reference.py ``reach``), on the hips and soles of every check the 20 m walk makes."""
    checks: list[tuple[object, object, np.ndarray, np.ndarray]] = []
    fast = swing_legs.SwingLegs._reach

    def keep(legs: swing_legs.SwingLegs, sp: object) -> swing.Reach:
        new, old = fast(legs, sp), ref.reach(legs, sp)  # type: ignore[arg-type]

        def joints(hips: np.ndarray, soles: np.ndarray) -> bool:
            checks.append((new.joints, old.joints, hips, soles))
            return new.joints(hips, soles)  # type: ignore[misc]

        return swing.Reach(new.hip, new.r_min, new.r_max, new.ankle, joints)

    swing_legs.SwingLegs._reach = keep  # type: ignore[method-assign,assignment]
    _python_search(True)  # (the compiled search asks the reach's joints only for the candidates it hands back)
    try:
        Walker(course(20.0), PARAMS, seed=1).run()
    finally:
        swing_legs.SwingLegs._reach = fast  # type: ignore[method-assign]
        _python_search(False)
    cpu: dict[str, list[float]] = {"new": [], "reference": []}
    for _ in range(repeats):
        for name, k in (("new", 0), ("reference", 1)):
            start = time.process_time()
            for c in checks:
                c[k](c[2], c[3])  # type: ignore[operator]
            cpu[name].append((time.process_time() - start) / len(checks))
    for name, values in cpu.items():
        print(f"joint-limit check of a search ({len(checks)}), {name:9}: CPU {_spread(values, 1e6, '.1f')} us")
    ratio = statistics.median(cpu["reference"]) / statistics.median(cpu["new"])
    print(f"joint-limit check CPU, reference / new: {ratio:.2f}")


if __name__ == "__main__":
    sys.exit(main())
