"""The map log's records: ``MapSnapshot`` (M as it was from a time on, §5.2) and what snapshots share.

Successive snapshots differ near the robot only: ``Shared`` keeps a tuple as a
prefix of an earlier one plus a short tail, and ``Frontier`` is the one record
the snapshots of a run of readings share (they differ only where the scan
frontier moved). ``MapSnapshots``, the log's list of them, keeps a run's
snapshots as one record until they are read. Positions in world [m], times in [s].
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from typing import Any, NamedTuple, overload

from .chunked import CHUNK, Chunked

Interval = tuple[float, float]  # [start, end] in [m]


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
        tail = self.tail[: same - keep] + rest if same > keep else rest  # (= self.after(keep)[: same - keep] + rest)
        if len(tail) > max_tail:
            return Shared.of(self.base[:keep] + tail)
        return Shared(self.base, keep, tail)


class Frontier(NamedTuple):
    """What the snapshots of one run of readings (``map_log.MapLog.run``) share: they differ from ``base``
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


class _RunSnapshots:
    """The snapshots one run of readings logged (``map_log.MapLog.run``), as the run's columns: snapshot r
    (the list's ``start + r``) is the map after reading k = ``picked[r]``, at ``times[k]`` [s], its scanned
    ground ending at ``scan_ends[k]`` and M at ``scan_ends[k] - gap`` [m], the rest as ``frontier`` says.
    Never changed once made (copies of the list share it)."""

    __slots__ = ("start", "frontier", "times", "scan_ends", "gap", "picked")

    def __init__(
        self, start: int, frontier: Frontier, times: list[float], scan_ends: list[float], gap: float, picked: list[int]
    ) -> None:
        self.start, self.frontier, self.times, self.scan_ends = start, frontier, times, scan_ends
        self.gap, self.picked = gap, picked

    def snapshot(self, i: int) -> MapSnapshot:
        """The list's snapshot i (one of this run's)."""
        k = self.picked[i - self.start]
        e = self.scan_ends[k]
        return MapSnapshot.frontier(self.times[k], (self.frontier, e - self.gap, e))


class MapSnapshots(Chunked[MapSnapshot]):
    """The map log (``WalkLog.maps``): ``MapSnapshot`` in time order, in chunks (a copy shares the full ones).

    The snapshots of a run of readings (``extend_run``) are kept as one record for the run, each of its slots
    pointing to it, and become snapshots when first read, in place (the same object on every read after), as
    ``ground_profile.SensedProfile`` does with its rows: most are never read in a headless walk.
    """

    __slots__ = ()

    def __init__(self, snapshots: Iterable[MapSnapshot] = ()) -> None:
        super().__init__(snapshots)

    def extend_run(
        self, frontier: Frontier, times: list[float], scan_ends: list[float], gap: float, picked: list[int]
    ) -> None:
        """Append the snapshots after the readings ``picked`` (indices into ``times`` [s] and ``scan_ends`` [m])
        of a run (``_RunSnapshots``). The lists become the log's: the caller must not change them after."""
        if picked:
            self._put_repeated(_RunSnapshots(self._n, frontier, times, scan_ends, gap, picked), len(picked))

    def copy(self) -> MapSnapshots:
        """A copy sharing the full chunks (O(1) in the length), a run's record with them."""
        twin = MapSnapshots()
        twin._chunks, twin._n = list(self._chunks), self._n
        if twin._chunks:
            twin._chunks[-1] = list(twin._chunks[-1])
        return twin

    def _get(self, i: int) -> MapSnapshot:
        """Snapshot i (0 <= i < len), made from its run's record on the first read."""
        chunk = self._chunks[i // CHUNK]
        k = i % CHUNK
        snapshot = chunk[k]
        if snapshot.__class__ is _RunSnapshots:
            snapshot = chunk[k] = snapshot.snapshot(i)
        return snapshot  # type: ignore[no-any-return]

    @overload
    def __getitem__(self, i: int) -> MapSnapshot: ...

    @overload
    def __getitem__(self, i: slice) -> list[MapSnapshot]: ...

    def __getitem__(self, i: int | slice) -> MapSnapshot | list[MapSnapshot]:
        if isinstance(i, slice):
            return [self._get(k) for k in range(*i.indices(self._n))]
        if i < 0:
            i += self._n
        if not 0 <= i < self._n:
            raise IndexError("map log index out of range")
        return self._get(i)

    def __iter__(self) -> Iterator[MapSnapshot]:
        for c, chunk in enumerate(list(self._chunks)):
            for k, snapshot in enumerate(chunk):
                if snapshot.__class__ is _RunSnapshots:
                    chunk[k] = snapshot.snapshot(c * CHUNK + k)
            yield from list(chunk) if chunk is self._chunks[-1] else chunk
