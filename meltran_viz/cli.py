"""The command line ``meltran-viz``: ``walk``, ``app``, ``figures`` and ``study`` (docs/formats.md; README).

Each subcommand is one ``_add_*`` function that builds its parser and names the
function that runs it (``set_defaults(run=...)``); a new subcommand or flag is one
more such function or one more ``add_argument`` line. Heavy modules (the
simulation, viser, matplotlib) are imported only by the subcommand that needs them.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from collections.abc import Sequence
from pathlib import Path

from .cli_paths import UsageError as _UsageError
from .cli_paths import html_path, out_path, refuse_overwriting_input, result_file, stdout_to_stderr
from .errors import MeltranError, ParameterError, one_line, safe_text
from .files import write_atomic as _write_file
from .param_docs import parameters_help
from .params import WalkParams
from .resources import find_terrain, preset_names

PROG = "meltran-viz"


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # type: ignore[override]
        raise _UsageError(message)


def _terrain_help() -> str:
    return f"terrain file (meltran-terrain/1, docs/formats.md) or a preset's name: {', '.join(preset_names())}"


class _Version(argparse.Action):
    """``--version``: the installed package's version (pyproject.toml), looked up only when asked (the lookup
    costs some 15 ms of CPU, which every command would pay if the text were made with the parser)."""

    def __init__(self, option_strings: Sequence[str], dest: str, **kwargs: object) -> None:
        super().__init__(option_strings, dest, nargs=0, default=argparse.SUPPRESS, help=str(kwargs.get("help")))

    def __call__(self, parser: argparse.ArgumentParser, *args: object) -> None:
        from importlib.metadata import PackageNotFoundError, version

        try:
            text = version("meltran_viz")
        except PackageNotFoundError:  # a bare checkout on PYTHONPATH, not installed
            text = "unknown"
        from meltran_viz.native import status

        print(f"{parser.prog} {text} ({status()})")  # to stdout, as argparse's own version action
        parser.exit()


def _parser(prog: str = PROG) -> argparse.ArgumentParser:
    parser = _Parser(
        prog=prog,
        description="Meltran II walking over ground it senses 30 cm ahead (Kajita & Tani): "
        "headless walks, the browser playground, the paper's figures and studies of many walks. "
        "Units are SI (m, s, kg, N).",
        epilog=f"'{prog} COMMAND --help' explains each command and its parameters with units.",
    )
    parser.add_argument("--version", action=_Version, help="print the version and exit")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND", parser_class=_Parser)
    _add_walk(sub)
    _add_app(sub)
    _add_figures(sub)
    _add_study(sub)
    return parser


def _add_walk(sub: argparse._SubParsersAction) -> None:
    walk = sub.add_parser(
        "walk",
        help="simulate a whole walk headless and write the result JSON (meltran-walk/1)",
        description="Simulate a whole walk (sensing, maps, foothold planning, LIPM control) without a\n"
        "browser; write the result JSON (docs/formats.md) and a one-line summary to stderr.\n"
        "Exit 0 whatever the outcome, 2 on bad input.",
        epilog=parameters_help(),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    walk.add_argument("terrain", help=_terrain_help())
    walk.add_argument("--out", help="write the result JSON to this file ('-' or absent: stdout)")
    walk.add_argument(
        "--html", help="also write a self-contained HTML replay of the walk (the 3D scene, plays offline)"
    )
    walk.add_argument(
        "--seed", type=int, default=0, help="random seed: sensor noise and dropouts, body-pitch phase (default 0)"
    )
    walk.add_argument("--max-time", type=float, help="simulated time limit [s] (default 120)")
    walk.add_argument(
        "--planner",
        metavar="NAME|MODULE:NAME",
        help="foothold planner: a built-in (paper, the default; longest_step) or MODULE:NAME (docs/formats.md §6)",
    )
    walk.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help="a parameter, see below")
    walk.set_defaults(run=_walk)


def _add_app(sub: argparse._SubParsersAction) -> None:
    app = sub.add_parser("app", help="serve the browser playground (also: python app.py)", description=_APP_ABOUT)
    app_arguments(app)


_APP_ABOUT = "Serve the playground: each browser tab gets its own terrain, walk and controls. Ctrl-C stops it."


def app_arguments(app: argparse.ArgumentParser) -> None:
    """The words of ``meltran-viz app`` and ``python app.py`` (the same command)."""
    app.add_argument("--terrain", default="paper_stairs", help=_terrain_help() + " (default paper_stairs)")
    app.add_argument("--host", default="127.0.0.1", help="address to listen on (default 127.0.0.1: this machine "
                     "only; 0.0.0.0: every interface, reachable from other machines)")  # fmt: skip
    app.add_argument("--port", type=int, default=8080, help="port (default 8080; if busy, the next free one)")
    app.add_argument(
        "--allow-origin",
        action="append",
        default=[],
        metavar="https://NAME[:PORT]",
        help="another web origin whose pages may drive the playground (repeatable; default: none)",
    )
    app.add_argument("--max-sessions", type=int, default=16, help="browser tabs served at once (default 16)")
    app.add_argument(
        "--planner",
        action="append",
        default=[],
        metavar="MODULE:NAME",
        help="a planner of your own the page offers besides the built-ins (repeatable; loaded at start). Served "
        "on loopback a page may also type any MODULE:NAME; beyond it, only these",
    )
    app.set_defaults(run=_app)


def _add_figures(sub: argparse._SubParsersAction) -> None:
    figures = sub.add_parser(
        "figures",
        help="draw the paper's Figs 6, 11, 12 and x/x_ref from a result JSON (PNG and SVG)",
        description="Draw paper-style figures from a 'walk' result: Fig 6 (sensed profile, dy of eq 11, "
        "detected steps, landing-area map), Fig 11 (stick picture, footholds by pattern), Fig 12 (each foot's "
        "displacement from the hip) and x / x_ref of eq (3). Needs matplotlib: pip install 'meltran_viz[figures]'.",
    )
    figures.add_argument("result", help="a result JSON written by 'meltran-viz walk --out'")
    figures.add_argument("--out", default="figures", help="folder for the PNG and SVG files (default ./figures)")
    figures.set_defaults(run=_figures)


def _add_study(sub: argparse._SubParsersAction) -> None:
    study = sub.add_parser(
        "study",
        help="run a study: many walks over terrains x parameter grids x seeds (Dask)",
        description="Run every walk of a study spec (meltran-study/1, TOML) on Dask and write walks.csv/.parquet, "
        "summary.csv, plots and report.html into the output folder; run it again to resume where it stopped.",
    )
    study.add_argument("spec", type=Path, help="study spec (meltran-study/1, TOML)")
    study.add_argument("--out", type=Path, help="output folder (default: studies/out/NAME)")
    study.add_argument("--workers", type=int, help="local Dask worker processes (default: the number of cores)")
    study.add_argument("--scheduler", help="run on this Dask scheduler instead, e.g. tcp://HOST:8786")
    study.add_argument("--no-progress", action="store_true", help="no progress bar")
    study.set_defaults(run=_study)


def _study(args: argparse.Namespace) -> int:
    from .study import StudyInterrupted, load_spec, run_study

    spec = load_spec(args.spec)
    out = args.out if args.out is not None else Path("studies") / "out" / spec.name
    try:
        run = run_study(spec, out, workers=args.workers, scheduler=args.scheduler, progress=not args.no_progress)
    except StudyInterrupted as stop:
        print(f"meltran-viz: {stop}", file=sys.stderr)
        return 130
    for part in run.set_aside:
        print(
            f"meltran-viz: note: {part} held lines that are not rows; set aside, their walks ran again", file=sys.stderr
        )
    errors = [r for r in run.rows if r["outcome"] == "error"]
    if errors:  # a walk that raised (a parameter the robot cannot carry out, a planner that failed): say why
        first = errors[0]
        print(
            one_line(
                f"meltran-viz: note: {len(errors)} walk{'s' * (len(errors) > 1)} ended in error (outcome 'error' in"
                f" walks.csv); the first, {first.get('terrain')} seed {first.get('seed')}: {first['reason']}"
            ),
            file=sys.stderr,
        )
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
        try:
            params = params.replace(max_time=max_time)
        except ParameterError as err:  # named as typed: --max-time, not the parameter it sets
            raise _UsageError(f"--max-time {max_time:g}: {err.problem}") from None
    return params


def _terrain_path(text: str) -> Path:
    """The terrain file ``text`` names (a path or a preset), or a usage error listing the presets."""
    if not text.strip():
        raise _UsageError(f"terrain: give a file or a preset's name ({', '.join(preset_names())})")
    path = find_terrain(text)
    if not path.exists() and path.name == text:
        raise _UsageError(f"terrain '{text}': no such file, and no preset of that name ({', '.join(preset_names())})")
    return path


def write_atomic(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file and a rename (``files.write_atomic``)."""
    _write_file(path, text, overwrite=True)


def _walk(args: argparse.Namespace) -> int:
    from .terrain import Terrain
    from .walk import check_terrain, simulate

    if not 0 <= args.seed < 2**63:
        raise _UsageError(f"--seed must be a whole number in [0, 2**63), got {one_line(args.seed)[:40]}")
    params = _params(args.set, args.max_time)
    if args.planner is not None:
        params = params.with_text("planner", args.planner)
    out = out_path(args.out)
    source = _terrain_path(args.terrain)
    terrain = Terrain.load(source)
    check_terrain(terrain, params, source=str(source))
    html = html_path(args.html)
    refuse_overwriting_input(out, html, source)
    if out is None:  # the result goes to stdout: what a planner prints goes to stderr, not into the JSON
        with stdout_to_stderr():
            result = simulate(terrain, params, seed=args.seed)
    else:
        result = simulate(terrain, params, seed=args.seed)
    text = json.dumps(result.to_json(), allow_nan=False)
    if out is None:
        sys.stdout.write(text + "\n")
    else:
        write_atomic(out, text + "\n")
    if html is not None:  # viser is imported only for this (the core never needs it)
        from .viz.export import Ending, write_replay
        from .walk import default_model

        ending = Ending(result.plant, result.outcome, result.reason)
        write_replay(html, result.log, terrain, default_model(), result.sim_time, ending)
    print(one_line(result.summary()), file=sys.stderr)
    return 0


def _app(args: argparse.Namespace) -> int:
    from .netcheck import free_port
    from .viz.server import check_server_args

    check_server_args(args.host, args.port, args.allow_origin, args.max_sessions)
    free_port(args.host, args.port)  # port range, host, bind: refused before the (slower) model and viser load
    terrain = _terrain_path(args.terrain)
    from .viz.launch import serve

    serve(
        terrain,
        host=args.host,
        port=args.port,
        say=lambda line: print(line, flush=True),
        allow_origins=tuple(args.allow_origin),
        max_sessions=args.max_sessions,
        planners=tuple(args.planner),
    )
    return 0


def _figures(args: argparse.Namespace) -> int:
    from .figures import draw_figures, load_result

    doc = load_result(result_file(Path(args.result)))
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise _UsageError(f"--out: {out} is a file; give a folder for the figures")
    try:
        written = draw_figures(doc, out)
    except OSError as err:  # the folder cannot be made or written in
        raise _UsageError(f"--out: cannot write the figures in {out}: {err.strerror or err}") from None
    print(f"{len(written)} files in {out}: {', '.join(p.name for p in written)}", file=sys.stderr)
    return 0


def app_main(argv: Sequence[str] | None = None, prog: str = "app.py") -> int:
    """``python app.py``: the ``app`` command on its own; returns the exit code."""
    parser = _Parser(prog=prog, description=_APP_ABOUT)
    app_arguments(parser)
    return _run(parser, argv, prog)


def main(argv: Sequence[str] | None = None, prog: str = PROG) -> int:
    """Entry point of ``meltran-viz``; returns the exit code (0 whatever the outcome, 2 for bad input)."""
    one_blas_thread()
    return _run(_parser(prog), argv, prog)


def one_blas_thread() -> None:
    """OpenBLAS starts a thread per core when numpy is imported; the engine's linear algebra is 3x3 and 5x5, so
    they only spin: about 0.1 s of CPU in a whole ``walk paper_stairs`` process (0.467 -> 0.367 s, medians of 7
    alternated processes each; benchmarks/bench_walk.py prints the CLI figure). One thread unless the user set it
    (read only before numpy is first imported; a study's Dask workers inherit it, as Dask advises)."""
    if "numpy" not in sys.modules:
        os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")


def _run(parser: argparse.ArgumentParser, argv: Sequence[str] | None, prog: str) -> int:
    try:
        args = parser.parse_args(argv)
        return int(args.run(args))
    except (_UsageError, MeltranError, OSError, ValueError, OverflowError, RecursionError) as err:
        print(f"{prog}: error: {one_line(err)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        return 130
    except Exception as err:  # a bug: say so in one line, never a traceback
        print(f"{prog}: internal error: {type(err).__name__}: {one_line(err)}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
