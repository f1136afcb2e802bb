"""What the ground map's readers ask of it (§5): M, the scanned and inhibited ground, heights, counters.

``GroundMap`` takes readings in (``ground_map``); this mixin holds its read side, every answer built from
the map's state only when read (cached until that state changes).
"""

from __future__ import annotations

import math
from bisect import bisect_left, bisect_right
from collections.abc import Callable

from .hole_rule import SURE_GAP
from .intervals import IntervalSet
from .map_cover import PAD, Cover
from .map_equations import inhibited_band
from .map_points import SortedPoints
from .noise_gauge import WIDE_HALF
from .step_judge import StepJudge

HEIGHT_WINDOW = 0.012  # [m] half width of the neighbourhood height_at takes the median over (8 samples)


class MapReads:
    """The read side of ``GroundMap`` (its state is set by ``GroundMap.__init__``)."""

    d: float  # [m]
    max_gap: float  # [m]
    known: tuple[float, float, float]
    detections: list[tuple[float, float]]
    _r: float  # [m]
    _m: list[tuple[float, float]]
    _scanned: Cover
    _inhibited: Cover
    _steps: StepJudge
    _points: SortedPoints
    _cache: dict[str, tuple[int, IntervalSet]]

    @property
    def reach(self) -> float:
        """How far [m] from the newest reading M, the scanned and the inhibited ground may change."""
        wide = WIDE_HALF * max(self.max_gap, SURE_GAP)  # the wide window proposes this far behind the newest echo
        return self._steps.reach(self.max_gap) + wide + self._r + PAD

    @property
    def proposals(self) -> int:
        """How many steps eq (11) (or the wide window) has proposed so far [-]."""
        return self._steps.proposed

    @property
    def version(self) -> int:
        """A counter that grows whenever M (or the scanned or inhibited ground) may have changed."""
        return self._scanned.changes + self._inhibited.changes + self._steps.changes

    def profile_between(self, lo: float, hi: float) -> tuple[list[float], list[float]]:
        """The sensed points with lo <= x <= hi [m], sorted by x (equal x in the order they were sensed): (x, z)."""
        xs, zs = self._points.read(lo - PAD)
        i, j = bisect_left(xs, lo), bisect_right(xs, hi)
        return xs[i:j], zs[i:j]

    def landing_tail(self, lo: float) -> tuple[int, int, tuple[tuple[float, float], ...]]:
        """(number of intervals of M, index k of the first reaching x >= lo [m], M's intervals from k on)."""
        m = self._m
        k = 0 if lo == -math.inf else bisect_left(m, (lo,))  # the first starting at or after lo, or the one before
        if k > 0 and m[k - 1][1] >= lo:
            k -= 1
        return len(m), k, tuple(m[k:])

    def scanned_tail(self, lo: float) -> tuple[int, tuple[tuple[float, float], ...]]:
        """(index k of the first scanned interval reaching x >= lo [m], the scanned intervals from k on)."""
        return self._scanned.tail(lo)

    def _cached(self, name: str, changes: int, build: Callable[[], IntervalSet]) -> IntervalSet:
        hit = self._cache.get(name)
        if hit is None or hit[0] != changes:
            hit = (changes, build())
            self._cache[name] = hit
        return hit[1]

    def scanned(self) -> IntervalSet:
        """The ground the sensor has covered, plus the known starting tread [m]."""
        return self._cached("scanned", self._scanned.changes, self._scanned.to_set)

    def landing_area_map(self) -> IntervalSet:
        """M (§5.2): the scanned ground eroded by d + margin, minus the inhibited areas [m].

        Eroding keeps a foot wholly on seen ground: ditch edges, gaps wider
        than max_gap and the scan frontier are kept d + margin away like steps.
        Unscanned ground is never landable. Equal to
        ``scanned().erode(d + margin) - inhibited()``, maintained locally.
        """
        version = self._scanned.changes + self._inhibited.changes + self._steps.changes  # ``version``, inline
        hit = self._cache.get("landing")
        if hit is None or hit[0] != version:
            hit = self._cache["landing"] = (version, IntervalSet._normalised(tuple(self._m)))
        return hit[1]

    def relaxed_landing_area_map(self) -> IntervalSet:
        """M without the margin or unconfirmed steps: scanned ground eroded by d, minus eq (12) itself [m].

        Only for a last step when M leaves no foothold (built in full, O(n)).
        """
        bands = IntervalSet(inhibited_band(lo, hi, self.d) for lo, hi in self.detections)
        return self.scanned().erode(self.d) - bands

    def height_at(self, x: float) -> float | None:
        """The sensed height [m] at x [m], for dead reckoning of footholds (eqs 9-10); None if unscanned.

        The median of the profile within +-12 mm of x (M keeps d + margin from steps, so
        a foothold's window holds one tread); else the known tread's
        height if x lies on it; else the nearest sample within d.
        """
        if not self._scanned.contains(x):
            return None
        return self._points.height_near(x, HEIGHT_WINDOW, self.known, self.d)
