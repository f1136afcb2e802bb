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

    __slots__ = ("_diffs", "_new", "sigma")

    def __init__(self) -> None:
        self._diffs: list[float] = []
        self._new = 0
        self.sigma = 0.0  # [m] the estimated standard deviation of one height

    def add(self, diff: float) -> None:
        """One height difference [m] of two consecutive echoes."""
        self._diffs.append(abs(diff))
        if len(self._diffs) > NOISE_SAMPLES:
            del self._diffs[0]
        self._new += 1
        if self._new >= NOISE_EVERY:
            self._new = 0
            self.sigma = statistics.median(self._diffs) / (0.6745 * math.sqrt(2.0))

    def room(self) -> int:
        """How many differences ``add`` takes before the one that re-estimates sigma [-]."""
        return NOISE_EVERY - 1 - self._new

    def add_many(self, diffs: list[float]) -> None:
        """``add`` for each difference [m], at once (re-estimating sigma after the same ones)."""
        kept, i = self._diffs, 0
        while i < len(diffs):
            take = min(len(diffs) - i, NOISE_EVERY - self._new)
            kept.extend([abs(d) for d in diffs[i : i + take]])
            if len(kept) > NOISE_SAMPLES:
                del kept[: len(kept) - NOISE_SAMPLES]
            self._new += take
            i += take
            if self._new >= NOISE_EVERY:
                self._new = 0
                self.sigma = statistics.median(kept) / (0.6745 * math.sqrt(2.0))

    def peek(self, diffs: list[float]) -> NoiseGauge:
        """A copy of this gauge after ``add_many(diffs)``; this one is left as it is."""
        twin = NoiseGauge()
        twin._diffs, twin._new, twin.sigma = list(self._diffs), self._new, self.sigma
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
