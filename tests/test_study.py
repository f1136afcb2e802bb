"""Studies (meltran-study/1): spec checks, Dask runs, tables, resume, determinism, errors, Ctrl-C."""

from __future__ import annotations

import csv
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import cloudpickle
import pytest

from meltran_viz.cli import main
from meltran_viz.study import StudyError, load_spec, read_parts, run_study
from meltran_viz.study.walks import simulate_job

cloudpickle.register_pickle_by_value(sys.modules[__name__])  # the walk functions below travel to Dask workers

GRID = """
format = "meltran-study/1"
name = "grid"
description = "ditch width x s_max"
seeds = [0]
[terrains]
ditch = { width = [0.04, 0.20] }
[params]
s_max = [0.14, 0.16]
max_time = 30.0
"""


def _spec(tmp_path: Path, text: str, name: str = "spec.toml") -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    return path


def _rows(path: Path) -> list[dict[str, str]]:
    with path.open(encoding="utf-8") as f:
        return list(csv.DictReader(f))


def _without_timing(rows: list[dict[str, str]]) -> list[dict[str, str]]:
    return [{k: v for k, v in r.items() if k not in ("wall_time", "cpu_time")} for r in rows]


@pytest.fixture(scope="module")
def grid_run(tmp_path_factory: pytest.TempPathFactory):
    tmp = tmp_path_factory.mktemp("grid")
    spec = load_spec(_spec(tmp, GRID))
    return spec, run_study(spec, tmp / "out", workers=2, progress=False)


def test_spec_expands_every_combination_with_its_axes(tmp_path: Path) -> None:
    """Generators' lists and parameter lists are grid axes; each combination x seed is one job with a stable key."""
    spec = load_spec(_spec(tmp_path, GRID.replace("seeds = [0]", "seeds = { from = 3, count = 2 }")))
    assert spec.axes == ("ditch_width", "s_max")
    assert len(spec.jobs) == 2 * 2 * 2
    assert [j.seed for j in spec.jobs[:2]] == [3, 4]
    assert len({j.key for j in spec.jobs}) == len(spec.jobs)
    again = load_spec(_spec(tmp_path, GRID.replace("seeds = [0]", "seeds = { from = 3, count = 2 }"), "b.toml"))
    assert [j.key for j in again.jobs] == [j.key for j in spec.jobs]


def test_ranges_presets_and_random_terrains(tmp_path: Path) -> None:
    """A range {from, to, count} is an axis; presets and Terrain.random seeds are terrains."""
    spec = load_spec(
        _spec(
            tmp_path,
            """
            format = "meltran-study/1"
            name = "mix"
            [terrains]
            presets = ["flat", "paper_stairs"]
            random = { seeds = { from = 0, count = 3 }, length = 3.0, step = [0.01, 0.02] }
            [params]
            sensor_noise = { from = 0.0, to = 0.002, count = 3 }
            """,
        )
    )
    assert spec.axes == ("terrain", "sensor_noise")
    assert len(spec.jobs) == (2 + 3) * 3
    assert sorted({dict(j.params)["sensor_noise"] for j in spec.jobs}) == [0.0, 0.001, 0.002]
    assert {j.terrain.label for j in spec.jobs} >= {"flat", "paper_stairs", "random_0", "random_2"}


@pytest.mark.parametrize(
    ("text", "field"),
    [
        ('format = "meltran-study/2"\nname = "x"\n[terrains]\npresets = ["flat"]', "format"),
        ('format = "meltran-study/1"\nname = "a b"\n[terrains]\npresets = ["flat"]', "name"),
        ('format = "meltran-study/1"\nname = "x"\n[terrains]\npresets = ["nope"]', "terrains.presets"),
        (
            'format = "meltran-study/1"\nname = "x"\n[terrains]\npresets = ["flat"]\n[params]\ns_maxx = 1',
            "params.s_maxx",
        ),
        (
            'format = "meltran-study/1"\nname = "x"\n[terrains]\npresets = ["flat"]\n[params]\ns_max = [0.16, -1]',
            "params.s_max",
        ),
        ('format = "meltran-study/1"\nname = "x"\nseeds = [-1]\n[terrains]\npresets = ["flat"]', "seeds"),
        ('format = "meltran-study/1"\nname = "x"\n[terrains]\nditch = { width = [0.0] }', "terrains.ditch"),
        ('format = "meltran-study/1"\nname = "x"\n[terrains]\nrandom = { lenght = 3 }', "terrains.random.lenght"),
        (
            'format = "meltran-study/1"\nname = "x"\n[terrains]\npresets = ["flat"]\n'
            "[params]\ns_max = [0.14, 0.16]\ns_d = 0.15",
            "params.s_max",
        ),
        (
            'format = "meltran-study/1"\nname = "x"\n[terrains]\npresets = ["flat"]\n'
            "[params]\ns_max = [0.14, 0.16]\ns_d = [0.12, 0.15]",
            "params",
        ),
        ('format = "meltran-study/1"\nname = "x"\n[terrains]\npresets = ["flat"\n', "<toml>"),
    ],
)
def test_bad_specs_are_refused_naming_the_field(tmp_path: Path, text: str, field: str) -> None:
    """A bad spec is a StudyError naming the file and the field, in one line."""
    with pytest.raises(StudyError) as info:
        load_spec(_spec(tmp_path, text))
    assert info.value.field == field
    assert "\n" not in str(info.value) and str(tmp_path) in str(info.value)


def test_cli_bad_spec_exits_2_with_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`meltran-viz study` on a bad spec: exit 2, one line, nothing written."""
    out = tmp_path / "out"
    assert main(["study", str(_spec(tmp_path, 'format = "x"')), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("meltran-viz: error:") and "\n" not in err
    assert not out.exists()


def test_a_grid_study_writes_rows_summary_plots_and_report(grid_run) -> None:
    """Every walk is a row with its parameters and outcome; the summary counts per cell; plots and report exist."""
    spec, run = grid_run
    rows = _rows(run.out / "walks.csv")
    assert [int(r["index"]) for r in rows] == list(range(4))
    assert {r["ditch_width"] for r in rows} == {"0.04", "0.2"}
    assert all(r["s_min"] == "0.1" and r["max_time"] == "30.0" for r in rows)  # every parameter, resolved
    by = {(r["ditch_width"], r["s_max"]): r for r in rows}
    assert by[("0.04", "0.16")]["outcome"] == "goal" and by[("0.2", "0.16")]["outcome"] == "stopped"
    assert all(float(r["cpu_time"]) > 0 and int(r["footholds"]) > 1 for r in rows)
    summary = _rows(run.out / "summary.csv")
    assert len(summary) == 4 and all(int(s["walks"]) == 1 for s in summary)
    assert sum(int(s["goal"]) for s in summary) == sum(r["outcome"] == "goal" for r in rows)
    for name in ("heatmap_goal_ditch_width_s_max", "sweep_ditch_width", "sweep_s_max"):
        assert (run.out / f"{name}.png").stat().st_size > 1000
        assert (run.out / f"{name}.svg").read_text(encoding="utf-8").lstrip().startswith("<?xml")
    report = (run.out / "report.html").read_text(encoding="utf-8")
    assert "<svg" in report and "grid" in report and 'src="http' not in report


def test_parquet_matches_csv(grid_run) -> None:
    """walks.parquet holds the same rows as walks.csv."""
    import pyarrow.parquet as pq

    _, run = grid_run
    table = pq.read_table(run.out / "walks.parquet").to_pylist()
    rows = _rows(run.out / "walks.csv")
    assert [t["outcome"] for t in table] == [r["outcome"] for r in rows]
    assert [t["key"] for t in table] == [r["key"] for r in rows]


def test_rerun_resumes_and_same_spec_gives_the_same_table(grid_run, tmp_path: Path) -> None:
    """A re-run into the same folder runs nothing again; a fresh run gives the same table (timing aside)."""
    spec, run = grid_run
    parts = sorted((run.out / "parts").glob("part-*.jsonl"))
    again = run_study(spec, run.out, workers=1, progress=False, figures=False)
    assert again.ran == 0 and len(again.rows) == 4
    assert sorted((run.out / "parts").glob("part-*.jsonl")) == parts
    fresh = run_study(spec, tmp_path / "fresh", workers=1, progress=False, figures=False)
    assert fresh.ran == 4
    assert _without_timing(_rows(tmp_path / "fresh" / "walks.csv")) == _without_timing(_rows(run.out / "walks.csv"))


def test_resume_runs_only_what_is_missing(grid_run, tmp_path: Path) -> None:
    """With some parts gone, a re-run runs exactly the missing walks."""
    spec, _ = grid_run
    out = tmp_path / "partial"
    run_study(spec, out, workers=1, progress=False, figures=False)
    parts = sorted((out / "parts").glob("part-*.jsonl"))
    removed = sum(1 for line in parts[0].read_text().splitlines() if line.strip())
    parts[0].unlink()
    again = run_study(spec, out, workers=2, progress=False, figures=False)
    assert again.ran == removed and len(again.rows) == len(spec.jobs)


def test_another_spec_into_the_same_folder_is_refused(grid_run, tmp_path: Path) -> None:
    """A folder holds one study: a different spec there is refused, its walks untouched."""
    _, run = grid_run
    other = load_spec(_spec(tmp_path, GRID.replace("0.04, 0.20", "0.05, 0.20")))
    with pytest.raises(StudyError, match="holds another study"):
        run_study(other, run.out, workers=1, progress=False)
    assert len(read_parts(run.out)) == 4


def _walk_that_raises(job):
    if job.index == 1:
        raise ValueError("the planner broke\non two lines")
    return simulate_job(job)


def _walk_that_kills_its_worker(job):
    if job.index == 2:
        os._exit(3)
    return simulate_job(job)


def test_a_walk_that_raises_is_an_error_row(grid_run, tmp_path: Path) -> None:
    """An exception in a walk is a row with outcome `error` and a one-line message; the others complete."""
    spec, _ = grid_run
    run = run_study(spec, tmp_path / "raise", workers=1, progress=False, figures=False, walk=_walk_that_raises)
    by_index = {r["index"]: r for r in run.rows}
    assert by_index[1]["outcome"] == "error"
    assert by_index[1]["reason"] == "ValueError: the planner broke on two lines"
    assert by_index[1]["s_min"] == 0.1  # the row still carries every parameter
    assert all(by_index[i]["outcome"] != "error" for i in (0, 2, 3))


def test_a_worker_that_dies_gives_error_rows_not_a_lost_study(grid_run, tmp_path: Path) -> None:
    """A walk that kills its worker process: its batch becomes error rows, the study finishes."""
    spec, _ = grid_run
    run = run_study(spec, tmp_path / "die", workers=2, progress=False, figures=False, walk=_walk_that_kills_its_worker)
    assert len(run.rows) == 4
    by_index = {r["index"]: r for r in run.rows}
    assert by_index[2]["outcome"] == "error" and "worker" in by_index[2]["reason"]
    assert by_index[0]["outcome"] != "error" or by_index[3]["outcome"] != "error"


def test_ctrl_c_keeps_what_finished_and_a_rerun_completes(tmp_path: Path) -> None:
    """SIGINT stops the study with exit 130 and a one-line message; the re-run runs only the rest."""
    spec = _spec(
        tmp_path,
        GRID.replace("[0.04, 0.20]", "[0.04, 0.06, 0.08, 0.10, 0.12, 0.14, 0.16, 0.18, 0.20]").replace(
            "seeds = [0]", "seeds = { from = 0, count = 4 }"
        ),
    )
    out = tmp_path / "out"
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).resolve().parents[1]))
    cmd = [
        sys.executable,
        "-m",
        "meltran_viz",
        "study",
        str(spec),
        "--out",
        str(out),
        "--workers",
        "1",
        "--no-progress",
    ]
    proc = subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True, env=env)
    deadline = time.monotonic() + 120
    while not list((out / "parts").glob("part-*.jsonl")) and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    kept = len(read_parts(out))
    if proc.returncode == 0:  # the study finished before the signal arrived: nothing to resume
        assert kept == 72
        return
    assert proc.returncode == 130, err
    last = err.strip().splitlines()[-1]
    assert last.startswith("meltran-viz: stopped:") and "resume" in last
    assert 0 < kept < 72 and (out / "walks.csv").is_file()
    done = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=300)
    assert done.returncode == 0, done.stderr
    assert f"({72 - kept} run now)" in done.stderr
    assert len(read_parts(out)) == 72
