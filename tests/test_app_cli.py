"""``python app.py`` and ``meltran-viz app`` (issue 11): one command, bad addresses refused, installed as a tool."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import urllib.request
from pathlib import Path

import pytest
from waiting import banner_line

from meltran_viz.netcheck import AddressError, check_port, free_port, resolve_host

ROOT = Path(__file__).resolve().parent.parent
APP = ROOT / "app.py"


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--port", "99999"], "--port"),
        (["--port", "-1"], "--port"),
        (["--port", "eighty"], "--port"),
        (["--host", "256.1.1.1"], "256.1.1.1"),
        (["--host", "192.0.2.1"], "192.0.2.1"),  # TEST-NET: a valid address, but not this machine's
        (["--terrain", "no_such_preset"], "no_such_preset"),
    ],
)
def test_bad_addresses_exit_2_with_one_line(args: list[str], words: str) -> None:
    """A port out of range, a host that is no address or not this machine's: exit 2, one line, no hang."""
    run = subprocess.run([sys.executable, str(APP), *args], capture_output=True, text=True, timeout=120)
    assert run.returncode == 2, run.stderr
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and words in lines[0] and lines[0].startswith("app.py: error:"), run.stderr
    assert "Traceback" not in run.stderr and run.stdout == ""


def test_port_and_host_checks() -> None:
    """check_port accepts 0..65535; resolve_host passes addresses through and resolves names; bind is checked."""
    assert check_port(0) == 0 and check_port(65535) == 65535
    for bad in (-1, 65536, True):
        with pytest.raises(AddressError):
            check_port(bad)  # type: ignore[arg-type]
    assert resolve_host("127.0.0.1") == "127.0.0.1" and resolve_host("localhost") in ("127.0.0.1", "::1")
    with pytest.raises(AddressError, match="not an IP address"):
        resolve_host("256.1.1.1")
    with pytest.raises(AddressError, match="cannot listen"):
        free_port("192.0.2.1", 8080)
    assert 0 < free_port("127.0.0.1", 0) <= 65535


def _serve_and_fetch(command: list[str], cwd: Path, env: dict[str, str] | None = None) -> str:
    """Start the app with --port 0, wait for its address line, fetch the page, stop it; return the line."""
    app = subprocess.Popen(
        [*command, "--port", "0"], cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    try:
        line = banner_line(app)
        assert "meltran_viz playground on http://127.0.0.1:" in line, (line, app.stderr.read() if app.stderr else "")
        url = line.split("on ")[1].split(";")[0]
        with urllib.request.urlopen(url, timeout=30) as page:
            assert page.status == 200 and b"<html" in page.read(2000).lower()
        return line
    finally:
        app.terminate()
        try:
            app.wait(timeout=20)
        except subprocess.TimeoutExpired:
            app.kill()
            pytest.fail("the app did not stop on SIGTERM")


def test_meltran_viz_app_serves_a_preset_by_name(tmp_path: Path) -> None:
    """``meltran-viz app --terrain flat`` (here via python -m) serves the page from any folder."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    _serve_and_fetch([sys.executable, "-m", "meltran_viz", "app", "--terrain", "flat"], tmp_path, env)


def _build_wheel(tmp_path: Path) -> Path:
    wheels = tmp_path / "wheels"
    build = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", str(ROOT), "--no-deps", "-q", "-w", str(wheels)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    if build.returncode != 0:
        pytest.skip(f"cannot build a wheel here (pip wheel: {build.stderr.strip().splitlines()[-1:]})")
    return next(wheels.glob("meltran_viz-*.whl"))


def test_an_installed_wheel_walks_presets_by_name(tmp_path: Path) -> None:
    """Installed from a wheel (not editable), ``meltran-viz walk paper_stairs`` finds the preset in the package."""
    site = tmp_path / "site"
    wheel = _build_wheel(tmp_path)
    subprocess.run(
        [sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--target", str(site), str(wheel)],
        check=True,
        capture_output=True,
        timeout=300,
    )
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"} | {"PYTHONPATH": str(site)}
    here = tmp_path / "elsewhere"
    here.mkdir()
    where = subprocess.run(
        [sys.executable, "-c", "import meltran_viz.resources as r; print(r.terrains_dir())"],
        cwd=here, env=env, capture_output=True, text=True, timeout=120, check=True,
    )  # fmt: skip
    assert Path(where.stdout.strip()).is_relative_to(site), where.stdout
    script = site / "bin" / "meltran-viz"
    command = [sys.executable, str(script)] if script.is_file() else [sys.executable, "-m", "meltran_viz"]
    run = subprocess.run(
        [*command, "walk", "paper_stairs", "--max-time", "2", "--out", "r.json"],
        cwd=here, env=env, capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert run.returncode == 0, run.stderr
    assert json.loads((here / "r.json").read_text())["terrain"] == "paper_stairs"
    _serve_and_fetch([*command, "app", "--terrain", "ditch_stop"], here, env)


# Run a script as from a terminal's foreground: a job started in the background by a non-interactive shell
# (a CI script's `&`) inherits SIGINT ignored, and Python then installs no KeyboardInterrupt handler.
AS_IN_A_TERMINAL = (
    "import runpy, signal, sys; signal.signal(signal.SIGINT, signal.default_int_handler); "
    "sys.argv = sys.argv[1:]; runpy.run_path(sys.argv[0], run_name='__main__')"
)


def test_ctrl_c_stops_the_app_cleanly() -> None:
    """Ctrl-C (SIGINT) stops the server and exits 0, without a KeyboardInterrupt traceback.

    The exit may take a while on a loaded machine (viser joins its threads with timeouts); after 120 s the
    app is aborted and the failure shows where each of its threads was (faulthandler)."""
    import signal

    env = {**os.environ, "PYTHONFAULTHANDLER": "1"}
    app = subprocess.Popen(
        [sys.executable, "-c", AS_IN_A_TERMINAL, str(APP), "--port", "0", "--terrain", "flat"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env,
    )  # fmt: skip
    try:
        line = banner_line(app)
        assert "meltran_viz playground" in line
        app.send_signal(signal.SIGINT)
        try:
            _, err = app.communicate(timeout=120)
        except subprocess.TimeoutExpired:
            app.send_signal(signal.SIGABRT)  # faulthandler prints every thread's stack
            _, err = app.communicate(timeout=30)
            pytest.fail(f"the app did not exit within 120 s of Ctrl-C; its threads:\n{err[-6000:]}")
        assert app.returncode == 0 and "Traceback" not in err, err
    finally:
        if app.poll() is None:
            app.kill()


CTRL_C_ELSEWHERE = """
import signal, sys, threading, time
signal.signal(signal.SIGINT, signal.default_int_handler)  # as in a terminal's foreground (AS_IN_A_TERMINAL)
from meltran_viz.resources import preset_path
from meltran_viz.viz.launch import serve

def ctrl_c_to_another_thread() -> None:
    time.sleep(1.0)  # let the main thread settle into its wait (sooner only makes the test easier)
    signal.pthread_kill(threading.get_ident(), signal.SIGINT)  # the OS may hand Ctrl-C to any thread

def say(line: str) -> None:
    print(line, flush=True)
    threading.Thread(target=ctrl_c_to_another_thread).start()

serve(preset_path("flat"), port=0, say=say)
print("stopped", flush=True)
"""


def test_ctrl_c_handed_to_another_thread_still_stops_the_app() -> None:
    """A SIGINT the OS delivers to a thread other than the main one still stops the server: Python runs the
    handler only in the main thread, so the main thread's wait must wake (it once waited without a timeout
    and the app never exited)."""
    app = subprocess.Popen([sys.executable, "-c", CTRL_C_ELSEWHERE], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           text=True)  # fmt: skip
    try:
        out, err = app.communicate(timeout=120)
    finally:
        if app.poll() is None:
            app.kill()
    assert app.returncode == 0 and "stopped" in out and "Traceback" not in err, (out, err[-2000:])
