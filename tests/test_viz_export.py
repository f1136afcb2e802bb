"""The HTML replay export (viz/export.py) and ``meltran-viz walk --html`` (CONTRACTS.md §2)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from meltran_viz.resources import preset_path


def test_walk_html_writes_a_self_contained_replay_and_keeps_stdout_json(tmp_path: Path) -> None:
    """--html writes one HTML file with viser's client and the recorded scene embedded (no outside
    script or style), while the result JSON still goes alone to stdout."""
    page = tmp_path / "walk.html"
    run = subprocess.run(
        [sys.executable, "-m", "meltran_viz", "walk", str(preset_path("flat")), "--html", str(page)],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert run.returncode == 0, run.stderr
    assert json.loads(run.stdout)["format"] == "meltran-walk/1"
    text = page.read_text()
    assert text.startswith("<!doctype html>") and "window.__VISER_EMBED_DATA__=" in text
    embedded = text.split('window.__VISER_EMBED_DATA__="', 1)[1].split('"', 1)[0]
    assert len(embedded) > 10_000  # the frames of the walk, not an empty scene
    assert 'src="http' not in text and 'href="http' not in text


def test_walk_html_into_a_missing_folder_is_refused_before_simulating(tmp_path: Path) -> None:
    """A --html path in a folder that does not exist exits 2 with one line, and no result is written."""
    page = tmp_path / "missing" / "w.html"
    run = subprocess.run(
        [sys.executable, "-m", "meltran_viz", "walk", str(preset_path("flat")), "--html", str(page)],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert run.returncode == 2 and run.stdout == ""
    assert run.stderr.strip().startswith("meltran-viz: error: --html") and len(run.stderr.strip().splitlines()) == 1
