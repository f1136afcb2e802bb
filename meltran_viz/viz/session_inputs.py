"""What the inputs of one tab do to its walk: parameters, terrain edits, presets, saving, lessons, the replay.

A mixin of ``session.Session`` (its loop calls these methods, one input at a
time, in its own thread). A refused value is said next to its field and kept
as typed until the user moves on (``_refuse``); an edit during the walk
changes the ground from the playhead on (runner.py), an edit after the walk
ended starts a new walk on the edited ground (docs/formats.md §1).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import viser

from ..errors import ParameterError, PlannerError, TerrainError, safe_text
from ..terrain import Terrain
from . import editing
from .gui_params import ParamsPanel, param_text
from .gui_planners import PlannerPolicy
from .gui_study import StudyControl
from .gui_terrain import TerrainPanel
from .inputs import (
    AddSegment,
    EditSegment,
    Input,
    LoadPreset,
    RandomTerrain,
    RemoveSegment,
    SaveTerrain,
    SetGoal,
    SetParam,
    field_key,
)
from .lessons import LESSONS, Ending, Lesson, Moment, key_moments
from .playback import Playback
from .runner import WalkRunner

END_SLACK = 0.01  # [s] a playhead this close to the end of a finished walk is at its end (scrubber step)
LESSON_BUDGET = 20.0  # [s] of wall time at most to simulate a lesson's walk before finding its moments


class SessionInputs:
    """The input handlers of ``Session``; the attributes below are the session's (set in its ``__init__``)."""

    client: viser.ClientHandle
    folder: Path
    runner: WalkRunner
    playback: Playback
    terrain_panel: TerrainPanel
    params_panel: ParamsPanel
    planners: PlannerPolicy
    study: StudyControl
    _refused: dict[tuple[str, object], Callable[[], None]]
    _terrain_name: str
    _edited_from: str | None
    _kept: tuple[Terrain, str] | None  # unsaved edits another terrain replaced, and what they were edited from
    _lesson: Lesson | None
    _moments: list[Moment]
    _moment: int

    def _settle_refusals(self, keep: tuple[str, object] | None) -> None:
        """An input arrived: every refused field but ``keep`` (still being typed) gets its value in force back."""
        for key in [k for k in self._refused if k != keep]:
            self._refused.pop(key)()

    def _refuse(self, key: tuple[str, object], settle: Callable[[], None]) -> None:
        """Remember that field ``key`` holds a refused text; ``settle`` restores it and clears its message."""
        self._refused[key] = settle

    def _study_input(self, item: Input) -> None:
        """A Study tab input; opening a cell's walk loads its terrain and parameters as a new walk."""
        opened = self.study.apply(item, self.runner.terrain, self.runner.params)
        if opened is None:
            return
        terrain, params, what = opened
        kept = self._keep_edits()
        self.runner.restart(terrain, params)
        self._terrain_name, self._edited_from = terrain.name, None
        self.playback.reset()
        self.terrain_panel.show_terrain(terrain, rebuild=True)
        self._show_presets(f"(study walk on {terrain.name or 'its terrain'})")
        what += kept
        self.terrain_panel.show_description(terrain, None)
        self.params_panel.show_params(params)
        self.study.panel.say(what, ok=True)

    def _set_param(self, item: SetParam) -> None:
        old = self.runner.params
        try:
            if item.name == "planner":
                self.planners.check(item.text)  # beyond loopback, only the offered ones (PlannerPolicy)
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

    def _settle_terrain(self, segment: int | None, field: str = "") -> None:
        self.terrain_panel.restore(self.runner.terrain, segment, field)  # the values in force back into the fields
        self.terrain_panel.show_message("", segment=segment)

    def _edit_terrain(self, item: EditSegment | AddSegment | RemoveSegment | SetGoal) -> None:
        terrain = self.runner.terrain
        segment = item.index if isinstance(item, (EditSegment, RemoveSegment)) else None
        try:
            if isinstance(item, EditSegment):
                item = editing.in_force(terrain, item)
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
                field = item.field if isinstance(item, EditSegment) else ""
                self._refuse(key, lambda: self._settle_terrain(segment, field))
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
        self._show_presets(f"(edited from {self._edited_from})")

    def _keep_edits(self, terrain: Terrain | None = None) -> str:
        """Another terrain replaces ``terrain`` (default: the one in force): keep it if it has unsaved edits (the
        list's "(unsaved edits of NAME)" brings it back); the words that say so ('' if nothing was kept)."""
        if self._edited_from is None:
            return ""
        self._kept = (self.runner.terrain if terrain is None else terrain, self._edited_from)
        return f"; your unsaved edits stay in the list as '{self._kept_label()}'"

    def _kept_label(self) -> str | None:
        return None if self._kept is None else f"(unsaved edits of {self._kept[1]})"

    def _show_presets(self, current: str) -> None:
        self.terrain_panel.set_presets(editing.preset_names(self.folder), current, self._kept_label())

    def _back_to_edits(self) -> None:
        """The kept edits in force again (a new walk); the edits they replace, if any, kept in turn."""
        assert self._kept is not None
        terrain, edited_from = self._kept
        self._kept = None
        kept = self._keep_edits()
        self.runner.restart(terrain, self.runner.params)
        self._terrain_name, self._edited_from = edited_from, edited_from
        self.playback.reset()
        self.terrain_panel.show_terrain(terrain, rebuild=True)
        self.terrain_panel.show_description(terrain, edited_from)
        self._show_presets(f"(edited from {edited_from})")
        self.terrain_panel.show_message(f"your edits of {edited_from} are back: a new walk from t = 0{kept}", ok=True)

    def _new_terrain(self, item: LoadPreset | RandomTerrain) -> None:
        try:
            if isinstance(item, LoadPreset):
                if item.name == self._kept_label():
                    self._back_to_edits()
                    return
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
                    typed = f"'{safe_text(item.text, 40)}'" if item.text else f"{seed:g}"
                    self._say_refusal(f"seed: a whole number >= 0, got {typed}; the terrain stays")
                    self.terrain_panel.show_seed(0 if seed != seed or seed < 0 else int(seed))
                    return
                new = Terrain.random(int(seed))
                name = f"random seed {int(seed)}"
            before = self.runner.terrain
            self.runner.restart(new, self.runner.params)
        except (TerrainError, ParameterError) as err:
            self._say_refusal(str(err))
            return
        kept = self._keep_edits(before)
        self._terrain_name, self._edited_from = name, None
        self.playback.reset()
        self.terrain_panel.show_terrain(new, rebuild=True)
        self.terrain_panel.show_description(new, None)
        self._show_presets(name)
        self.terrain_panel.show_message(f"{name}: a new walk from t = 0{kept}", ok=True)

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
        self._show_presets(path.stem)
        self._terrain_name, self._edited_from = path.stem, None
        self.terrain_panel.show_description(terrain, None)

    def _start_lesson(self, key: str) -> None:
        """Load the lesson's terrain and parameters, simulate the walk, find its moments, play to the first."""
        lesson = next(x for x in LESSONS if x.key == key)
        terrain = Terrain.load(editing.save_path(lesson.terrain, self.folder))
        params = lesson.walk_params()
        kept = self._keep_edits()
        self.runner.restart(terrain, params)
        self.runner.extend(float("inf"), LESSON_BUDGET)  # the moments are found in the whole walk's log
        self._terrain_name, self._edited_from = lesson.terrain, None
        self.terrain_panel.show_terrain(terrain, rebuild=True)
        self.terrain_panel.show_description(terrain, None)
        self._show_presets(lesson.terrain)
        self.params_panel.show_params(params)
        if kept:
            self.terrain_panel.show_message(f"the lesson's terrain {lesson.terrain}{kept}", ok=True)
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
        t, w = self._moments[self._moment].t, self.runner.walker
        if w.done and t >= w.t - END_SLACK:  # the walk's end: play on through a drawn fall (fall.timeline_end)
            t = self.runner.play_end
        self.playback.play_to(t)

    def _export(self) -> None:
        """Send the whole walk (simulated to its end first) as a self-contained HTML replay."""
        from .export import Ending, replay_html  # a second, private viser server: only when asked

        r = self.runner
        r.extend(float("inf"), LESSON_BUDGET)
        w = r.walker
        ending = Ending(w.params.plant, (w.outcome or "") if w.done else "", w.reason)
        text = replay_html(w.log, r.start_ground, r.model, w.t, grounds=r.ground_changes(), ending=ending)
        name = f"meltran_{self._terrain_name}.html".replace(" ", "_").replace("(", "").replace(")", "")
        self.client.send_file_download(name, text.encode("utf-8"), save_immediately=True)
