"""`meltran-viz walk` against a user's own mistakes: output that would replace the input, unwritable folders,
and a planner that prints while the result goes to stdout (docs/formats.md §2, §6)."""

from __future__ import annotations

import json
import shutil
import sys
import textwrap
from pathlib import Path

import pytest

import meltran_viz.walk
from meltran_viz.cli import main
from meltran_viz.resources import preset_path

PLANNERS = """
import sys
from meltran_viz.planner import paper

def prints(view):
    print("thinking at", view.x)
    return paper(view)

def closes_stdout(view):
    sys.stdout.close()
    return paper(view)
"""


def _no_walk(monkeypatch: pytest.MonkeyPatch) -> None:
    def no_walk(*args: object, **kwargs: object) -> None:
        raise AssertionError("simulated before refusing the command")

    monkeypatch.setattr(meltran_viz.walk, "simulate", no_walk)


def _one_error_line(capsys: pytest.CaptureFixture[str]) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("meltran-viz: error: "), err
    return err[0]


def test_out_over_the_terrain_file_is_refused_and_the_file_kept(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """`walk my.json --out my.json` (also by another path to it) exits 2 before simulating; my.json is unchanged."""
    terrain = tmp_path / "my.json"
    shutil.copy(preset_path("flat"), terrain)
    before = terrain.read_bytes()
    _no_walk(monkeypatch)
    monkeypatch.chdir(tmp_path)
    for out in ("my.json", str(tmp_path / "." / "my.json")):
        assert main(["walk", "my.json", "--out", out]) == 2
        assert "is the terrain file" in _one_error_line(capsys)
    assert main(["walk", "my.json", "--html", "my.json"]) == 2
    assert "--html" in _one_error_line(capsys)
    assert terrain.read_bytes() == before


def test_out_and_html_naming_one_file_is_refused(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """`--out a --html a` would write the replay over the result: exit 2 before simulating, nothing written."""
    _no_walk(monkeypatch)
    target = str(tmp_path / "a.json")
    assert main(["walk", "flat", "--out", target, "--html", target]) == 2
    assert "same file" in _one_error_line(capsys)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="needs Linux /proc (a folder nobody can write in)")
@pytest.mark.parametrize("option", ["--out", "--html"])
def test_an_unwritable_folder_is_refused_before_simulating(
    option: str, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """A file in a folder nothing can be written in (/proc, even for root) exits 2 naming the option and the
    folder, before the walk is simulated (it was found only after, in a message naming a temporary file)."""
    _no_walk(monkeypatch)
    assert main(["walk", "flat", option, "/proc/result.json"]) == 2
    line = _one_error_line(capsys)
    assert f"{option}: cannot write in folder /proc" in line and ".tmp" not in line


def test_a_planner_that_prints_leaves_the_stdout_json_clean(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """With the result on stdout, a planner's prints go to stderr: stdout parses as one meltran-walk/1 document
    (it began with the planner's lines), and a planner closing sys.stdout does not lose the result."""
    (tmp_path / "noisy_planner.py").write_text(textwrap.dedent(PLANNERS), encoding="utf-8")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, "noisy_planner", raising=False)
    for name in ("prints", "closes_stdout"):
        assert main(["walk", "flat", "--max-time", "3", "--planner", f"noisy_planner:{name}", "--out", "-"]) == 0
        captured = capsys.readouterr()
        doc = json.loads(captured.out)
        assert doc["format"] == "meltran-walk/1" and doc["params"]["planner"] == f"noisy_planner:{name}"
        if name == "prints":
            assert "thinking at 0.0" in captured.err
    assert not sys.stdout.closed
