"""What one walk leaves behind: the log the browser draws and the result JSON.

Everything here is plain data (no physics): the walker appends to it, the
browser and the CLI read it. Times in [s], positions in world [m] (x forward,
z up), angles in [rad], torques in [N m].
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

Interval = tuple[float, float]  # [start, end] in [m]
Point = tuple[float, float]  # (x, z) in [m]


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
    kind: str  # "walk", "stepping", "step_back" (the committed P2 of a stepping gait), "stop", "goal", "rest", "fall"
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


@dataclass(frozen=True)
class Frame:
    """The state every sensing period (10 ms): enough to draw and plot one instant."""

    t: float  # [s]
    phase: int  # support phase index
    pattern: str
    com: Point  # [m] centre of mass (world)
    com_vx: float  # [m/s]
    x_ref: float  # [m] reference of eq (3), world x
    vx_ref: float  # [m/s]
    u1: float  # [N m] ankle torque of eq (2), after the ZMP limit
    pitch: float  # [rad] body inclination, clockwise (forward) positive
    left: Point  # [m] left sole
    right: Point  # [m] right sole
    double_support: bool
    q: tuple[float, ...]  # Pinocchio configuration (PX, PZ, RY, 6 joints)
    tau: tuple[float, ...]  # [N m] joint torques (RNEA), 6 joints
    sensor_origin: Point  # [m] sensor head
    sensor_hit: Point | None  # [m] where the beam met the ground (None: no echo)


@dataclass(frozen=True)
class ProfileSample:
    """One sensed point of the ground-profile map, eqs (9)-(10), with eq (11)."""

    t: float  # [s]
    x: float  # [m] absolute (world) x
    z: float  # [m] absolute (world) height
    dy: float  # [m] eq (11) at this sample (0 for the first three)
    step: bool  # |dy| exceeded the threshold: a step was detected here


@dataclass(frozen=True)
class MapSnapshot:
    """The landing-area map M as it was from time ``t`` on (§5.2)."""

    t: float  # [s]
    landing: tuple[Interval, ...]
    inhibited: tuple[Interval, ...]
    scanned: tuple[Interval, ...]
    heights: tuple[float, ...] = ()  # [m] the robot's belief of each landing interval's height (its midpoint)


@dataclass
class WalkLog:
    """Everything the walk produced, appended as it goes."""

    frames: list[Frame] = field(default_factory=list)
    footholds: list[Foothold] = field(default_factory=list)
    phases: list[Phase] = field(default_factory=list)
    decisions: list[Decision] = field(default_factory=list)
    profile: list[ProfileSample] = field(default_factory=list)
    maps: list[MapSnapshot] = field(default_factory=list)
    exchanges: list[float] = field(default_factory=list)  # [s] touchdown times

    def map_at(self, t: float) -> MapSnapshot | None:
        """The map in force at time ``t`` (the last snapshot at or before it)."""
        import bisect

        i = bisect.bisect_right([m.t for m in self.maps], t) - 1
        return self.maps[i] if i >= 0 else None

    def frame_at(self, t: float) -> Frame | None:
        """The last frame at or before time ``t``."""
        import bisect

        i = bisect.bisect_right([f.t for f in self.frames], t) - 1
        return self.frames[max(i, 0)] if self.frames else None
