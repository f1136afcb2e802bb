"""The noise gauge (§5, eq 11; issue 12 item 5): the range noise the robot measures on its own profile,
and the levels at which eq (11) and the wide window propose steps under it."""

from __future__ import annotations

import math
import statistics

PROPOSE_LEVEL = 0.5  # [-] eq (11) proposes a step once |dy| exceeds this share of its threshold
NOISE_SAMPLES = 256  # [-] height differences of consecutive echoes the noise gauge keeps
NOISE_EVERY = 32  # [-] the gauge re-estimates the noise after this many new differences
PROPOSE_SIGMAS = 3.0  # [-] eq (11) proposes only above this many of its own standard deviations
WIDE_HALF = 6  # [-] heights a side of the wide window that proposes steps once noise is measured
WIDE_SIGMAS = 2.5  # [-] the wide window proposes above this many of its standard deviations


class NoiseGauge:
    """The range noise the robot measures on its own profile (issue 12 item 5).

    The height differences of consecutive echoes are noise on a tread (their
    spread is sigma * sqrt 2) and a step now and then; their median absolute
    value, over the last ``NOISE_SAMPLES``, gives a robust sigma that steps
    hardly move. Without noise it is 0 (treads are flat), so thresholds tied to
    it stay at their noise-free values.
    """

    __slots__ = ("_diffs", "_new", "_sigma", "_cut", "_over", "floor")

    def __init__(self, floor: float | None = None) -> None:
        self._diffs: list[float] = []  # [m] |differences|: the last re-estimate's NOISE_SAMPLES, then the newer
        self._new = 0  # [-] differences since the last re-estimate
        self._sigma: float | None = 0.0  # [m] sigma; None: re-estimated, its median not taken yet (``sigma``)
        self._cut = math.inf if floor is None else _quiet_cut(floor)  # [m] see ``quiet``
        self._over = 0  # [-] kept differences over ``_cut``
        self.floor = floor  # [m] the eq (11) level ``quiet`` is asked about (PROPOSE_LEVEL of its threshold)

    @property
    def sigma(self) -> float:
        """[m] the estimated standard deviation of one height, as of the last re-estimate (0 before the first):
        the median taken when first read, on the differences the re-estimate had (nobody reads most)."""
        if self._sigma is None:
            end = len(self._diffs) - self._new
            window = self._diffs[max(end - NOISE_SAMPLES, 0) : end]
            self._sigma = statistics.median(window) / (0.6745 * math.sqrt(2.0))
        return self._sigma

    def add(self, diff: float) -> None:
        """One height difference [m] of two consecutive echoes."""
        kept, v = self._diffs, abs(diff)
        kept.append(v)
        if v > self._cut:
            self._over += 1
        self._new += 1
        if self._new >= NOISE_EVERY:
            self._new, self._sigma = 0, None
        drop = len(kept) - NOISE_SAMPLES - self._new
        if drop > 0:
            self._drop(drop)

    def room(self) -> int:
        """How many differences ``add`` takes before the one that re-estimates sigma [-]."""
        return NOISE_EVERY - 1 - self._new

    def add_many(self, diffs: list[float]) -> None:
        """``add`` for each difference [m], at once (re-estimating sigma after the same ones)."""
        kept, cut = self._diffs, self._cut
        fresh = list(map(abs, diffs))
        kept.extend(fresh)
        if cut != math.inf:
            self._over += len([v for v in fresh if v > cut])
        total = self._new + len(diffs)
        if total >= NOISE_EVERY:  # one re-estimate or more: the last one's differences are what sigma reads
            self._new, self._sigma = total % NOISE_EVERY, None
        else:
            self._new = total
        drop = len(kept) - NOISE_SAMPLES - self._new
        if drop > 0:
            self._drop(drop)

    def _drop(self, n: int) -> None:
        """Forget the n oldest differences (older than the last re-estimate's window)."""
        kept, cut = self._diffs, self._cut
        if cut != math.inf:
            self._over -= len([v for v in kept[:n] if v > cut])
        del kept[:n]

    def quiet(self, floor: float) -> bool:
        """True if ``propose_level(floor)`` is ``floor`` (the noise does not raise eq 11's level), from how
        many differences the re-estimate's median lies over when the gauge was made for this floor
        (``NoiseGauge(floor)``): the median itself only when that count cannot tell."""
        if self._sigma is None and floor == self.floor:
            end = len(self._diffs) - self._new
            n = min(end, NOISE_SAMPLES)
            over = self._over - len([v for v in self._diffs[end:] if v > self._cut])
            if over <= n - 1 - n // 2:  # the middle value(s) at or under the cut: sigma raises nothing
                return True
            if over >= n - n // 2 + (1 - n % 2):  # the middle value(s) over it
                return False
        return not self.propose_level(floor) > floor

    def peek(self, diffs: list[float]) -> NoiseGauge:
        """A copy of this gauge after ``add_many(diffs)``; this one is left as it is."""
        twin = NoiseGauge.__new__(NoiseGauge)
        twin._diffs, twin._new, twin._sigma = list(self._diffs), self._new, self._sigma
        twin._cut, twin._over, twin.floor = self._cut, self._over, self.floor
        twin.add_many(diffs)
        return twin

    def propose_level(self, floor: float) -> float:
        """The |dy| [m] above which eq (11) proposes: ``floor``, or 3 sigma of dy (sigma / 2) if larger."""
        return max(floor, PROPOSE_SIGMAS * 0.5 * self.sigma)

    def jump_level(self, floor: float) -> float:
        """The jump [m] between two consecutive echoes above which a chain too short for eq (11) proposes a
        step: ``floor``, or 3 standard deviations of the difference of two heights (sigma * sqrt 2) if
        larger. At twice eq 11's threshold alone (4 mm), 2 mm noise made a chain restarting after a hole
        propose on 16 % of its first differences, a band next to every sixth ditch edge that its few
        heights there could never judge; a real step so close to a hole lies where M already keeps
        d + margin from the hole's edge."""
        return max(floor, PROPOSE_SIGMAS * math.sqrt(2.0) * self.sigma)

    def wide_level(self) -> float:
        """The difference [m] of the wide window's two means above which it proposes (2.5 of its sigmas)."""
        return WIDE_SIGMAS * self.sigma * math.sqrt(2.0 / WIDE_HALF)


def _quiet_cut(floor: float) -> float:
    """The largest median [m] of the differences whose sigma leaves ``propose_level(floor)`` at ``floor``
    (the arithmetic of ``sigma`` and ``propose_level``, which only grows with the median)."""

    def raises(median: float) -> bool:
        return PROPOSE_SIGMAS * 0.5 * (median / (0.6745 * math.sqrt(2.0))) > floor

    m = floor / (PROPOSE_SIGMAS * 0.5) * (0.6745 * math.sqrt(2.0))
    while raises(m):
        m = math.nextafter(m, -math.inf)
    while not raises(math.nextafter(m, math.inf)):
        m = math.nextafter(m, math.inf)
    return m
