"""``meltran-viz walk`` exactly as docs/formats.md §2-3."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from meltran_viz.cli import main
from meltran_viz.resources import preset_path

KEYS = {
    "format",
    "terrain",
    "outcome",
    "reason",
    "params",
    "footholds",
    "stepping_gait_uses",
    "landing_area_map",
    "inhibited",
    "profile",
    "com",
    "sim_time",
    "wall_time",
}


def test_walk_writes_the_result_document(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """--out gets a meltran-walk/1 document with every contract key; stderr gets one summary line; exit 0."""
    out = tmp_path / "r.json"
    code = main(["walk", str(preset_path("paper_stairs")), "--out", str(out), "--seed", "3"])
    assert code == 0
    doc = json.loads(out.read_text())
    assert doc.keys() >= KEYS
    assert doc["format"] == "meltran-walk/1" and doc["terrain"] == "paper_stairs" and doc["outcome"] == "goal"
    for name in ("s_max", "s_min", "s_d", "s_step", "d", "y_c", "dt_control", "dt_sense"):
        assert isinstance(doc["params"][name], float)
    assert doc["params"]["d"] == pytest.approx(0.04)
    f0 = doc["footholds"][0]
    assert f0 == {"index": 0, "x": 0.0, "z": 0.0, "t": 0.0, "pattern": "I", "foot": "right"}
    assert {f["pattern"] for f in doc["footholds"]} <= {"I", "II", "III", "IV"}
    assert all(a[1] <= b[0] for a, b in zip(doc["landing_area_map"], doc["landing_area_map"][1:], strict=False))
    assert len(doc["profile"]["t"]) == len(doc["profile"]["x"]) == len(doc["profile"]["z"]) > 100
    com_t = doc["com"]["t"]
    assert com_t[1] - com_t[0] == pytest.approx(0.01)
    assert doc["sim_time"] > 1.0 and doc["wall_time"] > 0.0
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "goal" in err[0]


def test_set_overrides_parameters_and_stdout_is_json(capsys: pytest.CaptureFixture[str]) -> None:
    """--set NAME=VALUE changes the named parameter; without --out the document goes to stdout."""
    code = main(["walk", str(preset_path("flat")), "--set", "s_d=0.14", "--set", "double_support=true"])
    assert code == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["params"]["s_d"] == 0.14 and doc["params"]["double_support"] is True
    xs = [f["x"] for f in doc["footholds"]]
    assert xs[1] - xs[0] == pytest.approx(0.14)


def test_ditch_stop_still_exits_zero(capsys: pytest.CaptureFixture[str]) -> None:
    """Exit 0 whatever the outcome: a safe stop is a result, not an error."""
    assert main(["walk", str(preset_path("ditch_stop"))]) == 0
    assert json.loads(capsys.readouterr().out)["outcome"] == "stopped"


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["walk", "no/such/file.json"], "no/such/file.json"),
        (["walk", "{bad}"], "segments[0].length"),
        (["walk", "{flat}", "--set", "nonsense=1"], "nonsense"),
        (["walk", "{flat}", "--set", "s_max=abc"], "s_max"),
        (["walk", "{flat}", "--set", "s_min=0.2"], "s_min"),
        (["walk", "{flat}", "--set", "y_c=nan"], "y_c"),
        (["walk", "{flat}", "--set", "s_max"], "NAME=VALUE"),
        (["walk", "{flat}", "--max-time", "-1"], "max-time"),
        (["walk", "{flat}", "--max-time", "1e300"], "--max-time 1e+300: must be in (0, 600]"),
        (["walk", "{flat}", "--seed", "x"], "seed"),
        (["walk"], "terrain"),
        (["walk", "{near_step}"], "near_step.json: field 'start'"),
    ],
)
def test_bad_input_exits_2_with_one_line(
    args: list[str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Bad input: exit 2, one line on stderr naming the problem, no result written."""
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "meltran-terrain/1", "segments": [{"length": -1, "height": 0}], "goal": 1}')
    near = tmp_path / "near_step.json"  # a step 0.2 m ahead of the start: inside the sensor's first view
    near.write_text(
        '{"format": "meltran-terrain/1", "goal": 1.0, "segments": [{"length": 0.5, "height": 0},'
        ' {"length": 1.5, "height": 0.02}]}'
    )
    subs = {"{flat}": str(preset_path("flat")), "{bad}": str(bad), "{near_step}": str(near)}
    args = [subs.get(a, a) for a in args]
    out = tmp_path / "r.json"
    assert main([*args, "--out", str(out)] if len(args) > 1 else args) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and message in lines[0] and "Traceback" not in captured.err
    assert not out.exists() and captured.out == ""


def test_python_dash_m_runs_the_same_cli(tmp_path: Path) -> None:
    """``python -m meltran_viz walk`` is the same command (checked in a subprocess)."""
    out = tmp_path / "r.json"
    proc = subprocess.run(
        [sys.executable, "-m", "meltran_viz", "walk", str(preset_path("flat")), "--out", str(out), "--max-time", "2"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    assert json.loads(out.read_text())["outcome"] == "timeout"
