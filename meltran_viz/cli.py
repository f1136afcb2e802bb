"""The headless command line: ``meltran-viz walk`` (CONTRACTS.md §2)."""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence
from pathlib import Path

from .errors import MeltranError, one_line, safe_text
from .files import write_atomic
from .params import WalkParams, field_names


class _UsageError(Exception):
    """Bad command-line words (exit 2)."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # type: ignore[override]
        raise _UsageError(message)


def _parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="meltran-viz", description="Meltran II adaptive walking over sensed ground.")
    sub = parser.add_subparsers(dest="command", required=True)
    walk = sub.add_parser("walk", help="simulate a whole walk headless and write the result JSON")
    walk.add_argument("terrain", type=Path, help="terrain file (meltran-terrain/1)")
    walk.add_argument("--out", type=Path, help="write the result here (default: stdout)")
    walk.add_argument("--seed", type=int, default=0, help="random seed (sensor noise, pitch phase)")
    walk.add_argument("--max-time", type=float, help="simulated time limit [s] (default 120)")
    walk.add_argument(
        "--planner",
        metavar="NAME|MODULE:NAME",
        help="foothold planner: a built-in (paper, the default; longest_step) or MODULE:NAME (CONTRACTS §6)",
    )
    walk.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help=f"override a parameter; names: {', '.join(field_names())}",
    )
    study = sub.add_parser("study", help="run a study: many walks over terrains x parameter grids x seeds (Dask)")
    study.add_argument("spec", type=Path, help="study spec (meltran-study/1, TOML)")
    study.add_argument("--out", type=Path, help="output folder (default: studies/out/NAME)")
    study.add_argument("--workers", type=int, help="local Dask worker processes (default: the number of cores)")
    study.add_argument("--scheduler", help="run on this Dask scheduler instead, e.g. tcp://HOST:8786")
    study.add_argument("--no-progress", action="store_true", help="no progress bar")
    return parser


def _study(args: argparse.Namespace) -> int:
    from .study import StudyInterrupted, load_spec, run_study

    spec = load_spec(args.spec)
    out = args.out if args.out is not None else Path("studies") / "out" / spec.name
    try:
        run = run_study(spec, out, workers=args.workers, scheduler=args.scheduler, progress=not args.no_progress)
    except StudyInterrupted as stop:
        print(f"meltran-viz: {stop}", file=sys.stderr)
        return 130
    counts = ", ".join(f"{o} {n}" for o, n in sorted(_count(run.rows).items()))
    print(f"{spec.name}: {run.total} walks ({run.ran} run now), {counts}; results in {run.out}", file=sys.stderr)
    return 0


def _count(rows: list[dict]) -> dict[str, int]:
    counts: dict[str, int] = {}
    for row in rows:
        counts[row["outcome"]] = counts.get(row["outcome"], 0) + 1
    return counts


def _params(settings: Sequence[str], max_time: float | None) -> WalkParams:
    params = WalkParams()
    for item in settings:
        name, sep, value = item.partition("=")
        if not sep:
            raise _UsageError(f"--set expects NAME=VALUE, got '{safe_text(item, 60)}'")
        params = params.with_text(name.strip(), value)
    if max_time is not None:
        if not (math.isfinite(max_time) and max_time > 0):
            raise _UsageError(f"--max-time must be a positive number of seconds, got {max_time}")
        params = params.replace(max_time=max_time)
    return params


def _write_atomic(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file and a rename (``files.write_atomic``)."""
    write_atomic(path, text, overwrite=True)


def _walk(args: argparse.Namespace) -> int:
    from .terrain import Terrain
    from .walk import check_terrain, simulate

    if not 0 <= args.seed < 2**63:
        raise _UsageError(f"--seed must be a whole number in [0, 2**63), got {one_line(args.seed)[:40]}")
    params = _params(args.set, args.max_time)
    if args.planner is not None:
        params = params.with_text("planner", args.planner)
    terrain = Terrain.load(args.terrain)
    check_terrain(terrain, params, source=str(args.terrain))
    if args.out is not None and not args.out.parent.is_dir():
        raise _UsageError(f"--out: folder {args.out.parent} does not exist")
    result = simulate(terrain, params, seed=args.seed)
    text = json.dumps(result.to_json(), allow_nan=False)
    if args.out is None:
        sys.stdout.write(text + "\n")
    else:
        _write_atomic(args.out, text + "\n")
    print(one_line(result.summary()), file=sys.stderr)
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``meltran-viz``; returns the exit code (0 whatever the outcome, 2 for bad input).

    Every refusal is one printable line (``errors.one_line``); an unexpected
    error is one line too, with exit status 1, never a traceback.
    """
    try:
        args = _parser().parse_args(argv)
        return _study(args) if args.command == "study" else _walk(args)
    except (_UsageError, MeltranError, OSError, ValueError, OverflowError, RecursionError) as err:
        print(f"meltran-viz: error: {one_line(err)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("meltran-viz: interrupted", file=sys.stderr)
        return 130
    except Exception as err:  # a bug: say so in one line, never a traceback
        print(f"meltran-viz: internal error: {type(err).__name__}: {one_line(err)}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
