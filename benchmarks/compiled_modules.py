"""Would compiling the engine's modules make the walk faster? (why the engine stays Python + numpy)

Run from the checkout, by hand (it takes a few minutes: the compilers run first):
``python benchmarks/compiled_modules.py [--variants python,cython-typed] [--modules map_batch,...] [--repeats 5]``
(``--kernels`` adds a loop of each typed function over the calls one walk makes of it, ``--instructions`` the
instructions per walk counted by callgrind, ``--typed swing_bounds,...`` picks the .pxd files cython-typed uses).

It copies ``meltran_viz/`` into a temporary folder per variant, compiles the named modules there in place, and
walks the 20 m course of ``bench_walk.py`` in a fresh process per variant and repeat (interleaved), printing the
CPU of one walk (``time.process_time``, the best of three walks per process), median and range over the repeats,
and each variant's ratio to the plain Python one. Variants:

- ``python``: the modules as they are;
- ``mypyc``: the modules compiled by mypyc (it comes with mypy, the ``test`` extra), which uses their type
  annotations;
- ``cython``: the modules compiled by Cython (``pip install cython``; skipped if it is not installed), annotations
  ignored, as untyped Python compiled to C;
- ``cython-typed``: the modules that have an augmenting ``benchmarks/pxd/NAME.pxd`` (C types for their
  functions' arguments and locals, ``cpdef`` signatures; ``_cmath.pxd`` puts the C library's cosh, sinh, ... for
  the module's ``import math``) compiled by Cython with those files beside them: the .py sources unchanged.

Every compiled variant's walks are compared with the plain one's, bit for bit, on the 20 m course and every
preset (outcome, reason, end time, footholds, phases, decisions, exchanges, the sensed profile, the map
snapshots, every frame column and servo trace; on the 20 m course also a checkpoint, a deep copy of the walker
half way walked on to the end, and the result after a pickle round trip, as Dask sends it): it prints which
parts differ, and exits 1 if any does.
It also prints the CPU of each variant's ``meltran-viz walk paper_stairs --out FILE`` as a whole process (one
a repeat, interleaved), and of ``import numba`` in a fresh process if numba is installed (it is not a
dependency): the CLI's whole process (imports included) must stay under 0.5 s (``bench_walk.MAX_CLI_CPU``).
A variant that fails to compile is reported with the compiler's last line and left out.
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PXD = ROOT / "benchmarks" / "pxd"
DEFAULT_MODULES = "map_batch,ground_map,map_points,map_cover,step_judge,hole_rule,noise_gauge"
VARIANTS = ("python", "mypyc", "cython", "cython-typed")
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
_WALKS = r"""
import sys
sys.path.insert(0, {bench!r})
from bench_walk import course, PARAMS
from meltran_viz.walk import Walker
terrain = course(20.0)
for _ in range({walks}):
    Walker(terrain, PARAMS, seed=1).run()
"""
_DIGEST = r"""
import copy, hashlib, pickle, sys
sys.path.insert(0, {bench!r})
from bench_walk import course, PARAMS
from meltran_viz import Terrain
from meltran_viz.resources import preset_names, preset_path
from meltran_viz.walk import Walker

def h(text):
    return hashlib.sha256(text.encode()).hexdigest()[:16]

COLUMNS = ("t", "com", "com_vx", "x_ref", "vx_ref", "u1", "pitch", "left", "right", "double", "q", "origin", "hit")

def parts(w):
    log = w.log
    return {{
        "end": h(repr((w.outcome, w.reason, w.t))),
        "footholds": h(repr(list(log.footholds))),
        "phases": h(repr(list(log.phases))),
        "decisions": h(repr(list(log.decisions))),
        "exchanges": h(repr(list(log.exchanges))),
        "profile": h(repr(list(log.profile))),
        "maps": h(repr([m.astuple() for m in log.maps])),
        "frames": h(repr([log.frames.column(c).tobytes().hex() for c in COLUMNS])),
        "traces": h(repr([(x.t.tobytes(), x.x_rel.tobytes(), x.vx.tobytes(), x.u1.tobytes()) for x in log.traces])),
    }}

def attempt(what):
    try:
        return h(repr(what()))
    except Exception as e:  # what a compiled class breaks: said, not raised
        return "failed:" + type(e).__name__

def checkpoint(terrain):  # the browser's checkpoint: a copy of the walker half way, walked on to the end
    w = Walker(terrain, PARAMS, seed=1)
    w.advance(30.0)
    twin = copy.deepcopy(w)
    twin.run()
    return parts(twin)

terrains = [("random 20 m", course(20.0))] + [(n, Terrain.load(preset_path(n))) for n in preset_names()]
for name, terrain in terrains:
    w = Walker(terrain, PARAMS, seed=1)
    w.run()
    out = parts(w)
    if name == "random 20 m":
        out["checkpoint"] = attempt(lambda: checkpoint(terrain))  # (the walk's own parts, if the copy works)
        out["pickled"] = attempt(lambda: pickle.loads(pickle.dumps(w.result())).to_json())  # (Dask's results)
    print(name.replace(" ", "_"), *(f"{{k}}={{v}}" for k, v in out.items()))
"""
_CYTHON_SETUP = r"""
import sys
from setuptools import setup
from Cython.Build import cythonize
files = sys.argv[1:]
sys.argv[1:] = ["build_ext", "--inplace"]
exts = cythonize(files, include_path=["."], quiet=True,
                 compiler_directives={"language_level": 3, "annotation_typing": False, "infer_types": False})
for ext in exts:  # no fused multiply-add (x86-64's baseline has none; said anyway): each + and * rounds as Python's
    ext.extra_compile_args = ["-ffp-contract=off"]
setup(ext_modules=exts)
"""


def typed_modules(pxd: Path = PXD) -> list[str]:
    """The modules that have an augmenting .pxd in ``pxd`` (``_cmath`` is a header, no module)."""
    return sorted(f.stem for f in pxd.glob("*.pxd") if not f.stem.startswith("_"))


def _instructions(into: Path, walks: int) -> int:
    """Instructions (callgrind) of a fresh process that imports the engine and walks the 20 m course ``walks``
    times in the package in ``into``."""
    code = _WALKS.format(bench=str(ROOT / "benchmarks"), walks=walks)
    cmd = ["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", sys.executable, "-c", code]
    out = subprocess.run(cmd, cwd=into, env={**os.environ, "PYTHONPATH": str(into)}, capture_output=True, text=True)
    found = [line for line in out.stderr.splitlines() if "Collected :" in line]
    if out.returncode != 0 or not found:
        raise SystemExit(f"callgrind failed in {into.name}: {(out.stderr.strip().splitlines() or ['?'])[-1]}")
    return int(found[-1].split()[-1])


def instructions(ready: dict[str, Path]) -> None:
    """Print each variant's instructions per 20 m walk (callgrind: three walks less one, halved; load-proof)."""
    base = 0.0
    for name, into in ready.items():
        per_walk = (_instructions(into, 3) - _instructions(into, 1)) / 2.0
        base = base or per_walk
        print(f"{name:12s} 20 m walk: {per_walk / 1e6:7.1f} M instructions  {base / per_walk:4.2f}x the plain's")


def _variant(name: str, modules: list[str], into: Path, pxd: Path = PXD) -> str:
    """Copy the package into ``into`` and compile ``modules`` there; '' on success, else the compiler's last line."""
    shutil.copytree(ROOT / "meltran_viz", into / "meltran_viz", ignore=shutil.ignore_patterns("__pycache__", "*.so"))
    for data in ("static", "terrains"):  # the robot's description and the presets, found beside the package
        shutil.copytree(ROOT / data, into / data)
    shutil.copy(ROOT / "pyproject.toml", into)  # marks the copy as a checkout (resources.resource_dir)
    if name == "cython-typed":
        for module in ["_cmath", *modules]:
            shutil.copy(pxd / f"{module}.pxd", into / "meltran_viz" / f"{module}.pxd")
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
        errors = [line for line in lines if ": error:" in line or "Error" in line or ".py:" in line]
        return (errors or lines or [f"exit {done.returncode}"])[-1]
    return ""


def _child(into: Path, code: str) -> str:
    """The output of ``code`` run in a fresh process that imports the package in ``into``."""
    env = {**os.environ, "PYTHONPATH": str(into)}
    out = subprocess.run([sys.executable, "-c", code], cwd=into, env=env, capture_output=True, text=True)
    if out.returncode != 0:
        raise SystemExit(f"the child failed in {into.name}: {(out.stderr.strip().splitlines() or ['?'])[-1]}")
    return out.stdout


def _walk_cpu(into: Path, probe: str) -> tuple[float, bool]:
    """(CPU s of the best of three 20 m walks in a fresh process using the package in ``into``, whether the probe
    module was the .py)."""
    cpu, plain = _child(into, _WALK.format(bench=str(ROOT / "benchmarks"), probe=probe)).split()
    return float(cpu), plain == "True"


def _cli_cpu(into: Path) -> float:
    """[s] CPU (user + system) of a whole ``meltran-viz walk paper_stairs --out FILE`` process (imports included,
    as ``bench_walk.cli_cost``) using the package in ``into``."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    cmd = [sys.executable, "-m", "meltran_viz", "walk", "paper_stairs", "--out", str(into / "result.json")]
    subprocess.run(cmd, cwd=into, env={**os.environ, "PYTHONPATH": str(into)}, check=True, capture_output=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime


def digests(into: Path) -> dict[str, dict[str, str]]:
    """Per course (the 20 m one, every preset): the hash of each part of its walk's record (``_DIGEST``)."""
    out: dict[str, dict[str, str]] = {}
    for line in _child(into, _DIGEST.format(bench=str(ROOT / "benchmarks"))).splitlines():
        name, *parts = line.split()
        out[name] = dict(part.split("=", 1) for part in parts)
    return out


def differences(base: dict[str, dict[str, str]], mine: dict[str, dict[str, str]]) -> list[str]:
    """Each part of ``base``'s digests (``digests``) that ``mine`` lacks or has otherwise, as "course: part" (and
    the exception's name where ``mine`` failed to make it: "course: part (failed:TypeError)")."""
    out = []
    for course, parts in base.items():
        for part, value in parts.items():
            got = mine.get(course, {}).get(part)
            if got != value:
                out.append(f"{course}: {part}" + (f" ({got})" if got and got.startswith("failed:") else ""))
    return out


def compare(ready: dict[str, Path]) -> bool:
    """Print, per compiled variant, whether its walks are the plain one's bit for bit; True if all are."""
    base, same = digests(ready["python"]), True
    for name, into in ready.items():
        if name == "python":
            continue
        diff = differences(base, digests(into))
        same = same and not diff
        print(f"{name}: {'bit for bit the plain walks' if not diff else 'DIFFERS: ' + ', '.join(diff)}"
              f" ({len(base)} courses: {', '.join(base)})")  # fmt: skip
    return same


def _numba_import() -> str:
    if importlib.util.find_spec("numba") is None:
        return "numba is not installed: not measured"
    code = "import time; c = time.process_time(); import numba; print(time.process_time() - c)"
    runs = [subprocess.run([sys.executable, "-c", code], capture_output=True, text=True) for _ in range(3)]
    cpus = [float(run.stdout) for run in runs]
    return f"import numba: {statistics.median(cpus):.3f} s CPU [{min(cpus):.3f}, {max(cpus):.3f}] (3 processes)"


def _spread(values: list[float], scale: float = 1e3) -> str:
    return f"{statistics.median(values) * scale:7.2f} [{min(values) * scale:.2f}, {max(values) * scale:.2f}]"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--variants", default=",".join(VARIANTS), help="comma-separated, of " + ", ".join(VARIANTS))
    ap.add_argument("--modules", default=DEFAULT_MODULES, help="comma-separated modules of meltran_viz that mypyc "
                    "and cython compile (cython-typed: --typed)")  # fmt: skip
    ap.add_argument("--pxd", type=Path, default=PXD, help="the folder of the .pxd files (default benchmarks/pxd)")
    ap.add_argument("--typed", help="comma-separated modules cython-typed compiles with their PXD/NAME.pxd "
                    "(default: all that have one)")  # fmt: skip
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--instructions", action="store_true", help="also count instructions per walk (valgrind)")
    ap.add_argument("--kernels", action="store_true", help="also time each typed function over one walk's calls")
    args = ap.parse_args()
    modules = [m.strip() for m in args.modules.split(",") if m.strip()]
    have = typed_modules(args.pxd)
    typed = [m.strip() for m in args.typed.split(",") if m.strip()] if args.typed else have
    if not typed or not set(typed) <= set(have):
        ap.error(f"--typed: no .pxd in {args.pxd} for {', '.join(sorted(set(typed) - set(have))) or 'any module'}")
    asked = [v.strip() for v in args.variants.split(",") if v.strip()]
    if not set(asked) <= set(VARIANTS):
        ap.error(f"--variants: unknown {', '.join(sorted(set(asked) - set(VARIANTS)))} (of {', '.join(VARIANTS)})")
    variants = ["python"] + [v for v in VARIANTS[1:] if v in asked]
    if importlib.util.find_spec("Cython") is None:
        variants = [v for v in variants if not v.startswith("cython")]
    with tempfile.TemporaryDirectory() as tmp:
        ready: dict[str, Path] = {}
        for name in variants:
            into = Path(tmp) / name
            into.mkdir()
            names = typed if name == "cython-typed" else modules
            print(f"{name}: compiling {', '.join(names)}" if name != "python" else "python: as it is")
            problem = _variant(name, names, into, args.pxd)
            if problem:
                print(f"{name}: did not compile: {problem}")
            else:
                ready[name] = into
        same = compare(ready)
        cpus: dict[str, list[float]] = {name: [] for name in ready}
        clis: dict[str, list[float]] = {name: [] for name in ready}
        for _ in range(args.repeats):
            for name, into in ready.items():
                clis[name].append(_cli_cpu(into))
                probe = typed[0] if name == "cython-typed" else modules[0]
                cpu, plain = _walk_cpu(into, probe)
                if plain != (name == "python"):
                    print(f"{name}: meltran_viz.{probe} was {'not ' if name == 'python' else ''}compiled")
                cpus[name].append(cpu)
        base = statistics.median(cpus["python"])
        for name, values in cpus.items():
            print(
                f"{name:12s} 20 m walk: {_spread(values)} ms CPU  {base / statistics.median(values):4.2f}x the plain"
                f" Python's speed  (median [range] over {args.repeats} fresh processes, interleaved)"
            )
        for name, values in clis.items():
            print(f"{name:12s} meltran-viz walk paper_stairs --out FILE (whole process): {_spread(values, 1.0)} s CPU")
        if args.instructions:
            instructions(ready)
        if args.kernels:
            from pxd.kernels import kernels  # (benchmarks/pxd/kernels.py: the loops of the typed functions)

            kernels({name: into for name, into in ready.items() if name in ("python", "cython-typed")}, args.repeats)
    print(_numba_import())
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
