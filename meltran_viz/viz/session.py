"""One browser tab: its own terrain, walk, playhead, scene and controls, run by its own loop.

viser runs GUI callbacks in a thread pool; here they only put an input in a
queue. The session's thread applies the inputs, keeps the walk simulated ahead
of the playhead, moves the playhead at wall-clock speed times the speed factor,
and updates scene and panels inside ``client.atomic()`` at ``RATE`` Hz. Typed
edits are debounced per field (``inputs.Debouncer``): "0.305" is applied once,
after the field has been still for ``DEBOUNCE``, not as "0", "0.", "0.3", ...
It measures the re-plan latency: from the moment an edit that changes the walk
was applied to the end of the scene update that shows the new walk [ms].
"""

from __future__ import annotations

import math
import queue
import threading
import time
from collections import deque
from collections.abc import Callable
from pathlib import Path

import viser

from ..dynamics import Verdict, contact_forces_at
from ..errors import MeltranError, ParameterError, PlannerError, TerrainError, safe_text
from ..log import Frame
from ..params import WalkParams
from ..robot import MeltranModel
from ..terrain import Terrain
from . import editing
from .camera import camera_pose, framing
from .dynamics_view import DynamicsPlots, verdict_html, zmp_at
from .fall import DRAWN_NOTE, SIMULATED_NOTE, FallDrawing
from .gui import Status, WalkPanel, decision_html, fig10_html, map_html, status_html
from .gui_lessons import LessonsPanel, lesson_html
from .gui_params import ParamsPanel, param_text
from .gui_planners import ComparePanel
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
from .lessons import LESSONS, Ending, Lesson, Moment, key_moments
from .playback import Playback
from .plots import Plots
from .runner import WalkRunner
from .safety import report
from .scene import SceneView
from .timeline import LogIndex

RATE = 40.0  # [Hz] scene updates per second while playing
SIM_BUDGET = 0.010  # [s] of wall time per update spent simulating ahead
PLOT_PERIOD = 0.25  # [s] between plot refreshes while playing
END_SLACK = 0.01  # [s] a playhead this close to the end of a finished walk is at its end (scrubber step)
LESSON_BUDGET = 20.0  # [s] of wall time at most to simulate a lesson's walk before finding its moments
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


class Session:
    """The playground of one client; ``close()`` stops its loop."""

    def __init__(self, client: viser.ClientHandle, model: MeltranModel, terrain: Terrain, folder: Path) -> None:
        self.client = client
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
        # Fields whose typed value was refused: the text stays (the user may still be typing) until
        # another input shows the user moved on; then the value in force goes back and the message goes.
        self._refused: dict[tuple[str, object], Callable[[], None]] = {}
        self.updates = 0  # scene updates sent so far (tests wait on it)
        self.fall = FallDrawing()  # the point-mass robot drawn tipping over at the end of a fall
        self._dt = 0.0  # [s] wall time between the last two updates
        self._verdict: tuple[object, Verdict | None] = (None, None)  # (walk it belongs to, the full-body verdict)
        with client.atomic():
            self.scene = SceneView(client.scene, model)
            self.panel = WalkPanel(client.gui, self.emit)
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
                self.params_panel = ParamsPanel(client.gui, WalkParams(), self.emit)
            with tabs.add_tab("Study"):
                self.study = StudyControl(client.gui, self.emit)
            with tabs.add_tab("Compare"):
                self.compare = ComparePanel(client.gui, client.scene, self.emit)
        self._lesson: Lesson | None = None  # the lesson being followed, its key moments and the one shown
        self._moments: list[Moment] = []
        self._moment = -1
        # No welcome notification: viser stacks them at the top left, over the robot on a 1024x640
        # canvas; the panel opens with the introduction instead (gui.intro_html).
        self.framed: tuple[int, int] | None = None  # canvas size [px] the camera was framed for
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
        """The browser reported its camera (on connect, orbit or resize): note a new canvas size."""
        size = canvas_size(camera)
        if size is not None and size != self.framed and size[0] > 0 and size[1] > 0:
            self.emit(Viewport(*size))

    def _frame_camera(self, item: Viewport) -> None:
        """Frame the robot and the ground ahead of its beam in the part of the canvas the panel leaves free."""
        size = (item.width, item.height)
        if size == self.framed:
            return
        self.framed = size
        position, look_at = camera_pose(self.scene.anchor, framing(*size))
        with self.client.atomic():  # position first: viser's position setter shifts look_at along with it
            self.client.camera.position = position
            self.client.camera.look_at = look_at

    @property
    def update_rate(self) -> float:
        """[Hz] scene updates per second over the last couple of seconds."""
        times = self._update_times
        if len(times) < 2 or times[-1] == times[0]:
            return 0.0
        return (len(times) - 1) / (times[-1] - times[0])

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
        self.playback.tick(now - last, w.t, w.done, self.index.next_exchange)
        self._dt, last = now - last, now  # [s] since the last update (the drawn fall advances by it)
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

    def _settle_refusals(self, keep: tuple[str, object] | None) -> None:
        """An input arrived: every refused field but ``keep`` (still being typed) gets its value in force back."""
        for key in [k for k in self._refused if k != keep]:
            self._refused.pop(key)()

    def _refuse(self, key: tuple[str, object], settle: Callable[[], None]) -> None:
        """Remember that field ``key`` holds a refused text; ``settle`` restores it and clears its message."""
        self._refused[key] = settle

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
            if item.button in ("walk", "step") and w.done and pb.t >= w.t - END_SLACK:
                pb.t = 0.0  # at the end of the walk (the scrubber rounds to 0.01 s): play it again
            {"walk": pb.walk, "pause": pb.pause, "step": pb.step, "reset": pb.reset}[item.button]()
        elif isinstance(item, SetSpeed):
            pb.set_speed(_finite(item.speed, "Speed"))
            self.panel.show_speed(pb.speed)
        elif isinstance(item, Scrub):
            pb.scrub(_finite(item.t, "Time"), self.runner.walker.t)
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

    def _study_input(self, item: Input) -> None:
        """A Study tab input; opening a cell's walk loads its terrain and parameters as a new walk."""
        opened = self.study.apply(item, self.runner.terrain, self.runner.params)
        if opened is None:
            return
        terrain, params, what = opened
        self.runner.restart(terrain, params)
        self._terrain_name, self._edited_from = terrain.name, None
        self.playback.reset()
        self.terrain_panel.show_terrain(terrain, rebuild=True)
        self.terrain_panel.show_description(terrain, None)
        self.params_panel.show_params(params)
        self.study.panel.say(what, ok=True)

    def _set_param(self, item: SetParam) -> None:
        old = self.runner.params
        try:
            new = old.with_text(item.name, item.text)
            self.runner.restart(self.runner.terrain, new)
        except (ParameterError, TerrainError, PlannerError) as err:
            self.params_panel.show_error(item.name, f"{err} — keeping {param_text(getattr(old, item.name))}")
            if item.typed:  # what was typed stays: the user may still be typing (0 on the way to 0.15)
                self._refuse(("param", item.name), lambda: self._settle_param(item.name))
            else:
                self.params_panel.show_params(old, item.name)
            return
        self._refused.pop(("param", item.name), None)
        self.params_panel.show_error(item.name, "")
        self.playback.t = 0.0

    def _say_refusal(self, text: str) -> None:
        """A refusal under the terrain buttons; the next input clears it."""
        self.terrain_panel.show_message(text)
        self._refuse(("message", None), lambda: self.terrain_panel.show_message(""))

    def _settle_param(self, name: str) -> None:
        self.params_panel.show_params(self.runner.params, name)  # the value in force back into the field
        self.params_panel.show_error(name, "")

    def _settle_terrain(self, segment: int | None) -> None:
        self.terrain_panel.restore(self.runner.terrain, segment)  # the values in force back into the fields
        self.terrain_panel.show_message("", segment=segment)

    def _edit_terrain(self, item: EditSegment | AddSegment | RemoveSegment | SetGoal) -> None:
        terrain = self.runner.terrain
        segment = item.index if isinstance(item, (EditSegment, RemoveSegment)) else None
        try:
            if isinstance(item, EditSegment):
                new = editing.set_segment(terrain, item.index, item.length, item.height)
            elif isinstance(item, AddSegment):
                insert = editing.insert_step if item.kind == "step" else editing.insert_ditch
                new = insert(terrain, item.after)
            elif isinstance(item, RemoveSegment):
                new = editing.remove_segment(terrain, item.index)
            else:
                new = editing.set_goal(terrain, item.text)
            w = self.runner.walker
            restart = editing.edit_restarts(self.playback.t, w.done, w.t, END_SLACK)
            ended = restart and self.playback.t > 0.0
            if restart:  # nothing of the walk is left to change: a new one, which checks the start (docs/formats.md §1)
                self.runner.restart(new, self.runner.params)
            else:
                self.runner.edit_terrain(new, self.playback.t)
        except TerrainError as err:
            self.terrain_panel.show_message(editing.explain_refusal(terrain, item, err), segment=segment)
            key = field_key(item)
            if key is not None:  # a typed field keeps its text until the user moves on
                self._refuse(key, lambda: self._settle_terrain(segment))
            else:
                self._refuse(("terrain", None), lambda: self._settle_terrain(segment))
            return
        key = field_key(item)
        if key is not None:
            self._refused.pop(key, None)
        rebuild = len(new.segments) != len(terrain.segments)
        self.terrain_panel.show_terrain(new, rebuild=rebuild)
        if ended:
            self.playback.reset()
            said = "The walk had ended: a new walk on the edited ground from t = 0 (press Walk)."
        elif restart:
            said = ""
        else:
            said = f"The ground changes from t = {self.playback.t:.2f} s on; the robot learns of it when it senses it."
        self.terrain_panel.show_message(said, ok=True)
        self._edited_from = self._edited_from or self._terrain_name
        self.terrain_panel.show_description(new, self._edited_from)
        self.terrain_panel.set_presets(editing.preset_names(self.folder), f"(edited from {self._edited_from})")

    def _new_terrain(self, item: LoadPreset | RandomTerrain) -> None:
        try:
            if isinstance(item, LoadPreset):
                if item.name.startswith("("):  # the entry standing for the terrain in force, not a file
                    return
                if item.name not in editing.preset_names(self.folder):
                    self._say_refusal(f"'{item.name}' is not a terrain file in {self.folder}")
                    return
                new = Terrain.load(editing.save_path(item.name, self.folder))
                name = item.name
            else:
                seed = item.seed
                if not (seed == seed and seed >= 0 and float(seed).is_integer()):
                    self._say_refusal(f"seed: a whole number >= 0, got {seed:g}; the terrain stays")
                    self.terrain_panel.show_seed(0 if seed != seed or seed < 0 else int(seed))
                    return
                new = Terrain.random(int(seed))
                name = f"random seed {int(seed)}"
            self.runner.restart(new, self.runner.params)
        except (TerrainError, ParameterError) as err:
            self._say_refusal(str(err))
            return
        self._terrain_name, self._edited_from = name, None
        self.playback.reset()
        self.terrain_panel.show_terrain(new, rebuild=True)
        self.terrain_panel.show_description(new, None)
        self.terrain_panel.set_presets(editing.preset_names(self.folder), name)
        self.terrain_panel.show_message(f"{name}: a new walk from t = 0", ok=True)

    def _export(self) -> None:
        """Send the whole walk (simulated to its end first) as a self-contained HTML replay."""
        from .export import Ending, replay_html  # a second, private viser server: only when asked

        r = self.runner
        r.extend(float("inf"), LESSON_BUDGET)
        w = r.walker
        ending = Ending(fell=w.done and w.outcome == "fell", plant=w.params.plant)
        text = replay_html(w.log, r.start_ground, r.model, w.t, grounds=r.ground_changes(), ending=ending)
        name = f"meltran_{self._terrain_name}.html".replace(" ", "_").replace("(", "").replace(")", "")
        self.client.send_file_download(name, text.encode("utf-8"), save_immediately=True)

    # -- lessons ----------------------------------------------------------------------------------

    def _start_lesson(self, key: str) -> None:
        """Load the lesson's terrain and parameters, simulate the walk, find its moments, play to the first."""
        lesson = next(x for x in LESSONS if x.key == key)
        terrain = Terrain.load(editing.save_path(lesson.terrain, self.folder))
        params = lesson.walk_params()
        self.runner.restart(terrain, params)
        self.runner.extend(float("inf"), LESSON_BUDGET)  # the moments are found in the whole walk's log
        self._terrain_name, self._edited_from = lesson.terrain, None
        self.terrain_panel.show_terrain(terrain, rebuild=True)
        self.terrain_panel.show_description(terrain, None)
        self.terrain_panel.set_presets(editing.preset_names(self.folder), lesson.terrain)
        self.params_panel.show_params(params)
        w = self.runner.walker
        self._lesson, self._moment = lesson, -1
        self._moments = key_moments(lesson, w.log, Ending(w.outcome or "running", w.reason, w.t))
        self.playback.reset()
        self._move_in_lesson(+1)

    def _move_in_lesson(self, step: int) -> None:
        """Next: play on to the next key moment; Back: jump back to the previous one, paused."""
        if self._lesson is None or not self._moments:
            return
        self._moment = min(max(self._moment + step, 0), len(self._moments) - 1)
        self.playback.play_to(self._moments[self._moment].t)

    def _save(self, item: SaveTerrain) -> None:
        try:
            terrain = self.runner.terrain
            if self._edited_from is not None:  # the file says what it was edited from
                terrain = editing.with_description(terrain, editing.edited_description(terrain, self._edited_from))
            path = editing.save_terrain(terrain, item.name, self.folder, overwrite=item.overwrite)
        except FileExistsError:
            self.terrain_panel.ask_overwrite(item.name.strip())
            return
        except TerrainError as err:
            self.terrain_panel.ask_overwrite(None)
            self.terrain_panel.show_save_message(str(err))
            return
        self.terrain_panel.ask_overwrite(None)
        self.terrain_panel.show_save_message(f"saved {path.parent.name}/{path.name}", ok=True)
        self.terrain_panel.set_presets(editing.preset_names(self.folder), path.stem)
        self._terrain_name, self._edited_from = path.stem, None
        self.terrain_panel.show_description(terrain, None)

    # -- drawing ----------------------------------------------------------------------------------

    def verdict(self) -> Verdict | None:
        """The full-body verdict of the walk, once it is simulated to its end (computed once per walk)."""
        w = self.runner.walker
        key = (self.runner.generation, id(w), w.t)
        if not w.done:
            return None
        if self._verdict[0] != key:
            self._verdict = (key, w.result().dynamics)
        return self._verdict[1]

    def status(self) -> Status:
        """The status readout as of the playhead."""
        t, w, index = self.playback.t, self.runner.walker, self.index
        frame = index.frame(t)
        at_end = w.done and t >= w.t - END_SLACK
        exchange = index.exchange_number(t)
        return Status(
            pattern=frame.pattern if frame else "I",
            footholds=len(index.footholds(t)),
            stepping_uses=index.stepping_uses(t),
            t=t,
            simulated=w.t,
            playing=self.playback.playing,
            speed=self.playback.speed,
            exchange=exchange if exchange else None,
            outcome=w.outcome if at_end else None,
            reason=w.reason if at_end else "",
            replan_ms=self.replan_ms[-1] if self.replan_ms else None,
            rate_hz=self.update_rate,
            session=self.client.client_id,
            dynamics=verdict_html(self.verdict()),
            plant=w.params.plant,
        )

    def _fall_mark(self, frame: Frame | None) -> tuple[float, float] | None:
        """(x, z) [m] of the foremost sole when the playhead is at the end of a walk that fell, else None."""
        w = self.runner.walker
        if frame is None or not (w.done and w.outcome == "fell" and self.playback.t >= w.t - END_SLACK):
            return None
        sole = max(frame.left, frame.right, key=lambda p: p[0])
        return (sole[0], sole[1])

    def _show_fall(self, frame: Frame | None) -> None:
        """At the end of a walk that fell: the mark, and the robot falling (fall.py) — as simulated by the
        multibody plant (its log holds the fall), drawn tipping over for the point mass (its log stops)."""
        mark, w = self._fall_mark(frame), self.runner.walker
        if mark is None or frame is None:
            self.fall.reset()
            self.scene.show_end(None)
        elif w.params.plant == "multibody":
            self.scene.show_end(mark, frame.q, SIMULATED_NOTE)
        else:
            self.fall.advance((self.runner.generation, id(w), w.t), self._dt, self.playback.speed)
            self.scene.show_end(mark, self.fall.pose(frame, self.runner.model.d), DRAWN_NOTE)

    def _draw(self, force_plots: bool) -> None:
        t, index, panel = self.playback.t, self.index, self.panel
        ground = self.runner.ground_at(t)
        with self.client.atomic():
            self.compare.poll()
            if ground is not self._ground:  # the ground in force at the playhead (edits have a time)
                self._ground = ground
                self.scene.draw_terrain(ground)
            frame = self.scene.draw(index, t, self.show_reach)
            self._show_fall(frame)
            self.scene.show_zmp(zmp_at(self.verdict(), t))
            self.scene.show_contacts(contact_forces_at(index.log, t, self.runner.model))
            panel.show("status", panel.gui_status, status_html(self.status()))
            panel.show("decision", panel.gui_decision, decision_html(index.decision(t)))
            if frame is not None:
                footholds = index.log.footholds
                previous = footholds[frame.phase - 1].pattern if 0 < frame.phase <= len(footholds) else None
                panel.show("fig10", panel.gui_fig10, fig10_html(frame.pattern, previous))
                self.scene.follow(frame.com[0] if self.follow else None)
            maps = index.log.maps
            end = maps[-1] if maps else None
            panel.show("map", panel.gui_map, map_html(index.map(t), t, end, self.runner.walker.t))
            panel.show_time(t, self.runner.walker.t)
            self.lessons_panel.show(lesson_html(self._lesson, self._moments, self._moment, self.playback.playing))
        now = time.perf_counter()
        moved = t != self._plots_t
        due = now - self._plots_at >= PLOT_PERIOD or not self.playback.playing
        if force_plots or (moved and due):
            self._plots_at, self._plots_t = now, t
            params = self.runner.walker.params
            self.plots.update(index, t, params.step_threshold, params.t_c)
            self.dynamics_plots.update(self.verdict(), t)
