"""`meltran-viz walk` against a user's own mistakes: output that would replace the input, unwritable folders,
and a planner that prints while the result goes to stdout (docs/formats.md §2, §6)."""

from __future__ import annotations

import json
import os
import select
import shutil
import stat
import sys
import textwrap
import threading
import time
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

def writes_fd_1(view):
    import os
    os.write(1, b"written below Python\\n")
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


def _read_fifo(path: Path, got: list[bytes], deadline: float) -> None:
    """Read ``path`` (a FIFO, opened without waiting for a writer) until a writer came and went, or the deadline."""
    fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK)
    try:
        while time.monotonic() < deadline:
            ready, _, _ = select.select([fd], [], [], 0.1)
            chunk = os.read(fd, 1 << 16) if ready else b""
            if chunk:
                got.append(chunk)
            elif ready and got:  # end of file after data: the writer closed
                return
            elif ready:  # no writer yet: the FIFO reads as at its end; ask again shortly
                time.sleep(0.01)
    finally:
        os.close(fd)


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
def test_out_into_a_fifo_writes_into_it_and_leaves_it_a_fifo(tmp_path: Path) -> None:
    """`--out FIFO` (as `--out /dev/null` or `>(jq ...)`) writes the document into it; the FIFO stays a FIFO
    (the atomic rename replaced it with a regular file: as root, /dev/null became one)."""
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    got: list[bytes] = []
    reader = threading.Thread(target=_read_fifo, args=(fifo, got, time.monotonic() + 120.0))
    reader.start()
    try:
        assert main(["walk", "flat", "--max-time", "1", "--out", str(fifo)]) == 0
    finally:
        reader.join(130.0)
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)
    assert json.loads(b"".join(got))["format"] == "meltran-walk/1"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["pipe"]


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
def test_out_into_a_fifo_nobody_reads_is_one_line_not_a_hang(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A FIFO with no reader: exit 2 with one line saying so, at once (opening it for writing would wait)."""
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    assert main(["walk", "flat", "--max-time", "1", "--out", str(fifo)]) == 2
    assert "a FIFO that no process reads" in _one_error_line(capsys)
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
def test_html_into_a_special_file_is_refused_before_simulating(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """`--html FIFO` is refused before simulating (the replay writer would rename a file over it)."""
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    _no_walk(monkeypatch)
    assert main(["walk", "flat", "--html", str(fifo)]) == 2
    assert "--html" in _one_error_line(capsys)
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)


def test_out_into_a_character_device_leaves_it_a_device(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`--out` naming a copy of /dev/null (a character device made in a temporary folder; needs root) writes
    into it: it is still a device afterwards, nothing else is left in the folder, exit 0."""
    null = tmp_path / "null"
    try:
        os.mknod(null, 0o666 | stat.S_IFCHR, os.makedev(1, 3))
    except (PermissionError, AttributeError, OSError):
        pytest.skip("making a device needs root on Linux")
    assert main(["walk", "flat", "--max-time", "1", "--out", str(null)]) == 0
    assert stat.S_ISCHR(os.stat(null).st_mode)
    assert [p.name for p in tmp_path.iterdir()] == ["null"]
    assert "flat:" in capsys.readouterr().err


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
def test_figures_of_a_fifo_or_a_device_is_one_line_at_once(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`figures FIFO` and `figures /dev/zero` exit 2 with one line at once (the first waited for a writer
    forever, the second read until memory ran out); nothing is drawn."""
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    for source in (str(fifo), "/dev/zero"):
        assert main(["figures", source, "--out", str(tmp_path / "figs")]) == 2
        assert "not a regular file" in _one_error_line(capsys)
    assert not (tmp_path / "figs").exists()


@pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="needs Linux /proc (a folder nobody can write in)")
def test_figures_into_a_folder_that_cannot_be_made_names_out(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`figures --out /proc/f`: exit 2, one line naming --out (it was a bare '[Errno 2] ...')."""
    result = tmp_path / "r.json"
    assert main(["walk", "flat", "--max-time", "1", "--out", str(result)]) == 0
    capsys.readouterr()
    assert main(["figures", str(result), "--out", "/proc/f"]) == 2
    assert "--out: cannot write the figures in /proc/f" in _one_error_line(capsys)


def test_version_prints_the_packages_version(capsys: pytest.CaptureFixture[str]) -> None:
    """`meltran-viz --version` prints `meltran-viz X.Y.Z (kernels: ...)` and exits 0 (it said a COMMAND was
    required)."""
    from importlib.metadata import version

    from meltran_viz.native import status

    with pytest.raises(SystemExit) as info:
        main(["--version"])
    assert info.value.code == 0
    assert capsys.readouterr().out.strip() == f"meltran-viz {version('meltran_viz')} ({status()})"


def test_a_planner_writing_to_file_descriptor_1_leaves_the_stdout_json_clean(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capfd: pytest.CaptureFixture[str]
) -> None:
    """A planner that writes to file descriptor 1 itself (os.write, as a C library or a child process would)
    while the result goes to stdout: its bytes go to stderr and stdout is one meltran-walk/1 document."""
    (tmp_path / "noisy_planner.py").write_text(textwrap.dedent(PLANNERS), encoding="utf-8")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, "noisy_planner", raising=False)
    argv = ["walk", "flat", "--max-time", "3", "--planner", "noisy_planner:writes_fd_1", "--out", "-"]
    assert main(argv) == 0
    captured = capfd.readouterr()
    assert json.loads(captured.out)["format"] == "meltran-walk/1"
    assert "written below Python" in captured.err


def test_out_over_another_terrain_file_is_refused_and_kept(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """`walk paper_stairs --out mine.json` where mine.json is a terrain file (meltran-terrain/1, even with a
    BOM): exit 2 before simulating, the file kept; an earlier result, or any other file, is replaced as before."""
    mine = tmp_path / "mine.json"
    mine.write_bytes(b"\xef\xbb\xbf" + preset_path("flat").read_bytes())
    before = mine.read_bytes()
    monkeypatch.chdir(tmp_path)
    _no_walk(monkeypatch)
    assert main(["walk", "paper_stairs", "--out", "mine.json"]) == 2
    assert "is a terrain file (meltran-terrain/1)" in _one_error_line(capsys)
    assert mine.read_bytes() == before
    monkeypatch.undo()
    old = tmp_path / "old.json"
    old.write_text('{"format": "meltran-walk/1"}', encoding="utf-8")
    assert main(["walk", "flat", "--max-time", "1", "--out", str(old)]) == 0
    assert json.loads(old.read_text(encoding="utf-8"))["terrain"] == "flat"


@pytest.mark.parametrize(("user", "seen"), [(None, "1"), ("2", "2")])
def test_the_cli_starts_one_blas_thread_unless_the_user_set_it(user: str | None, seen: str) -> None:
    """OpenBLAS's per-core threads only spin on the engine's 3x3 and 5x5 algebra (0.08 s CPU a `walk`)."""
    import os
    import subprocess
    import sys

    env = {k: v for k, v in os.environ.items() if k != "OPENBLAS_NUM_THREADS"}
    if user is not None:
        env["OPENBLAS_NUM_THREADS"] = user
    code = "import os; from meltran_viz import cli; cli.one_blas_thread(); print(os.environ['OPENBLAS_NUM_THREADS'])"
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120, check=True)
    assert out.stdout.strip() == seen
