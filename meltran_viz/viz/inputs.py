"""What a browser tab asked for: the GUI callbacks only record one of these in a queue.

The session loop applies them in order, in its own thread (viser runs the
callbacks in a thread pool).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Press:
    """One of the playback buttons: "walk", "pause", "step" or "reset"."""

    button: str


@dataclass(frozen=True)
class SetSpeed:
    speed: float  # [-] simulated seconds per wall second
    seq: int = 0  # the how-manyth value the user sent with the slider (slider_sync.py)


@dataclass(frozen=True)
class Scrub:
    t: float  # [s] playhead asked for
    seq: int = 0  # the how-manyth value the user sent with the slider (slider_sync.py)


@dataclass(frozen=True)
class SetParam:
    """A parameter field was edited: its name and the text typed (or true/false)."""

    name: str
    text: str
    typed: bool = True  # a text field (debounced); False for a checkbox (applied at once)


@dataclass(frozen=True)
class EditSegment:
    """A segment's field was edited; ``field`` names which ("length" or "height"; "" means both as given).

    The other field's text is then replaced by its value in force (``editing.in_force``): a refused
    text left in it does not block this edit.
    """

    index: int  # 0-based segment
    length: str  # text of the length field [m]
    height: str  # text of the height field [m] ('ditch' or empty for a ditch)
    field: str = ""  # "length", "height" or "" (both fields as given)


@dataclass(frozen=True)
class AddSegment:
    kind: str  # "step" or "ditch"
    after: int  # 0-based segment it goes after


@dataclass(frozen=True)
class RemoveSegment:
    index: int  # 0-based


@dataclass(frozen=True)
class SetGoal:
    text: str  # [m]


@dataclass(frozen=True)
class LoadPreset:
    name: str


@dataclass(frozen=True)
class RandomTerrain:
    seed: float  # as typed in the seed field: a whole number >= 0 is used, anything else refused
    text: str = ""  # the field's text, for the refusal (NaN says nothing of what was typed)


@dataclass(frozen=True)
class SaveTerrain:
    name: str
    overwrite: bool  # True only from the confirmation button


@dataclass(frozen=True)
class EditName:
    """The save name was edited (hides a pending overwrite confirmation)."""

    text: str


@dataclass(frozen=True)
class Toggle:
    """A display option: "reach" (S1/S2 shown) or "follow" (camera follows the robot)."""

    name: str
    value: bool


@dataclass(frozen=True)
class RunStudy:
    """Run a live study (Study tab): parameter ``x`` over ``x_values`` against ``y`` (a parameter or RANDOM)."""

    x: str
    x_values: str  # comma-separated text
    y: str
    y_values: str  # comma-separated text, or the number of random staircases


@dataclass(frozen=True)
class StopStudy:
    """Drop the live study's walks not started yet."""


@dataclass(frozen=True)
class OpenStudyWalk:
    """Open the walk of a Study heatmap cell (column ``column`` of row ``row``) in the playground."""

    row: int
    column: int


@dataclass(frozen=True)
class StartLesson:
    key: str  # lessons.Lesson.key


@dataclass(frozen=True)
class LessonMove:
    step: int  # +1: play on to the next key moment; -1: back to the previous one


@dataclass(frozen=True)
class RestoreDefaults:
    """Every parameter back to its default (a new walk)."""


@dataclass(frozen=True)
class ExportReplay:
    """Download the walk as a self-contained HTML replay (export.py)."""


@dataclass(frozen=True)
class Viewport:
    """The tab's canvas has this size (the camera is framed for it)."""

    width: int  # [px]
    height: int  # [px]
    again: bool = False  # frame it even if it was framed for this size (the browser went back to the initial view)


@dataclass(frozen=True)
class ComparePlanners:
    """The Compare button: walk planners ``a`` and ``b`` (names or MODULE:NAME) on the ground in force."""

    a: str
    b: str


Input = (
    Press | SetSpeed | Scrub | SetParam | EditSegment | AddSegment | RemoveSegment | SetGoal | LoadPreset
    | RandomTerrain | SaveTerrain | Toggle | EditName | RunStudy | StopStudy | OpenStudyWalk | Viewport
    | StartLesson | LessonMove | ComparePlanners | ExportReplay | RestoreDefaults
)  # fmt: skip

DEBOUNCE = 0.4  # [s] a text edit is applied once its field has not changed for this long


def field_key(item: Input) -> tuple[str, object] | None:
    """The text field an input comes from, if it is a typed edit to debounce (else None)."""
    if isinstance(item, SetParam) and item.typed:
        return ("param", item.name)
    if isinstance(item, EditSegment):  # each field its own: a refused length does not hold the height back
        return ("segment", (item.index, item.field) if item.field else item.index)
    if isinstance(item, SetGoal):
        return ("goal", None)
    return None


class Debouncer:
    """Typed edits held back per field until it has been still for ``delay`` [s].

    Repeated edits of one field coalesce into the last; times are passed in
    (no clock here), so the session decides what "now" is.
    """

    def __init__(self, delay: float = DEBOUNCE) -> None:
        self.delay = delay
        self._pending: dict[tuple[str, object], tuple[float, Input]] = {}

    def hold(self, key: tuple[str, object], item: Input, t: float) -> None:
        """Keep ``item`` as the latest edit of field ``key``, made at t [s]."""
        self._pending.pop(key, None)
        self._pending[key] = (t, item)

    def due(self, now: float) -> list[Input]:
        """The edits whose field has been still for ``delay`` by ``now`` [s], oldest first; forgets them."""
        ready = [k for k, (t, _) in self._pending.items() if now - t >= self.delay - 1e-9]
        return [self._pending.pop(k)[1] for k in ready]

    def flush(self) -> list[Input]:
        """Every held edit, oldest first (before an input that must see them applied)."""
        items = [item for _, item in self._pending.values()]
        self._pending.clear()
        return items

    def __len__(self) -> int:
        return len(self._pending)
