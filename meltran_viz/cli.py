"""The headless command line: ``meltran-viz walk`` (CONTRACTS.md §2)."""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path

from .errors import MeltranError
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
        "--set",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help=f"override a parameter; names: {', '.join(field_names())}",
    )
    return parser


def _params(settings: Sequence[str], max_time: float | None) -> WalkParams:
    params = WalkParams()
    for item in settings:
        name, sep, value = item.partition("=")
        if not sep:
            raise _UsageError(f"--set expects NAME=VALUE, got '{item}'")
        params = params.with_text(name.strip(), value)
    if max_time is not None:
        if not (math.isfinite(max_time) and max_time > 0):
            raise _UsageError(f"--max-time must be a positive number of seconds, got {max_time}")
        params = params.replace(max_time=max_time)
    return params


def _write_atomic(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file and a rename."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    umask = os.umask(0)
    os.umask(umask)
    try:
        os.chmod(tmp, 0o666 & ~umask)  # as an ordinary new file, not mkstemp's 0600
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _walk(args: argparse.Namespace) -> int:
    from .terrain import Terrain
    from .walk import check_terrain, simulate

    params = _params(args.set, args.max_time)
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
    print(result.summary(), file=sys.stderr)
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``meltran-viz``; returns the exit code (0 whatever the outcome, 2 for bad input)."""
    try:
        args = _parser().parse_args(argv)
        return _walk(args)
    except (_UsageError, MeltranError, OSError, ValueError) as err:
        print(f"meltran-viz: error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
