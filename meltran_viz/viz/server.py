"""The viser server of the playground: one ``Session`` per browser tab.

A tab that connects gets its own session (terrain, walk, controls); closing
it frees the session. All sessions share one robot model (read-only).
Only the playground's own pages drive it (``access.AccessPolicy``, enforced by
``gatekeeper.Gatekeeper``): other Hosts and Origins are refused, a server bound
beyond loopback needs its access token, at most ``max_sessions`` tabs are
served, and a client that stops reading is cut off so its session is freed.
At start, temporary files of saves that were killed are removed from the
terrains folder.
"""

from __future__ import annotations

import contextlib
import ctypes
import gc
import re
import threading
import warnings
from collections.abc import Sequence
from pathlib import Path

import viser

from ..errors import safe_text
from ..files import clean_stale_temps
from ..planning import load_planner
from ..resources import terrains_dir
from ..robot import MeltranModel
from ..terrain import Terrain
from ..walk import Walker, default_model
from .access import AccessError, AccessPolicy, is_loopback, normalise_origin
from .camera import FOV, initial_pose
from .gatekeeper import HELLO_TIMEOUT, STALL_TIMEOUT, Gatekeeper
from .gui_planners import PlannerPolicy
from .session import Session

MAX_SESSIONS = 16  # [-] browser tabs served at once (each is a thread and a walk)
WATCH_PERIOD = 0.5  # [s] between sweeps for clients that do not read
HOST_NAME = re.compile(r"[A-Za-z0-9._:-]{1,253}")  # an IPv4/IPv6 address or a DNS name

# A session checks its stop flag before each scene update, but a tab can still close while one is being
# sent; viser then warns once that the update will never be delivered. That is expected: not shown.
warnings.filterwarnings("ignore", message=r"Queued a \w+ on a closed connection", category=UserWarning)


def load_start_terrain(path: Path, model: MeltranModel) -> Terrain:
    """The terrain every new tab starts on; raises ``TerrainError`` if it cannot be walked from its start."""
    terrain = Terrain.load(path)
    Walker(terrain, model=model)  # checks the start (docs/formats.md §1)
    return terrain


def release_memory() -> None:
    """Collect cycles and hand freed heap pages back to the system (glibc's malloc_trim; a no-op elsewhere).

    Without it the heap a closed tab used stays mapped in the process, and the
    RSS of a server whose tabs come and go keeps creeping up.
    """
    gc.collect()
    with contextlib.suppress(OSError, AttributeError):
        ctypes.CDLL("libc.so.6").malloc_trim(0)


def check_server_args(host: str, port: int, allow_origins: Sequence[str], max_sessions: int) -> None:
    """Refuse server options that cannot work (``AccessError``, one line naming the option)."""
    if not isinstance(port, int) or not 0 <= port <= 65535:
        raise AccessError(f"--port: a port number in 0..65535, got {safe_text(port, 20)}")
    if not isinstance(max_sessions, int) or not 1 <= max_sessions <= 1024:
        raise AccessError(f"--max-sessions: a whole number in 1..1024, got {safe_text(max_sessions, 20)}")
    if not HOST_NAME.fullmatch(host):
        raise AccessError(f"--host: an address or host name, got {safe_text(host, 60)!r}")
    for origin in allow_origins:
        normalise_origin(origin)  # raises AccessError naming the origin


class Playground:
    """A running viser server with its sessions; ``stop()`` ends both."""

    def __init__(
        self,
        terrain: Terrain,
        host: str = "127.0.0.1",
        port: int = 8080,
        model: MeltranModel | None = None,
        folder: Path | None = None,
        *,
        allow_origins: Sequence[str] = (),
        max_sessions: int = MAX_SESSIONS,
        stall_timeout: float = STALL_TIMEOUT,
        hello_timeout: float = HELLO_TIMEOUT,
        require_token: bool | None = None,
        planners: Sequence[str] = (),
        planner_imports: bool | None = None,
    ) -> None:
        self.terrain = terrain
        for name in planners:  # a planner offered to every tab is loaded now: PlannerError before serving
            load_planner(name)
        # any MODULE:NAME a page names is imported only on loopback, unless told (PlannerPolicy)
        imports = is_loopback(host) if planner_imports is None else planner_imports
        self.planners = PlannerPolicy(tuple(dict.fromkeys(n.strip() for n in planners)), imports)
        self.model = model or default_model()
        self.folder = folder or terrains_dir()  # presets are listed from and saved into this folder only
        self.sessions: dict[int, Session] = {}
        self._lock = threading.Lock()
        clean_stale_temps(self.folder)
        self.server = viser.ViserServer(host=host, port=port, label="meltran_viz", verbose=False)
        policy = AccessPolicy.for_server(host, self.port, allow_origins, require_token)
        self.gate = Gatekeeper(policy, max_sessions, stall_timeout=stall_timeout, hello_timeout=hello_timeout)
        try:
            self.gate.install(self.server)
        except RuntimeError:
            self.server.stop()
            raise
        self._stop = threading.Event()
        self._freed = threading.Event()  # a session ended since the last sweep
        self._greeted: set[int] = set()  # clients that said hello (their session may still be being made)
        self._watch = threading.Thread(target=self._watch_clients, name="playground-watch", daemon=True)
        self._watch.start()
        self.server.scene.set_up_direction("+z")
        camera = self.server.initial_camera  # a side view from -y; each tab is framed again for its canvas
        camera.position, camera.look_at = initial_pose(terrain.start)
        camera.fov = FOV
        self.server.on_client_connect(self._connect)
        self.server.on_client_disconnect(self._disconnect)

    @property
    def port(self) -> int:
        """The port actually served (viser moves on when the one asked for is busy)."""
        return self.server.get_port()

    @property
    def token(self) -> str | None:
        """The access token every request needs (None on loopback)."""
        return self.gate.policy.token

    def url(self, host: str | None = None) -> str:
        """The address to open, with the token when there is one."""
        name = host or self.gate.policy.host
        name = f"[{name}]" if ":" in name else name
        return f"http://{name}:{self.port}/" + (f"?token={self.token}" if self.token else "")

    def _connect(self, client: viser.ClientHandle) -> None:
        with self._lock:
            self._greeted.add(client.client_id)  # it said hello: the door's hello timeout no longer applies
            full = len(self.sessions) >= self.gate.max_sessions
        if full:  # two tabs raced past the door's count: this one gets a line, not a session
            client.gui.add_markdown(f"**Too many sessions** ({self.gate.max_sessions}): close a tab and reload.")
            return
        session = Session(client, self.model, self.terrain, self.folder, self.server.get_event_loop(), self.planners)
        with self._lock:
            self.sessions[client.client_id] = session
        session.start()

    def _watch_clients(self) -> None:
        while not self._stop.wait(WATCH_PERIOD):
            with self._lock:
                ids = set(self.sessions) | self._greeted
            self.gate.sweep(ids)
            if self._freed.is_set():  # sessions ended: give their memory back to the system
                self._freed.clear()
                release_memory()

    def _disconnect(self, client: viser.ClientHandle) -> None:
        with self._lock:
            session = self.sessions.pop(client.client_id, None)
            self._greeted.discard(client.client_id)
        if session is not None:
            session.close()
            self._freed.set()

    def stop(self) -> None:
        self._stop.set()
        with self._lock:
            sessions, self.sessions = list(self.sessions.values()), {}
        for session in sessions:
            session.close()
        self.server.stop()
