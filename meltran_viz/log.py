"""What one walk leaves behind: the log the browser draws and the result JSON.

Everything here is data: the walker (through its recorder) appends to it, the
browser and the CLI read it. This module holds the walk's records (footholds,
phases, decisions) and ``WalkLog``; the frames live in ``frame_log``, the
ground profile in ``ground_profile``, the map snapshots in ``map_snapshots``
(all re-exported here). A copy of a log (the browser's checkpoints) shares
everything already written, so it costs O(1) in the length of the walk. Times
in [s], positions in world [m] (x forward, z up), angles in [rad], torques in
[N m].
"""

from __future__ import annotations

import bisect
import copy
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from .chunked import Chunked
from .frame_log import Frame, FrameBlock, FrameLog
from .ground_profile import ProfileSample, SensedProfile
from .map_snapshots import Frontier, Interval, MapSnapshot, MapSnapshots, Shared

if TYPE_CHECKING:
    from .plant import Trace
    from .terrain import Terrain

Point = tuple[float, float]  # (x, z) in [m]

__all__ = [
    "Decision",
    "Foothold",
    "Frame",
    "FrameBlock",
    "FrameLog",
    "Frontier",
    "Interval",
    "MapSnapshot",
    "MapSnapshots",
    "Phase",
    "Point",
    "ProfileSample",
    "SensedProfile",
    "Shared",
    "WalkLog",
]


@dataclass(frozen=True)
class Foothold:
    """One support foothold, in landing order (P0 first)."""

    index: int
    x: float  # [m] world x of the sole centre
    z: float  # [m] world z of the tread the sole stands on (as the robot believes it)
    t: float  # [s] touchdown time
    pattern: str  # "I", "II", "III" or "IV": the support-phase pattern on it (Table 1)
    foot: str  # "left" or "right"

    def to_json(self) -> dict[str, Any]:
        return {
            "index": self.index,
            "x": self.x,
            "z": self.z,
            "t": self.t,
            "pattern": self.pattern,
            "foot": self.foot,
        }


@dataclass(frozen=True)
class Decision:
    """One decision of the foothold planner (§6.3), with the reason shown to the user."""

    t: float  # [s] when it was made
    phase: int  # index of the support phase (= foothold) it was made in
    kind: str  # "walk", "stepping", "step_back" (the committed P2 of a stepping gait), "stop", "goal", "rest", "fall",
    # or "error" (the planner raised, returned something else or took too long: planning.py)
    reason: str  # one line, for people
    p1: float | None  # [m] foothold one step ahead, world x
    p2: float | None  # [m] foothold two steps ahead, world x
    next_pattern: str | None  # pattern committed for the support phase on p1
    s1: tuple[Interval, ...] = ()  # landing area one step ahead
    s2: tuple[Interval, ...] = ()  # landing area two steps ahead (S2, or S3 in a stepping gait)


@dataclass(frozen=True)
class Phase:
    """One support phase: where, which pattern, and its exchange (eqs 4-6)."""

    index: int  # = foothold index
    foot: str  # support foot
    x: float  # [m] believed foothold x
    z: float  # [m] believed foothold z
    pattern: str
    x_bar: float  # [m] (x_bar, v_bar) of Table 1, relative to the foothold
    v_bar: float  # [m/s]
    t_start: float  # [s] exchange into this phase
    t_mid: float  # [s] time of (x_bar, v_bar): CoM over the foot, or the turning point
    t_end: float | None  # [s] exchange out of it (None: the walk ended in it)
    x_f: float | None  # [m] eq (4): exchange position relative to this foothold
    v_f: float | None  # [m/s] eq (5): exchange speed
    line_in: tuple[Point, Point]  # constraint line of the first half (Q_prev -> Q)
    line_out: tuple[Point, Point] | None  # constraint line of the latter half (-> Q_next)
    r: Point  # R: the point the swing leg passes over this foothold


@dataclass
class WalkLog:
    """Everything the walk produced, appended as it goes."""

    frames: FrameLog = field(default_factory=FrameLog)
    footholds: Chunked[Foothold] = field(default_factory=Chunked)  # (each list: a copy shares its full chunks)
    phases: Chunked[Phase] = field(default_factory=Chunked)
    decisions: Chunked[Decision] = field(default_factory=Chunked)
    profile: SensedProfile = field(default_factory=SensedProfile)
    maps: MapSnapshots = field(default_factory=MapSnapshots)  # (a run's snapshots: one record until read)
    exchanges: Chunked[float] = field(default_factory=Chunked)  # [s] touchdown times
    traces: Chunked[Trace] = field(default_factory=Chunked)  # every servo tick, one Trace per stretch (plant.py)
    # (t [s], the true ground from then on), in time order: the start ground at t = 0 and every edit after it
    # (``ground_changed``); empty for a walk whose ground never changed (the verdict judges each time on its own)
    grounds: Chunked[tuple[float, Terrain]] = field(default_factory=Chunked)

    def ground_changed(self, t: float, before: Terrain, after: Terrain) -> None:
        """The true ground becomes ``after`` at time t [s] (``Walker.set_terrain``); the first change also
        records ``before``, the ground the walk started on."""
        if not self.grounds:
            self.grounds.append((0.0, before))
        self.grounds.append((t, after))

    def map_at(self, t: float) -> MapSnapshot | None:
        """The map in force at time ``t`` (the last snapshot at or before it)."""
        i = bisect.bisect_right(self.maps, t, key=_time) - 1
        return self.maps[i] if i >= 0 else None

    def frame_at(self, t: float) -> Frame | None:
        """The last frame at or before time ``t``."""
        if not len(self.frames):
            return None
        i = int(np.searchsorted(self.frames.column("t"), t, side="right")) - 1
        return self.frames[max(i, 0)]

    def torques(self) -> np.ndarray:
        """[N m] (n_frames, 6) RNEA joint torques of every frame (computed when first read)."""
        return self.frames.torques()

    def __deepcopy__(self, memo: dict[int, Any]) -> WalkLog:
        """A copy for a checkpoint: new lists that share the records (all immutable) and the frame blocks."""
        twin = WalkLog(
            frames=copy.deepcopy(self.frames, memo),
            footholds=self.footholds.copy(),
            phases=self.phases.copy(),
            decisions=self.decisions.copy(),
            profile=memo[id(self.profile)] if id(self.profile) in memo else copy.deepcopy(self.profile, memo),
            maps=self.maps.copy(),
            exchanges=self.exchanges.copy(),
            traces=self.traces.copy(),
            grounds=self.grounds.copy(),
        )
        memo[id(self)] = twin
        memo.setdefault(id(self.profile), twin.profile)
        return twin


def _time(record: MapSnapshot) -> float:
    return record.t
