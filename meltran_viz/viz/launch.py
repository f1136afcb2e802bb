"""Start the playground from the command line: ``meltran-viz app`` and ``python app.py`` (docs/formats.md §4).

The host and port are checked before viser starts (``netcheck``): a port out of
range or an address this machine does not have is one line and exit 2, never a
traceback in viser's thread or a silent hang.
"""

from __future__ import annotations

import socket
import threading
from collections.abc import Callable
from pathlib import Path

from ..netcheck import free_port
from ..walk import default_model
from .access import WILDCARDS
from .server import MAX_SESSIONS, Playground, load_start_terrain


def serve(
    terrain: Path,
    host: str = "127.0.0.1",
    port: int = 8080,
    say: Callable[[str], None] = print,
    stop: threading.Event | None = None,
    allow_origins: tuple[str, ...] = (),
    max_sessions: int = MAX_SESSIONS,
) -> None:
    """Serve the playground until Ctrl-C (or until ``stop`` is set).

    Raises ``MeltranError`` (``TerrainError``, ``AddressError``) before serving
    when the terrain or the address cannot be used.
    """
    model = default_model()
    start = load_start_terrain(terrain, model)
    port_free = free_port(host, port)
    playground = Playground(
        start, host=host, port=port_free, model=model, allow_origins=allow_origins, max_sessions=max_sessions
    )
    taken = playground.port
    note = f" (port {port} was busy)" if port and taken != port else ""
    try:  # from the line on, Ctrl-C is a clean stop (it may come as soon as the line is read)
        if playground.token is None:
            shown = f"[{host}]" if ":" in host else host
            say(f"meltran_viz playground on http://{shown}:{taken}{note}; Ctrl-C to stop")
        else:  # served beyond loopback: the URL carries the access token (README "Security and reliability")
            shown = socket.gethostname() if host in WILDCARDS else host
            say(f"meltran_viz playground on {playground.url(shown)}{note} (open it with the token); Ctrl-C to stop")
        (stop or threading.Event()).wait()
    except KeyboardInterrupt:
        pass
    finally:
        playground.stop()
