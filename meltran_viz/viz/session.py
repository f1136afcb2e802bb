"""One browser tab: its own terrain, walk, playhead, scene and controls, run by its own loop.

viser runs GUI callbacks in a thread pool; here they only put an input in a
queue. The session's thread applies the inputs, keeps the walk simulated ahead
of the playhead, moves the playhead at wall-clock speed times the speed factor,
and updates scene and panels inside ``client.atomic()`` at ``RATE`` Hz. Typed
edits are debounced per field (``inputs.Debouncer``): "0.305" is applied once,
after the field has been still for ``DEBOUNCE``, not as "0", "0.", "0.3", ...
It measures the re-plan latency: from the moment an edit that changes the walk
was applied to the end of the scene update that shows the new walk [ms].
What each input does is in session_inputs.py, what the tab shows in session_view.py.
"""

from __future__ import annotations

import asyncio
import math
import queue
import threading
import time
from collections import deque
from collections.abc import Callable
from pathlib import Path

import viser

from ..dynamics import Verdict
from ..errors import MeltranError, safe_text
from ..params import WalkParams
from ..robot import MeltranModel
from ..terrain import Terrain
from . import editing
from .camera import camera_pose, framing, initial_pose
from .dynamics_view import DynamicsPlots
from .fall import FallDrawing, playhead_step
from .gui import WalkPanel
from .gui_lessons import LessonsPanel
from .gui_params import ParamsPanel
from .gui_planners import ON_LOOPBACK, ComparePanel, PlannerPolicy
from .gui_study import STUDY_INPUTS, StudyControl
from .gui_terrain import TerrainPanel
from .inputs import (
    AddSegment,
    ComparePlanners,
    Debouncer,
    EditName,
    EditSegment,
    ExportReplay,
    Input,
    LessonMove,
    LoadPreset,
    Press,
    RandomTerrain,
    RemoveSegment,
    RestoreDefaults,
    SaveTerrain,
    Scrub,
    SetGoal,
    SetParam,
    SetSpeed,
    StartLesson,
    Toggle,
    Viewport,
    field_key,
)  # fmt: skip
from .lessons import Lesson, Moment
from .playback import Playback
from .plots import Plots
from .runner import WalkRunner
from .safety import report
from .scene import SceneView
from .session_inputs import END_SLACK, SessionInputs
from .session_view import SessionView
from .timeline import LogIndex

RATE = 40.0  # [Hz] scene updates per second while playing
SIM_BUDGET = 0.010  # [s] of wall time per update spent simulating ahead
REPLANS = (RestoreDefaults, SetParam, EditSegment, AddSegment, RemoveSegment, SetGoal, LoadPreset, RandomTerrain)


class InputError(MeltranError):
    """A control sent a value it can never hold (not a finite number)."""


def _finite(value: float, label: str) -> float:
    """``value`` if it is a finite number, else an InputError naming the control."""
    if not (isinstance(value, int | float) and math.isfinite(value)):
        raise InputError(f"{label}: a finite number, got {safe_text(value, 40)}; kept the value in force")
    return float(value)


def canvas_size(camera: viser.CameraHandle) -> tuple[int, int] | None:
    """The canvas size [px] the tab last reported with its camera; None before its first report."""
    try:
        return int(camera.image_width), int(camera.image_height)
    except AssertionError:  # viser asserts on a camera no message has described yet
        return None


def _at(camera: viser.CameraHandle, pose: tuple[tuple[float, float, float], tuple[float, float, float]]) -> bool:
    """Does the browser's camera stand at ``pose`` (position, look_at) [m], to a micrometre?"""
    (px, py, pz), (lx, ly, lz) = camera.position, camera.look_at
    (qx, qy, qz), (mx, my, mz) = pose
    return max(abs(px - qx), abs(py - qy), abs(pz - qz), abs(lx - mx), abs(ly - my), abs(lz - mz)) < 1e-6


class Session(SessionInputs, SessionView):
    """The playground of one client; ``close()`` stops its loop."""

    def __init__(
        self,
        client: viser.ClientHandle,
        model: MeltranModel,
        terrain: Terrain,
        folder: Path,
        loop: asyncio.AbstractEventLoop,  # viser's event loop (the sliders' writes run on it: slider_sync.py)
        planners: PlannerPolicy = ON_LOOPBACK,  # the planners this tab may walk (gui_planners.py)
    ) -> None:
        self.client = client
        self.planners = planners
        self.folder = folder  # terrains/ : presets are read from and saved into it only
        self._inputs: queue.SimpleQueue[tuple[float, Input]] = queue.SimpleQueue()
        self._stop = threading.Event()
        self._wake = threading.Event()  # set by an input (or close) to cut the wait for the next update
        self._debounce = Debouncer()
        self._ground: Terrain | None = None  # the ground drawn (the one in force at the playhead)
        self.playback = Playback()
        self.runner = WalkRunner(terrain, WalkParams(), model)
        self.index = LogIndex(self.runner.walker.log)
        self._generation = self.runner.generation
        self._failed = -1  # generation of a walk whose simulation raised (not simulated further)
        self.show_reach, self.follow = True, True
        self.replan_ms: deque[float] = deque(maxlen=200)  # [ms] edit -> scene updated
        self._update_times: deque[float] = deque(maxlen=2 * int(RATE))
        self._plots_at = 0.0  # [s] wall time of the last plot refresh
        self._plots_t = -1.0  # [s] playhead they show
        self._terrain_name = terrain.name or "terrain"
        self._edited_from: str | None = None  # name of the terrain the one in force was edited from
        self._kept: tuple[Terrain, str] | None = None  # unsaved edits another terrain replaced (session_inputs.py)
        # Fields whose typed value was refused: the text stays (the user may still be typing) until
        # another input shows the user moved on; then the value in force goes back and the message goes.
        self._refused: dict[tuple[str, object], Callable[[], None]] = {}
        self.updates = 0  # scene updates sent so far (tests wait on it)
        self.fall = FallDrawing()  # the point-mass robot drawn tipping over at the end of a fall
        self._verdict: tuple[object, Verdict | None] = (None, None)  # (walk it belongs to, the full-body verdict)
        with client.atomic():
            self.scene = SceneView(client.scene, model)
            self.panel = WalkPanel(client.gui, self.emit, loop)
            tabs = client.gui.add_tab_group()
            with tabs.add_tab("Explain"):
                self.panel.add_explanations(client.gui)
            with tabs.add_tab("Lessons"):
                self.lessons_panel = LessonsPanel(client.gui, self.emit)
            with tabs.add_tab("Plots"):
                self.plots = Plots(client.gui)
                self.dynamics_plots = DynamicsPlots(client.gui, model.joint_names)
            with tabs.add_tab("Terrain"):
                self.terrain_panel = TerrainPanel(
                    client.gui, editing.preset_names(folder), self._terrain_name, self.emit
                )
                self.terrain_panel.show_terrain(terrain, rebuild=True)
                self.terrain_panel.show_description(terrain, None)
            with tabs.add_tab("Params"):
                self.params_panel = ParamsPanel(client.gui, WalkParams(), self.emit, planners)
            with tabs.add_tab("Study"):
                self.study = StudyControl(client.gui, self.emit)
            with tabs.add_tab("Compare"):
                self.compare = ComparePanel(client.gui, client.scene, self.emit, planners)
        self._lesson: Lesson | None = None  # the lesson being followed, its key moments and the one shown
        self._moments: list[Moment] = []
        self._moment = -1
        # No welcome notification: viser stacks them at the top left, over the robot on a 1024x640
        # canvas; the panel opens with the introduction instead (gui.intro_html).
        self.framed: tuple[int, int] | None = None  # canvas size [px] the camera was framed for
        self._initial_camera = initial_pose(terrain.start)  # where the browser puts the camera when it resets it
        self._framed_pose = self._initial_camera  # (position, look_at) [m] the camera was last framed at
        client.camera.on_update(self._camera_moved)
        # The tab reports its camera (and canvas size) once on connect, often while this session was
        # still being built: that report came before the callback above and is not sent again.
        if canvas_size(client.camera) is not None:
            self._camera_moved(client.camera)
        self._thread = threading.Thread(target=self._loop, name=f"session-{client.client_id}", daemon=True)

    # -- life cycle -------------------------------------------------------------------------------

    def start(self) -> None:
        self._thread.start()

    def close(self, timeout: float = 2.0) -> None:
        """Stop the loop (the client is gone) and wait for it."""
        self._stop.set()
        self._wake.set()
        self.study.stop()
        if self._thread.is_alive() and threading.current_thread() is not self._thread:
            self._thread.join(timeout)

    def emit(self, item: Input) -> None:
        """Record an input (called from viser's callback threads)."""
        self._inputs.put((time.perf_counter(), item))
        self._wake.set()

    def _camera_moved(self, camera: viser.CameraHandle) -> None:
        """The browser reported its camera (on connect, orbit or resize): note a new canvas size, or that the
        browser went back to the server's initial view (viser's client resets to it on its Reset View button
        and, on a busy machine, when its re-render after connecting comes after this session framed it)."""
        size = canvas_size(camera)
        if size is None or size[0] <= 0 or size[1] <= 0:
            return
        if size != self.framed:
            self.emit(Viewport(*size))
        elif self._framed_pose != self._initial_camera and _at(camera, self._initial_camera):
            self.emit(Viewport(*size, again=True))

    def _frame_camera(self, item: Viewport) -> None:
        """Frame the robot and the ground ahead of its beam in the part of the canvas the panel leaves free."""
        size = (item.width, item.height)
        if size == self.framed and not item.again:
            return
        position, look_at = camera_pose(self.scene.anchor, framing(*size))
        with self.client.atomic():  # position first: viser's position setter shifts look_at along with it
            self.client.camera.position = position
            self.client.camera.look_at = look_at
        self._framed_pose = position, look_at
        self.framed = size  # after the camera is set: a reader that sees it framed finds the camera where it is put

    # -- the loop ---------------------------------------------------------------------------------

    def _loop(self) -> None:
        last = time.perf_counter()
        while not self._stop.is_set():
            try:
                last = self._update(last)
            except Exception as err:  # the safety net: the tab hears of it in one line, the loop goes on
                report(self.client, "session", err)
                self._wake.wait(1.0 / RATE)
                self._wake.clear()

    def _update(self, last: float) -> float:
        """One update of the loop: inputs, simulation ahead, playback, drawing; returns its time [s]."""
        began = time.perf_counter()
        arrived = self._apply_inputs()
        if arrived is None and self._failed != self.runner.generation:  # after an edit, show the new walk first
            try:
                self.runner.extend(float("inf"), SIM_BUDGET)
            except Exception as err:  # this walk cannot go on; an edit, a parameter or a preset starts another
                self._failed = self.runner.generation
                report(self.client, "simulation", err)
        now = time.perf_counter()
        w = self.runner.walker
        self.index.sync()
        end, pb = self.runner.play_end, self.playback
        pb.tick(playhead_step(now - last, pb.t, w.t, end, pb.speed), end, w.done, self.index.next_exchange)
        last = now
        if self._stop.is_set():  # the tab closed while simulating: send nothing more to it
            return last
        self._draw(force_plots=arrived is not None)
        self.study.refresh()
        done = time.perf_counter()
        self._update_times.append(done)
        self.updates += 1
        if arrived is not None:
            self.replan_ms.append(1e3 * (done - arrived))
        self._wake.wait(max(0.0, 1.0 / RATE - (done - began)))
        self._wake.clear()
        return last

    def _apply_inputs(self) -> float | None:
        """Apply the queued inputs and the typed edits now due; returns when the first re-plan was applied."""
        arrived: float | None = None
        while True:
            try:
                t_in, item = self._inputs.get_nowait()
            except queue.Empty:
                break
            key = field_key(item)
            if not isinstance(item, Viewport):  # a user's input: a refused field they left gets its value back
                self._settle_refusals(keep=key)
            if key is not None:  # typed: wait until the field is still
                self._debounce.hold(key, item, t_in)
                continue
            if isinstance(item, (*REPLANS, SaveTerrain)):  # a button acts on what was typed before it
                for held in self._debounce.flush():
                    arrived = self._run(held, arrived)
            arrived = self._run(item, arrived)
        for held in self._debounce.due(time.perf_counter()):
            arrived = self._run(held, arrived)
        if self.runner.generation != self._generation:
            self._generation = self.runner.generation
            self.index = LogIndex(self.runner.walker.log)
            self.scene.invalidate()
        return arrived

    def _run(self, item: Input, arrived: float | None) -> float | None:
        """Apply one input; returns when the first re-plan of this update was applied [s]."""
        if isinstance(item, REPLANS) and arrived is None:
            arrived = time.perf_counter()
        # The overwrite confirmation is for the moment it was asked; a late echo of the very name it
        # asks about (the browser may deliver the field's update after the Save click) does not withdraw it.
        same_name = isinstance(item, EditName) and item.text.strip() == self.terrain_panel.confirming
        if not isinstance(item, (SaveTerrain, Viewport)) and not same_name:
            self.terrain_panel.ask_overwrite(None)
        if isinstance(item, REPLANS):  # the walk will no longer be the lesson's
            self._lesson, self._moments, self._moment = None, [], -1
        try:
            self._apply(item)
        except InputError as err:  # a value no field may hold (nan, inf): said in the tab
            report(self.client, type(item).__name__, err)
        except MeltranError as err:  # any refusal is shown, never raised out of the loop
            self._say_refusal(str(err))
        except Exception as err:  # a bug must not end the tab's session: one line, and go on
            report(self.client, type(item).__name__, err)
        return arrived

    def _apply(self, item: Input) -> None:
        pb = self.playback
        if isinstance(item, Press):
            w = self.runner.walker
            if item.button in ("walk", "step") and w.done and pb.t >= self.runner.play_end - END_SLACK:
                pb.t = 0.0  # at the end of the walk (the scrubber rounds to 0.01 s): play it again
            {"walk": pb.walk, "pause": pb.pause, "step": pb.step, "reset": pb.reset}[item.button]()
        elif isinstance(item, SetSpeed):
            self.panel.speed.applied(item.seq)
            pb.set_speed(_finite(item.speed, "Speed"))
            self.panel.show_speed(pb.speed)
        elif isinstance(item, Scrub):
            self.panel.time.applied(item.seq)
            pb.scrub(_finite(item.t, "Time"), self.runner.play_end)
        elif isinstance(item, Toggle):
            setattr(self, "show_reach" if item.name == "reach" else "follow", item.value)
        elif isinstance(item, SetParam):
            self._set_param(item)
        elif isinstance(item, (EditSegment, AddSegment, RemoveSegment, SetGoal)):
            self._edit_terrain(item)
        elif isinstance(item, (LoadPreset, RandomTerrain)):
            self._new_terrain(item)
        elif isinstance(item, SaveTerrain):
            self._save(item)
        elif isinstance(item, Viewport):
            self._frame_camera(item)
        elif isinstance(item, RestoreDefaults):
            self.runner.restart(self.runner.terrain, WalkParams())
            self._refused = {k: v for k, v in self._refused.items() if k[0] != "param"}
            self.params_panel.show_params(WalkParams())
            self.params_panel.clear_errors()
            self.playback.reset()
        elif isinstance(item, ExportReplay):
            self._export()
        elif isinstance(item, StartLesson):
            self._start_lesson(item.key)
        elif isinstance(item, LessonMove):
            self._move_in_lesson(item.step)
        elif isinstance(item, ComparePlanners):
            self.compare.start(item, self.runner.terrain, self.runner.params, self.runner.seed)
        elif isinstance(item, EditName):
            pass  # it only hid the overwrite confirmation (in ``_run``)
        elif isinstance(item, STUDY_INPUTS):
            self._study_input(item)

    # -- lessons ----------------------------------------------------------------------------------
