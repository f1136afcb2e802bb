"""Resuming a study whose part files were damaged (docs/study.md "Output"): the bad lines' walks run again,
every row that parses is kept, the damaged file is kept aside for inspection."""

from __future__ import annotations

import contextlib
import json
import textwrap
from pathlib import Path

import pytest

from meltran_viz.cli import main
from meltran_viz.study import load_spec, read_parts, run_study

SPEC = """
format = "meltran-study/1"
name = "resume"
seeds = [0, 1]
[terrains]
ditch = { width = [0.04, 0.20] }
[params]
max_time = 20.0
"""


def _parsed(part: Path) -> int:
    """How many lines of ``part`` are whole JSON rows."""
    count = 0
    for line in part.read_text(encoding="utf-8").splitlines():
        with contextlib.suppress(ValueError):
            count += isinstance(json.loads(line), dict)
    return count


def test_damaged_parts_are_set_aside_and_only_their_bad_rows_run_again(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A part cut off mid-line, a part with a stray line and a row of a key the study lacks: the re-run exits 0,
    runs exactly the walks whose rows were lost, keeps each damaged file as NAME.damaged and says so on stderr;
    the table is the same as before the damage (timing aside). Before, the re-run ended in a JSON error and
    the study could not be resumed at all."""
    spec_path = tmp_path / "spec.toml"
    spec_path.write_text(textwrap.dedent(SPEC), encoding="utf-8")
    spec, out = load_spec(spec_path), tmp_path / "out"
    first = run_study(spec, out, workers=1, progress=False, figures=False)
    assert first.ran == 4
    before = {r["key"]: r["outcome"] for r in read_parts(out)}
    parts = sorted((out / "parts").glob("part-*.jsonl"))
    assert len(parts) >= 2
    cut = parts[0].read_text(encoding="utf-8")
    parts[0].write_text(cut[: len(cut) // 2], encoding="utf-8")  # a row cut off mid-line
    lost = len(cut.splitlines()) - _parsed(parts[0])  # the rows the cut took
    with parts[-1].open("a", encoding="utf-8") as f:
        stray = {"key": "not-a-walk-of-this-study", "index": 1, "outcome": "goal", "reason": ""}
        f.write("garbage\n" + json.dumps(stray) + "\n" + json.dumps({"key": spec.jobs[0].key, "index": 0}) + "\n")
    assert main(["study", str(spec_path), "--out", str(out), "--workers", "1", "--no-progress"]) == 0
    err = capsys.readouterr().err
    assert err.count("meltran-viz: note:") == 2 and "set aside" in err
    assert "resume: 4 walks (" + str(lost) + " run now)" in err
    damaged = sorted(p.name for p in (out / "parts").glob("*.damaged"))
    assert damaged == sorted(p.name + ".damaged" for p in (parts[0], parts[-1]))
    after = {r["key"]: r["outcome"] for r in read_parts(out)}
    assert after == before


@pytest.mark.parametrize("name", ["report.html", "walks.csv"])
def test_a_folder_with_files_of_ones_own_is_refused_and_kept(
    tmp_path: Path, name: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """`--out DIR` where DIR (no study.json) holds a report.html or walks.csv of one's own: exit 2 with one line
    naming the file, and the folder is left exactly as it was (the study wrote over them)."""
    spec_path = tmp_path / "spec.toml"
    spec_path.write_text(textwrap.dedent(SPEC), encoding="utf-8")
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / name).write_text("my own notes\n", encoding="utf-8")
    assert main(["study", str(spec_path), "--out", str(mine), "--workers", "1", "--no-progress"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("meltran-viz: error: ") and "\n" not in err and f"holds a {name}" in err
    assert [p.name for p in mine.iterdir()] == [name]
    assert (mine / name).read_text(encoding="utf-8") == "my own notes\n"


def test_a_walk_written_twice_is_one_row(tmp_path: Path) -> None:
    """Two runs into one folder at once write some walks twice, in parts of different batches: the table has
    each walk once (it had both copies)."""
    spec_path = tmp_path / "spec.toml"
    spec_path.write_text(textwrap.dedent(SPEC), encoding="utf-8")
    spec, out = load_spec(spec_path), tmp_path / "out"
    run_study(spec, out, workers=1, progress=False, figures=False)
    parts = sorted((out / "parts").glob("part-*.jsonl"))
    (out / "parts" / "part-000000000-zzzzzzzz.jsonl").write_text(parts[-1].read_text(encoding="utf-8"))
    again = run_study(spec, out, workers=1, progress=False, figures=False)
    assert again.ran == 0 and len(again.rows) == len(spec.jobs) == 4
    assert sorted(r["key"] for r in again.rows) == sorted(j.key for j in spec.jobs)


@pytest.mark.parametrize("marker", ["[1, 2]", "null", "{not json"])
def test_a_study_json_that_is_not_a_studys_is_another_studys_folder(
    tmp_path: Path, marker: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """A study.json holding a list, null or no JSON: the folder is refused as another study's, exit 2 in one
    line (a list was 'internal error: AttributeError', exit 1)."""
    spec_path = tmp_path / "spec.toml"
    spec_path.write_text(textwrap.dedent(SPEC), encoding="utf-8")
    out = tmp_path / "out"
    out.mkdir()
    (out / "study.json").write_text(marker, encoding="utf-8")
    assert main(["study", str(spec_path), "--out", str(out), "--workers", "1", "--no-progress"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("meltran-viz: error: ") and "\n" not in err and "holds another study" in err
