"""The hole rule (§5.1): which holes in the echoes are ground the sole spans, from the dropout rate measured."""

from __future__ import annotations

import math
import statistics
from bisect import bisect_left, bisect_right
from typing import TYPE_CHECKING

from .noise_gauge import WIDE_HALF

if TYPE_CHECKING:
    from .ground_map import GroundMap

SURE_GAP = 0.01  # [m] a hole in the echoes this narrow is always ground (the sampling, a crack an eighth of the sole)
DROPOUT_CHANCE = 1e-5  # [-] a longer hole is lost readings only if the dropout rate makes its run this likely
SIDE_WINDOW = 0.05  # [m] how far behind a re-bridged gap its heights are taken (``_sides_differ``)


class HoleRule:
    """Which holes in the echoes (§5.1: readings that gave no echo) are ground the sole spans.

    A hole up to ``SURE_GAP`` wide is always ground (the old rule: the
    readings' spacing, a crack an eighth of the sole). A wider one, up to
    ``max_gap`` [m], is ground only if the run of lost readings in it is
    plausible as dropouts: the robot estimates its dropout rate q from the
    readings lost in the holes it bridged, and bridges a run of k lost
    readings if q**k >= ``DROPOUT_CHANCE``. A ditch too narrow to tell from
    a dropout run is narrower than max_gap plus the beam, which the sole
    spans (referee.LANDING_GAP). With no dropouts q is 0 and every hole over
    ``SURE_GAP`` stays unscanned: a ditch of 2 cm is never bridged by a
    robot whose sensor does not drop readings.
    """

    __slots__ = ("max_gap", "sure", "readings", "lost", "run", "open")

    def __init__(self, max_gap: float) -> None:
        self.max_gap = max_gap  # [m]
        self.sure = min(SURE_GAP, max_gap)  # [m] the widest hole an echo right after another always bridges
        # (``echo`` True without lost readings)
        self.readings = 0  # [-] every reading so far, echo or not
        self.lost = 0  # [-] readings lost in the holes bridged (up to SURE_GAP surely dropouts)
        self.run = 0  # [-] readings lost since the last echo
        self.open: list[tuple[float, float, int]] = []  # [m, m, -] holes not bridged: (x_lo, x_hi, readings lost)

    def no_echo(self) -> None:
        self.no_echoes(1)

    def no_echoes(self, n: int) -> None:
        """n readings in a row lost (``no_echo`` n times)."""
        self.readings += n
        self.run += n

    def echo(self, x: float, last: float) -> bool:
        """An echo at x [m] after the last one at ``last`` [m]: True if the ground between them counts as
        scanned; a hole left open with lost readings in it is kept (``open``) for ``rebridge``."""
        self.readings += 1
        run, self.run = self.run, 0
        gap = abs(x - last)
        if gap <= min(SURE_GAP, self.max_gap):
            self.lost += run
            return True
        if gap > self.max_gap or run == 0 or self.rate() ** run < DROPOUT_CHANCE:
            if run:
                self.open.append((min(x, last), max(x, last), run))
            return False
        self.lost += run  # judged dropouts too: only the short runs would bias it low
        return True

    def rebridge(self, lo: float, hi: float) -> bool:
        """True if the unscanned gap (lo, hi) [m], what re-scans left of a hole ``echo`` kept open, now
        counts as scanned: up to ``max_gap`` wide and plausible as dropouts at the rate measured now, with
        all the readings lost in the whole hole counted in it (some of them fell where a re-scan since
        found ground). A sensor that drops nothing (rate 0) never bridges it: a ditch stays a ditch.

        A pass over a hole wider than the bridge left it open; a re-scan from the far side (the stepping
        gait turning back) found ground in part of it, but the echoes either side of what was left were
        never consecutive, so it stayed open for good (15 mm holes cost M 10 cm; dropout 20 %).
        """
        if hi - lo > self.max_gap:
            return False
        for k, (a, b, run) in enumerate(self.open):
            if a <= lo and hi <= b:
                if self.rate() ** run < DROPOUT_CHANCE:
                    return False
                self.lost += run
                del self.open[k]
                return True
        return False

    def sure_echoes(self, n: int) -> float:
        """n echoes in a row, each within ``sure`` of the last and none lost before them: ``echo`` n times;
        returns the ``rate`` after them."""
        assert self.run == 0
        self.readings += n
        return self.lost / self.readings if self.readings else 0.0

    def rate(self) -> float:
        """The estimated share [-] of readings lost to dropouts."""
        return self.lost / self.readings if self.readings else 0.0


def rebridge(gm: GroundMap, a: float, b: float, fresh: tuple[bool, bool]) -> None:
    """After [a, b] [m] joined the scanned ground of the map ``gm``: bridge the gap it closed in on
    (``HoleRule.rebridge``), behind it if a was not scanned before (the interval's start moved), ahead
    of it if b was not and a later interval follows (a re-scan filling a hole from behind). A bridged
    gap whose sides' median heights differ by over half the judge's level is a proposed step, judged as
    any other.

    Runs of readings taken at once (``add_readings``) only extend the last interval at its end, so
    they never close in on a gap: batch and one by one agree."""
    lo, hi = gm._scanned.stretch(a)
    gaps: list[tuple[float | None, float | None]] = []
    if fresh[0] and lo == a:
        gaps.append((gm._scanned.end_before(lo), lo))
    if fresh[1] and hi != math.inf:
        gaps.append((hi, gm._scanned.start_after(hi)))
    for g0, g1 in gaps:
        if g0 is None or g1 is None or not gm._holes.rebridge(g0, g1):
            continue
        gm._scanned.add(g0, g1)
        gm._refresh(g0 - gm._r, g1 + gm._r)
        if _sides_differ(gm, g0, g1) and gm._steps.propose(g0, g1):
            gm._refresh(g0 - gm._r, g1 + gm._r)


def _sides_differ(gm: GroundMap, g0: float, g1: float) -> bool:
    """True if the medians of the ``WIDE_HALF`` heights [m] nearest either side of the gap (g0, g1) [m]
    (behind it, within ``SIDE_WINDOW``) differ by over half the step judge's level (it judges at that
    level: a step hides in the gap), or a side has none."""
    lo = g0 - SIDE_WINDOW
    xs, zs = gm._points.read(lo)  # holding every point from lo on
    i0, i, j = bisect_left(xs, lo), bisect_right(xs, g0), bisect_left(xs, g1)
    before, after = zs[max(i - WIDE_HALF, i0) : i], zs[j : j + WIDE_HALF]
    if not before or not after:
        return True
    return abs(statistics.median(after) - statistics.median(before)) > 0.5 * gm._steps.level
