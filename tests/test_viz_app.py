"""The command line of the playground, app.py (docs/formats.md §4), run as a subprocess."""

from __future__ import annotations

import socket
import subprocess
import sys
from pathlib import Path

import pytest
from waiting import banner_line

APP = Path(__file__).resolve().parent.parent / "app.py"


def test_a_bad_terrain_is_one_line_and_exit_2(tmp_path: Path) -> None:
    """A terrain file that is missing or malformed exits 2 with one line naming the problem."""
    broken = tmp_path / "broken.json"
    broken.write_text('{"format": "meltran-terrain/1", "goal": 1.0, "segments": [], "typo": 1}')
    for path, words in ((tmp_path / "missing.json", "missing.json"), (broken, "broken.json")):
        run = subprocess.run(
            [sys.executable, str(APP), "--terrain", str(path)], capture_output=True, text=True, timeout=120
        )
        assert run.returncode == 2
        lines = run.stderr.strip().splitlines()
        assert len(lines) == 1 and words in lines[0] and "Traceback" not in run.stderr
        assert run.stdout == ""


def test_a_busy_port_is_left_for_the_next_and_said() -> None:
    """When the port asked for is taken, the app serves on another and prints which one."""
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        app = subprocess.Popen(
            [sys.executable, str(APP), "--port", str(port)],
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
            text=True,
        )
        try:
            line = banner_line(app)
            assert f"port {port} was busy" in line, line
            taken = int(line.split("http://127.0.0.1:")[1].split()[0].rstrip(";"))
            assert taken != port
        finally:
            app.terminate()
            try:
                app.wait(timeout=10)
            except subprocess.TimeoutExpired:
                app.kill()
                pytest.fail("app.py did not stop on SIGTERM")
