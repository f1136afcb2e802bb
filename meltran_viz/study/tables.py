"""A study's tables: one row per walk (Parquet and CSV) and the rates per grid cell (summary.csv)."""

from __future__ import annotations

import csv
import io
from collections import Counter, defaultdict
from pathlib import Path
from typing import Any

from ..files import write_atomic
from .spec import StudySpec
from .walks import RESULT_COLUMNS, ROW_FIRST

OUTCOMES = ("goal", "stopped", "fell", "timeout", "error")
TIMING = ("wall_time", "cpu_time")  # the only columns that differ between two runs of one spec


def columns(spec: StudySpec, rows: list[dict[str, Any]]) -> list[str]:
    """Identity first, then the grid axes, every other parameter, and the results."""
    seen = dict.fromkeys([*ROW_FIRST, *spec.axes])
    for row in rows:
        seen |= dict.fromkeys(k for k in row if k not in RESULT_COLUMNS)
    return [*seen, *RESULT_COLUMNS]


def _csv_text(header: list[str], rows: list[dict[str, Any]]) -> str:
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=header, restval="", extrasaction="ignore", lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return buffer.getvalue()


def _cell(row: dict[str, Any], axes: tuple[str, ...]) -> tuple[Any, ...]:
    return tuple(row.get(a) for a in axes)


def summary(spec: StudySpec, rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Per grid cell (one value of each axis): walk count, outcome counts and rates, mean stepping gaits."""
    cells: dict[tuple[Any, ...], list[dict[str, Any]]] = defaultdict(list)
    for row in rows:
        cells[_cell(row, spec.axes)].append(row)
    order = {_cell(r, spec.axes): r["index"] for r in reversed(rows)}
    table = []
    for cell in sorted(cells, key=lambda c: order[c]):
        group = cells[cell]
        counts = Counter(r["outcome"] for r in group)
        entry: dict[str, Any] = dict(zip(spec.axes, cell, strict=True)) | {"walks": len(group)}
        entry |= {o: counts.get(o, 0) for o in OUTCOMES}
        entry |= {f"{o}_rate": round(counts.get(o, 0) / len(group), 6) for o in OUTCOMES}
        gaits = [r["stepping_gait_uses"] for r in group if r.get("stepping_gait_uses") is not None]
        entry["stepping_gait_uses_mean"] = round(sum(gaits) / len(gaits), 6) if gaits else None
        verdicts = [r["feasible"] for r in group if r.get("feasible") is not None]
        entry["feasible_rate"] = round(sum(verdicts) / len(verdicts), 6) if verdicts else None
        table.append(entry)
    return table


def _parquet(rows: list[dict[str, Any]], header: list[str]) -> bytes | None:
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return None
    table = pa.Table.from_pylist([{k: r.get(k) for k in header} for r in rows])
    sink = pa.BufferOutputStream()
    pq.write_table(table, sink)
    return sink.getvalue().to_pybytes()


def write_outputs(spec: StudySpec, rows: list[dict[str, Any]], out: Path, *, figures: bool = True) -> tuple[Path, ...]:
    """walks.csv (and walks.parquet where pyarrow is installed), summary.csv, plots and report.html."""
    header = columns(spec, rows)
    written = [out / "walks.csv", out / "summary.csv"]
    write_atomic(written[0], _csv_text(header, rows), overwrite=True)
    cells = summary(spec, rows)
    write_atomic(written[1], _csv_text(list(cells[0]) if cells else list(spec.axes), cells), overwrite=True)
    data = _parquet(rows, header)
    if data is not None:
        write_atomic(out / "walks.parquet", data, overwrite=True)
        written.append(out / "walks.parquet")
    if figures and rows:
        from .report import write_report

        written += write_report(spec, cells, rows, out)
    return tuple(written)
