"""A small study run while a browser tab watches: walks in worker processes, rows collected as they finish.

The browser's Study tab builds a ``meltran-study/1`` document from two chosen
parameters (or one parameter against random staircases), and a ``LiveStudy``
runs its walks in a process pool (off the session's thread and off its GIL, so
playback stays smooth); the tab polls ``rows()`` and draws the heatmap from
``grid()``. The same spec checks and the same walk function as the command line.
"""

from __future__ import annotations

import functools
import threading
from collections import Counter
from concurrent.futures import Executor, Future
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .spec import StudySpec, WalkJob, parse_spec
from .walks import failed_row, run_batch

MAX_LIVE_WALKS = 400  # a live study is small; larger ones belong on the command line


@dataclass(frozen=True)
class Cell:
    """One heatmap cell: its axis values, outcome counts and the walk a click opens."""

    x: Any
    y: Any
    counts: dict[str, int]
    walks: int  # finished
    total: int  # planned
    open_job: int | None  # index of the walk to open (the first that did not reach the goal, else the first)

    @property
    def goal_rate(self) -> float | None:
        return self.counts.get("goal", 0) / self.walks if self.walks else None


def live_spec(
    x: tuple[str, list[Any]],
    y: tuple[str, list[Any]] | None,
    terrains: dict[str, Any],
    base: dict[str, Any] | None = None,
) -> StudySpec:
    """The spec of a live study: parameter x against parameter y, or (``y`` None) x against ``terrains``.

    ``terrains`` is the spec's [terrains] table (e.g. ``{"documents": [doc]}`` or ``{"random": {...}}``);
    ``base`` the other parameters as fixed values (the axes override them).
    """
    params = dict(base or {}) | {x[0]: x[1]}
    if y is not None:
        params[y[0]] = y[1]
    doc = {"format": "meltran-study/1", "name": "live", "terrains": terrains, "params": params}
    return parse_spec(doc, "study tab", Path.cwd(), max_walks=MAX_LIVE_WALKS)  # refused before listing a job


class LiveStudy:
    """The walks of ``spec`` submitted to ``executor``; thread-safe reads of what has finished."""

    def __init__(self, spec: StudySpec, executor: Executor, x_axis: str, y_axis: str) -> None:
        self.spec, self.x_axis, self.y_axis = spec, x_axis, y_axis
        self._lock = threading.Lock()
        self._rows: list[dict[str, Any]] = []
        self._futures: list[Future] = []
        for job in spec.jobs:
            try:
                future = executor.submit(run_batch, [job])
            except RuntimeError as err:  # the pool is broken or shut down: the walk is an error row
                with self._lock:
                    self._rows.append(failed_row(job, err))
                continue
            future.add_done_callback(functools.partial(self._collect, job=job))
            self._futures.append(future)

    def _collect(self, future: Future, job: WalkJob) -> None:
        if future.cancelled():
            return
        try:
            rows = future.result()
        except Exception as err:  # the pool broke (a worker died): the walk is an error row, the tab lives on
            rows = [failed_row(job, err)]
        with self._lock:
            self._rows += rows

    def cancel(self) -> None:
        """Drop the walks not started yet."""
        for future in self._futures:
            future.cancel()

    @property
    def done(self) -> bool:
        return all(f.done() for f in self._futures)

    def rows(self) -> list[dict[str, Any]]:
        with self._lock:
            return sorted(self._rows, key=lambda r: r["index"])

    def job(self, index: int) -> WalkJob:
        return self.spec.jobs[index]

    def _value(self, job: WalkJob, axis: str) -> Any:
        return (dict(job.params) | dict(job.terrain.columns) | {"terrain": job.terrain.label}).get(axis)

    def grid(self) -> tuple[list[Any], list[Any], dict[tuple[Any, Any], Cell]]:
        """(x values, y values, cells): every planned cell, with what has finished in it."""
        rows = {r["index"]: r for r in self.rows()}
        groups: dict[tuple[Any, Any], list[WalkJob]] = {}
        for job in self.spec.jobs:
            groups.setdefault((self._value(job, self.x_axis), self._value(job, self.y_axis)), []).append(job)
        cells = {}
        for (x, y), jobs in groups.items():
            finished = [rows[j.index] for j in jobs if j.index in rows]
            counts = Counter(r["outcome"] for r in finished)
            misses = [r["index"] for r in finished if r["outcome"] != "goal"]
            first = misses[0] if misses else (finished[0]["index"] if finished else None)
            cells[(x, y)] = Cell(x, y, dict(counts), len(finished), len(jobs), first)
        xs = list(dict.fromkeys(k[0] for k in groups))
        ys = list(dict.fromkeys(k[1] for k in groups))
        return xs, ys, cells
