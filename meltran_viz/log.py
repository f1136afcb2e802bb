"""What one walk leaves behind: the log the browser draws and the result JSON.

Everything here is data: the walker (through its recorder) appends to it, the
browser and the CLI read it. Frames are kept as columns, one block per stretch
between the walk's events, and become ``Frame`` objects when read; joint
torques (RNEA) are computed only when read. Map snapshots share the unchanged
part of M with the snapshot before them. A copy of a log (the browser's
checkpoints) shares everything already written, so it costs O(1) in the length
of the walk. Times in [s], positions in world [m] (x forward,
z up), angles in [rad], torques in [N m].
"""

from __future__ import annotations

import bisect
import copy
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, NamedTuple, overload

import numpy as np

if TYPE_CHECKING:
    from .plant import Trace
    from .robot import MeltranModel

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


class _LazyTorques:
    """``Frame.tau``: the value given, or the log's RNEA torques computed when first read."""

    def __get__(self, obj: Frame | None, owner: type | None = None) -> tuple[float, ...]:
        if obj is None:
            return ()
        value = obj.__dict__.get("_tau")
        if value is None:
            source = obj.__dict__.get("source")
            value = () if source is None else source.tau(obj.__dict__["index"])
            obj.__dict__["_tau"] = value
        return value  # type: ignore[no-any-return]

    def __set__(self, obj: Frame, value: tuple[float, ...] | None) -> None:
        obj.__dict__["_tau"] = value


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
    tau: tuple[float, ...] = _LazyTorques()  # type: ignore[assignment]  # [N m] RNEA joint torques, when read
    sensor_origin: Point = (0.0, 0.0)  # [m] sensor head
    sensor_hit: Point | None = None  # [m] where the beam met the ground (None: no echo)
    source: FrameLog | None = field(default=None, compare=False, repr=False)  # computes tau when it is read
    index: int = field(default=-1, compare=False, repr=False)  # this frame's index in ``source``


@dataclass(frozen=True)
class ProfileSample:
    """One sensed point of the ground-profile map, eqs (9)-(10), with eq (11)."""

    t: float  # [s]
    x: float  # [m] absolute (world) x
    z: float  # [m] absolute (world) height
    dy: float  # [m] eq (11) at this sample (0 for the first three)
    step: bool  # |dy| exceeded the threshold: a step was detected here


class Profile(Sequence[ProfileSample]):
    """The ground-profile map (eqs 9-10): an append-only sequence of ``ProfileSample``, kept as columns.

    Samples taken in at once (``extend``) become objects only when read, each once (the same object on
    every read); ``append`` keeps the object it is given. The columns come in chunks of ``CHUNK``
    samples: a copy shares the full ones (they never change but for objects made on reading, which
    both copies would make alike) and copies the last, so it costs O(1) in the length of the walk.
    """

    CHUNK = 1024  # [-] samples a chunk holds
    __slots__ = ("_chunks", "_n")

    def __init__(self, samples: Iterable[ProfileSample] = ()) -> None:
        # each chunk: [t [s], x [m], z [m], dy [m], step, the objects (None where not made yet)]
        self._chunks: list[list[list[Any]]] = []
        self._n = 0
        for sample in samples:
            self.append(sample)

    def _last(self) -> list[list[Any]]:
        """The chunk the next sample goes to."""
        if not self._chunks or len(self._chunks[-1][0]) >= self.CHUNK:
            self._chunks.append([[], [], [], [], [], []])
        return self._chunks[-1]

    def append(self, sample: ProfileSample) -> None:
        t, x, z, dy, step, made = self._last()
        t.append(sample.t)
        x.append(sample.x)
        z.append(sample.z)
        dy.append(sample.dy)
        step.append(sample.step)
        made.append(sample)
        self._n += 1

    def extend(self, t: list[float], x: list[float], z: list[float], dy: list[float], step: list[bool]) -> None:
        """Append samples given as columns (equal lengths)."""
        i = 0
        while i < len(t):
            chunk = self._last()
            j = min(len(t), i + self.CHUNK - len(chunk[0]))
            columns: tuple[list[Any], ...] = (t, x, z, dy, step)
            for column, values in zip(chunk, columns, strict=False):
                column.extend(values[i:j])
            chunk[5].extend([None] * (j - i))
            self._n += j - i
            i = j

    def _get(self, i: int) -> ProfileSample:
        chunk = self._chunks[i // self.CHUNK]
        k = i % self.CHUNK
        sample = chunk[5][k]
        if sample is None:
            sample = chunk[5][k] = ProfileSample(chunk[0][k], chunk[1][k], chunk[2][k], chunk[3][k], chunk[4][k])
        return sample  # type: ignore[no-any-return]

    def __len__(self) -> int:
        return self._n

    @overload
    def __getitem__(self, i: int) -> ProfileSample: ...

    @overload
    def __getitem__(self, i: slice) -> list[ProfileSample]: ...

    def __getitem__(self, i: int | slice) -> ProfileSample | list[ProfileSample]:
        if isinstance(i, slice):
            return [self._get(k) for k in range(*i.indices(self._n))]
        if i < 0:
            i += self._n
        if not 0 <= i < self._n:
            raise IndexError("profile index out of range")
        return self._get(i)

    def __iter__(self) -> Iterator[ProfileSample]:
        for c, chunk in enumerate(list(self._chunks)):
            made = chunk[5]
            if None in made:  # make the chunk's objects not made yet (a scan in C when all are)
                for k, sample in enumerate(made):
                    if sample is None:
                        self._get(c * self.CHUNK + k)
            yield from made[: self._n - c * self.CHUNK]

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Profile | list):
            return len(self) == len(other) and list(self) == list(other)
        return NotImplemented

    __hash__ = None  # type: ignore[assignment]

    def copy(self) -> Profile:
        """A copy sharing the full chunks (O(1) in the length of the profile)."""
        twin = Profile()
        twin._chunks, twin._n = list(self._chunks), self._n
        if twin._chunks:
            twin._chunks[-1] = [list(column) for column in twin._chunks[-1]]
        return twin

    def __deepcopy__(self, memo: dict[int, Any]) -> Profile:
        twin = self.copy()
        memo[id(self)] = twin
        return twin


class Shared:
    """A tuple kept as the first ``keep`` items of an earlier tuple ``base`` plus a short ``tail``.

    Successive map snapshots differ near the robot only, so each keeps a few
    intervals of its own and shares the rest: memory O(change), not O(map).
    """

    __slots__ = ("base", "keep", "tail")

    def __init__(self, base: tuple[Any, ...], keep: int, tail: tuple[Any, ...]) -> None:
        self.base, self.keep, self.tail = base, keep, tail

    @classmethod
    def of(cls, value: Sequence[Any]) -> Shared:
        value = tuple(value)
        return cls(value, len(value), ())

    def __len__(self) -> int:
        return self.keep + len(self.tail)

    def value(self) -> tuple[Any, ...]:
        if not self.tail and self.keep == len(self.base):
            return self.base
        return self.base[: self.keep] + self.tail

    def after(self, k: int) -> tuple[Any, ...]:
        """value()[k:], without building the shared prefix."""
        if k >= self.keep:
            return self.tail[k - self.keep :]
        return self.base[k : self.keep] + self.tail

    def then(self, same: int, rest: tuple[Any, ...], max_tail: int = 16) -> Shared:
        """The next version: this one's first ``same`` items, then ``rest`` (a new base when the tail grew long)."""
        keep = min(self.keep, same)
        tail = self.after(keep)[: same - keep] + rest
        if len(tail) > max_tail:
            return Shared.of(self.base[:keep] + tail)
        return Shared(self.base, keep, tail)


class Frontier(NamedTuple):
    """What the snapshots of one run of readings (``recorder.MapLog.run``) share: they differ from ``base``
    only where the scan frontier moved.

    A snapshot's landing intervals are base's first ``k_land``, then ``land_head``, then (``land_start``,
    its own end); its scanned ones base's first ``k_scan``, then ``scan_head``, then (``scan_start``, its
    own end) [m]; its inhibited areas ``inhibited``; its heights base's (the same intervals' starts).
    """

    base: MapSnapshot
    k_land: int
    land_head: tuple[Interval, ...]
    land_start: float  # [m]
    k_scan: int
    scan_head: tuple[Interval, ...]
    scan_start: float  # [m]
    inhibited: Shared

    def parts(self, land_end: float, scan_end: float) -> tuple[Shared, Shared, Shared, Shared]:
        """The parts of the snapshot whose M ends at ``land_end`` and scanned ground at ``scan_end`` [m]."""
        base = self.base.parts
        land = base[0].then(self.k_land, (*self.land_head, (self.land_start, land_end)))
        scan = base[2].then(self.k_scan, (*self.scan_head, (self.scan_start, scan_end)))
        return (land, self.inhibited, scan, base[3])


class MapSnapshot:
    """The landing-area map M as it was from time ``t`` on (§5.2).

    ``landing``, ``inhibited``, ``scanned`` are sorted disjoint intervals [m];
    ``heights`` [m] the robot's belief of each landing interval's height (at its
    midpoint). Stored as ``Shared`` parts (see there); read as tuples.
    """

    __slots__ = ("t", "_parts", "_delta")

    def __init__(
        self,
        t: float,
        landing: Sequence[Interval] = (),
        inhibited: Sequence[Interval] = (),
        scanned: Sequence[Interval] = (),
        heights: Sequence[float] = (),
        *,
        parts: tuple[Shared, Shared, Shared, Shared] | None = None,
    ) -> None:
        self.t = t  # [s]
        self._parts: tuple[Shared, Shared, Shared, Shared] | None = parts or (
            Shared.of(landing),
            Shared.of(inhibited),
            Shared.of(scanned),
            Shared.of(heights),
        )
        self._delta: tuple[Frontier, float, float] | None = None

    @classmethod
    def frontier(cls, t: float, delta: tuple[Frontier, float, float]) -> MapSnapshot:
        """The map at time t [s] of ``delta`` = (frontier, M's end, the scanned end) [m], built when read."""
        new = cls.__new__(cls)
        new.t, new._parts, new._delta = t, None, delta
        return new

    @property
    def parts(self) -> tuple[Shared, Shared, Shared, Shared]:
        if self._parts is None:
            assert self._delta is not None
            frontier, land_end, scan_end = self._delta
            self._parts, self._delta = frontier.parts(land_end, scan_end), None
        return self._parts

    @property
    def landing(self) -> tuple[Interval, ...]:
        return self.parts[0].value()

    @property
    def inhibited(self) -> tuple[Interval, ...]:
        return self.parts[1].value()

    @property
    def scanned(self) -> tuple[Interval, ...]:
        return self.parts[2].value()

    @property
    def heights(self) -> tuple[float, ...]:
        return self.parts[3].value()

    def astuple(self) -> tuple[Any, ...]:
        return (self.t, self.landing, self.inhibited, self.scanned, self.heights)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, MapSnapshot) and self.astuple() == other.astuple()

    def __hash__(self) -> int:
        return hash(self.astuple())

    def __repr__(self) -> str:
        return f"MapSnapshot(t={self.t}, landing={self.landing}, inhibited={self.inhibited})"


_NO_HIT = float("nan")


class FrameBlock:
    """The frames of one stretch, as columns (n rows); ``Frame`` objects are built when read."""

    __slots__ = ("cols", "phase", "pattern", "support", "n", "_frames")

    def __init__(self, phase: int, pattern: str, support: str, cols: dict[str, np.ndarray]) -> None:
        self.phase, self.pattern, self.support = phase, pattern, support  # support foot: "left"/"right"
        self.cols = cols  # t, com (n,2), com_vx, x_ref, vx_ref, u1, pitch, left, right, double, q, origin, hit
        self.n = len(cols["t"])
        self._frames: list[Frame] | None = None

    def frames(self, source: FrameLog, start: int) -> list[Frame]:
        if self._frames is None:
            c = self.cols
            rows = zip(
                c["t"].tolist(),
                c["com"].tolist(),
                c["com_vx"].tolist(),
                c["x_ref"].tolist(),
                c["vx_ref"].tolist(),
                c["u1"].tolist(),
                c["pitch"].tolist(),
                c["left"].tolist(),
                c["right"].tolist(),
                c["double"].tolist(),
                c["q"].tolist(),
                c["origin"].tolist(),
                c["hit"].tolist(),
                strict=True,
            )
            self._frames = [
                Frame(
                    t=t,
                    phase=self.phase,
                    pattern=self.pattern,
                    com=(com[0], com[1]),
                    com_vx=vx,
                    x_ref=xr,
                    vx_ref=vr,
                    u1=u1,
                    pitch=pitch,
                    left=(left[0], left[1]),
                    right=(right[0], right[1]),
                    double_support=bool(double),
                    q=tuple(q),
                    tau=None,  # type: ignore[arg-type]
                    sensor_origin=(origin[0], origin[1]),
                    sensor_hit=None if hit[0] != hit[0] else (hit[0], hit[1]),
                    source=source,
                    index=start + i,
                )
                for i, (t, com, vx, xr, vr, u1, pitch, left, right, double, q, origin, hit) in enumerate(rows)
            ]
        return self._frames


class FrameLog(Sequence[Frame]):
    """The walk's frames (every 10 ms): a list-like sequence over column blocks.

    Appending a block is O(1); reading frame i builds its block's ``Frame``
    objects once. ``tau(i)`` gives the RNEA joint torques of frame i, computed
    in batches when first asked for (finite differences of q, as the frames
    come every dt_sense). A copy shares the blocks.
    """

    _TORQUE_CHUNK = 256  # [-] frames whose torques are computed together

    def __init__(self, model: MeltranModel | None = None, dt: float = 0.01) -> None:
        self.model = model
        self.dt = dt  # [s] nominal time between frames (dt_sense)
        self.blocks: list[FrameBlock] = []
        self.starts: list[int] = []  # index of each block's first frame
        self._n = 0
        self._torques: dict[int, np.ndarray] = {}  # chunk index -> (chunk, 6) torques of full chunks

    def add(self, block: FrameBlock) -> None:
        if block.n:
            self.blocks.append(block)
            self.starts.append(self._n)
            self._n += block.n

    def append(self, frame: Frame) -> None:
        """Add one ready-made ``Frame`` (tests and tools; the walker adds blocks)."""
        cols = {
            "t": np.array([frame.t]),
            "com": np.array([frame.com]),
            "com_vx": np.array([frame.com_vx]),
            "x_ref": np.array([frame.x_ref]),
            "vx_ref": np.array([frame.vx_ref]),
            "u1": np.array([frame.u1]),
            "pitch": np.array([frame.pitch]),
            "left": np.array([frame.left]),
            "right": np.array([frame.right]),
            "double": np.array([frame.double_support]),
            "q": np.array([frame.q], dtype=float).reshape(1, -1),
            "origin": np.array([frame.sensor_origin]),
            "hit": np.array([frame.sensor_hit or (_NO_HIT, _NO_HIT)]),
        }
        self.add(FrameBlock(frame.phase, frame.pattern, "right", cols))

    def __len__(self) -> int:
        return self._n

    @overload
    def __getitem__(self, i: int) -> Frame: ...

    @overload
    def __getitem__(self, i: slice) -> list[Frame]: ...

    def __getitem__(self, i: int | slice) -> Frame | list[Frame]:
        if isinstance(i, slice):
            start, stop, step = i.indices(self._n)
            if step != 1:
                return [self[j] for j in range(start, stop, step)]
            return self._range(start, stop)
        if i < 0:
            i += self._n
        if not 0 <= i < self._n:
            raise IndexError("frame index out of range")
        b = bisect.bisect_right(self.starts, i) - 1
        return self.blocks[b].frames(self, self.starts[b])[i - self.starts[b]]

    def _range(self, start: int, stop: int) -> list[Frame]:
        out: list[Frame] = []
        if start >= stop:
            return out
        b = bisect.bisect_right(self.starts, start) - 1
        while b < len(self.blocks) and self.starts[b] < stop:
            s0 = self.starts[b]
            frames = self.blocks[b].frames(self, s0)
            out.extend(frames[max(0, start - s0) : stop - s0])
            b += 1
        return out

    def __iter__(self) -> Iterator[Frame]:
        for b, block in enumerate(self.blocks):
            yield from block.frames(self, self.starts[b])

    def __eq__(self, other: object) -> bool:
        if isinstance(other, FrameLog | list):
            return len(self) == len(other) and all(a == b for a, b in zip(self, other, strict=True))
        return NotImplemented

    __hash__ = None  # type: ignore[assignment]

    def column(self, name: str) -> np.ndarray:
        """One column of every frame (``t``, ``com``, ``q``, ...), concatenated."""
        if not self.blocks:
            return np.zeros(0)
        return np.concatenate([b.cols[name] for b in self.blocks])

    def _supports(self, i0: int, i1: int) -> list[str]:
        out: list[str] = []
        for b, block in enumerate(self.blocks):
            s0 = self.starts[b]
            if s0 + block.n > i0 and s0 < i1:
                out.extend([block.support] * (min(i1, s0 + block.n) - max(i0, s0)))
        return out

    def _q(self, i0: int, i1: int) -> np.ndarray:
        rows = [
            block.cols["q"][max(0, i0 - s0) : i1 - s0]
            for s0, block in zip(self.starts, self.blocks, strict=True)
            if s0 + block.n > i0 and s0 < i1
        ]
        return np.concatenate(rows)

    def torques(self, i0: int = 0, i1: int | None = None) -> np.ndarray:
        """[N m] (n, 6) RNEA joint torques of frames i0..i1, velocities and accelerations by finite differences."""
        i1 = self._n if i1 is None else min(i1, self._n)
        if self.model is None or i1 <= i0:
            return np.zeros((max(0, i1 - i0), 6))
        c = self._TORQUE_CHUNK
        parts = [self._chunk(k) for k in range(i0 // c, (i1 - 1) // c + 1)]
        return np.concatenate(parts)[i0 - (i0 // c) * c : i1 - (i0 // c) * c]

    def _chunk(self, k: int) -> np.ndarray:
        hit = self._torques.get(k)
        if hit is not None:
            return hit
        c, model = self._TORQUE_CHUNK, self.model
        assert model is not None
        i0, i1 = k * c, min((k + 1) * c, self._n)
        lo = max(0, i0 - 2)
        q = self._q(lo, i1)
        dq = np.zeros_like(q)
        dq[1:] = (q[1:] - q[:-1]) / self.dt
        if lo == 0:
            dq[0] = 0.0
        ddq = np.zeros_like(q)
        ddq[1:] = (dq[1:] - dq[:-1]) / self.dt
        supports = self._supports(i0, i1)
        off = i0 - lo
        tau = np.array(
            [model.joint_torques(q[j + off], dq[j + off], ddq[j + off], foot) for j, foot in enumerate(supports)]
        )
        if i1 - i0 == c:
            self._torques[k] = tau  # only whole chunks: a copy of the log may go on differently
        return tau

    def tau(self, i: int) -> tuple[float, ...]:
        """[N m] the six joint torques of frame i."""
        return tuple(float(a) for a in self.torques(i, i + 1)[0])

    def __deepcopy__(self, memo: dict[int, Any]) -> FrameLog:
        twin = copy.copy(self)
        twin.blocks, twin.starts, twin._torques = list(self.blocks), list(self.starts), dict(self._torques)
        return twin


@dataclass
class WalkLog:
    """Everything the walk produced, appended as it goes."""

    frames: FrameLog = field(default_factory=FrameLog)
    footholds: list[Foothold] = field(default_factory=list)
    phases: list[Phase] = field(default_factory=list)
    decisions: list[Decision] = field(default_factory=list)
    profile: Profile = field(default_factory=Profile)
    maps: list[MapSnapshot] = field(default_factory=list)
    exchanges: list[float] = field(default_factory=list)  # [s] touchdown times
    traces: list[Trace] = field(default_factory=list)  # every servo tick, one Trace per stretch (plant.py)

    def map_at(self, t: float) -> MapSnapshot | None:
        """The map in force at time ``t`` (the last snapshot at or before it)."""
        i = bisect.bisect_right([m.t for m in self.maps], t) - 1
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
            footholds=list(self.footholds),
            phases=list(self.phases),
            decisions=list(self.decisions),
            profile=memo[id(self.profile)] if id(self.profile) in memo else copy.deepcopy(self.profile, memo),
            maps=list(self.maps),
            exchanges=list(self.exchanges),
            traces=list(self.traces),
        )
        memo[id(self)] = twin
        memo.setdefault(id(self.profile), twin.profile)
        return twin
