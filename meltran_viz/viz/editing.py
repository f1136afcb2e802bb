"""Terrain edits and terrain files as the playground makes them (no viser here).

Each edit returns a new, validated ``Terrain`` or raises ``TerrainError`` with
a message for the panel; the terrain in force stays as it was. Saving writes
only into the terrains folder, under a checked name.
"""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..errors import TerrainError, TerrainExistsError
from ..terrain import Segment, Terrain

if TYPE_CHECKING:
    from .inputs import EditSegment

SAVE_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_-]{0,63}")
SAVE_NAME_RULE = "1-64 letters, digits, '_' or '-', starting with a letter or digit (no '/', '.' or spaces)"
NEW_STEP_LENGTH = 0.18  # [m] tread added by "Add step"
NEW_STEP_RISE = 0.02  # [m] height of the step it makes up from the segment before
NEW_DITCH_WIDTH = 0.06  # [m] ditch added by "Add ditch"
DITCH_WORDS = ("", "ditch", "none", "null", "-")


def parse_length(text: str, where: str) -> float:
    """A segment length [m] > 0 from the text of its field."""
    try:
        value = float(text)
    except ValueError:
        raise TerrainError(where, "length", f"a number of metres > 0, got '{text.strip()}'") from None
    if not value > 0 or value == float("inf"):
        raise TerrainError(where, "length", f"a number of metres > 0, got '{text.strip()}'")
    return value


def parse_height(text: str, where: str) -> float | None:
    """A tread height [m], or None for a ditch ('ditch' or an empty field)."""
    if text.strip().lower() in DITCH_WORDS:
        return None
    try:
        value = float(text)
    except ValueError:
        raise TerrainError(where, "height", f"a height in metres, or 'ditch', got '{text.strip()}'") from None
    if value != value or abs(value) == float("inf"):
        raise TerrainError(where, "height", f"a finite height in metres, got '{text.strip()}'")
    return value


def _check_index(terrain: Terrain, index: int) -> None:
    if not 0 <= index < len(terrain.segments):
        raise TerrainError("edit", "segment", f"a segment number 1..{len(terrain.segments)}, got {index + 1}")


def set_segment(terrain: Terrain, index: int, length: str, height: str) -> Terrain:
    """Segment ``index`` (0-based) with the length and height typed for it."""
    _check_index(terrain, index)
    where = f"segment {index + 1}"
    segment = Segment(parse_length(length, where), parse_height(height, where))
    segments = list(terrain.segments)
    segments[index] = segment
    return _validated(terrain, segments)


def insert_step(terrain: Terrain, after: int) -> Terrain:
    """A new tread after segment ``after``, one step up from the last tread at or before it."""
    _check_index(terrain, after)
    below = next((s.height for s in reversed(terrain.segments[: after + 1]) if s.height is not None), 0.0)
    segments = list(terrain.segments)
    segments.insert(after + 1, Segment(NEW_STEP_LENGTH, below + NEW_STEP_RISE))
    return _validated(terrain, segments)


def insert_ditch(terrain: Terrain, after: int) -> Terrain:
    """A ditch of ``NEW_DITCH_WIDTH`` after segment ``after``."""
    _check_index(terrain, after)
    segments = list(terrain.segments)
    segments.insert(after + 1, Segment(NEW_DITCH_WIDTH, None))
    return _validated(terrain, segments)


def remove_segment(terrain: Terrain, index: int) -> Terrain:
    """The terrain without segment ``index``; the ones after it move back."""
    _check_index(terrain, index)
    if len(terrain.segments) == 1:
        raise TerrainError("edit", "segment", "at least one segment to remain")
    segments = list(terrain.segments)
    del segments[index]
    return _validated(terrain, segments)


def set_goal(terrain: Terrain, text: str) -> Terrain:
    """The terrain with another goal x [m]."""
    try:
        goal = float(text)
    except ValueError:
        raise TerrainError("edit", "goal", f"a position in metres, got '{text.strip()}'") from None
    return _replace(terrain, goal=goal)


def _validated(terrain: Terrain, segments: list[Segment]) -> Terrain:
    """The edited terrain; the goal is pulled back onto the ground if it fell off the end."""
    x_end = _replace(terrain, segments=tuple(segments), goal=terrain.x0).x_end  # summed as the terrain sums it
    goal = min(terrain.goal, x_end)
    return _replace(terrain, segments=tuple(segments), goal=goal)


def _replace(terrain: Terrain, **changes: Any) -> Terrain:
    try:
        return dataclasses.replace(terrain, **changes)
    except TerrainError as err:
        raise TerrainError("edit", err.field, err.expected) from None


def ground_summary(terrain: Terrain) -> str:
    """The terrain as it is, in words: each tread's extent and rise, each ditch's width, and the goal."""
    parts, last = [], None
    for a, b, h in terrain.tread_bounds():
        if h is None:
            parts.append(f"a {fmt_m(100 * (b - a))} cm ditch")
            continue
        if last is None or abs(h - last) < 1e-9:
            parts.append(f"{'ground' if last is None else 'on'} at z = {fmt_m(100 * h)} cm to x = {fmt_m(b)} m")
        else:
            rise = "up" if h > last else "down"
            parts.append(f"{rise} {fmt_m(100 * abs(h - last))} cm to a {fmt_m(b - a)} m tread (to x = {fmt_m(b)} m)")
        last = h
    return "; ".join(parts) + f"; goal at x = {fmt_m(terrain.goal)} m."


def edited_description(terrain: Terrain, edited_from: str) -> str:
    """The description of a terrain edited in the playground from the one called ``edited_from``.

    The old description no longer holds, so it is replaced by what the ground is now.
    """
    prefix = f"edited from {edited_from}"
    return f"{prefix}: {ground_summary(terrain)}"


def with_description(terrain: Terrain, description: str) -> Terrain:
    return _replace(terrain, description=description)


def preset_names(folder: Path) -> list[str]:
    """Names of the terrain files in ``folder`` (without ``.json``), sorted."""
    return sorted(p.stem for p in folder.glob("*.json") if SAVE_NAME.fullmatch(p.stem))


def save_path(name: str, folder: Path) -> Path:
    """Where ``name`` is saved: ``folder/NAME.json``, after a strict check of the name."""
    name = name.strip()
    if not SAVE_NAME.fullmatch(name):
        raise TerrainError("save", "name", f"{SAVE_NAME_RULE}; got '{name}'")
    path = folder / f"{name}.json"
    if path.resolve().parent != folder.resolve():
        raise TerrainError("save", "name", f"a file inside {folder}")
    return path


def save_terrain(terrain: Terrain, name: str, folder: Path, overwrite: bool = False) -> Path:
    """Write the terrain as ``folder/NAME.json`` with its name set to NAME.

    An existing file is replaced only with ``overwrite``; otherwise this raises
    ``FileExistsError`` so the panel can ask for a confirmation.
    """
    path = save_path(name, folder)
    if path.exists() and not overwrite:
        raise FileExistsError(path)
    named = _replace(terrain, name=name.strip())
    try:
        named.save(path, overwrite=overwrite)
    except TerrainExistsError:  # another tab created it since the check above: ask, never replace silently
        raise FileExistsError(path) from None
    return path


def fmt_m(value: float) -> str:
    """A length [m] as the terrain fields show it."""
    return f"{value:.4g}"


def height_text(height: float | None) -> str:
    """A tread height [m] as its field shows it ('ditch' for a ditch)."""
    return "ditch" if height is None else fmt_m(height)


def in_force(terrain: Terrain, item: EditSegment) -> EditSegment:
    """The edit of one field of a segment, the other field as it is in force in ``terrain``."""
    if item.field not in ("length", "height") or not 0 <= item.index < len(terrain.segments):
        return item
    segment = terrain.segments[item.index]
    if item.field == "length":
        return dataclasses.replace(item, height=height_text(segment.height))
    return dataclasses.replace(item, length=fmt_m(segment.length))


def describe_edit(terrain: Terrain, item: object) -> str:
    """What an edit input would do to ``terrain``, in words ("Removing segment 1 (…)")."""
    from .inputs import AddSegment, EditSegment, RemoveSegment, SetGoal

    if isinstance(item, EditSegment):
        return f"Setting segment {item.index + 1} to length {item.length.strip()} m, height {item.height.strip()}"
    if isinstance(item, AddSegment):
        return f"Adding a {item.kind} after segment {item.after + 1}"
    if isinstance(item, RemoveSegment):
        if 0 <= item.index < len(terrain.segments):
            moved = fmt_m(terrain.segments[item.index].length)
            return f"Removing segment {item.index + 1} (the segments after it move back {moved} m)"
        return f"Removing segment {item.index + 1}"
    if isinstance(item, SetGoal):
        return f"Moving the goal to x = {item.text.strip()} m"
    return "This edit"


def edit_restarts(t: float, done: bool, t_end: float, slack: float = 0.01) -> bool:
    """Whether a terrain edit at playhead t [s] starts a new walk (True) or changes only the future.

    Before the start (t = 0) and once the walk has ended and the playhead stands at its end
    (``t_end`` [s], within ``slack``), there is no future to change: the walk starts again on the
    edited ground. Anywhere else the walk up to t is kept.
    """
    return t <= 0.0 or (done and t >= t_end - slack)


def explain_refusal(terrain: Terrain, item: object, err: TerrainError) -> str:
    """The message for an edit the terrain or the walk refused, naming the edit, not a field it moved."""
    action = describe_edit(terrain, item)
    index = getattr(item, "index", -1)
    if err.field in ("length", "height") and 0 <= index < len(terrain.segments):
        segment = terrain.segments[index]
        value = segment.length if err.field == "length" else segment.height
        kept = "ditch" if value is None else fmt_m(value)
        return f"segment {index + 1} {err.field}: {err.expected}; keeping {kept}"
    what = {
        "start": f"the robot's start at x = {fmt_m(terrain.start)} m would not be on known flat ground",
        "goal": "the goal would not be a point on the ground",
        "segment": "the segment list would be wrong",
        "segments": "the segment list would be wrong",
    }.get(err.field, f"the terrain's {err.field} would be wrong")
    return f"{action} is refused: {what} (needs {err.expected}); the ground in force stays."
