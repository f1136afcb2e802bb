"""Cost of the exports: the result document (with its rounding), its JSON text, and the figures.

For the paper's stairs and a 20 m random course, times over ``--repeats`` runs
(CPU with ``time.process_time`` and wall with ``time.perf_counter``, median and
range) of:

- ``WalkResult.to_json()`` with the rounding of times and positions, and the same
  document unrounded, to show what the rounding costs (the ratio);
- ``json.dumps`` of the document (what ``meltran-viz walk`` writes);
- ``figures.draw_figures`` (four figures, PNG and SVG each), for the stairs only.

    python -m benchmarks.bench_exports [--repeats 5]   (from the checkout root)
"""

from __future__ import annotations

import argparse
import functools
import json
import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any
from unittest import mock

import numpy as np

from meltran_viz import Terrain, WalkParams, simulate
from meltran_viz.resources import preset_path


def timed(run: Callable[[], object], repeats: int) -> tuple[list[float], list[float]]:
    """CPU and wall seconds of ``repeats`` calls of ``run``."""
    cpu, wall = [], []
    for _ in range(repeats):
        c0, w0 = time.process_time(), time.perf_counter()
        run()
        cpu.append(time.process_time() - c0)
        wall.append(time.perf_counter() - w0)
    return cpu, wall


def show(name: str, cpu: list[float], wall: list[float]) -> float:
    """Print median and range in ms; return the median CPU time [s]."""

    def fmt(xs: list[float]) -> str:
        return f"{1000 * statistics.median(xs):8.2f} ms [{1000 * min(xs):.2f}, {1000 * max(xs):.2f}]"

    print(f"  {name:28s} CPU {fmt(cpu)}   wall {fmt(wall)}")
    return statistics.median(cpu)


def plain(value: Any, digits: int = 6) -> Any:
    """The document as ``rounded`` makes it, without the rounding (arrays become lists)."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, dict):
        return {k: plain(v) for k, v in value.items()}
    if isinstance(value, list):
        return [plain(v) for v in value]
    return value


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    courses = {
        "paper_stairs": Terrain.load(preset_path("paper_stairs")),
        "random 20 m": Terrain.random(7, length=20.0, tread=(0.26, 0.40), ditch_width=(0.02, 0.06)),
    }
    for name, terrain in courses.items():
        result = simulate(terrain, WalkParams(max_time=300.0), seed=1)
        print(f"{name}: {result.outcome}, {result.sim_time:.1f} s simulated, {len(result.log.frames)} frames")
        rounded = show("to_json (rounded)", *timed(result.to_json, args.repeats))
        with mock.patch("meltran_viz.result.rounded", plain):
            raw = show("to_json (not rounded)", *timed(result.to_json, args.repeats))
        print(f"  {'rounding costs':28s} x{rounded / raw:.2f} of the unrounded document")
        doc = result.to_json()
        show("json.dumps", *timed(functools.partial(json.dumps, doc, allow_nan=False), args.repeats))
        if name == "paper_stairs":
            from meltran_viz.figures import draw_figures

            with tempfile.TemporaryDirectory() as out:
                show("figures (4 x PNG + SVG)", *timed(functools.partial(draw_figures, doc, Path(out)), args.repeats))


if __name__ == "__main__":
    main()
