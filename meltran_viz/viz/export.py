"""A self-contained HTML replay of a walk: the playground's 3D scene, played back with no server and no network.

The walk log is drawn frame by frame into the scene of a private viser server
(loopback, any free port, no client), recorded by viser's scene serializer with
the time between frames, and written as one HTML file that embeds viser's
client (``StateSerializer.as_html``). Drawing only: the log is the walk.
"""

from __future__ import annotations

import contextlib
import io
import os
import tempfile
from pathlib import Path

import numpy as np
import viser

from ..log import WalkLog
from ..robot import MeltranModel
from ..terrain import Terrain
from .camera import FOV, camera_pose, framing
from .scene import SceneView
from .timeline import LogIndex

FPS = 15.0  # [1/s] frames of the replay per second of walk


def replay_html(log: WalkLog, terrain: Terrain, model: MeltranModel, t_end: float, fps: float = FPS) -> str:
    """The HTML document replaying ``log`` from t = 0 to ``t_end`` [s] on ``terrain`` (the ground at the end)."""
    with contextlib.redirect_stdout(io.StringIO()):  # viser's own messages must not mix with a result on stdout
        server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    try:
        server.scene.set_up_direction("+z")
        camera = server.initial_camera
        camera.position, camera.look_at = camera_pose(terrain.start, framing(1280, 800))
        camera.fov = FOV
        view = SceneView(server.scene, model)
        view.draw_terrain(terrain)
        index = LogIndex(log)
        serializer = server.get_scene_serializer()
        for t in np.arange(0.0, t_end + 0.5 / fps, 1.0 / fps):
            frame = view.draw(index, float(t), show_reach=True)
            if frame is not None:
                view.follow(frame.com[0])
            serializer.insert_sleep(1.0 / fps)
        return serializer.as_html()
    finally:
        with contextlib.redirect_stdout(io.StringIO()):
            server.stop()


def write_replay(path: Path, log: WalkLog, terrain: Terrain, model: MeltranModel, t_end: float) -> None:
    """Write the replay to ``path`` atomically (a temporary file beside it, then renamed)."""
    text = replay_html(log, terrain, model, t_end)
    fd, tmp = tempfile.mkstemp(prefix=".replay.", suffix=".tmp", dir=path.resolve().parent)
    umask = os.umask(0)
    os.umask(umask)
    try:
        os.chmod(tmp, 0o666 & ~umask)  # an ordinary new file, not mkstemp's 0600
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
