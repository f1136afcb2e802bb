"""Speed of the swing path search and the leg IK (issue 9), against the versions kept in tests/ as references.

Run from the checkout, by hand: ``python benchmarks/bench_swing.py [--repeats N]``. It walks the 20 m course of
``bench_walk.py`` once, recording every half-swing search the walker asks for (its sensed ground, reach and
joint checks), then replays them all with ``swing.lift_path``/``land_path`` and with the reference search
(tests/swing_reference.py), interleaved; and times ``MeltranModel.configurations`` against the reference
(tests/ik_reference.py) on the reach check's 240 rows. Prints CPU (``time.process_time``) and wall time, median
and range over the repeats, and the ratios; exits 1 if a replayed search chooses another path than the reference.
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
from meltran_viz import swing  # noqa: E402
from meltran_viz.walk import Walker, default_model  # noqa: E402
from tests import ik_reference  # noqa: E402
from tests import swing_reference as ref  # noqa: E402

Call = tuple[str, tuple, dict]


def record() -> list[Call]:
    """Every lift_path/land_path call of the 20 m walk, with its arguments."""
    calls: list[Call] = []

    def keep(name: str, f: Callable) -> Callable:
        def g(*a: object, **k: object) -> object:
            calls.append((name, a, k))
            return f(*a, **k)

        return g

    lift, land = swing_legs.lift_path, swing_legs.land_path
    swing_legs.lift_path, swing_legs.land_path = keep("lift", lift), keep("land", land)  # type: ignore[assignment]
    try:
        Walker(course(20.0), PARAMS, seed=1).run()
    finally:
        swing_legs.lift_path, swing_legs.land_path = lift, land  # type: ignore[assignment]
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


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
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
    if not same:
        print("REGRESSION: a search chose another path than the reference")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
