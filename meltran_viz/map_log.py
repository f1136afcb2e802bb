"""The map log (§5.2): a ``MapSnapshot`` of M whenever it changed visibly, each sharing what did not
change with the one before it (a run's snapshots are deltas of the frontier, ``log.Frontier``, kept in the
log as one record for the run until they are read, ``log.MapSnapshots``)."""

from __future__ import annotations

import bisect
import copy
from typing import Any

import numpy as np

from . import native
from .ground_map import GroundMap, Run
from .log import Frontier, Interval, MapSnapshot, WalkLog

SNAPSHOT_RESOLUTION = 0.002  # [m] the log keeps a new M when an end moved farther than this
_REACH = 0.15  # [m] how far from a reading the maps can change (a chain gap, eq 12's d, margins, erosion)
_K = native.load("maps")  # ``MapLog.run``'s loop in C (meltran_viz/_c/maps.c), or None


class MapLog:
    """Appends a ``MapSnapshot`` whenever M changed visibly (new or lost intervals, new inhibited areas, or
    an end moved more than ``SNAPSHOT_RESOLUTION``), comparing only near the readings since the last one.

    ``exact=True`` compares the whole map every time (the reference the tests use).
    """

    def __init__(self, log: WalkLog, ground: GroundMap, exact: bool = False) -> None:
        self.log, self.ground, self.exact = log, ground, exact
        self._version = -1
        self._lo, self._hi = np.inf, -np.inf  # [m] x range of the readings since the last snapshot
        self._last_inhibited: tuple[Interval, ...] = ()  # the inhibited areas of the last snapshot
        self._seen: tuple[int, tuple[Interval, ...]] = (-1, ())  # (M's changes, inhibited areas) at the last look
        self._reach: float | None = None  # [m] how far from a reading the maps can change (from the map, once)
        self._prep: tuple[Any, ...] = ()  # what ``can_run`` found for ``run``
        # (frontier, M's end logged last, M's end, the map's version, snapshots) after the last run that moved
        # M's end: the next run follows on with the same frontier while nothing else changed (``can_run``)
        self._follow: tuple[Frontier, float, float, int, int] | None = None

    def __deepcopy__(self, memo: dict[int, Any]) -> MapLog:
        twin = copy.copy(self)
        twin.log, twin.ground = copy.deepcopy(self.log, memo), copy.deepcopy(self.ground, memo)
        return twin  # _last_inhibited is a tuple: shared

    def reading(self, t: float, x: float | None) -> None:
        """After a reading at x [m] (None: no echo): log M if it changed."""
        if x is not None:
            if x < self._lo:
                self._lo = x
            if x > self._hi:
                self._hi = x
        ground = self.ground
        if ground.version != self._version:
            self._version = ground.version
            changes = getattr(ground, "landing_changes", None)  # (a map that does not count them: its version)
            seen = (ground.version if changes is None else changes, ground.inhibited().intervals)
            if self.exact or seen[0] != self._seen[0] or seen[1] is not self._seen[1]:
                self._seen = seen  # M or the inhibited areas changed since the last look: compare with the snapshot
                self._snapshot(t)

    def can_run(self, lo: float, moves: bool) -> bool:
        """Whether a run of readings down to x = lo [m] (``GroundMap.add_readings``) can be logged at once.

        Not in ``exact`` mode, nor before the first snapshot. If M's end moves with the run, M must have
        the intervals (by their starts) of the last snapshot near the readings: then the run changes only
        that end, and a snapshot is due where it moved more than ``SNAPSHOT_RESOLUTION`` from the last.
        """
        maps, m, follow = self.log.maps, self.ground, self._follow
        if moves and follow is not None and follow[3] == m.version and follow[4] == len(maps):
            self._prep = follow  # nothing changed since the last run but its end: its frontier goes on
            return True  # (a run was logged: not exact, maps not empty)
        if self.exact or not maps:
            return False
        if not moves:
            return True
        base = maps[-1]
        if self._reach is None:
            self._reach = max(_REACH, getattr(m, "reach", 0.0))
        near = min(self._lo, lo) - self._reach
        n_land, k_land, land = m.landing_tail(near)
        before = base.parts[0].after(k_land)
        inhibited = m.inhibited().intervals
        if not land or n_land != len(base.parts[0]) or len(inhibited) != len(self._last_inhibited):
            return False
        if any(a0 != a1 for (a0, _), (a1, _) in zip(before, land, strict=True)):
            return False  # an interval starts elsewhere: its height is looked up when logged
        k_inh = _first_near(inhibited, near)
        self._prep = (base, near, k_land, land, before[-1][1], base.parts[1].then(k_inh, inhibited[k_inh:]))
        return True

    def run(self, run: Run) -> None:
        """After readings taken at once: the snapshots the one-by-one ``reading`` would have logged."""
        ground, gap = self.ground, run.land_gap
        last = -1  # the run's reading of the last snapshot
        self._follow, follow = None, self._follow
        if gap is not None:
            if self._prep is follow and follow is not None:
                frontier, logged, prev = follow[:3]
            else:
                base, near, k_land, land, logged, inhibited = self._prep
                k_scan, scanned = ground.scanned_tail(near)
                frontier = Frontier(
                    base, k_land, land[:-1], land[-1][0], k_scan, scanned[:-1], scanned[-1][0], inhibited
                )
                prev = land[-1][1]
            due = _K.snapshots_due if _K is not None and run.scan_end.__class__ is list else snapshots_due
            picked, prev, logged, last = due(run.scan_end, gap, prev, logged, SNAPSHOT_RESOLUTION)
            maps, inhibited, version = self.log.maps, ground.inhibited().intervals, ground.version
            maps.extend_run(frontier, run.t, run.scan_end, gap, picked)  # made when read
            if last >= 0:
                self._last_inhibited = inhibited
                self._lo, self._hi = np.inf, -np.inf
            self._seen = (ground.landing_changes, inhibited)
            self._follow = (frontier, logged, prev, version, len(maps))
            self._version = version
        else:
            self._version = ground.version
        xs = run.x[last + 1 :]
        if xs:
            both = _K.min_max(xs) if _K is not None and xs.__class__ is list else None  # (min and max in C: maps.c)
            lo, hi = (min(xs), max(xs)) if both is None else both
            self._lo, self._hi = min(self._lo, lo), max(self._hi, hi)

    def _snapshot(self, t: float) -> None:
        """Log M if it changed visibly near the readings since the last snapshot (only that part is read)."""
        m, maps = self.ground, self.log.maps
        inhibited = m.inhibited().intervals
        if self._reach is None:  # GroundMap.reach (constant for a map), where the map says how far it changes
            self._reach = max(_REACH, getattr(m, "reach", 0.0))
        lo = -np.inf if self.exact or not maps else self._lo - self._reach  # (the first: all of it, with heights)
        n_land, k_land, land = m.landing_tail(lo)
        k_inh = _first_near(inhibited, lo)
        last = maps[-1].parts if maps else None
        last_inh = self._last_inhibited
        before = last[0].after(k_land) if last is not None else ()
        same_count = last is not None and n_land == len(last[0]) and len(inhibited) == len(last_inh)
        if same_count and (inhibited is last_inh or inhibited[k_inh:] == last_inh[k_inh:]):
            moved = 0.0
            for (a0, b0), (a1, b1) in zip(before, land, strict=True):
                moved = max(moved, abs(a0 - a1), abs(b0 - b1))
            if moved <= SNAPSHOT_RESOLUTION:
                return
        known = dict(zip((a for a, _ in before), last[3].after(k_land) if last is not None else (), strict=False))
        fresh = tuple(known[a] if a in known else (m.height_at(0.5 * (a + b)) or 0.0) for a, b in land)
        if last is None:
            snapshot = MapSnapshot(t, land if k_land == 0 else m.landing_tail(-np.inf)[2], inhibited,
                                   m.scanned_tail(-np.inf)[1], fresh)  # fmt: skip
        else:
            k_scan, scanned = m.scanned_tail(lo)
            parts = (
                last[0].then(k_land, land),
                last[1].then(k_inh, inhibited[k_inh:]),
                last[2].then(k_scan, scanned),
                last[3].then(k_land, fresh),
            )
            snapshot = MapSnapshot(t, parts=parts)
        maps.append(snapshot)
        self._last_inhibited = inhibited
        self._lo, self._hi = np.inf, -np.inf


def snapshots_due(
    scan_end: list[float], gap: float, prev: float, logged: float, resolution: float
) -> tuple[list[int], float, float, int]:
    """(the readings of a run after which a snapshot is due, M's end after the run, the end logged last, the last
    of those readings or -1) [m]: M's end after reading i is ``scan_end[i] - gap``; where it moved from ``prev``
    and lies more than ``resolution`` from the end ``logged`` last, a snapshot is due (``MapLog.run``; in C:
    ``maps.c``'s ``snapshots_due``)."""
    picked: list[int] = []
    keep, last = picked.append, -1
    for i, e in enumerate(scan_end):
        c = e - gap  # M's end after reading i
        if c != prev:  # M's end moved: compared with the last snapshot, as ``_snapshot`` does
            prev = c
            if abs(c - logged) > resolution:
                keep(i)
                logged, last = c, i
    return picked, prev, logged, last


def _first_near(intervals: tuple[Interval, ...], lo: float) -> int:
    """Index of the first interval reaching x >= lo [m] (all before it lie wholly left of lo)."""
    if lo == -np.inf:
        return 0
    i = bisect.bisect_left(intervals, (lo,))  # the first interval starting at or after lo
    return i - 1 if i > 0 and intervals[i - 1][1] >= lo else i
