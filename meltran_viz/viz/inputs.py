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


@dataclass(frozen=True)
class Scrub:
    t: float  # [s] playhead asked for


@dataclass(frozen=True)
class SetParam:
    """A parameter field was edited: its name and the text typed (or true/false)."""

    name: str
    text: str


@dataclass(frozen=True)
class EditSegment:
    index: int  # 0-based segment
    length: str  # text of the length field [m]
    height: str  # text of the height field [m] ('ditch' or empty for a ditch)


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
    seed: int


@dataclass(frozen=True)
class SaveTerrain:
    name: str
    overwrite: bool  # True only from the confirmation button


@dataclass(frozen=True)
class Toggle:
    """A display option: "reach" (S1/S2 shown) or "follow" (camera follows the robot)."""

    name: str
    value: bool


Input = (
    Press | SetSpeed | Scrub | SetParam | EditSegment | AddSegment | RemoveSegment | SetGoal | LoadPreset
    | RandomTerrain | SaveTerrain | Toggle
)  # fmt: skip
