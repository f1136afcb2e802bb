"""A study's rows without Dask: an error row carries every parameter as a walk that ran reports it."""

from __future__ import annotations

import textwrap
from pathlib import Path

from meltran_viz.study import load_spec
from meltran_viz.study.walks import job_row

SPEC = """
format = "meltran-study/1"
name = "gains"
seeds = [0]
[terrains]
presets = ["flat"]
[params]
k_d = [53.0, 6000.0]
max_time = 2.0
"""


def test_an_error_row_has_the_model_d_like_the_rows_that_ran(tmp_path: Path) -> None:
    """k_d = 6000 cannot hold the pendulum (its walk raises): its row is `error`, and its `d` column is the URDF's
    half foot length that the walked row reports, not empty."""
    path = tmp_path / "gains.toml"
    path.write_text(textwrap.dedent(SPEC), encoding="utf-8")
    walked, refused = (job_row(job) for job in load_spec(path).jobs)
    assert walked["outcome"] == "timeout" and refused["outcome"] == "error"
    assert "spectral radius" in refused["reason"]
    assert walked["d"] == refused["d"] == 0.04
