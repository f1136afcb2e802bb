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

SIGNAL_POLL = 0.2  # [s] how often the main thread wakes while serving: Python runs a signal's handler (Ctrl-C)
# only in the main thread, and a wait without a timeout is not woken when the OS hands SIGINT to another thread


def serve(
    terrain: Path,
    host: str = "127.0.0.1",
    port: int = 8080,
    say: Callable[[str], None] = print,
    stop: threading.Event | None = None,
    allow_origins: tuple[str, ...] = (),
    max_sessions: int = MAX_SESSIONS,
    planners: tuple[str, ...] = (),
) -> None:
    """Serve the playground until Ctrl-C (or until ``stop`` is set); ``planners`` (MODULE:NAME) are offered to
    every tab besides the built-ins (beyond loopback, the only others a tab may walk).

    Raises ``MeltranError`` (``TerrainError``, ``AddressError``, ``PlannerError``) before serving
    when the terrain, the address or a planner cannot be used.
    """
    model = default_model()
    start = load_start_terrain(terrain, model)
    port_free = free_port(host, port)
    playground = Playground(
        start,
        host=host,
        port=port_free,
        model=model,
        allow_origins=allow_origins,
        max_sessions=max_sessions,
        planners=planners,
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
        stopping = stop or threading.Event()
        while not stopping.wait(SIGNAL_POLL):  # a Ctrl-C the OS gave another thread is seen within SIGNAL_POLL
            pass
    except KeyboardInterrupt:
        pass
    finally:
        playground.stop()
