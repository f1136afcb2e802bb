"""The sensed points of the ground profile sorted by x (§5.1, eqs 9-10), for height look-ups and the step judge.

A walk senses about 100 points a second and inserts each where its x falls,
almost always near the newest ones. ``SortedPoints`` keeps the old points in
frozen chunks (tuples, never changed) and the recent ones in a live tail that
takes the inserts, so a copy (the browser's checkpoints) shares the chunks and
copies only the tail: O(1) in the length of the walk. Positions in world [m].
"""

from __future__ import annotations

import statistics
from bisect import bisect_left, bisect_right
from itertools import chain
from operator import itemgetter
from typing import Any

from . import native
from .chunked import CHUNK  # [-] points a frozen chunk holds
from .map_cover import PAD  # [m] a look reaches this much past the points it needs

KEEP = 1.0  # [m] the live tail keeps the points this far behind the newest one (re-scans insert there)
_K = native.load("maps")  # ``insert_many`` in C (meltran_viz/_c/maps.c), or None


class SortedPoints:
    """Points (x, z) [m] sorted by x, equal x in the order they came (each after the equal ones already there).

    Every point of the frozen chunks lies at x <= ``bound`` and every point of the live tail at x >= it.
    ``view(lo)`` gives lists holding, as a contiguous suffix of the whole order, every point at x >= lo: the
    live tail itself when lo is past ``bound`` (the usual case), else all points, the chunks merged back.
    """

    __slots__ = ("_chunks_x", "_chunks_z", "_x", "_z", "bound", "_flat")

    def __init__(self) -> None:
        self._chunks_x: list[tuple[float, ...]] = []  # frozen, oldest first
        self._chunks_z: list[tuple[float, ...]] = []
        self._x: list[float] = []  # [m] the live tail, sorted
        self._z: list[float] = []  # [m] its heights
        self.bound = -float("inf")  # [m] the largest x of the frozen chunks
        self._flat: tuple[list[float], list[float]] | None = None  # every point, built when read, until a change

    def __len__(self) -> int:
        return CHUNK * len(self._chunks_x) + len(self._x)

    def __deepcopy__(self, memo: dict[int, Any]) -> SortedPoints:
        twin = SortedPoints.__new__(SortedPoints)
        memo[id(self)] = twin
        twin._chunks_x, twin._chunks_z = list(self._chunks_x), list(self._chunks_z)  # the chunks are shared
        twin._x, twin._z, twin.bound, twin._flat = list(self._x), list(self._z), self.bound, self._flat
        return twin

    def insert(self, x: float, z: float) -> bool:
        """Insert the point (x, z) [m] after the points at x or before it (``bisect_right``); True if the tail
        is long enough for ``freeze`` to freeze a chunk."""
        if x < self.bound:
            self._thaw()
        self._flat = None
        xs = self._x
        i = bisect_right(xs, x)
        xs.insert(i, x)
        self._z.insert(i, z)
        return len(xs) >= 2 * CHUNK

    def insert_many(self, xl: list[float], zl: list[float]) -> bool:
        """``insert`` each point of (xl, zl) [m] in order (appended at once when they go forward past the end);
        True if the tail is long enough for ``freeze`` to freeze a chunk."""
        self._flat = None
        xs, zs = self._x, self._z
        if not xl:
            return len(xs) >= 2 * CHUNK
        if _K is not None and _K.merge_points(xs, zs, xl, zl, self.bound):  # the two cases below, in C
            return len(xs) >= 2 * CHUNK
        if (not xs or xl[0] >= xs[-1]) and sorted(xl) == xl and xl[0] >= self.bound:
            xs.extend(xl)
            zs.extend(zl)
            return len(xs) >= 2 * CHUNK
        lo = min(xl)
        if lo < self.bound:
            self._thaw()
        # the points past lo and the new ones, sorted by x stably (those already there first, then the new
        # in order): what inserting each after the equal ones gives, in one sort of a short tail
        p = bisect_right(xs, lo)
        tx, tz = xs[p:] + xl, zs[p:] + zl
        order = sorted(range(len(tx)), key=tx.__getitem__)
        xs[p:] = sorted(tx)  # the same stable sort on the same keys: tx in ``order``
        zs[p:] = itemgetter(*order)(tz) if len(order) > 1 else tz
        return len(xs) >= 2 * CHUNK

    def may_freeze(self, upto: float) -> bool:
        """False if ``freeze(u)`` surely freezes nothing for any u <= upto [m] (the cheap test first)."""
        xs = self._x
        return len(xs) >= 2 * CHUNK and xs[CHUNK - 1] < upto

    def freeze(self, upto: float) -> None:
        """Freeze whole chunks of the oldest tail points while they lie below x = upto [m] and the tail keeps
        at least a chunk (the copies share them from then on)."""
        xs, zs = self._x, self._z
        while len(xs) >= 2 * CHUNK and xs[CHUNK - 1] < upto:
            self._chunks_x.append(tuple(xs[:CHUNK]))
            self._chunks_z.append(tuple(zs[:CHUNK]))
            self.bound = xs[CHUNK - 1]
            del xs[:CHUNK], zs[:CHUNK]

    def view(self, lo: float) -> tuple[list[float], list[float]]:
        """(x, z) lists [m] holding every point at x >= lo as their suffix: the live tail (merged with the
        chunks first if lo is not past ``bound``). The lists change with the points: read, do not keep."""
        if not lo > self.bound:
            self._thaw()
        return self._x, self._z

    def read(self, lo: float) -> tuple[list[float], list[float]]:
        """``view(lo)`` without merging: every point, as lists built once until the next change, if lo is not
        past ``bound``. Read only."""
        if lo > self.bound:
            return self._x, self._z
        if self._flat is None:
            self._flat = ([*chain(*self._chunks_x), *self._x], [*chain(*self._chunks_z), *self._z])
        return self._flat

    def height_near(self, x: float, window: float, known: tuple[float, float, float], d: float) -> float | None:
        """The sensed height [m] at x [m] (``GroundMap.height_at``, on scanned ground): the median of the points
        within ``window`` [m] of x; else the known tread's height z if x lies on it (``known`` = (x_lo, x_hi,
        z) [m]); else the nearest point's within d [m]; else None."""
        xs, zs = self.read(x - max(window, d) - PAD)
        lo = bisect_left(xs, x - window)
        hi = bisect_right(xs, x + window)
        if hi > lo:
            return statistics.median(zs[lo:hi])
        if known[0] <= x <= known[1]:
            return known[2]
        i = bisect_left(xs, x)
        near = [j for j in (i - 1, i) if 0 <= j < len(xs) and abs(xs[j] - x) <= d]
        if not near:
            return None
        return zs[min(near, key=lambda j: abs(xs[j] - x))]

    def _thaw(self) -> None:
        """Merge the frozen chunks back into the live tail (a point goes, or a look reaches, behind them)."""
        if self._chunks_x:
            self._x[:0] = list(chain(*self._chunks_x))
            self._z[:0] = list(chain(*self._chunks_z))
            self._chunks_x, self._chunks_z = [], []
        self.bound = -float("inf")
