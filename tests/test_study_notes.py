"""What `meltran-viz study` tells a user about walks that could not be walked (docs/study.md)."""

from __future__ import annotations

import csv
import textwrap
from pathlib import Path

import pytest

from meltran_viz.cli import main

SPEC = """
format = "meltran-study/1"
name = "reach"
[terrains]
presets = ["flat"]
[params]
y_c = [0.25, 0.9]
max_time = 10.0
"""


def test_a_grid_value_the_legs_cannot_carry_out_is_an_error_row_and_the_cli_says_why(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """y_c = 0.9 m (beyond the legs' reach) in a grid: its walk is a row with outcome `error` naming y_c (the
    contract's "a walk that raises is a row"; the spec is valid), the other walks run, exit 0, and stderr has
    one note line with the count and the first reason (before, only "error 1" in the summary)."""
    spec = tmp_path / "spec.toml"
    spec.write_text(textwrap.dedent(SPEC), encoding="utf-8")
    out = tmp_path / "out"
    assert main(["study", str(spec), "--out", str(out), "--workers", "1", "--no-progress"]) == 0
    with (out / "walks.csv").open(encoding="utf-8") as f:
        rows = {float(r["y_c"]): r for r in csv.DictReader(f)}
    assert rows[0.25]["outcome"] == "goal"
    assert rows[0.9]["outcome"] == "error" and "parameter 'y_c': the legs cannot carry it out" in rows[0.9]["reason"]
    notes = [line for line in capsys.readouterr().err.splitlines() if line.startswith("meltran-viz: note:")]
    assert len(notes) == 1 and "1 walk ended in error" in notes[0] and "flat seed 0" in notes[0]
    assert "parameter 'y_c'" in notes[0] and len(notes[0]) <= 400


def test_a_scheduler_without_workers_is_said_at_once(capsys: pytest.CaptureFixture[str]) -> None:
    """`--scheduler` naming a Dask scheduler that has no worker: one note line on stderr says the walks wait
    for one (the study sat silent at 0 walks)."""
    from dask.distributed import LocalCluster

    from meltran_viz.study.runner import _client

    with (
        LocalCluster(n_workers=0, processes=False, dashboard_address=":0") as cluster,
        _client(1, cluster.scheduler_address),
    ):
        pass
    notes = [line for line in capsys.readouterr().err.splitlines() if line.startswith("meltran-viz: note:")]
    assert len(notes) == 1 and "has no workers yet" in notes[0] and cluster.scheduler_address in notes[0]
