"""Would compiling the engine's modules as they are make the walk faster? (why the engine stays Python + numpy)

Run from the checkout, by hand (it takes a few minutes: the compilers run first):
``python benchmarks/compiled_modules.py [--modules map_batch,ground_map,...] [--repeats 3]``.

It copies ``meltran_viz/`` into a temporary folder per variant, compiles the named modules there in place, and
walks the 20 m course of ``bench_walk.py`` in a fresh process per variant and repeat (interleaved), printing the
CPU of one walk (``time.process_time``, the best of three walks per process), median and range over the repeats,
and each variant's ratio to the plain Python one. Variants:

- ``python``: the modules as they are;
- ``mypyc``: the modules compiled by mypyc (it comes with mypy, the ``test`` extra), which uses their type
  annotations;
- ``cython``: the modules compiled by Cython (``pip install cython``; skipped if it is not installed), annotations
  ignored, as untyped Python compiled to C.

It also prints the CPU of ``import numba`` in a fresh process if numba is installed (it is not a dependency): the
CLI's whole process (imports included) must stay under 0.5 s (``bench_walk.MAX_CLI_CPU``).
A variant that fails to compile is reported with the compiler's last line and left out.
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DEFAULT_MODULES = "map_batch,ground_map,map_points,map_cover,step_judge,hole_rule,noise_gauge"
_WALK = r"""
import gc, sys, time
sys.path.insert(0, {bench!r})
from bench_walk import course, PARAMS
from meltran_viz.walk import Walker
terrain = course(20.0)
best = float("inf")
for _ in range(3):
    gc.collect()
    cpu = time.process_time()
    Walker(terrain, PARAMS, seed=1).run()
    best = min(best, time.process_time() - cpu)
import meltran_viz.{probe} as probe
print(best, probe.__file__.endswith(".py"))
"""
_CYTHON_SETUP = r"""
import sys
from setuptools import setup
from Cython.Build import cythonize
files = sys.argv[1:]
sys.argv[1:] = ["build_ext", "--inplace"]
setup(ext_modules=cythonize(files, compiler_directives={"language_level": 3, "annotation_typing": False,
                                                        "infer_types": False}, quiet=True))
"""


def _variant(name: str, modules: list[str], into: Path) -> str:
    """Copy the package into ``into`` and compile ``modules`` there; '' on success, else the compiler's last line."""
    shutil.copytree(ROOT / "meltran_viz", into / "meltran_viz", ignore=shutil.ignore_patterns("__pycache__", "*.so"))
    for data in ("static", "terrains"):  # the robot's description and the presets, found beside the package
        shutil.copytree(ROOT / data, into / data)
    shutil.copy(ROOT / "pyproject.toml", into)  # marks the copy as a checkout (resources.resource_dir)
    files = [f"meltran_viz/{m}.py" for m in modules]
    if name == "python":
        return ""
    if name == "mypyc":
        cmd = [sys.executable, "-m", "mypyc", *files]
    else:
        (into / "cy_setup.py").write_text(_CYTHON_SETUP)
        cmd = [sys.executable, "cy_setup.py", *files]
    done = subprocess.run(cmd, cwd=into, capture_output=True, text=True)
    if done.returncode != 0:
        lines = (done.stdout + done.stderr).strip().splitlines()
        errors = [line for line in lines if ": error:" in line or "Error" in line]
        return (errors or lines or [f"exit {done.returncode}"])[-1]
    return ""


def _walk_cpu(into: Path, probe: str) -> tuple[float, bool]:
    """(CPU s of the best of three 20 m walks in a fresh process using the package in ``into``, whether the probe
    module was the .py)."""
    env = {**os.environ, "PYTHONPATH": str(into)}
    code = _WALK.format(bench=str(ROOT / "benchmarks"), probe=probe)
    out = subprocess.run([sys.executable, "-c", code], cwd=into, env=env, capture_output=True, text=True)
    if out.returncode != 0:
        raise SystemExit(f"the walk failed in {into.name}: {(out.stderr.strip().splitlines() or ['?'])[-1]}")
    cpu, plain = out.stdout.split()
    return float(cpu), plain == "True"


def _numba_import() -> str:
    if importlib.util.find_spec("numba") is None:
        return "numba is not installed: not measured"
    code = "import time; c = time.process_time(); import numba; print(time.process_time() - c)"
    runs = [subprocess.run([sys.executable, "-c", code], capture_output=True, text=True) for _ in range(3)]
    cpus = [float(run.stdout) for run in runs]
    return f"import numba: {statistics.median(cpus):.3f} s CPU [{min(cpus):.3f}, {max(cpus):.3f}] (3 processes)"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--modules", default=DEFAULT_MODULES, help="comma-separated modules of meltran_viz to compile")
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    modules = [m.strip() for m in args.modules.split(",") if m.strip()]
    variants = ["python", "mypyc"] + (["cython"] if importlib.util.find_spec("Cython") else [])
    print(f"compiling {', '.join(modules)}")
    with tempfile.TemporaryDirectory() as tmp:
        ready: dict[str, Path] = {}
        for name in variants:
            into = Path(tmp) / name
            into.mkdir()
            problem = _variant(name, modules, into)
            if problem:
                print(f"{name}: did not compile: {problem}")
            else:
                ready[name] = into
        cpus: dict[str, list[float]] = {name: [] for name in ready}
        for _ in range(args.repeats):
            for name, into in ready.items():
                cpu, plain = _walk_cpu(into, modules[0])
                if plain != (name == "python"):
                    print(f"{name}: meltran_viz.{modules[0]} was {'not ' if name == 'python' else ''}compiled")
                cpus[name].append(cpu)
    base = statistics.median(cpus["python"])
    for name, values in cpus.items():
        med = statistics.median(values)
        print(
            f"{name:7s} 20 m walk: {med * 1e3:6.1f} ms CPU [{min(values) * 1e3:.1f}, {max(values) * 1e3:.1f}]"
            f"  {base / med:4.2f}x the plain Python's speed  (median [range] over {args.repeats})"
        )
    print(_numba_import())
    return 0


if __name__ == "__main__":
    sys.exit(main())
