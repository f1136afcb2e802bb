"""The growing cover of scanned (or inhibited) ground and the local update of M (§5).

The landing-area map M changes only near where a sample falls, so the ground
map recomputes it on a short window and splices the result in (``splice``),
rather than rebuilding it on every sample.
"""

from __future__ import annotations

import math
from bisect import bisect_left, bisect_right
from collections.abc import Sequence
from typing import Any

from .intervals import Interval, IntervalSet

PAD = 1e-6  # [m] a local update of M reaches this much past the ground that changed


class Cover:
    """A growing union of closed intervals, as sorted disjoint lists of starts and ends.

    Adding to the interval touched last costs O(1), elsewhere O(log n) plus a
    list insertion: cheap enough to call on every 10 ms sample.
    """

    __slots__ = ("_a", "_b", "_last", "changes")

    def __init__(self) -> None:
        self._a: list[float] = []
        self._b: list[float] = []
        self._last = -1
        self.changes = 0

    def __deepcopy__(self, memo: dict[int, Any]) -> Cover:
        twin = Cover()
        memo[id(self)] = twin  # the step judge reads the same cover (``StepJudge.scanned``)
        twin._a, twin._b, twin._last, twin.changes = list(self._a), list(self._b), self._last, self.changes
        return twin

    def add(self, a: float, b: float) -> bool:
        """Add [a, b] (a <= b); True if the union grew."""
        starts, ends = self._a, self._b
        i = self._last
        if not (0 <= i < len(starts) and starts[i] <= a <= ends[i]):
            i = bisect_right(starts, a) - 1
        if i >= 0 and a <= ends[i]:
            if b <= ends[i]:
                self._last = i
                return False
            ends[i] = b
        else:
            i += 1
            starts.insert(i, a)
            ends.insert(i, b)
        while i + 1 < len(starts) and starts[i + 1] <= ends[i]:
            ends[i] = max(ends[i], ends[i + 1])
            del starts[i + 1], ends[i + 1]
        self._last = i
        self.changes += 1
        return True

    def columns(self) -> tuple[list[float], list[float]]:
        """(the starts, the ends) [m] of the intervals, sorted: the lists themselves (read, do not change)."""
        return self._a, self._b

    def contains(self, x: float) -> bool:
        """True if x lies in the union (O(log n))."""
        i = bisect_right(self._a, x) - 1
        return i >= 0 and x <= self._b[i]

    def overlapping(self, lo: float, hi: float) -> list[tuple[float, float]]:
        """The intervals that meet [lo, hi], in order (O(log n) plus their number)."""
        i, j = bisect_left(self._b, lo), bisect_right(self._a, hi)  # from the first ending at or after lo on
        return list(zip(self._a[i:j], self._b[i:j], strict=True))  # (to the last starting at or before hi)

    def meets(self, lo: float, hi: float) -> bool:
        """True if an interval of the union meets [lo, hi] (O(log n))."""
        i = bisect_left(self._b, lo)
        return i < len(self._a) and self._a[i] <= hi

    def tail(self, lo: float) -> tuple[int, tuple[tuple[float, float], ...]]:
        """(index k of the first interval reaching x >= lo, the intervals from k on), O(log n) plus their number."""
        k = 0 if lo == -math.inf else bisect_left(self._b, lo)
        return k, tuple(zip(self._a[k:], self._b[k:], strict=True))

    def stretch(self, x: float) -> tuple[float, float]:
        """The interval [m] holding x, its end +inf if it is the last (the scan goes on there); else (x, x)."""
        i = bisect_right(self._a, x) - 1
        if i < 0 or x > self._b[i]:
            return (x, x)
        return (self._a[i], self._b[i] if i + 1 < len(self._a) else math.inf)

    def end_before(self, x: float) -> float | None:
        """The end [m] of the last interval ending before x, or None."""
        i = bisect_left(self._b, x) - 1
        return self._b[i] if i >= 0 else None

    def start_after(self, x: float) -> float | None:
        """The start [m] of the first interval starting after x, or None."""
        i = bisect_right(self._a, x)
        return self._a[i] if i < len(self._a) else None

    def covers(self, lo: float, hi: float) -> bool:
        """True if one interval of the union holds all of [lo, hi]."""
        i = bisect_right(self._a, lo) - 1
        return i >= 0 and hi <= self._b[i]

    def split(self, x: float) -> tuple[tuple[Interval, ...], list[Interval]]:
        """(the intervals ending before x, the rest), in order; the first part made in C (O(n) without a loop)."""
        k = bisect_left(self._b, x)
        return tuple(zip(self._a[:k], self._b[:k], strict=True)), list(zip(self._a[k:], self._b[k:], strict=True))

    def last(self) -> Interval | None:
        """The last interval of the union (the largest x), or None if empty."""
        return (self._a[-1], self._b[-1]) if self._a else None

    def to_set(self) -> IntervalSet:
        """The union as an ``IntervalSet`` (already sorted, disjoint and apart: wrapped as it is, O(n) in C)."""
        return IntervalSet._normalised(tuple(zip(self._a, self._b, strict=True)))


def splice(m: list[Interval], lo: float, hi: float, fresh: Sequence[Interval]) -> bool:
    """Replace the part of the sorted disjoint intervals ``m`` on [lo, hi] [m] by ``fresh`` (inside [lo, hi]).

    ``m`` must not change at lo and hi themselves: the pieces cut there join again. True if ``m`` changed.
    """
    i = bisect_left(m, (lo,))  # the first interval starting at or after lo, or the one before if it reaches lo
    if i > 0 and m[i - 1][1] >= lo:
        i -= 1
    j = bisect_right(m, (hi, math.inf))  # the first starting after hi (tuples compare in C: no key calls)
    pieces = list(fresh)
    if i < j:
        if m[i][0] < lo:
            pieces.insert(0, (m[i][0], lo))
        if m[j - 1][1] > hi:
            pieces.append((hi, m[j - 1][1]))
    merged: list[Interval] = []
    for a, b in pieces:
        if merged and a <= merged[-1][1]:
            if b > merged[-1][1]:
                merged[-1] = (merged[-1][0], b)
        else:
            merged.append((a, b))
    if m[i:j] == merged:
        return False
    m[i:j] = merged
    return True
