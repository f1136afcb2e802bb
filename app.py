"""Meltran II playground: edit stair terrain, walk, and watch sensing, maps and patterns I-IV live.

Serves the browser playground of meltran_viz (CONTRACTS.md §4) with viser: each
browser tab gets its own terrain, walk and controls. Meltran II senses the ground
30 cm ahead (Kajita & Tani, §5), builds the landing-area map M, chooses footholds
two steps ahead (§6.3) and walks with LIPM patterns I-IV (§4); the page plays the
simulated walk back at wall-clock speed times the speed factor.

Usage:

    python app.py [--terrain terrains/NAME.json] [--host 127.0.0.1] [--port 8080]
                  [--allow-origin https://NAME[:PORT] ...] [--max-sessions 16]

If the port is busy, the next free one is taken; the line printed at start says which.
Only the playground's own page may drive it (README, "Security and reliability"):
served beyond loopback (``--host 0.0.0.0``), every request needs the access token
printed in the URL, and other pages need ``--allow-origin``.
"""

from __future__ import annotations

import contextlib
import functools
import io
import socket
import sys
import time
from pathlib import Path

import tyro

from meltran_viz.errors import MeltranError, one_line
from meltran_viz.resources import preset_path
from meltran_viz.viz.access import WILDCARDS
from meltran_viz.viz.server import MAX_SESSIONS, Playground, check_server_args, load_start_terrain
from meltran_viz.walk import default_model

DEFAULT_TERRAIN = preset_path("paper_stairs")


def main(
    terrain: Path = DEFAULT_TERRAIN,
    host: str = "127.0.0.1",
    port: int = 8080,
    allow_origin: tuple[str, ...] = (),
    max_sessions: int = MAX_SESSIONS,
) -> None:
    """Serve the playground.

    Args:
        terrain: Terrain file (format meltran-terrain/1) every new tab starts on.
        host: Address to listen on; loopback only unless you say otherwise.
        port: Port to serve on; if it is busy, the next free one is taken.
        allow_origin: Other web origins (https://NAME[:PORT]) whose pages may drive the playground.
        max_sessions: Browser tabs served at once; more are refused until one closes.
    """
    try:
        check_server_args(host, port, allow_origin, max_sessions)
        model = default_model()
        start = load_start_terrain(terrain, model)
    except MeltranError as err:
        print(f"app.py: error: {one_line(err)}", file=sys.stderr)
        raise SystemExit(2) from None
    try:
        playground = Playground(
            start, host=host, port=port, model=model, allow_origins=allow_origin, max_sessions=max_sessions
        )
    except (OSError, RuntimeError) as err:
        print(f"app.py: error: cannot serve on {one_line(host)}:{port}: {one_line(err)}", file=sys.stderr)
        raise SystemExit(2) from None
    taken = playground.port
    note = f" (port {port} was busy)" if port and taken != port else ""
    if playground.token is None:
        print(f"meltran_viz playground on http://{host}:{taken}{note}; Ctrl-C to stop", flush=True)
    else:
        shown = socket.gethostname() if host in WILDCARDS else host
        print(f"meltran_viz playground on {playground.url(shown)}{note} (open it with the token); Ctrl-C to stop")
    sys.stdout.flush()
    try:
        while True:
            time.sleep(1.0)
    except KeyboardInterrupt:
        pass
    finally:
        playground.stop()


def cli() -> None:
    """``tyro.cli(main)``, with a bad command line told in one line (exit 2) instead of tyro's box."""
    errors = io.StringIO()
    try:
        with contextlib.redirect_stderr(errors):
            kwargs = tyro.cli(functools.wraps(main)(lambda **kw: kw))
    except SystemExit as stop:
        if stop.code in (0, None):
            raise
        body = [ln.strip(" │─") for ln in errors.getvalue().splitlines() if ln.startswith("│")]
        reason = next((ln for ln in body if ln), "bad arguments")
        print(f"app.py: error: {one_line(reason)} (python app.py --help)", file=sys.stderr)
        raise SystemExit(2) from None
    main(**kwargs)


if __name__ == "__main__":
    cli()
