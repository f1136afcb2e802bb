"""The walk's frames (every sensing period): ``Frame``, the column blocks they are stored in, ``FrameLog``.

Frames are kept as columns, one block per stretch between the walk's events,
and become ``Frame`` objects when read; joint torques (RNEA) are computed only
when read. A copy shares the blocks. Times in [s], positions in world [m]
(x forward, z up), angles in [rad], torques in [N m].
"""

from __future__ import annotations

import bisect
import copy
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, overload

import numpy as np

from .chunked import Chunked

if TYPE_CHECKING:
    from .leg_ik import LegIK
    from .robot import MeltranModel

Point = tuple[float, float]  # (x, z) in [m]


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


_NO_HIT = float("nan")


Recipe = tuple[Any, ...]  # how ``Columns`` makes a column when it is first read (see ``Columns.make``)


class Columns(dict[str, np.ndarray]):
    """A block's columns by name. What the walk itself does not read is made when first read, once (a copy
    of the log shares it): the configurations ``q`` of a block without them (``LegIK.configurations`` of its
    hip ``com``, ``pitch``, ``left`` and ``right``: the numbers the recorder would have logged, bit for bit),
    and the columns of ``recipes`` (``make``)."""

    __slots__ = ("ik", "recipes")

    def __init__(
        self, cols: dict[str, np.ndarray], ik: LegIK | None = None, recipes: dict[str, Recipe] | None = None
    ) -> None:
        super().__init__(cols)
        self.ik = ik  # computes q when read (None: q is among the columns)
        self.recipes = recipes if recipes is not None else {}

    def __missing__(self, name: str) -> np.ndarray:
        if name == "q" and self.ik is not None:
            value = self.ik.configurations(self["com"], self["pitch"], self["left"], self["right"])[0]
        elif name in self.recipes:
            value = self.make(self.recipes[name])
        else:
            raise KeyError(name)
        self[name] = value
        return value

    def make(self, recipe: Recipe) -> np.ndarray:
        """The column of a recipe: ("fill", (x, z)): that point [m] on every row; ("add", x0, a): x0 + a;
        ("hit", y, downs): where the beams from ``origin`` along ``downs`` (n, 2) meet the ground at the
        ranges y (n,) [m] (NaN: no echo); ("double", t_in, t_out): both feet down at ``t`` [s] before t_in or
        from t_out on (None: never); ("call", f, *args): f(*args) (a module-level function: it pickles)."""
        kind = recipe[0]
        if kind == "call":
            return recipe[1](*recipe[2:])  # type: ignore[no-any-return]
        if kind == "fill":
            out = np.empty((len(self["t"]), 2))
            out[:] = recipe[1]
            return out
        if kind == "add":
            return recipe[1] + recipe[2]  # type: ignore[no-any-return]
        if kind == "hit":
            return self["origin"] + recipe[1][:, None] * recipe[2]  # type: ignore[no-any-return]
        t, t_in, t_out = self["t"], recipe[1], recipe[2]
        both = np.zeros(len(t), dtype=bool)
        if t_in is not None:
            both |= t < t_in
        if t_out is not None:
            both |= t >= t_out
        return both


class FrameBlock:
    """The frames of one stretch, as columns (n rows); ``Frame`` objects are built when read.

    Without a "q" column, ``ik`` (the robot model) computes the configurations when they are first read
    (the recorder logs them so when the legs surely reach every row: ``LegBounds.surely_reach``); ``recipes``
    make the columns the walk does not read when they are read (``Columns``)."""

    __slots__ = ("cols", "phase", "pattern", "support", "n", "_frames")

    def __init__(
        self,
        phase: int,
        pattern: str,
        support: str,
        cols: dict[str, np.ndarray],
        ik: LegIK | None = None,
        recipes: dict[str, Recipe] | None = None,
    ) -> None:
        self.phase, self.pattern, self.support = phase, pattern, support  # support foot: "left"/"right"
        # t, com (n,2), com_vx, x_ref, vx_ref, u1, pitch, left, right, double, q, origin, hit (some when read)
        if isinstance(cols, Columns):  # (made by the caller: its model computes q if it has none)
            cols.ik = None if dict.__contains__(cols, "q") else cols.ik
            self.cols = cols
        else:
            self.cols = Columns(cols, None if "q" in cols else ik, recipes)
        self.n = len(cols["t"])
        self._frames: list[Frame] | None = None

    def __getstate__(self) -> tuple[None, dict[str, Any]]:
        """Pickled without the ``Frame`` objects read so far (they are built again when read)."""
        return None, {"cols": self.cols, "phase": self.phase, "pattern": self.pattern, "support": self.support,
                      "n": self.n, "_frames": None}  # fmt: skip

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


def _fill_q(blocks: Sequence[FrameBlock]) -> None:
    """Compute the q of the blocks that have none yet, in one ``configurations`` call per model: row by row
    the same arithmetic (the knee's clamp changes no number inside the reach), so the numbers each block
    would get alone; each block keeps its rows (a view)."""
    todo = [b for b in blocks if b.cols.ik is not None and not dict.__contains__(b.cols, "q")]
    while len(todo) > 1:
        ik = todo[0].cols.ik
        assert ik is not None
        same = [b for b in todo if b.cols.ik is ik]
        cat = np.concatenate
        q = ik.configurations(*(cat([b.cols[name] for b in same]) for name in ("com", "pitch", "left", "right")))[0]
        i = 0
        for block in same:
            block.cols["q"] = q[i : i + block.n]
            i += block.n
        todo = [b for b in todo if b.cols.ik is not ik]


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
        self.blocks: Chunked[FrameBlock] = Chunked()  # (a copy shares their full chunks)
        self.starts: Chunked[int] = Chunked()  # index of each block's first frame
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
        if name == "q":
            _fill_q(self.blocks)
        return np.concatenate([b.cols[name] for b in self.blocks])

    def _supports(self, i0: int, i1: int) -> list[str]:
        out: list[str] = []
        for b, block in enumerate(self.blocks):
            s0 = self.starts[b]
            if s0 + block.n > i0 and s0 < i1:
                out.extend([block.support] * (min(i1, s0 + block.n) - max(i0, s0)))
        return out

    def _q(self, i0: int, i1: int) -> np.ndarray:
        blocks = [
            (s0, block) for s0, block in zip(self.starts, self.blocks, strict=True) if s0 + block.n > i0 and s0 < i1
        ]
        _fill_q([block for _, block in blocks])
        return np.concatenate([block.cols["q"][max(0, i0 - s0) : i1 - s0] for s0, block in blocks])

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
        twin.blocks, twin.starts, twin._torques = self.blocks.copy(), self.starts.copy(), dict(self._torques)
        return twin
