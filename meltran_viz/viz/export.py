"""A self-contained HTML replay of a walk: the playground's 3D scene, played back with no server and no network.

The walk log is drawn frame by frame into the scene of a private viser server
(loopback, any free port, no client), recorded by viser's scene serializer with
the time between frames, and written as one HTML file that embeds viser's
client (``StateSerializer.as_html``). The replay shows what the page showed:
the ground in force at each instant (a ground edited during the walk changes
at the time of the edit, as ``WalkRunner.ground_changes`` lists them) and a
fall as a fall (fall.py: the point-mass robot drawn tipping over for
``FALL_DRAW`` after the log ends, the multibody fall as simulated), and ends on
the walk's outcome and reason under the robot. Drawing only: the log is the walk.
"""

from __future__ import annotations

import contextlib
import io
import os
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import viser

from ..log import Frame, WalkLog
from ..robot import MeltranModel
from ..terrain import Terrain
from .camera import FOV, camera_pose, framing
from .fall import DRAWN_NOTE, FALL_DRAW, SIMULATED_NOTE, FallDrawing
from .scene import SceneView
from .timeline import LogIndex

FPS = 15.0  # [1/s] frames of the replay per second of walk
OUTCOME_DROP = 0.15  # [m] the outcome's label stands this far below the lower sole at the end (under the numbers)
OUTCOME_HOLD = 3.0  # [s] the replay holds its last frame with the outcome this long


@dataclass(frozen=True)
class Ending:
    """How the walk ended, for the replay: which plant moved the robot, the outcome and its reason."""

    plant: str = "point_mass"  # "point_mass": a fall's tipping is drawn; "multibody": the log holds the fall
    outcome: str = ""  # the walk's outcome (goal, stopped, fell, ...), shown at the replay's end; "": not ended
    reason: str = ""  # its one-line reason

    @property
    def fell(self) -> bool:
        """Did the walk end in a fall (drawn after the log, or as simulated)?"""
        return self.outcome == "fell"

    def words(self) -> str:
        """What the replay's last frame says of the walk's end, as the page's readout does ("" if not ended)."""
        return f"Outcome: {self.outcome} — {self.reason}" if self.outcome else ""


@dataclass(frozen=True)
class ReplayFrame:
    """One frame of the replay: the playhead t [s], the ground in force, and the fall (if shown)."""

    t: float  # [s]
    ground: Terrain
    fell: tuple[float, float] | None = None  # [m] the fall mark (x, z), None while walking
    q: tuple[float, ...] | None = None  # the configuration drawn at a fall (tipping), None: as logged
    note: str = ""


def ground_in_force(grounds: Sequence[tuple[float, Terrain]], t: float) -> Terrain:
    """The last ground of ``grounds`` ((t_from [s], ground), sorted) in force at ``t`` [s]."""
    ground = grounds[0][1]
    for t_from, g in grounds:
        if t_from > t + 1e-9:
            break
        ground = g
    return ground


def _fall_frames(last: Frame, ground: Terrain, t_end: float, half_foot: float, fps: float) -> list[ReplayFrame]:
    """The point-mass robot drawn tipping over after its log ended: ``FALL_DRAW`` [s] at ``fps``."""
    drawing, frames = FallDrawing(), []
    sole = max(last.left, last.right, key=lambda p: p[0])
    for k in range(1, int(np.ceil(FALL_DRAW * fps - 1e-9)) + 1):
        drawing.at("fall", k / fps)  # the replay's own timeline: one frame per 1/fps past the end
        frames.append(ReplayFrame(t_end + k / fps, ground, sole, drawing.pose(last, half_foot), DRAWN_NOTE))
    return frames


def replay_frames(
    log: WalkLog, grounds: Sequence[tuple[float, Terrain]], t_end: float, ending: Ending, half_foot: float,
    fps: float = FPS,
) -> list[ReplayFrame]:  # fmt: skip
    """The frames of the replay from t = 0 to ``t_end`` [s], then the fall: ``grounds`` (t_from [s], ground)
    starts with (0, the start terrain); ``half_foot`` [m] is half the sole length (the tipping's pivot)."""
    times = np.arange(0.0, t_end + 0.5 / fps, 1 / fps)  # [s]
    frames = [ReplayFrame(float(t), ground_in_force(grounds, float(t))) for t in times]
    last = log.frame_at(t_end)
    if not ending.fell or last is None or not frames:
        return frames
    sole = max(last.left, last.right, key=lambda p: p[0])
    end = frames.pop()
    if ending.plant == "multibody":  # the log holds the simulated fall: its end is marked as such
        return [*frames, ReplayFrame(end.t, end.ground, sole, None, SIMULATED_NOTE)]
    return [*frames, ReplayFrame(end.t, end.ground, sole, last.q, DRAWN_NOTE), *_fall_frames(
        last, end.ground, end.t, half_foot, fps)]  # fmt: skip


def replay_html(
    log: WalkLog, terrain: Terrain, model: MeltranModel, t_end: float, fps: float = FPS,
    grounds: Sequence[tuple[float, Terrain]] = (), ending: Ending = Ending(),
) -> str:  # fmt: skip
    """The HTML document replaying ``log`` from t = 0 to ``t_end`` [s]: on ``terrain`` changed by ``grounds``
    ((t_from [s], ground) edits; none: ``terrain`` throughout), ending as ``ending`` says."""
    with contextlib.redirect_stdout(io.StringIO()):  # viser's own messages must not mix with a result on stdout
        server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    try:
        server.scene.set_up_direction("+z")
        camera = server.initial_camera
        camera.position, camera.look_at = camera_pose(terrain.start, framing(1280, 800))
        camera.fov = FOV
        view = SceneView(server.scene, model)
        index = LogIndex(log)
        serializer = server.get_scene_serializer()
        shown: Terrain | None = None
        for item in replay_frames(log, [(0.0, terrain), *grounds], t_end, ending, model.d, fps):
            if item.ground is not shown:
                shown = item.ground
                view.draw_terrain(item.ground)
            frame = view.draw(index, min(item.t, t_end), show_reach=True)
            view.show_end(item.fell, item.q, item.note)
            if frame is not None:
                view.follow(frame.com[0])
            serializer.insert_sleep(1.0 / fps)
        if ending.words() and frame is not None:  # the end as the page says it, under the robot where it ended
            view.show_outcome(ending.words(), frame.com[0], min(frame.left[1], frame.right[1]) - OUTCOME_DROP)
            serializer.insert_sleep(OUTCOME_HOLD)
        return serializer.as_html()
    finally:
        with contextlib.redirect_stdout(io.StringIO()):
            server.stop()


def write_replay(
    path: Path, log: WalkLog, terrain: Terrain, model: MeltranModel, t_end: float, ending: Ending = Ending()
) -> None:
    """Write the replay to ``path`` atomically (a temporary file beside it, then renamed)."""
    text = replay_html(log, terrain, model, t_end, ending=ending)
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
