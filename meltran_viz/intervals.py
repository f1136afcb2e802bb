"""Immutable sets of closed intervals on the x axis: the landing-area map M and its kin.

The landing-area map of §5.2 is ``M = {[m_s1, m_e1], [m_s2, m_e2], ...}``; the
foothold selection of §6.3 builds S_1, S_2, S_3 and S'_1 from it with two
operations, the *product* (``intersection``) with a *reachable area*
(``reachable``, a Minkowski sum with the step-length range), and then picks
"the closest point" (``closest``). ``difference`` removes the landing-inhibited
areas of eq (12).

We keep this small class rather than the ``portion`` library: on ~10-interval
sets it is 5-60x faster per operation and about 8x faster on a whole two-step
plan (``benchmarks/bench_intervals.py``), it holds closed sets only (no open/closed
bookkeeping to undo after a difference) and it has the Minkowski sum, erosion
and closest point that ``portion`` lacks.
"""

from __future__ import annotations

import math
from bisect import bisect_right
from collections.abc import Iterable, Iterator, Sequence

from .errors import ParameterError

Interval = tuple[float, float]


def merge_sorted(intervals: list[Interval]) -> tuple[Interval, ...]:
    """Merge intervals already sorted by start; touching or overlapping ones join."""
    out: list[Interval] = []
    for a, b in intervals:
        if out and a <= out[-1][1]:
            if b > out[-1][1]:
                out[-1] = (out[-1][0], b)
        else:
            out.append((a, b))
    return tuple(out)


def intersect(xs: Sequence[Interval], ys: Sequence[Interval]) -> tuple[Interval, ...]:
    """``IntervalSet.intersection`` on plain sorted disjoint intervals (touching ends give a single point)."""
    out: list[Interval] = []
    nx, ny = len(xs), len(ys)
    i = j = 0
    while i < nx and j < ny:
        (xa, xb), (ya, yb) = xs[i], ys[j]
        a = ya if ya > xa else xa  # max(xa, ya), min(xb, yb): the first of equal ones, as the builtins
        b = yb if yb < xb else xb
        if a <= b:
            out.append((a, b))
        if xb < yb:
            i += 1
        else:
            j += 1
    return tuple(out)


def clip(xs: Sequence[Interval], lo: float, hi: float) -> tuple[Interval, ...]:
    """``intersect(xs, ((lo, hi),))`` [m], the same numbers (empty when lo > hi), without the pairing loop."""
    out: list[Interval] = []
    for a, b in xs:
        a = max(a, lo)
        b = min(b, hi)
        if a <= b:
            out.append((a, b))
    return tuple(out)


def closest_point(xs: Sequence[Interval], target: float) -> float | None:
    """``IntervalSet.closest`` on plain sorted disjoint intervals: the point closest to ``target`` [m] (the lower
    one on a tie); None if there are none."""
    if not xs:
        return None
    i = bisect_right(xs, (target, math.inf)) - 1  # the last interval starting at or before target
    if i >= 0 and target <= xs[i][1]:
        return target
    below = xs[i][1] if i >= 0 else None
    above = xs[i + 1][0] if i + 1 < len(xs) else None
    if below is None:
        return above
    if above is None or target - below <= above - target:
        return below
    return above


def subtract(pieces: Sequence[Interval], cuts: Sequence[Interval]) -> list[Interval]:
    """``IntervalSet.difference`` on plain sorted disjoint intervals: ``pieces`` minus the interiors of ``cuts``."""
    out: list[Interval] = []
    j0 = 0
    for c, e in pieces:
        while j0 < len(cuts) and cuts[j0][1] <= c:
            j0 += 1
        lo = c
        j = j0
        while j < len(cuts) and cuts[j][0] < e and lo <= e:
            a, b = cuts[j]
            if a < b:
                if a >= lo:
                    out.append((lo, a))
                lo = max(lo, b)
            j += 1
        if lo <= e:
            out.append((lo, e))
    return out


class IntervalSet:
    """A finite union of closed intervals [a, b], a <= b, kept sorted and disjoint.

    Single points [a, a] are allowed. Endpoints are in [m] wherever the set is a
    part of the ground. Instances are immutable and hashable.
    """

    __slots__ = ("_intervals",)

    def __init__(self, intervals: Iterable[tuple[float, float]] = ()) -> None:
        pieces: list[Interval] = []
        for a, b in intervals:
            a, b = float(a), float(b)
            if math.isnan(a) or math.isnan(b):
                raise ParameterError("intervals", f"interval endpoints must not be NaN, got [{a}, {b}]")
            if a <= b:
                pieces.append((a, b))
        pieces.sort()
        self._intervals: tuple[Interval, ...] = merge_sorted(pieces)

    @classmethod
    def _normalised(cls, intervals: tuple[Interval, ...]) -> IntervalSet:
        """Wrap intervals that are already sorted, disjoint and non-empty (no checks)."""
        new = cls.__new__(cls)
        new._intervals = intervals
        return new

    @classmethod
    def of(cls, a: float, b: float) -> IntervalSet:
        """The set holding the single interval [a, b] (empty if a > b)."""
        a, b = float(a), float(b)
        if math.isnan(a) or math.isnan(b):
            raise ParameterError("intervals", f"interval endpoints must not be NaN, got [{a}, {b}]")
        return cls._normalised(((a, b),) if a <= b else ())

    @property
    def intervals(self) -> tuple[Interval, ...]:
        """The sorted, disjoint intervals ``((a, b), ...)``."""
        return self._intervals

    def _last_from(self, x: float) -> int:
        """Index of the last interval starting at or before x (-1 if none), in O(log n): (a, b) <= (x, inf)
        exactly when a <= x."""
        return bisect_right(self._intervals, (x, math.inf)) - 1

    def window(self, lo: float, hi: float) -> IntervalSet:
        """The intervals that reach into [lo, hi] [m], whole, in O(log n): an intersection with a set that
        lies inside [lo, hi] gives the same on them as on the whole set."""
        xs = self._intervals
        i = max(self._last_from(lo), 0)
        if i < len(xs) and xs[i][1] < lo:
            i += 1
        j = self._last_from(hi) + 1
        return self if i == 0 and j == len(xs) else IntervalSet._normalised(xs[i:j])

    def __iter__(self) -> Iterator[Interval]:
        return iter(self._intervals)

    def __len__(self) -> int:
        return len(self._intervals)

    def __bool__(self) -> bool:
        return bool(self._intervals)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, IntervalSet):
            return NotImplemented
        return self._intervals == other._intervals

    def __hash__(self) -> int:
        return hash(self._intervals)

    def __repr__(self) -> str:
        body = ", ".join(f"[{a:g}, {b:g}]" for a, b in self._intervals)
        return f"IntervalSet({{{body}}})"

    def union(self, other: IntervalSet) -> IntervalSet:
        """Points in either set."""
        return IntervalSet._normalised(merge_sorted(sorted(self._intervals + other._intervals)))

    def intersection(self, other: IntervalSet) -> IntervalSet:
        """Points in both sets: the "product" of §6.3. Touching ends give a single point.

        A set many times longer than the other is first cut to the other's span (``window``): M with a
        step's window costs O(log n), not O(n), as the walk goes on.
        """
        xs, ys = self._intervals, other._intervals
        if xs and ys:
            if len(xs) > 8 * len(ys):
                xs = self.window(ys[0][0], ys[-1][1])._intervals
            elif len(ys) > 8 * len(xs):
                ys = other.window(xs[0][0], xs[-1][1])._intervals
        return IntervalSet._normalised(intersect(xs, ys))

    def difference(self, other: IntervalSet) -> IntervalSet:
        """This set minus the *interiors* of ``other``'s intervals; the result stays closed.

        Removing [a, b] from [c, e] leaves [c, a] and [b, e] (where they lie in
        [c, e]), so the ends a and b remain: the landing-inhibited area of eq (12),
        ``x_p - d < x < x_p + d``, is open. Removing a single point removes nothing.
        """
        return IntervalSet._normalised(tuple(subtract(self._intervals, other._intervals)))

    __or__ = union
    __and__ = intersection
    __sub__ = difference

    def minkowski(self, lo: float, hi: float) -> IntervalSet:
        """The Minkowski sum ``{x + s : x in self, lo <= s <= hi}``; lo and hi may be negative."""
        if not lo <= hi:
            raise ParameterError("minkowski", f"needs lo <= hi, got lo={lo}, hi={hi}")
        return IntervalSet._normalised(merge_sorted([(a + lo, b + hi) for a, b in self._intervals]))

    def reachable(self, s_min: float, s_max: float, backward: bool = False) -> IntervalSet:
        """The reachable area of §6.3: every foothold one step of length in [s_min, s_max] [m] away.

        Forward it is ``self + [s_min, s_max]``, backward ``self + [-s_max, -s_min]``.
        """
        if not s_min <= s_max:
            raise ParameterError("reachable", f"needs s_min <= s_max, got s_min={s_min}, s_max={s_max}")
        if backward:
            return self.minkowski(-s_max, -s_min)
        return self.minkowski(s_min, s_max)

    def erode(self, r: float) -> IntervalSet:
        """Shrink each [a, b] to [a + r, b - r] [m], dropping those that vanish (r < 0 grows them)."""
        if r < 0:
            return self.minkowski(r, -r)
        shrunk = tuple((a + r, b - r) for a, b in self._intervals if a + r <= b - r)
        return IntervalSet._normalised(shrunk)

    def closest(self, target: float) -> float | None:
        """The point of the set closest to ``target`` (the lower one on a tie); None if empty."""
        return closest_point(self._intervals, target)

    def contains(self, x: float) -> bool:
        """True if x lies in one of the intervals (ends included)."""
        i = self._last_from(x)
        return i >= 0 and x <= self._intervals[i][1]

    __contains__ = contains

    def total_length(self) -> float:
        """The summed length of the intervals [m]."""
        return sum(b - a for a, b in self._intervals)

    def to_list(self) -> list[list[float]]:
        """The intervals as JSON-ready ``[[a, b], ...]`` lists."""
        return [[a, b] for a, b in self._intervals]
