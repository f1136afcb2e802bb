"""The noise gauge (§5, eq 11; issue 12 item 5): the range noise the robot measures on its own profile,
and the levels at which eq (11) and the wide window propose steps under it."""

from __future__ import annotations

import math
import statistics

from . import native

PROPOSE_LEVEL = 0.5  # [-] eq (11) proposes a step once |dy| exceeds this share of its threshold
NOISE_SAMPLES = 256  # [-] height differences of consecutive echoes the noise gauge keeps
NOISE_EVERY = 32  # [-] the gauge re-estimates the noise after this many new differences
PROPOSE_SIGMAS = 3.0  # [-] eq (11) proposes only above this many of its own standard deviations
WIDE_HALF = 6  # [-] heights a side of the wide window that proposes steps once noise is measured
WIDE_SIGMAS = 2.5  # [-] the wide window proposes above this many of its standard deviations
_K = native.load("maps")  # ``add_many`` and ``peek`` in C (meltran_viz/_c/maps.c), or None


class NoiseGauge:
    """The range noise the robot measures on its own profile (issue 12 item 5).

    The height differences of consecutive echoes are noise on a tread (their
    spread is sigma * sqrt 2) and a step now and then; their median absolute
    value, over the last ``NOISE_SAMPLES``, gives a robust sigma that steps
    hardly move. Without noise it is 0 (treads are flat), so thresholds tied to
    it stay at their noise-free values.
    """

    __slots__ = ("_diffs", "_new", "_sigma", "_lazy", "_cut", "_over", "_over_new", "floor")

    def __init__(self, floor: float | None = None) -> None:
        self._diffs: list[float] = []  # [m] |differences|: the last re-estimate's NOISE_SAMPLES, then the newer
        self._new = 0  # [-] differences since the last re-estimate
        self._sigma: float | None = 0.0  # [m] sigma; None: re-estimated, its median not taken yet (``sigma``)
        self._lazy: LazySigma | None = None  # the re-estimate's sigma handed out before it was read (``later``)
        self._cut = math.inf if floor is None else _quiet_cut(floor)  # [m] see ``quiet``
        self._over = 0  # [-] kept differences over ``_cut``
        self._over_new = 0  # [-] those of them among the ``_new`` newest (after the last re-estimate's window)
        self.floor = floor  # [m] the eq (11) level ``quiet`` is asked about (PROPOSE_LEVEL of its threshold)

    @property
    def sigma(self) -> float:
        """[m] the estimated standard deviation of one height, as of the last re-estimate (0 before the first):
        the median taken when first read, on the differences the re-estimate had (nobody reads most)."""
        if self._sigma is None:
            lazy = self._lazy
            self._sigma = lazy.value() if lazy is not None else _sigma_of(self._window())
        return self._sigma

    def later(self) -> float | LazySigma:
        """``sigma`` as of now, its median taken only if it is read (``LazySigma``; the step judge's)."""
        if self._sigma is not None:
            return self._sigma
        if self._lazy is None:
            end = len(self._diffs) - self._new
            n, over = min(end, NOISE_SAMPLES), self._over - self._over_new  # (over the cut, in the window)
            bound = self._cut / (0.6745 * math.sqrt(2.0)) if over <= n - 1 - n // 2 else math.inf  # as ``quiet``
            self._lazy = LazySigma(self._window(), bound)
        return self._lazy

    def _window(self) -> list[float]:
        """The |differences| [m] the last re-estimate had (a copy)."""
        end = len(self._diffs) - self._new
        return self._diffs[max(end - NOISE_SAMPLES, 0) : end]

    def add(self, diff: float) -> None:
        """One height difference [m] of two consecutive echoes."""
        kept, v = self._diffs, abs(diff)
        kept.append(v)
        if v > self._cut:
            self._over += 1
            self._over_new += 1
        self._new += 1
        if self._new >= NOISE_EVERY:
            self._new, self._sigma, self._lazy, self._over_new = 0, None, None, 0
        drop = len(kept) - NOISE_SAMPLES - self._new
        if drop > 0:
            self._drop(drop)

    def room(self) -> int:
        """How many differences ``add`` takes before the one that re-estimates sigma [-]."""
        return NOISE_EVERY - 1 - self._new

    def add_many(self, diffs: list[float]) -> None:
        """``add`` for each difference [m], at once (re-estimating sigma after the same ones)."""
        if _K is not None and diffs.__class__ is list and self._took(diffs, self):
            return
        self._take(list(map(abs, diffs)), self)

    def _took(self, diffs: list[float], into: NoiseGauge) -> bool:
        """``_take`` of the |diffs| [m] into ``into`` in C (``maps.c``'s ``noise_take``); False where the kernel
        leaves it to ``_take`` (a value that is not a float), nothing changed."""
        assert _K is not None
        out = _K.noise_take(
            self._diffs, diffs, self._cut, self._new, self._over, self._over_new, NOISE_EVERY, NOISE_SAMPLES,
            into is self,
        )  # fmt: skip
        if out is None:
            return False
        into._diffs, into._new, reset, into._over, into._over_new = out
        if reset:
            into._sigma, into._lazy = None, None
        elif into is not self:
            into._sigma, into._lazy = self._sigma, self._lazy
        return True

    def _take(self, fresh: list[float], into: NoiseGauge) -> None:
        """Set ``into`` (this gauge, or its copy ``peek`` makes) to this gauge after the |differences| ``fresh``
        [m]: as many ``add`` calls would leave it; the count over the cut in C (``float.__lt__``)."""
        kept, cut = self._diffs, self._cut
        counts = cut != math.inf
        over = sum(map(cut.__lt__, fresh)) if counts else 0  # (v > cut)
        total = self._new + len(fresh)
        if total >= NOISE_EVERY:  # one re-estimate or more: the last one's differences are what sigma reads
            new, sigma, lazy = total % NOISE_EVERY, None, None
            over_new = sum(map(cut.__lt__, fresh[len(fresh) - new :])) if over else 0  # (new < len(fresh) here)
        else:
            new, sigma, lazy, over_new = total, self._sigma, self._lazy, self._over_new + over
        drop = len(kept) + len(fresh) - NOISE_SAMPLES - new  # the oldest, past the last re-estimate's window
        if drop > 0 and counts:
            over -= sum(map(cut.__lt__, kept[:drop] if drop <= len(kept) else kept + fresh[: drop - len(kept)]))
        if into is self:
            kept.extend(fresh)
            if drop > 0:
                del kept[:drop]
        else:
            into._diffs = (kept + fresh)[drop:] if drop > len(kept) else kept[max(drop, 0) :] + fresh
        into._new, into._sigma, into._lazy = new, sigma, lazy
        into._over, into._over_new = self._over + over, over_new

    def _drop(self, n: int) -> None:
        """Forget the n oldest differences (older than the last re-estimate's window)."""
        kept, cut = self._diffs, self._cut
        if cut != math.inf:
            self._over -= sum(map(cut.__lt__, kept[:n]))
        del kept[:n]

    def quiet(self, floor: float) -> bool:
        """True if ``propose_level(floor)`` is ``floor`` (the noise does not raise eq 11's level), from how
        many differences the re-estimate's median lies over when the gauge was made for this floor
        (``NoiseGauge(floor)``): the median itself only when that count cannot tell."""
        if self._sigma is None and floor == self.floor:
            end = len(self._diffs) - self._new
            n = min(end, NOISE_SAMPLES)
            over = self._over - self._over_new
            if over <= n - 1 - n // 2:  # the middle value(s) at or under the cut: sigma raises nothing
                return True
            if over >= n - n // 2 + (1 - n % 2):  # the middle value(s) over it
                return False
        return not self.propose_level(floor) > floor

    def peek(self, diffs: list[float]) -> NoiseGauge:
        """A copy of this gauge after ``add_many(diffs)``; this one is left as it is."""
        twin = NoiseGauge.__new__(NoiseGauge)
        twin._cut, twin.floor = self._cut, self.floor
        if _K is not None and diffs.__class__ is list and self._took(diffs, twin):
            return twin
        self._take(list(map(abs, diffs)), twin)  # (the differences copied once, as the twin keeps them)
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


class LazySigma:
    """A re-estimate's sigma [m] (``NoiseGauge.sigma``) whose median is taken when first read, on a copy of
    the differences it had; whether it is above 0 is mostly told by counting the zero ones (``positive``),
    and ``bound`` is at least sigma (from the gauge's count over its cut: a test against it may conclude)."""

    __slots__ = ("_window", "_value", "_positive", "bound")

    def __init__(self, window: list[float], bound: float = math.inf) -> None:
        self._window = window  # [m] |differences of consecutive heights|, kept as they were
        self._value: float | None = None
        self._positive: bool | None = None  # ``positive``, once told
        self.bound = bound  # [m] sigma is at most this (inf: not known)

    def value(self) -> float:
        """sigma [m]: the median, as ``NoiseGauge.sigma`` takes it."""
        if self._value is None:
            self._value = _sigma_of(self._window)
        return self._value

    def positive(self) -> bool:
        """``value() > 0``: the median of values >= 0 is over 0 when at most half of them are 0 (the middle
        one of an odd count, both middle ones of an even count above 0); where one middle value is 0, taken."""
        if self._positive is None:
            self._positive = self._counted() if self._value is None else self._value > 0
        return self._positive

    def _counted(self) -> bool:
        """``positive`` from the count of zero differences (the median taken where it cannot tell)."""
        n, zeros = len(self._window), self._window.count(0.0)
        if n % 2:
            return zeros <= n // 2  # the middle one is over 0
        if n and zeros != n // 2:
            return zeros < n // 2  # both middle ones over 0 (else both 0)
        return self.value() > 0  # (none: median raises, as sigma does)


def _sigma_of(window: list[float]) -> float:
    """sigma [m] from the |differences| [m] of consecutive heights: their median over that of |N(0, 2)|."""
    return statistics.median(window) / (0.6745 * math.sqrt(2.0))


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
