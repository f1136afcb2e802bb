"""The step judge (§5, eq 11; issue 12): steps eq (11) proposed, confirmed or rejected on the heights either side.

Step detection (issue 12): eq (11) on four consecutive heights fires on a
single noisy sample as readily as on a step (with 2 mm range noise, dy of eq
11 has a 1 mm standard deviation, against a 2 mm threshold). So eq (11) only
*proposes* a step (at half its threshold, or at 3 of its own standard
deviations under the range noise the robot measures, ``NoiseGauge``, where a
wider window proposes the small steps eq 11 then misses); ``StepJudge`` confirms it once ``CONFIRM_SAMPLES`` sensed
heights lie within ``CONFIRM_WINDOW`` on each side of the jump, if the
trimmed means of the nearest ones on the two sides differ by more than 1.5
times the eq (11) threshold (eq 11 itself finds steps over twice it, and the
feet tolerate steps under 5 mm). Every sample ever sensed there counts,
re-scans included, so going back over ground merges evidence instead of
giving noise another chance. Until judged, a proposed step is avoided exactly
like a confirmed one, so waiting changes nothing but what a rejection frees.
With lost readings the judged window widens by the dropout rate the robot
measured; the heights judged stay on the proposal's own tread (not past a
confirmed step, not across a hole in the scanned ground; beside a hole a step
is placed where the heights change, and a proposal with few heights there is
judged on them); and under noise a difference within the noise of the level is
judged again on twice the heights. A hole a re-scan shrank within the bridge is
ground again at the measured dropout rate (``HoleRule.rebridge``).
"""

from __future__ import annotations

import math
import statistics
from bisect import bisect_left, bisect_right, insort
from itertools import accumulate

from . import native
from .intervals import Interval
from .map_cover import Cover
from .noise_gauge import LazySigma

CONFIRM_WINDOW = 0.07  # [m] how far from a proposed step the heights judged on each side may lie (no dropouts)
MAX_CONFIRM_WINDOW = 0.14  # [m] the farthest that window widens when readings are lost (``StepJudge.window``)
CONFIRM_SAMPLES = 12  # [-] heights judged on each side (the nearest), needed before a proposed step is judged
RELOCATE = 0.02  # [m] how far from eq (11)'s bracket the judge may move a step
EARLY_SAMPLES = 6  # [-] heights a side enough to reject a proposal whose sides differ by under half the level
CONFIRM_LEVEL = 1.5  # [-] the two sides' heights must differ by this many eq (11) thresholds
CONFIRM_SIGMAS = 4.5  # [-] under measured noise a step also needs its sides to differ by this many spreads
TRIM_SPREAD = 1.05  # [-] a trimmed mean's spread over the plain mean's, for normal noise and 12 heights
LOCATE_SIGMAS = 1.5  # [-] a confirmed step spans every split whose difference of means is this close to the best
FOOT_STEP = 0.005  # [m] a step the sole rests across (the feet tolerate lower ones: referee.LANDING_STEP)
NARROW_SAMPLES = 3  # [-] heights in a row that make a narrow bump or dip under noise (2 where ``level`` is far off it)
NARROW_SIGMAS = 3.0  # [-] under noise, each height of a narrow bump or dip lies this many sigmas off the level
SURE_SIGMAS = 6.0  # [-] one height this many sigmas off the level is never noise (normal tail ~1e-9)
_K = native.load("maps")  # ``_sides_verdict``'s early verdict in C (meltran_viz/_c/maps.c), or None
_WATCH = MAX_CONFIRM_WINDOW + RELOCATE + 0.0  # [m] ``StepJudge.reach(0.0)``, the watched reach of a proposal


class StepJudge:
    """Steps eq (11) proposed, waiting for enough heights on both sides to be confirmed or rejected.

    ``threshold`` [m] is eq (11)'s; a step is real when the heights of the two
    sides differ by more than ``CONFIRM_LEVEL`` times it. ``known`` (x_end, z)
    [m] is the far end and height of the known starting tread: a proposal
    whose window on that side reaches into it lacks sensed heights there and
    would wait forever; it is judged against z (the tread it lies on).
    """

    __slots__ = (
        "level", "pending", "changes", "proposed", "slack", "_sigma", "_sigma_of", "known", "dropout", "scanned",
        "_starts", "_ends", "_memo",
    )  # fmt: skip

    def __init__(self, threshold: float, slack: float = 0.0, known: tuple[float, float] | None = None) -> None:
        self.known = known
        self.level = CONFIRM_LEVEL * threshold  # [m]
        self.slack = slack  # [m] how far off an edge may be located and still be covered (the landing margin)
        self._sigma: float | None = 0.0  # [m] the range noise the robot measured (``sigma``), set by the map
        self._sigma_of: LazySigma | None = None  # its median, taken when read (``NoiseGauge.later``)
        self.dropout = 0.0  # [-] the share of readings the robot measured lost (``HoleRule.rate``), set by the map
        self.pending: list[Interval] = []  # [m] (x_lo, x_hi) of the samples bracketing each proposed jump
        self.changes = 0
        self.proposed = 0  # [-] proposals made so far
        self.scanned: Cover | None = None  # the map's scanned ground: a hole in it ends the heights judged
        self._starts: list[float] = []  # [m] x_lo of every step confirmed so far, sorted
        self._ends: list[float] = []  # [m] their x_hi, sorted
        self._memo: tuple[tuple[object, ...], Interval | None | bool] | None = None  # ``waits``'s verdict for ``judge``

    @property
    def sigma(self) -> float:
        """[m] the range noise the robot measured (``NoiseGauge``), as the map last set it (``measured``)."""
        if self._sigma is None:
            assert self._sigma_of is not None
            self._sigma = self._sigma_of.value()
        return self._sigma

    @sigma.setter
    def sigma(self, value: float) -> None:
        self._sigma, self._sigma_of = value, None

    def measured(self, sigma: float | LazySigma) -> None:
        """Set the range noise [m] the robot measured now (``NoiseGauge.later``: its median taken if read)."""
        if isinstance(sigma, LazySigma):
            self._sigma, self._sigma_of = None, sigma
        else:
            self.sigma = sigma

    def _noisy(self) -> bool:
        """``sigma > 0``, told without the median where the count of zero differences tells it."""
        if self._sigma is None:
            assert self._sigma_of is not None
            return self._sigma_of.positive()
        return self._sigma > 0

    @staticmethod
    def reach(bracket: float) -> float:
        """How far [m] from the newest sample a verdict may move the step's bracket (wide up to ``bracket``)."""
        return MAX_CONFIRM_WINDOW + RELOCATE + bracket

    @property
    def window(self) -> float:
        """How far [m] from a proposal the judged heights may lie: ``CONFIRM_WINDOW`` over the share of readings
        that echo, so that as many heights are expected there as without dropouts (at 20 % lost, the 7 cm
        window holds 13 echoes on average against the 14 a verdict needs: most proposals waited forever)."""
        return min(CONFIRM_WINDOW / (1.0 - min(self.dropout, 0.5)), MAX_CONFIRM_WINDOW)

    def propose(self, lo: float, hi: float) -> bool:
        """Add the jump between samples lo and hi [m]; False if it was already proposed."""
        if (lo, hi) in self.pending:
            return False
        self.pending.append((lo, hi))
        self.changes += 1
        self.proposed += 1
        return True

    def watched(self) -> list[Interval]:
        """x ranges [m] outside which a new sample leaves every proposal as it is (``judge`` returns []):
        within ``reach(0)`` of each, which holds the window ``judge`` looks in."""
        if not self.pending:
            return []
        w = _WATCH
        return [(lo - w, hi + w) for lo, hi in self.pending]

    def patience(self, xs: list[float]) -> int:
        """How many more samples [-] ``judge`` surely answers [] for, given every sensed x so far (sorted).

        Each proposal still lacks heights on a side for even the early verdict of ``_verdict``
        (``EARLY_SAMPLES`` a side; ``CONFIRM_SAMPLES`` past the known tread's end), counted within
        ``reach(0)``, which holds any window it judges on; a new sample adds a height to a side at most.
        """
        w, need = self.reach(0.0), EARLY_SAMPLES
        for lo, hi in self.pending:
            left = bisect_right(xs, lo) - bisect_left(xs, lo - w)
            right = bisect_right(xs, hi + w) - bisect_left(xs, hi)
            n = EARLY_SAMPLES - self._sides(lo, hi, w, left, right)
            if self.known is not None and lo - w < self.known[0] <= hi:
                n = min(n, CONFIRM_SAMPLES - right)
            need = min(need, n)
        return max(need - 1, 0)

    def _sides(self, lo: float, hi: float, w: float, left: int, right: int) -> int:
        """The fewest heights [-] of ``left`` and ``right`` (a side's within w [m] of the proposal (lo, hi)) a
        verdict may come with: the side ahead of a hole within w behind it, or behind one ahead of it,
        alone (``_beside_hole`` judges with few heights on the side a hole closes)."""
        a, b = self.scanned.stretch(0.5 * (lo + hi)) if self.scanned is not None else (-math.inf, math.inf)
        if a > lo - w and b < hi + w:
            return max(left, right)
        if a > lo - w:
            return right
        return left if b < hi + w else min(left, right)

    def judge(self, x: float, xs: list[float], zs: list[float]) -> list[tuple[Interval, Interval | None]]:
        """After a sample at x [m]: the proposals near it that can now be judged, each with its verdict.

        The verdict is the bracket (x_lo, x_hi) [m] of the step found, or None
        if there is none. ``xs`` are every sensed x, sorted, ``zs`` their heights [m].
        """
        if not self.pending:  # nothing waits to be judged (most samples)
            return []
        decided: list[tuple[Interval, Interval | None]] = []
        kept: list[Interval] = []
        w = MAX_CONFIRM_WINDOW if self._noisy() else self.window  # a doubtful step is judged on more heights
        memo, self._memo = self._memo, None
        for lo, hi in self.pending:
            verdict: Interval | None | bool = False
            if lo - w <= x <= hi + w:
                if memo is not None and memo[0][:3] == (lo, hi, x) and memo[0] == self._state(lo, hi, x, xs):
                    verdict = memo[1]  # ``waits`` found it on these very heights, noise and dropouts
                else:
                    verdict = self._verdict(lo, hi, x, xs, zs)
            if verdict is False:
                kept.append((lo, hi))
            else:
                decided.append(((lo, hi), verdict if isinstance(verdict, tuple) else None))
                if isinstance(verdict, tuple):
                    insort(self._starts, verdict[0])
                    insort(self._ends, verdict[1])
        if decided:
            self.pending = kept
            self.changes += len(decided)
        return decided

    def waits(self, x: float, xs: list[float], zs: list[float], sigma: float | LazySigma, dropout: float) -> bool:
        """True if ``judge(x, xs, zs)`` would decide nothing were the measured noise ``sigma`` [m] (or its
        ``NoiseGauge.later``) and dropout rate ``dropout`` [-] these (the state after a reading
        ``map_batch.run_end`` takes in a run, before the map has it); this judge is left as it is."""
        saved = self._sigma, self._sigma_of, self.dropout
        self.measured(sigma)
        self.dropout = dropout
        try:
            w = MAX_CONFIRM_WINDOW if self._noisy() else self.window
            for lo, hi in self.pending:
                if lo - w <= x <= hi + w:
                    verdict = self._verdict(lo, hi, x, xs, zs)
                    if verdict is not False:  # kept for ``judge`` when the map then has this state
                        self._memo = (self._state(lo, hi, x, xs), verdict)
                        return False
            return True
        finally:
            self._sigma, self._sigma_of, self.dropout = saved

    def _state(self, lo: float, hi: float, x: float, xs: list[float]) -> tuple[object, ...]:
        """What a verdict on the proposal (lo, hi) [m] after a sample at x [m] reads besides the heights near it
        (counted from its farthest window on, and the newest x): the noise (sigma, or the differences its median
        is taken on), the dropout rate, the proposal's stretch of scanned ground, the steps confirmed so far."""
        sigma = self._sigma_of._window if self._sigma is None and self._sigma_of is not None else self._sigma
        stretch = self.scanned.stretch(0.5 * (lo + hi)) if self.scanned is not None else None
        heights = len(xs) - bisect_left(xs, lo - MAX_CONFIRM_WINDOW - RELOCATE), xs[-1] if xs else None
        return (lo, hi, x, sigma, self.dropout, stretch, heights, self.changes, len(self._starts))

    def _verdict(self, lo: float, hi: float, x: float, xs: list[float], zs: list[float]) -> Interval | None | bool:
        """``_sides`` verdict, where it finds no step unless a bump or a dip too narrow for it (``_narrow``)."""
        found = self._sides_verdict(lo, hi, x, xs, zs)
        return self._narrow(lo, hi, x, xs, zs) if found is None else found

    def _sides_verdict(
        self, lo: float, hi: float, x: float, xs: list[float], zs: list[float]
    ) -> Interval | None | bool:
        """False: not enough heights yet; None: no step; else the bracket of the step, re-located.

        The step is placed at the split of the heights near the proposal that
        best separates the means of the ``CONFIRM_SAMPLES`` heights on either
        side (a change point: eq 11's largest jump may be a noisy sample's), and
        it is real if the trimmed means there differ by more than ``level``. A
        best split at the end of the range means the change lies farther off,
        unless the range ends there for want of heights ahead while the sensor is
        still within ``CONFIRM_WINDOW``: then it waits for them (rejected there, a
        5.1 mm step under 2 mm noise was never proposed again, and a sole stood
        across it: a planning fall, Terrain.random(490)).
        Under noise the best split may miss a small step's edge by a few
        samples (16 mm for 5 mm under 2 mm noise), so the bracket also spans
        the splits whose difference of means lies within ``LOCATE_SIGMAS`` of
        its spread (from the measured noise ``sigma``) of the best, less the
        ``slack`` the landing margin already covers: without noise, the best alone.
        The heights judged lie within ``CONFIRM_WINDOW`` of the proposal while
        the newest sample x [m] does, within ``window`` once the sensor is past.
        """
        if _K is not None and xs.__class__ is list and zs.__class__ is list:  # the early verdict in C (maps.c)
            known, cover = self.known, self.scanned
            early = _K.early_verdict(
                xs, zs, lo, hi, x, CONFIRM_WINDOW, MAX_CONFIRM_WINDOW, self.dropout,
                None if known is None else known[0], None if cover is None else cover.stretch(0.5 * (lo + hi)),
                self.level, CONFIRM_SAMPLES, EARLY_SAMPLES,
            )  # fmt: skip
            if early is not True:  # (True: not decided there, the code below goes on)
                return early  # type: ignore[no-any-return]
        k = CONFIRM_SAMPLES
        w, i0, i1 = self._span(lo, hi, x, xs)
        first, last = bisect_right(xs, lo), bisect_left(xs, hi)  # the splits within the proposed bracket
        if self.known is not None and lo - w < self.known[0] <= hi and first - i0 < k + 2:
            return self._against_known(lo, hi, zs[last : last + k]) if i1 - last >= k else False
        if self.scanned is not None:
            a, b = self.scanned.stretch(0.5 * (lo + hi))
            i0, i1 = max(i0, bisect_left(xs, a)), min(i1, bisect_right(xs, b))
            if (first - i0 < k + 2 and a > lo - w) or (i1 - last < k + 2 and b < hi + w):
                holes = (a > lo - w, b < hi + w)
                return self._short_tread(lo, hi, xs, zs, (i0, i1), (first, last), holes)
        if first - i0 < k + 2 or i1 - last < k + 2:
            e = min(k, first - i0, i1 - last)  # all the heights there are, up to k a side
            if e < EARLY_SAMPLES:
                return False
            ahead, behind = sorted(zs[last : last + e]), sorted(zs[first - e : first])  # (``_trimmed_mean``, inline)
            early = abs(math.fsum(ahead[1:-1]) / (e - 2) - math.fsum(behind[1:-1]) / (e - 2))
            return None if early < 0.5 * self.level else False  # plainly no step: free the ground at once
        lo_x, hi_x = lo - RELOCATE, hi + RELOCATE
        splits = range(max(i0 + k, bisect_left(xs, lo_x)), min(i1 - k, bisect_right(xs, hi_x) - 1) + 1)
        if len(splits) < 3:
            return False
        j, jumps = _best_split(xs, zs, i0, splits, 0.5 * (lo + hi))
        if j == splits[-1] and splits[-1] == i1 - k < bisect_right(xs, hi_x) - 1 and x <= hi + CONFIRM_WINDOW:
            return False  # the heights ahead end there, not the relocation: wait while the sensor brings more
        if j in (splits[0], splits[-1]):
            return None  # the heights change most farther away: a step there is judged on its own proposal
        diff = abs(_trimmed_mean(zs[j : j + k]) - _trimmed_mean(zs[j - k : j]))
        if diff <= self.level:
            return None
        if diff <= self.sure_level(k, self._sigma_bound()) and diff <= self.sure_level(k):  # (bound first)
            # within the noise of the level: judged again on twice the heights
            c0, c1 = self._tread(lo, hi, MAX_CONFIRM_WINDOW, xs)
            if j - c0 < 2 * k or c1 - j < 2 * k:
                return False  # not yet (or never: still avoided, as a confirmed step would be)
            if abs(_trimmed_mean(zs[j : j + 2 * k]) - _trimmed_mean(zs[j - 2 * k : j])) <= self.level:
                return None
        if self._one_tread(lo, hi, w, j, xs, zs):
            return None
        near = self._near(splits, jumps, jumps[j - splits[0]])  # splits the noise cannot tell from the best
        lo_x, hi_x = xs[min(near) - 1] + self.slack, xs[max(near)] - self.slack  # the margin covers the rest
        found = (min(xs[j - 1], lo_x), max(xs[j], hi_x))
        narrow = self._narrow(lo, hi, x, xs, zs)  # a post's two heights can move the best split off it
        return (min(found[0], narrow[0]), max(found[1], narrow[1])) if isinstance(narrow, tuple) else found

    def _span(self, lo: float, hi: float, x: float, xs: list[float]) -> tuple[float, int, int]:
        """The window w [m] of the heights judged for the proposal (lo, hi) [m] after a sample at x [m]
        (``CONFIRM_WINDOW`` while x lies within it, ``window`` once the sensor is past), and the index range
        [i0, i1) of the sorted xs [m] within w of the proposal."""
        w = CONFIRM_WINDOW if lo - CONFIRM_WINDOW <= x <= hi + CONFIRM_WINDOW else self.window
        return w, bisect_left(xs, lo - w), bisect_right(xs, hi + w)

    def _narrow(self, lo: float, hi: float, x: float, xs: list[float], zs: list[float]) -> Interval | None | bool:
        """A bump or a dip too narrow for the two sides' means (the bracket [m] that spans it), or None; False
        (wait) while the sensor, at x [m], may still bring the level heights after a run that may be one.

        Two steps a centimetre or two apart (a 1 cm x 1 cm bump: 3 heights at 3.5 mm spacing) leave
        ``CONFIRM_SAMPLES`` heights on each side of either edge mostly on the same level, so both proposals
        were rejected and a sole landed across the bump: a fall on ground eq (11) had seen. A run of heights
        in a row that starts or ends within the proposal's bracket, all off the median of the heights judged
        (xs[i0:i1]) by more than ``level`` on the same side, with ``EARLY_SAMPLES`` heights on that median
        before and after it, is such a pair of edges: their bracket is the run with its neighbours. Two
        heights are enough where ``level`` is ``SURE_SIGMAS`` of the measured noise or more (no noise, or the
        range's rounding; one height alone may be an outlier); under more noise ``NARROW_SAMPLES``, each
        ``NARROW_SIGMAS`` sigmas off and their mean ``FOOT_STEP`` and two of its spreads off (the sigma
        measured early may be low). Its cost under 2 mm noise: 0.078 false detections per metre, against 0.052
        without it (``python -m benchmarks.step_detection --terrains 30``; none without noise, none missed).
        """
        w, i0, i1 = self._span(lo, hi, x, xs)
        if i1 - i0 < 2 * EARLY_SAMPLES + NARROW_SAMPLES:
            return None
        sigma = self.sigma if self._noisy() else 0.0  # [m]
        if self.level >= SURE_SIGMAS * sigma:  # no noise, or the range's rounding only
            off, need, mean = self.level, 2, self.level
        else:  # the sigma measured early may be low: the run's mean must also be one a sole cannot rest across
            off, need = max(self.level, NARROW_SIGMAS * sigma), NARROW_SAMPLES
            mean = max(off, FOOT_STEP) + 2.0 * sigma / math.sqrt(NARROW_SAMPLES)  # two spreads of a 3-mean over it
        base = statistics.median(zs[i0:i1])
        a = bisect_right(xs, lo) - 1  # the proposal's two samples: a run must begin or end with one of them
        b = bisect_left(xs, hi)
        i = i0
        while i < i1:
            side = _side(zs[i] - base, off)
            if side == 0:
                i += 1
                continue
            e = i + 1
            while e < i1 and _side(zs[e] - base, off) == side:
                e += 1
            edge = i in (a, b) or e - 1 in (a, b)
            tall = abs(math.fsum(zs[i:e]) / (e - i) - base) > mean
            if e - i >= need and edge and tall and _level_run(zs, base, off, i - EARLY_SAMPLES, i):
                if e + EARLY_SAMPLES > i1 and _level_run(zs, base, off, e, i1):
                    return False if x <= hi + w else None  # the level heights after it may still come
                if _level_run(zs, base, off, e, e + EARLY_SAMPLES):
                    return (xs[i - 1], xs[e])
            i = e
        return None

    def _short_tread(
        self,
        lo: float,
        hi: float,
        xs: list[float],
        zs: list[float],
        span: tuple[int, int],
        split: tuple[int, int],
        holes: tuple[bool, bool],
    ) -> Interval | None | bool:
        """The verdict on the proposal (lo, hi) [m] next to a hole in the scanned ground (a ditch, or readings
        lost past ``HoleRule``'s bridge) with fewer heights than a full verdict needs between it and the hole.

        Heights across a hole may lie on another tread: with them, such a proposal waited forever (with 2 mm
        noise and 20 % dropouts, its band was the ground lost in 11 of 35 stops, all next to ditches). It is
        judged on the ``e`` heights a side there are (at least ``EARLY_SAMPLES``) in ``span`` (the index
        range of the heights on its stretch of scanned ground), ``split`` (first, last) its bracket's
        indices, ``holes`` whether a hole bounds the heights behind / ahead: no step if their trimmed means
        differ by under ``level`` (with under ``EARLY_SAMPLES`` on a side closed by a hole:
        ``_beside_hole``); in between it waits; over
        ``sure_level(e)`` the step is placed where the heights change (``_relocate``), as the full verdict
        does: confirmed in place, the proposals a few mm to a cm off a true step near a hole each became a
        step of their own, the band past the true edge up to 2.6 cm wide (2 mm noise, 20 % dropouts).
        """
        (i0, i1), (first, last) = span, split
        e = min(CONFIRM_SAMPLES, first - i0, i1 - last)
        if e < EARLY_SAMPLES:
            return self._beside_hole(zs, span, split, holes)
        diff = abs(_trimmed_mean(zs[last : last + e]) - _trimmed_mean(zs[first - e : first]))
        if diff <= self.level:
            return None
        if diff <= self.sure_level(e):  # within the noise of the level: judged again on more heights
            left, right = first - i0, i1 - last
            if left <= right:
                few, many = zs[first - e : first], zs[last : last + min(2 * CONFIRM_SAMPLES, right)]
            else:
                few, many = zs[last : last + e], zs[first - min(2 * CONFIRM_SAMPLES, left) : first]
            if len(many) > e and abs(_trimmed_mean(many) - _trimmed_mean(few)) <= self.level:
                return None
            return False
        return self._relocate(lo, hi, xs, zs, span)

    def _beside_hole(
        self, zs: list[float], span: tuple[int, int], split: tuple[int, int], holes: tuple[bool, bool]
    ) -> None | bool:
        """The verdict on a proposal with under ``EARLY_SAMPLES`` heights between it and a hole (the chain
        restarting after a ditch or lost readings proposes on its first, noisy echoes): None (no step) if
        those few heights differ from the trimmed mean of up to ``CONFIRM_SAMPLES`` on the other side by
        no more than ``level`` and by no more than ``FOOT_STEP`` less two spreads of that difference (under
        the measured noise), so that a step the sole cannot rest across is missed only past two spreads;
        else False: it waits (no more heights come there but from a re-scan), avoided like a step. With 2
        mm noise and 20 % dropouts such proposals were never judged, their bands the ground lost in 11 of
        29 stops of walks that reached the goal without noise (seeds 200-399)."""
        (i0, i1), (first, last) = span, split
        left, right = first - i0, i1 - last
        if holes[0] and left < EARLY_SAMPLES <= right:
            few, many = zs[i0:first], zs[last : last + min(CONFIRM_SAMPLES, right)]
        elif holes[1] and right < EARLY_SAMPLES <= left:
            few, many = zs[last:i1], zs[first - min(CONFIRM_SAMPLES, left) : first]
        else:
            return False
        if not few:
            return False
        spread = self.sigma * math.sqrt(1.0 / len(few) + TRIM_SPREAD**2 / len(many))  # [m]
        diff = abs(statistics.fmean(few) - _trimmed_mean(many))
        return None if diff <= min(self.level, FOOT_STEP - 2.0 * spread) else False

    def _relocate(self, lo: float, hi: float, xs: list[float], zs: list[float], span: tuple[int, int]) -> Interval:
        """The bracket [m] of the step a short-tread proposal (lo, hi) [m] found: the split within ``RELOCATE``
        of it, ``EARLY_SAMPLES`` heights a side inside ``span``, whose means differ most (and the splits the
        measured noise cannot tell from it, as in ``_verdict``); the proposal itself if that split lies in
        its bracket or no split has the heights."""
        i0, i1 = span
        k = EARLY_SAMPLES
        splits = range(max(i0 + k, bisect_left(xs, lo - RELOCATE)), min(i1 - k, bisect_right(xs, hi + RELOCATE)) + 1)
        if not splits:
            return (lo, hi)
        sums = [0.0, *accumulate(zs[i0:i1])]

        def jump(j: int) -> float:
            return abs(sums[j - i0 + k] - 2.0 * sums[j - i0] + sums[j - i0 - k]) / k

        best = max(splits, key=jump)
        if lo <= xs[best - 1] and xs[best] <= hi:
            return (lo, hi)
        tol = LOCATE_SIGMAS * self.sigma * math.sqrt(2.0 / k)  # [m] the spread of one split's difference
        near = [i for i in splits if jump(i) >= jump(best) - tol]
        lo_x, hi_x = xs[min(near) - 1] + self.slack, xs[max(near)] - self.slack
        return (min(xs[best - 1], lo_x), max(xs[best], hi_x))

    def _sigma_bound(self) -> float:
        """[m] at least ``sigma``: sigma itself, or where its median is not taken yet its ``LazySigma.bound``."""
        if self._sigma is None:
            assert self._sigma_of is not None
            return self._sigma_of.bound
        return self._sigma

    def _near(self, splits: range, jumps: list[float], best: float) -> list[int]:
        """The splits whose difference of means [m] (``jumps``) lies within ``LOCATE_SIGMAS`` of its spread (from
        sigma) of the ``best``: first within that of the bound on sigma (``_sigma_bound``); if those are the
        best's ties alone, so are these (sigma's median not taken), else sigma's own."""
        k = CONFIRM_SAMPLES
        tol = LOCATE_SIGMAS * self._sigma_bound() * math.sqrt(2.0 / k)  # [m] at least the spread below
        near = [i for i, v in zip(splits, jumps, strict=True) if v >= best - tol]
        if all(jumps[i - splits[0]] >= best for i in near):
            return near
        tol = LOCATE_SIGMAS * self.sigma * math.sqrt(2.0 / k)  # [m] the spread of one split's difference of means
        return [i for i, v in zip(splits, jumps, strict=True) if v >= best - tol]

    def sure_level(self, k: int, sigma: float | None = None) -> float:
        """The difference [m] of two sides' trimmed means of k heights that makes a step surely: ``level``, or
        under the measured noise ``CONFIRM_SIGMAS`` of its spread if that is more. The proposals come where
        the noise already made the means differ, and the best of many splits is judged: at 3 mm against a
        0.85 mm spread at 2 mm noise, false steps took the ground in a third of the stops under noise. A
        difference between ``level`` and this is judged again on 2k heights a side (half the spread); not
        rejected outright, as a 5 mm step measured under it would be missed."""
        s = self.sigma if sigma is None else sigma  # [m] (a bound on it gives a bound on this level)
        return max(self.level, CONFIRM_SIGMAS * TRIM_SPREAD * s * math.sqrt(2.0 / k))

    def _one_tread(self, lo: float, hi: float, w: float, j: int, xs: list[float], zs: list[float]) -> bool:
        """True if the step found at split j for the proposal (lo, hi) [m] is the edge of another tread.

        The heights judged may reach past a step already confirmed near the
        proposal (up to ``w`` [m] away); they lie on another tread, and a
        proposal a few cm from a confirmed step, seeing part of it, was
        confirmed as a second step. Judged again on the heights between the
        confirmed steps alone (at least ``EARLY_SAMPLES`` a side, else the
        step stands): no step if their trimmed means differ by under ``level``.
        """
        c0, c1 = self._tread(lo, hi, w, xs)
        if c0 <= j - CONFIRM_SAMPLES and c1 >= j + CONFIRM_SAMPLES:
            return False  # the heights judged lay on the two treads of this step alone
        e = min(CONFIRM_SAMPLES, j - c0, c1 - j)
        if e < EARLY_SAMPLES:
            return False
        return abs(_trimmed_mean(zs[j : j + e]) - _trimmed_mean(zs[j - e : j])) <= self.level

    def _tread(self, lo: float, hi: float, w: float, xs: list[float]) -> tuple[int, int]:
        """The index range of the heights within ``w`` [m] of the proposal (lo, hi) [m] and not past a step
        already confirmed on either side; one confirmed within ``RELOCATE`` of it is the same step."""
        lo_x, hi_x = lo - w, hi + w
        i = bisect_right(self._ends, lo - RELOCATE) - 1  # the nearest confirmed step well behind the proposal
        if i >= 0:
            lo_x = max(lo_x, self._ends[i])
        j = bisect_left(self._starts, hi + RELOCATE)  # the nearest one well ahead of it
        if j < len(self._starts):
            hi_x = min(hi_x, self._starts[j])
        return bisect_left(xs, lo_x), bisect_right(xs, hi_x)

    def _against_known(self, lo: float, hi: float, after: list[float]) -> Interval | None:
        """The verdict on the proposal (lo, hi) [m] at the known tread's end, from the heights [m] past it."""
        assert self.known is not None
        return None if abs(_trimmed_mean(after) - self.known[1]) <= self.level else (lo, hi)


def _best_split(xs: list[float], zs: list[float], i0: int, splits: range, centre: float) -> tuple[int, list[float]]:
    """(the split j of ``splits`` whose ``CONFIRM_SAMPLES`` heights [m] either side have the means farthest
    apart, the nearest to ``centre`` [m] of equal ones (the first of those); every split's difference of
    means [m], in order). The heights are zs[i0:], at xs [m]: one prefix sum, each split's means in O(1)."""
    k = CONFIRM_SAMPLES
    if _K is not None and xs.__class__ is list and zs.__class__ is list and splits.step == 1:  # in C (maps.c)
        found: tuple[int, list[float]] | None = _K.best_split(xs, zs, i0, splits[0], splits[-1], k, centre)
        if found is not None:
            return found
    sums = [0.0, *accumulate(zs[i0 : splits[-1] + k])]
    jumps = [
        abs((sums[t + k] - sums[t]) - (sums[t] - sums[t - k])) / k for t in range(splits[0] - i0, splits[-1] - i0 + 1)
    ]
    top = max(jumps)
    ties = [splits[t] for t, v in enumerate(jumps) if v == top]
    if len(ties) == 1:
        return ties[0], jumps
    return min(ties, key=lambda j: abs(0.5 * (xs[j - 1] + xs[j]) - centre)), jumps


def _side(dz: float, off: float) -> int:
    """+1 above the level by more than ``off`` [m], -1 below it, 0 on it."""
    return 1 if dz > off else -1 if dz < -off else 0


def _level_run(zs: list[float], base: float, off: float, i: int, e: int) -> bool:
    """Do the heights zs[i:e] (i >= 0) all lie within ``off`` [m] of ``base`` [m]?"""
    return i >= 0 and all(-off <= z - base <= off for z in zs[i:e])


def _trimmed_mean(values: list[float]) -> float:
    """The mean [m] without the lowest and the highest value (one outlier moves it little); ``fmean``'s
    arithmetic (fsum over the count) without its call."""
    ordered = sorted(values)
    if len(ordered) < 3:
        return statistics.fmean(ordered[1:-1])  # (raises: no heights left)
    return math.fsum(ordered[1:-1]) / (len(ordered) - 2)
