"""The terrain panel of one browser tab: presets, per-segment edits, random terrain, saving.

Edits of a segment change the ground from the playhead on (the robot knows
only what it has sensed); a preset or a random terrain starts a new walk.
Callbacks only put an input in the session's queue; ``show_*`` are called
from the session loop.
"""

from __future__ import annotations

import html
import math
from collections.abc import Callable

import viser

from ..terrain import Terrain
from .editing import SAVE_NAME_RULE, edited_description, fmt_m
from .gui import on_user
from .inputs import (
    AddSegment,
    EditName,
    EditSegment,
    Input,
    LoadPreset,
    RandomTerrain,
    RemoveSegment,
    SaveTerrain,
    SetGoal,
)
from .safety import guarded

Emit = Callable[[Input], None]


_fmt = fmt_m


def _height(height: float | None) -> str:
    return "ditch" if height is None else _fmt(height)


def description_html(terrain: Terrain, edited_from: str | None) -> str:
    """The terrain's description under the preset list; after an edit, "edited from NAME" first."""
    text = terrain.description or "(no description)"
    if edited_from is not None:
        text = edited_description(terrain, edited_from)
    style = "color:#555;font-size:0.8em;padding:0 1em"
    return f'<div class="meltran-description" style="{style}">{html.escape(text)}</div>'


def message_html(text: str, ok: bool = False) -> str:
    """A one-line message under a control: red for a refusal, green for a success."""
    colour = "#1a7f37" if ok else "#c62828"
    style = f"color:{colour};font-size:0.8em;padding:0 1em"
    return f'<div class="meltran-message" style="{style}">{html.escape(text)}</div>'


class _Row:
    """The two fields of one segment and the message under them."""

    def __init__(self, gui: viser.GuiApi, i: int, length: float, height: float | None, emit: Emit) -> None:
        self.length = gui.add_text(f"{i + 1}: length [m]", _fmt(length))
        self.height = gui.add_text(
            f"{i + 1}: height [m]",
            _height(height),
            hint="a height in m, or 'ditch'",
        )
        self.message = gui.add_html("", visible=False)

        on_user(self.length, emit, lambda: EditSegment(i, self.length.value, self.height.value, "length"))
        on_user(self.height, emit, lambda: EditSegment(i, self.length.value, self.height.value, "height"))

    def remove(self) -> None:
        for handle in (self.length, self.height, self.message):
            handle.remove()


class TerrainPanel:
    """Terrain controls; ``emit`` receives every input."""

    def __init__(self, gui: viser.GuiApi, presets: list[str], current: str, emit: Emit) -> None:
        self._gui, self._emit = gui, emit
        self._rows: list[_Row] = []
        self._confirm = ""  # name whose overwrite the confirmation button stands for
        gui.add_markdown(
            "Editing a segment changes the ground **from now on**: the robot knows only what it "
            "has sensed. A preset or a random terrain starts a new walk."
        )
        options = presets or ["(none)"]  # files only: a random terrain is not one
        self.gui_preset = gui.add_dropdown(
            "Preset", options, initial_value=current if current in options else options[0]
        )
        self.gui_description = gui.add_html("")
        self.gui_load = gui.add_button("Load preset")
        self.gui_goal = gui.add_text("Goal x [m]", "")
        # A float: a typed 1e30 stays a number. No min or max: the box's own clamp (99 shown as 4) acted on
        # another segment unasked and could swallow the next number typed; the buttons refuse with the range.
        self.gui_segment = gui.add_number("Segment #", 1.0, step=1)
        self.gui_add_step = gui.add_button("Add step after #")
        self.gui_add_ditch = gui.add_button("Add ditch after #")
        self.gui_remove = gui.add_button("Remove segment #")
        # text, not a number field: viser casts a number typed into an int field (2.5 became 2 silently)
        self.gui_seed = gui.add_text("Seed", "0", hint="a whole number >= 0")
        self.gui_random = gui.add_button("Random terrain")
        self.gui_message = gui.add_html("")
        self._segments = gui.add_folder("Segments")
        with gui.add_folder("Save"):
            self.gui_name = gui.add_text("Name", "", hint=SAVE_NAME_RULE)
            self.gui_save = gui.add_button("Save to terrains/")
            self.gui_overwrite = gui.add_button("Overwrite", color="red", visible=False)
            self.gui_save_message = gui.add_html("")
        self._connect()

    def _connect(self) -> None:
        emit = self._emit
        on_user(self.gui_preset, emit, lambda: LoadPreset(self.gui_preset.value))
        self.gui_load.on_click(guarded(lambda _: emit(LoadPreset(self.gui_preset.value)), "button load"))
        on_user(self.gui_goal, emit, lambda: SetGoal(self.gui_goal.value))
        on_user(self.gui_name, emit, lambda: EditName(self.gui_name.value))
        self.gui_add_step.on_click(
            guarded(lambda _: emit(AddSegment("step", int(self.gui_segment.value) - 1)), "button add_step")
        )
        self.gui_add_ditch.on_click(
            guarded(lambda _: emit(AddSegment("ditch", int(self.gui_segment.value) - 1)), "button add_ditch")
        )
        self.gui_remove.on_click(
            guarded(lambda _: emit(RemoveSegment(int(self.gui_segment.value) - 1)), "button remove")
        )
        self.gui_random.on_click(guarded(lambda _: emit(self.random_request()), "button random"))
        self.gui_save.on_click(
            guarded(lambda _: emit(SaveTerrain(self.gui_name.value, overwrite=False)), "button save")
        )
        # the confirmation is for the name it was asked about, whatever the name field says now
        self.gui_overwrite.on_click(
            guarded(lambda _: emit(SaveTerrain(self._confirm, overwrite=True)), "button overwrite")
        )

    def show_terrain(self, terrain: Terrain, rebuild: bool) -> None:
        """Show the terrain in the fields; ``rebuild`` lays the segment rows out again."""
        if not rebuild and len(self._rows) == len(terrain.segments):
            for row in self._rows:  # the fields show what was typed: leave them alone
                row.message.visible = False
            return
        self.gui_goal.value = _fmt(terrain.goal)  # type: ignore[misc]
        for row in self._rows:
            row.remove()
        with self._segments:
            self._rows = [_Row(self._gui, i, s.length, s.height, self._emit) for i, s in enumerate(terrain.segments)]

    def show_description(self, terrain: Terrain, edited_from: str | None) -> None:
        self.gui_description.content = description_html(terrain, edited_from)

    def restore(self, terrain: Terrain, segment: int | None, field: str = "") -> None:
        """Put the values in force back into the goal field and the fields of ``segment`` (after a refusal);
        with ``field`` ("length" or "height") only into that one: the other may hold what is being typed."""
        if self.gui_goal.value != _fmt(terrain.goal):
            self.gui_goal.value = _fmt(terrain.goal)  # type: ignore[misc]
        if segment is not None and 0 <= segment < len(self._rows) and segment < len(terrain.segments):
            row, s = self._rows[segment], terrain.segments[segment]
            fields = {"length": (row.length, _fmt(s.length)), "height": (row.height, _height(s.height))}
            for name, (handle, text) in fields.items():
                if field in ("", name) and handle.value != text:
                    handle.value = text  # type: ignore[misc]

    def random_request(self) -> RandomTerrain:
        """The seed as typed (NaN if it is no number): the session refuses anything but a whole number >= 0."""
        text = self.gui_seed.value.strip()
        try:
            seed = float(text)
        except ValueError:
            seed = math.nan
        return RandomTerrain(seed, text)

    def show_seed(self, seed: int) -> None:
        if self.gui_seed.value != str(seed):
            self.gui_seed.value = str(seed)  # type: ignore[misc]

    def show_message(self, text: str, ok: bool = False, segment: int | None = None) -> None:
        """A message next to the segment's fields (or under the terrain buttons)."""
        if segment is not None and 0 <= segment < len(self._rows):
            row = self._rows[segment]
            row.message.content, row.message.visible = message_html(text, ok), bool(text)
        else:
            self.gui_message.content = message_html(text, ok) if text else ""

    def set_presets(self, presets: list[str], current: str | None, kept: str | None = None) -> None:
        """List the terrain files and select ``current``; a terrain that is no file ("random seed 3",
        "(edited from NAME)") gets an entry of its own in brackets, first; ``kept`` (the unsaved edits another
        terrain replaced, "(unsaved edits of NAME)") one of its own, last: choosing it brings them back."""
        options = presets or ["(none)"]
        if current is not None and current not in options:
            current = current if current.startswith("(") else f"({current})"
            options = [current, *presets]
        if kept is not None:
            options = [*options, kept]
        if list(self.gui_preset.options) != options:
            self.gui_preset.options = options
        if current in options and self.gui_preset.value != current:
            self.gui_preset.value = current  # type: ignore[misc]

    @property
    def confirming(self) -> str:
        """The name whose overwrite the confirmation button asks about ('' if none)."""
        return self._confirm

    def ask_overwrite(self, name: str | None) -> None:
        """Show (or hide, with None) the confirmation button for replacing terrains/NAME.json."""
        if name is None and not self._confirm:
            return  # nothing asked: nothing to hide
        if name is None:
            self.show_save_message("")
        self.gui_overwrite.visible = name is not None
        self._confirm = name or ""
        if name is not None:
            self.gui_overwrite.label = f"Overwrite {name}.json"
            self.show_save_message(f"terrains/{name}.json exists: press 'Overwrite {name}.json' to replace it.")

    def show_save_message(self, text: str, ok: bool = False) -> None:
        self.gui_save_message.content = message_html(text, ok) if text else ""
