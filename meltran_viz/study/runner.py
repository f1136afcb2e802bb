"""Run a study on Dask: a local cluster by default, or any Dask scheduler, resumable and interruptible.

Walks travel in batches (one Dask task each) so that the scheduler's cost per
task stays small next to the walks. Each finished batch is written at once as
a part file (atomic rename) in ``DIR/parts/``; the tables, the summary and the
report are rebuilt from the parts. A re-run of the same spec into the same
folder skips every walk whose key is already in a part.
"""

from __future__ import annotations

import contextlib
import json
import logging
import math
import os
import sys
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import safe_text
from ..files import write_atomic
from .spec import StudyError, StudySpec, WalkJob
from .walks import failed_row, run_batch

RUN_FORMAT = "meltran-study-run/1"


class StudyInterrupted(Exception):
    """Ctrl-C during a study: what finished is kept."""

    def __init__(self, done: int, total: int, out: Path) -> None:
        self.done, self.total, self.out = done, total, out
        super().__init__(f"stopped: {done} of {total} walks kept in {out}; run the same command again to resume")


@dataclass(frozen=True)
class StudyRun:
    """What a finished ``run_study`` left in its folder."""

    out: Path
    total: int  # walks in the study
    ran: int  # walks run by this call (the rest were there already)
    rows: list[dict[str, Any]]  # every walk, in the study's order
    files: tuple[Path, ...]  # tables, summary, plots, report
    set_aside: tuple[Path, ...] = ()  # damaged parts found on resuming, kept as NAME.damaged (their walks re-run)


OUTPUT_NAMES = ("walks.csv", "walks.parquet", "summary.csv", "report.html")  # what a study rewrites in its folder


def _refuse_foreign_outputs(spec: StudySpec, out: Path) -> None:
    """A folder that is not a study's (no study.json) but holds a file a study would write over, such as one's
    own report.html: refused before anything is written (``--out .`` replaced them)."""
    for name in OUTPUT_NAMES:
        if os.path.lexists(out / name):
            raise StudyError(
                str(spec.source),
                "--out",
                f"{out} holds a {name} that is not a study's (no study.json): choose another folder",
            )


def _prepare(spec: StudySpec, out: Path) -> None:
    """Create the folder, or check that it holds this study (and clear temporary files left by a kill)."""
    stamp = {"format": RUN_FORMAT, "name": spec.name, "digest": spec.digest, "walks": len(spec.jobs)}
    if out.is_dir() and not (out / "study.json").is_file():
        _refuse_foreign_outputs(spec, out)
    try:
        (out / "parts").mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise StudyError(str(spec.source), "--out", f"a folder that can be created: {err.strerror or err}") from None
    marker = out / "study.json"
    if marker.is_file():
        try:
            old = json.loads(marker.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            old = {}
        old = old if isinstance(old, dict) else {}  # a study.json that is not one: another study's folder
        if old.get("digest") != spec.digest:
            raise StudyError(
                str(spec.source), "--out", f"{out} holds another study ({old.get('name', '?')}): choose another folder"
            )
    else:
        write_atomic(marker, json.dumps(stamp, indent=1) + "\n", overwrite=True)
    for tmp in (out / "parts").glob(".*.tmp"):
        tmp.unlink(missing_ok=True)


def read_parts(out: Path) -> list[dict[str, Any]]:
    """Every row written so far (each part is a JSON-lines file), one per walk key (two runs into one folder
    at once write some walks twice, in parts of different batches); a line that is not a row is left out."""
    rows: dict[str, dict[str, Any]] = {}
    for part in sorted((out / "parts").glob("part-*.jsonl")):
        for row in _rows_of(part):
            if row is not None:
                rows.setdefault(row["key"], row)
    return list(rows.values())


def _rows_of(part: Path) -> list[dict[str, Any] | None]:
    """The rows of one part file, None for each line that is not one (and one None for an unreadable file)."""
    try:
        lines = part.read_text(encoding="utf-8", errors="replace").splitlines()
    except OSError:
        return [None]
    rows: list[dict[str, Any] | None] = []
    for line in filter(str.strip, lines):
        try:
            row = json.loads(line)
        except ValueError:
            row = None
        ok = isinstance(row, dict) and isinstance(row.get("key"), str) and type(row.get("index")) is int
        ok = ok and all(isinstance(row.get(k), str) for k in ("outcome", "reason"))  # what the tables read
        rows.append(row if ok else None)
    return rows


def _set_aside(spec: StudySpec, out: Path) -> tuple[Path, ...]:
    """Keep each damaged part (a line that is not a row, or a row of a key this study does not have at that
    index: a part edited by hand, a disk that lost a block) as ``NAME.damaged`` and write its good rows back:
    the walks of its bad lines run again, and no row that parsed is lost."""
    jobs = {j.key: j.index for j in spec.jobs}
    kept = []
    for part in sorted((out / "parts").glob("part-*.jsonl")):
        rows = _rows_of(part)
        good = [r for r in rows if r is not None and jobs.get(r["key"]) == r["index"]]
        if len(good) == len(rows):
            continue
        copy = part.with_name(part.name + ".damaged")
        write_atomic(copy, part.read_bytes(), overwrite=True)
        part.unlink()
        if good:
            _write_part(out, good)
        kept.append(copy)
    return tuple(kept)


def _write_part(out: Path, rows: list[dict[str, Any]]) -> None:
    first = min(r["index"] for r in rows)
    name = f"part-{first:09d}-{rows[0]['key'][:8]}.jsonl"
    write_atomic(
        out / "parts" / name, "".join(json.dumps(r, allow_nan=False, default=str) + "\n" for r in rows), overwrite=True
    )


def _batches(jobs: list[WalkJob], workers: int) -> Iterator[list[WalkJob]]:
    """Batches of about a tenth of a worker's share, 1 to 20 walks each."""
    size = max(1, min(20, math.ceil(len(jobs) / (10 * max(1, workers)))))
    for i in range(0, len(jobs), size):
        yield jobs[i : i + size]


@contextlib.contextmanager
def _client(workers: int, scheduler: str | None) -> Iterator[Any]:
    """A Dask client: on ``scheduler`` if given, else on a LocalCluster of ``workers`` processes."""
    import dask
    from dask.distributed import Client, LocalCluster

    if scheduler is not None:
        try:
            client = Client(scheduler, timeout="10s")
        except (OSError, TimeoutError, ValueError) as err:
            raise StudyError(safe_text(scheduler, 80), "--scheduler", f"a reachable Dask scheduler: {err}") from None
        with client:
            if not client.scheduler_info().get("workers"):  # else a silent wait: nothing runs until one joins
                where = safe_text(scheduler, 80)
                print(f"meltran-viz: note: {where} has no workers yet; the walks wait for one", file=sys.stderr)
            yield client
        return
    # A batch whose walk kills its worker is given up after one more try (it becomes error rows).
    with dask.config.set({"distributed.scheduler.allowed-failures": 1}):
        cluster = LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            dashboard_address=":0",  # any free port (None would mean the scheduler's default 8787)
            silence_logs=logging.CRITICAL,
        )
        with cluster, Client(cluster) as client:
            yield client


def _progress(total: int, done: int, enabled: bool) -> Any:
    from tqdm import tqdm

    return tqdm(total=total, initial=done, unit="walk", desc="study", disable=not enabled, file=sys.stderr)


def run_study(
    spec: StudySpec,
    out: Path,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    walk: Callable[[WalkJob], dict[str, Any]] | None = None,
    progress: bool = True,
    figures: bool = True,
) -> StudyRun:
    """Run every walk of ``spec`` not yet in ``out``; write tables, summary, plots and report."""
    from .tables import write_outputs

    workers = (os.cpu_count() or 1) if workers is None else workers  # 0 is refused below, not "all cores"
    if workers < 1 or workers > 256:
        raise StudyError(str(spec.source), "--workers", f"a whole number in [1, 256], got {workers}")
    _prepare(spec, out)
    set_aside = _set_aside(spec, out)
    done = {r["key"] for r in read_parts(out)}
    todo = [j for j in spec.jobs if j.key not in done]
    ran = 0
    if todo:
        bar = _progress(len(spec.jobs), len(spec.jobs) - len(todo), progress)
        try:
            ran = _run(todo, out, workers, scheduler, walk, bar)
        except KeyboardInterrupt:
            rows = sorted(read_parts(out), key=lambda r: r["index"])
            write_outputs(spec, rows, out, figures=False)
            raise StudyInterrupted(len(rows), len(spec.jobs), out) from None
    rows = sorted(read_parts(out), key=lambda r: r["index"])
    files = write_outputs(spec, rows, out, figures=figures)
    return StudyRun(out, len(spec.jobs), ran, rows, files, set_aside)


def _run(
    todo: list[WalkJob],
    out: Path,
    workers: int,
    scheduler: str | None,
    walk: Callable[[WalkJob], dict[str, Any]] | None,
    bar: Any,
) -> int:
    from dask.distributed import as_completed

    ran = 0
    with bar, _client(workers, scheduler) as client:
        batches = {client.submit(run_batch, b, walk, pure=False): b for b in _batches(todo, workers)}
        try:
            for future in as_completed(batches):
                try:
                    rows = future.result()
                except Exception as err:  # the worker died or the task failed: the walks become error rows
                    rows = [failed_row(job, err) for job in batches[future]]
                _write_part(out, rows)
                ran += len(rows)
                bar.update(len(rows))
        except KeyboardInterrupt:
            client.cancel(list(batches))
            raise
    return ran
