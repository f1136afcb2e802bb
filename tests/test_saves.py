"""Saves never lose work: exclusive creation against a racing writer, no temporary files left behind."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import threading
from pathlib import Path
from typing import Any

import pytest

from meltran_viz.cli import main
from meltran_viz.errors import TerrainExistsError
from meltran_viz.files import clean_stale_temps, temp_path, write_atomic
from meltran_viz.resources import preset_path, terrains_dir
from meltran_viz.terrain import Terrain
from meltran_viz.viz import editing

TRIALS = 25


def two_terrains() -> tuple[Terrain, Terrain]:
    flat = Terrain.load(preset_path("flat"))
    return flat.with_segments(flat.segments), Terrain.random(3)


def race(make: list[Any], barrier: threading.Barrier) -> list[object]:
    """Run the callables of ``make`` at the same moment in threads; each one's result or exception."""
    results: list[object] = [None] * len(make)

    def run(i: int) -> None:
        barrier.wait()
        try:
            results[i] = make[i]()
        except Exception as err:
            results[i] = err

    threads = [threading.Thread(target=run, args=(i,)) for i in range(len(make))]
    for t in threads:
        t.start()
    for t in threads:
        t.join(60)
    return results


def test_two_threads_saving_one_new_name_give_one_save_and_one_refusal(tmp_path: Path) -> None:
    """Of two saves of one new file at once, exactly one wins, the other is refused, and the file is the winner's."""
    a, b = two_terrains()
    for trial in range(TRIALS):
        path = tmp_path / f"t{trial}.json"
        out = race([lambda p=path: a.save(p), lambda p=path: b.save(p)], threading.Barrier(2))
        refused = [r for r in out if isinstance(r, TerrainExistsError)]
        assert len(refused) == 1 and out.count(None) == 1, out
        winner = a if out[0] is None else b
        assert Terrain.load(path).segments == winner.segments
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(f"t{i}.json" for i in range(TRIALS))


_SAVER = """
import os, sys, time
from meltran_viz.errors import TerrainExistsError
from meltran_viz.terrain import Terrain
path, seed, go = sys.argv[1], int(sys.argv[2]), sys.argv[3]
terrain = Terrain.random(seed)
print("ready", flush=True)
deadline = time.monotonic() + 60.0
while not os.path.exists(go) and time.monotonic() < deadline:
    time.sleep(0.001)
try:
    terrain.save(path)
    print("saved", flush=True)
except TerrainExistsError:
    print("refused", flush=True)
"""


def test_two_processes_saving_one_new_name_give_one_save_and_one_refusal(tmp_path: Path) -> None:
    """The same across processes (the exclusive link is atomic in the file system, not only in one process).
    The savers are fresh interpreters (not forks of this one, whose other threads, Playwright's and the
    servers', a fork would copy mid-step), each told to go when both are ready."""
    for trial in range(8):
        path, go = tmp_path / f"p{trial}.json", tmp_path / f"go{trial}"
        procs = {
            seed: subprocess.Popen(
                [sys.executable, "-c", _SAVER, str(path), str(seed), str(go)], stdout=subprocess.PIPE, text=True
            )
            for seed in (1, 2)
        }
        try:
            assert all(p.stdout is not None and p.stdout.readline().strip() == "ready" for p in procs.values())
            go.touch()
            results = {seed: p.communicate(timeout=120)[0].strip() for seed, p in procs.items()}
        finally:
            for p in procs.values():
                p.kill()
                p.wait(30)
        assert sorted(results.values()) == ["refused", "saved"], results
        winner = next(seed for seed, what in results.items() if what == "saved")
        assert Terrain.load(path).segments == Terrain.random(winner).segments
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]


def test_two_tabs_saving_one_new_name_ask_the_second_to_confirm(tmp_path: Path) -> None:
    """The playground's save: one tab saves, the other is asked to confirm an overwrite (never replaced silently)."""
    a, b = two_terrains()
    for trial in range(TRIALS):
        name = f"n{trial}"
        out = race(
            [lambda n=name: editing.save_terrain(a, n, tmp_path), lambda n=name: editing.save_terrain(b, n, tmp_path)],
            threading.Barrier(2),
        )
        assert sum(isinstance(r, Path) for r in out) == 1 and sum(isinstance(r, FileExistsError) for r in out) == 1


def _dead_pid() -> int:
    child = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    return int(child.stdout)


def plant_temp(folder: Path, name: str, pid: int) -> Path:
    """A temporary file as a writer with ``pid`` killed mid-save would leave it."""
    tmp = temp_path(folder / name)
    tmp = tmp.with_name(tmp.name.replace(f".{os.getpid()}.", f".{pid}."))
    tmp.write_text('{"format": "meltran-terr')
    return tmp


def test_a_killed_save_leaves_a_temp_file_that_the_next_start_removes(tmp_path: Path) -> None:
    """A save killed mid-write (kill -9 of a real writer) leaves its temp file; cleaning removes it, not live ones."""
    target = tmp_path / "big.json"
    code = (
        "import os, sys, signal\n"
        "from pathlib import Path\n"
        "import meltran_viz.files as f\n"
        "real = os.fsync\n"
        "def stop(fd):\n"
        "    print('writing', flush=True); os.kill(os.getpid(), signal.SIGKILL)\n"
        "os.fsync = stop\n"
        f"f.write_atomic(Path({str(target)!r}), 'x' * 100000, overwrite=False)\n"
    )
    killed = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert killed.returncode == -9 and "writing" in killed.stdout
    left = [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]
    assert len(left) == 1 and not target.exists()
    mine = plant_temp(tmp_path, "other.json", os.getpid())  # a save in progress in a live process
    assert clean_stale_temps(tmp_path) == left
    assert sorted(p.name for p in tmp_path.iterdir()) == [mine.name]


def test_the_playground_cleans_the_terrains_folder_at_start(tmp_path: Path) -> None:
    """Starting the playground removes temp files of dead writers from its terrains folder."""
    from meltran_viz.viz.server import Playground
    from meltran_viz.walk import default_model

    folder = tmp_path / "terrains"
    folder.mkdir()
    for preset in terrains_dir().glob("*.json"):
        (folder / preset.name).write_bytes(preset.read_bytes())
    stale = plant_temp(folder, "flat.json", _dead_pid())
    pg = Playground(Terrain.load(folder / "flat.json"), host="127.0.0.1", port=0, model=default_model(), folder=folder)
    pg.stop()
    assert not stale.exists()
    assert not [p for p in folder.iterdir() if p.name.endswith(".tmp")]


def test_out_cleans_what_a_killed_out_left(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """``--out`` writes atomically and removes the temp file a killed earlier ``--out`` left beside it."""
    out = tmp_path / "result.json"
    stale = plant_temp(tmp_path, "result.json", _dead_pid())
    assert main(["walk", str(preset_path("flat")), "--out", str(out), "--max-time", "2"]) == 0
    assert json.loads(out.read_text())["format"] == "meltran-walk/1"
    assert not stale.exists() and sorted(p.name for p in tmp_path.iterdir()) == ["result.json"]


def test_write_atomic_replaces_only_when_asked(tmp_path: Path) -> None:
    """Without overwrite an existing file stays as it was (FileExistsError); with it, it is replaced whole."""
    path = tmp_path / "f.txt"
    write_atomic(path, "one", overwrite=False)
    with pytest.raises(FileExistsError):
        write_atomic(path, "two", overwrite=False)
    assert path.read_text() == "one"
    write_atomic(path, "three", overwrite=True)
    assert path.read_text() == "three" and sorted(p.name for p in tmp_path.iterdir()) == ["f.txt"]
