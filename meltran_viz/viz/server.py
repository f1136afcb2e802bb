"""The viser server of the playground: one ``Session`` per browser tab.

A tab that connects gets its own session (terrain, walk, controls); closing
it frees the session. All sessions share one robot model (read-only).
"""

from __future__ import annotations

import threading
import warnings
from pathlib import Path

import viser

from ..resources import terrains_dir
from ..robot import MeltranModel
from ..terrain import Terrain
from ..walk import Walker, default_model
from .camera import FOV, camera_pose, framing
from .session import Session

# A session checks its stop flag before each scene update, but a tab can still close while one is being
# sent; viser then warns once that the update will never be delivered. That is expected: not shown.
warnings.filterwarnings("ignore", message=r"Queued a \w+ on a closed connection", category=UserWarning)


def load_start_terrain(path: Path, model: MeltranModel) -> Terrain:
    """The terrain every new tab starts on; raises ``TerrainError`` if it cannot be walked from its start."""
    terrain = Terrain.load(path)
    Walker(terrain, model=model)  # checks the start (docs/formats.md §1)
    return terrain


class Playground:
    """A running viser server with its sessions; ``stop()`` ends both."""

    def __init__(
        self,
        terrain: Terrain,
        host: str = "127.0.0.1",
        port: int = 8080,
        model: MeltranModel | None = None,
        folder: Path | None = None,
    ) -> None:
        self.terrain = terrain
        self.model = model or default_model()
        self.folder = folder or terrains_dir()  # presets are listed from and saved into this folder only
        self.sessions: dict[int, Session] = {}
        self._lock = threading.Lock()
        self.server = viser.ViserServer(host=host, port=port, label="meltran_viz", verbose=False)
        self.server.scene.set_up_direction("+z")
        camera = self.server.initial_camera  # a side view from -y; each tab is framed again for its canvas
        camera.position, camera.look_at = camera_pose(terrain.start, framing(1280, 800))
        camera.fov = FOV
        self.server.on_client_connect(self._connect)
        self.server.on_client_disconnect(self._disconnect)

    @property
    def port(self) -> int:
        """The port actually served (viser moves on when the one asked for is busy)."""
        return self.server.get_port()

    def _connect(self, client: viser.ClientHandle) -> None:
        session = Session(client, self.model, self.terrain, self.folder)
        with self._lock:
            self.sessions[client.client_id] = session
        session.start()

    def _disconnect(self, client: viser.ClientHandle) -> None:
        with self._lock:
            session = self.sessions.pop(client.client_id, None)
        if session is not None:
            session.close()

    def stop(self) -> None:
        with self._lock:
            sessions, self.sessions = list(self.sessions.values()), {}
        for session in sessions:
            session.close()
        self.server.stop()
