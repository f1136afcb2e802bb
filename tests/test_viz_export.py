"""The HTML replay export (viz/export.py) and ``meltran-viz walk --html`` (CONTRACTS.md §2)."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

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


def _stairs_fall() -> object:
    from meltran_viz import Terrain, WalkParams, simulate

    result = simulate(Terrain.load(preset_path("paper_stairs")), WalkParams(pitch_error=0.02, pitch_correction=False))
    assert result.outcome == "fell"
    return result


def test_the_replay_shows_the_ground_as_edited_during_the_walk() -> None:
    """A ground edited at t = 1.0 s is the start ground in the replay's frames before 1.0 s and the
    edited one from then on (the page's ground at each instant), whatever the walk did."""
    from meltran_viz import Terrain, simulate
    from meltran_viz.viz.editing import insert_ditch
    from meltran_viz.viz.export import Ending, replay_frames

    start = Terrain.load(preset_path("flat"))
    result = simulate(start)
    edited = insert_ditch(start, 0)
    frames = replay_frames(result.log, [(0.0, start), (1.0, edited)], result.sim_time, Ending(), 0.05)
    assert frames[0].t == 0.0 and frames[-1].t == pytest.approx(result.sim_time, abs=1 / 15)
    assert all(f.ground is (start if f.t < 1.0 - 1e-9 else edited) for f in frames)
    assert any(f.ground is start for f in frames) and any(f.ground is edited for f in frames)


def test_a_point_mass_fall_is_replayed_tipping_over_and_a_multibody_fall_as_logged() -> None:
    """Point mass: after the log's end the replay adds FALL_DRAW of frames, each tipped further (pitch
    grows to FALL_TILT), marked "tipping drawn, not simulated". Multibody: no frame added, the end is marked
    as a simulated fall and drawn as logged."""
    from meltran_viz import Terrain
    from meltran_viz.viz.export import Ending, replay_frames
    from meltran_viz.viz.fall import DRAWN_NOTE, FALL_DRAW, SIMULATED_NOTE
    from meltran_viz.viz.robot_view import FALL_TILT

    result = _stairs_fall()
    grounds = [(0.0, Terrain.load(preset_path("paper_stairs")))]
    walked = replay_frames(result.log, grounds, result.sim_time, Ending(), 0.05)
    drawn = replay_frames(result.log, grounds, result.sim_time, Ending(outcome="fell"), 0.05)
    extra = drawn[len(walked) :]
    assert len(extra) == math.ceil(FALL_DRAW * 15)
    last = result.log.frames[-1]
    pitches = [f.q[2] - last.q[2] for f in extra]
    assert all(abs(b) > abs(a) for a, b in zip(pitches, pitches[1:], strict=False))
    assert abs(pitches[-1]) == pytest.approx(FALL_TILT)
    assert all(f.note == DRAWN_NOTE and f.fell is not None for f in extra)
    assert extra[-1].t == pytest.approx(result.sim_time + FALL_DRAW, abs=1 / 15)
    multibody = replay_frames(result.log, grounds, result.sim_time, Ending("multibody", "fell"), 0.05)
    assert len(multibody) == len(walked)
    assert multibody[-1].note == SIMULATED_NOTE and multibody[-1].q is None and multibody[-1].fell is not None


def scene_bytes(page: str) -> bytes:
    """The replay's recorded scene messages, decompressed (viser embeds them zstd-compressed, base64-encoded)."""
    import base64

    import zstandard

    embedded = base64.b64decode(page.split('window.__VISER_EMBED_DATA__="', 1)[1].split('"', 1)[0])
    return zstandard.ZstdDecompressor().decompress(embedded[8:], max_output_size=1 << 30)  # (8 bytes: the length)


def test_the_replay_ends_on_the_walks_outcome() -> None:
    """The replay's last frame says the walk's outcome and reason as the page's readout does; a replay of a walk
    that has not ended (no outcome given) says none."""
    from meltran_viz import Terrain, simulate
    from meltran_viz.viz.export import Ending, replay_html
    from meltran_viz.walk import default_model

    flat = Terrain.load(preset_path("flat"))
    result = simulate(flat)
    ended = Ending(result.plant, result.outcome, result.reason)
    assert result.outcome == "goal" and ended.words().startswith("Outcome: goal — ")
    shown = scene_bytes(replay_html(result.log, flat, default_model(), result.sim_time, ending=ended))
    assert ended.words().encode() in shown
    assert b"Outcome:" not in scene_bytes(replay_html(result.log, flat, default_model(), result.sim_time))
