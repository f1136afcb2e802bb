"""The ground-profile map and the landing-area map M (§5).

Every sensor reading becomes a detection point relative to the current foothold
(eqs 7-8), then an absolute point (eqs 9-10) appended to the profile. Steps are
found on consecutive heights with eq (11); eq (12) forbids landing within d of
each one. The landing-area map M (§5.2) is the scanned ground, eroded by d so
that a foot stands wholly on ground that was seen, minus the inhibited areas.

Modelling decisions (the paper leaves them open):

- Two echoes are *consecutive* when the ground between them counts as
  scanned (``hole_rule.HoleRule``): always when they are at most 1 cm apart
  (the sampling; lost readings there are surely dropouts); up to ``max_gap``
  (WalkParams.bridge_gap, 2.2 cm: over a quarter of the 8 cm sole) when the run of
  lost readings between them is plausible at the dropout rate the robot has
  seen (q**k >= 1e-5 for k lost readings: seven in a row at q = 20 %, none
  without dropouts). Consecutive echoes cover the ground between them and
  chain for eq (11): the hole is ground the sole spans. Whatever gave no echo
  there is narrower than the hole plus the 2 mm beam (an echo means ground
  within the beam's radius), so under 2.4 cm, and the referee's sole stands
  across a crack under 2.5 cm. If the heights either side disagree, the jump
  between them is a proposed step like any other, and its band (the hole
  plus d + margin either side) keeps the feet off the hole unless the step
  judge finds the two sides level. Otherwise the chain restarts and the
  ground between stays unscanned (a ditch, the terrain's end, a long
  dropout). At 3 mm between readings (0.3 m/s, 10 ms), 20 % dropouts leave a
  hole over 1 cm (three lost in a row) about every 45 cm, and five in a row
  (1.8 cm, 2.6 cm at the fastest 4.4 mm between readings) about every 12 m;
  README "Walks". The far end of the known starting tread counts as the
  first echo, so the first reading joins it. A hole left open that a
  re-scan shrinks to within ``max_gap`` is judged again on all the readings
  lost in it (``hole_rule.rebridge``).
- Eq (12) is applied to the two samples that bracket the step. Eq (11) smooths
  over four samples, so its newest sample (the paper's x_p[i]) lags the step by
  one to two samples (3-6 mm at 0.3 m/s); instead we take the largest height
  jump inside the window and inhibit from the sample before it minus d to the
  sample after it plus d (the hull of their two eq (12) areas). The true edge
  lies between those samples, up to the beam's radius, however wide the gap.
- Eq (11) firing is a proposal, not a detection: ``step_judge.StepJudge``
  confirms it on the heights either side (issue 12; README "Step detection
  under noise"), so noise and re-scans do not inhibit flat ground. How
  readily it proposes follows the noise the robot measures on its profile
  (``noise_gauge.NoiseGauge``; README "Walks"): without noise, as before.
- ``margin`` (WalkParams.landing_margin) is the sensing tolerance on top of
  eq (12)'s d: bands and the ends of M keep d + margin from what was sensed.

The equations are in ``map_equations``; runs of plain readings are taken in at
once by ``map_batch`` (``add_readings``), equal to this module's one by one; what
readers ask of the map (M, the scanned and inhibited ground, heights) is ``map_reads``.
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Sequence
from typing import Any

from . import map_batch, native
from .errors import ParameterError
from .ground_profile import ProfileSample, SensedProfile
from .hole_rule import HoleRule, rebridge
from .intervals import IntervalSet, merge_sorted, subtract
from .map_batch import ReadingObserver, Run
from .map_copy import copy_map
from .map_cover import PAD, Cover, splice
from .map_equations import (
    absolute_point,
    detection_point,
    inhibited_area,
    inhibited_band,
    jump_bracket,
    step_indicator,
)
from .map_points import KEEP, SortedPoints
from .map_reads import MapReads
from .noise_gauge import PROPOSE_LEVEL, WIDE_HALF, NoiseGauge
from .step_judge import StepJudge

_K = native.load("maps")  # eq (11)'s jump bracket and M's local refresh in C (meltran_viz/_c/maps.c), or None

__all__ = [
    "GroundMap",
    "ReadingObserver",
    "Run",
    "absolute_point",
    "detection_point",
    "inhibited_area",
    "inhibited_band",
    "step_indicator",
]


class GroundMap(MapReads):
    """The ground-profile map (§5.1) and the landing-area map M (§5.2) of one walk.

    ``d`` [m] is the half width of eq (12); ``step_threshold`` [m] the bound on
    |dy| of eq (11); ``known = (x_lo, x_hi, z)`` [m] the flat tread the robot
    takes as known at the start (from start - d to the first sensed point),
    counted as scanned at height z; ``max_gap`` [m] the farthest apart two
    echoes may be and still cover the ground between them; ``margin`` [m] the
    sensing tolerance kept on top of d: every inhibited area and every end of
    M (ditch, terrain end, scan frontier) is kept d + margin from what was sensed.

    M is kept up to date locally: a sample changes it only within d + margin of
    where it fell, so each sample costs O(log n) and M is wrapped into an
    ``IntervalSet`` only when read.
    """

    def __init__(
        self,
        d: float,
        step_threshold: float,
        known: tuple[float, float, float],
        max_gap: float = 0.022,
        margin: float = 0.0,
    ) -> None:
        if not d > 0:
            raise ParameterError("d", f"eq (12) half width must be > 0 m, got {d}")
        if not step_threshold > 0:
            raise ParameterError("step_threshold", f"must be > 0 m, got {step_threshold}")
        if not max_gap >= 0:
            raise ParameterError("max_gap", f"must be >= 0 m, got {max_gap}")
        if not margin >= 0:
            raise ParameterError("landing_margin", f"must be >= 0 m, got {margin}")
        if not known[0] <= known[1]:
            raise ParameterError("known", f"needs x_lo <= x_hi, got ({known[0]}, {known[1]})")
        self.d = d  # [m]
        self.step_threshold = step_threshold  # [m]
        self.max_gap = max_gap  # [m]
        self.margin = margin  # [m]
        self._r = d + margin  # [m] how far M keeps from every sensed edge
        self.known = known
        self.profile = SensedProfile()  # append-only, eqs (9)-(10)
        self.detections: list[tuple[float, float]] = []  # [m] (x_lo, x_hi) bracketing each confirmed step
        self._found: set[tuple[float, float]] = set()
        self.no_echoes = 0  # [-] readings that returned no echo
        self._scanned = Cover()
        self._inhibited = Cover()
        self._steps = StepJudge(step_threshold, margin, (known[1], known[2]))
        self._holes = HoleRule(max_gap)
        self._steps.scanned = self._scanned
        self.noise = NoiseGauge(PROPOSE_LEVEL * step_threshold)  # the range noise measured on the profile
        self._m: list[tuple[float, float]] = []  # M, sorted and disjoint, updated locally
        # The chain of consecutive echoes, newest last; it starts from the known tread's far end.
        self._chain_x: list[float] = [known[1]]
        self._chain_z: list[float] = [known[2]]
        self._points = SortedPoints()  # the profile sorted by x, for height_at and the step judge
        self._cache: dict[str, tuple[int, IntervalSet]] = {}
        self._run_tail: tuple[int, tuple[float, float], float | None] | None = None  # ``map_batch.take_run``'s
        self.landing_changes = 0  # [-] how many times M itself changed (``version`` also counts what may change it)
        self._scanned.add(known[0], known[1])
        self._refresh(known[0] - self._r, known[1] + self._r)

    def __deepcopy__(self, memo: dict[int, Any]) -> GroundMap:
        """A copy (the browser's checkpoints), O(1) in the length of the walk (``map_copy.copy_map``)."""
        return copy_map(self, memo)

    def add_reading(
        self,
        t: float,
        foothold: tuple[float, float],
        hip_rel: tuple[float, float],
        y_sens: float | None,
        theta: float,
        s_x: float,
        s_y: float,
    ) -> ProfileSample | None:
        """One sensor reading at time t [s], through eqs (7)-(10); None if there was no echo.

        ``foothold`` is the current foothold P_n in absolute coordinates [m],
        ``hip_rel`` the hip from it [m], theta the body inclination [rad].
        """
        if y_sens is None:
            self.add_no_echo(t)
            return None
        rel = detection_point(hip_rel[0], hip_rel[1], y_sens, theta, s_x, s_y)
        x, z = absolute_point(foothold, rel)
        return self.add_echo(t, x, z)

    def add_echo(self, t: float, x: float, z: float) -> ProfileSample:
        """Append the absolute point (x, z) [m] sensed at time t [s]; detect steps with eq (11).

        Eq (11) only proposes a step (as does a jump of over twice its threshold
        between two consecutive echoes, where dropouts leave the chain too short
        for eq 11); ``StepJudge`` confirms it on the median
        heights either side, so one noisy or re-scanned sample cannot inhibit
        ground. A proposed step is avoided like a confirmed one until judged.
        """
        cx, cz = self._chain_x, self._chain_z
        bridged = bool(cx) and self._holes.echo(x, cx[-1])
        self._steps.dropout = self._holes.rate()
        if bridged:
            self._scan(min(x, cx[-1]), max(x, cx[-1]))
        else:
            cx.clear()
            cz.clear()
        cx.append(x)
        cz.append(z)
        if len(cz) >= 2:
            self.noise.add(cz[-1] - cz[-2])
        if len(cx) > 2 * WIDE_HALF:
            del cx[0], cz[0]
        dy, step = 0.0, False
        if len(cz) >= 4:
            dy = step_indicator(cz)
            step = abs(dy) > self.step_threshold
        sample = ProfileSample(t, x, z, dy, step)  # positional: a third of the keyword call's cost
        self.profile.append(sample)
        if self._points.insert(x, z):
            self._points.freeze(self._frozen_below(x))
        for lo, hi in self._proposals(dy):
            band = inhibited_band(lo, hi, self._r)  # where the proposal keeps the feet off until judged
            if not self._inhibited.covers(*band) and self._steps.propose(lo, hi):
                self._refresh(*band)
        if self._steps.pending:  # (else the judge has nothing to judge: most echoes)
            self._steps.measured(self.noise.later())  # the noise measured now (set here only: runs leave it)
            for (lo, hi), found in self._steps.judge(x, *self.judged_points()):
                self._judged(inhibited_band(lo, hi, self._r), found)
        return sample

    def _scan(self, a: float, b: float) -> None:
        """[a, b] [m] joins the scanned ground (two consecutive echoes); M follows (``_grown``), and a gap it
        closed in on is bridged (``hole_rule.rebridge``) unless it only carried the last interval's end forward (most
        echoes): then no gap is left for it to find, behind it or ahead."""
        scanned = self._scanned
        frontier = scanned.last()
        if frontier is not None and frontier[0] <= a <= frontier[1] < b:
            scanned.add(a, b)
            self._grown(a, b, frontier)
            return
        fresh = (not scanned.contains(a), not scanned.contains(b))
        if scanned.add(a, b):
            self._grown(a, b, frontier)
            if self._holes.open:
                rebridge(self, a, b, fresh)

    def _judged(self, band: tuple[float, float], found: tuple[float, float] | None) -> None:
        """M after the judge decided on a proposal whose band was ``band`` [m]: the step ``found`` (its bracket
        [m]; None: no step) confirmed, its band inhibited; one refresh where the two bands overlap (M is a
        function of the map's state: refreshed once over both or once each, it is the same)."""
        if found is not None and found not in self._found:
            self._found.add(found)
            self.detections.append(found)
            confirmed = inhibited_band(*found, self._r)
            if self._inhibited.add(*confirmed):
                if confirmed[0] <= band[1] and band[0] <= confirmed[1]:
                    band = (min(band[0], confirmed[0]), max(band[1], confirmed[1]))
                else:
                    self._refresh(*confirmed)
        self._refresh(*band)

    def _grown(self, a: float, b: float, frontier: tuple[float, float] | None) -> None:
        """Update M after [a, b] [m] joined the scanned ground, ``frontier`` its last interval before: where
        [a, b] only carried that interval's end forward short of the next band (``map_batch.frontier_limit``),
        M's last interval follows it (or M stays without ground there), as ``_refresh`` would find (and as a
        run of readings does, ``map_batch.take_run``); else ``_refresh``."""
        if frontier is not None and frontier[0] <= a <= frontier[1] < b:
            limit, moves = map_batch.frontier_limit(self, *frontier)
            if limit is not None and b - self._r < limit:
                m = self._m
                if moves and m[-1][1] != b - self._r:
                    m[-1] = (m[-1][0], b - self._r)
                    self.landing_changes += 1
                return
        self._refresh(a - self._r, b + self._r)

    def add_readings(
        self, ts: Sequence[float], xs: Sequence[float], zs: Sequence[float], observer: ReadingObserver | None = None
    ) -> None:
        """Readings at times ts [s]: echoes at (xs, zs) [m], NaN for no echo; exactly ``add_echo`` /
        ``add_no_echo`` one by one, plain runs of them at once (``map_batch.add_readings``: lists given may be
        kept, do not change them after)."""
        map_batch.add_readings(self, ts, xs, zs, observer)

    def add_readings_one_by_one(
        self, ts: Sequence[float], xs: Sequence[float], zs: Sequence[float], observer: ReadingObserver | None = None
    ) -> None:
        """``add_readings`` one reading at a time, ``observer`` told of each: the reference it must equal."""
        for t, x, z in zip(ts, xs, zs, strict=True):
            self._add_alone(t, x, z, observer)

    def _add_alone(self, t: float, x: float, z: float, observer: ReadingObserver | None) -> None:
        """One reading at time t [s] (x NaN: no echo) through ``add_echo`` / ``add_no_echo``, then ``observer``."""
        if x != x:
            self.add_no_echo(t)
            if observer is not None:
                observer.reading(t, None)
        else:
            self.add_echo(t, x, z)
            if observer is not None:
                observer.reading(t, x)

    def add_no_echo(self, t: float) -> None:
        """Record a reading at time t [s] that gave no echo.

        The chain of consecutive echoes is then held open: the next echo joins it
        (for eq 11 and coverage) only if it lies within ``max_gap`` of the last.
        """
        del t  # the time is not needed: the gap is judged in space
        self.add_no_echoes(1)

    def add_no_echoes(self, n: int) -> None:
        """Record n readings in a row that gave no echo (``add_no_echo`` n times; the times are not needed)."""
        self.no_echoes += n
        self._holes.no_echoes(n)

    def _proposals(self, dy: float) -> list[tuple[float, float]]:
        """The brackets (x_lo, x_hi) [m] of the steps the newest echo proposes (none on most echoes).

        Eq (11) proposes above ``PROPOSE_LEVEL`` of its threshold, or above 3 of
        its own standard deviations under the noise the robot measured
        (``NoiseGauge``), and so does a jump between two consecutive echoes
        over twice the threshold where the chain is too short for eq 11. Once
        noise raised that level, a wider window (the means of ``WIDE_HALF``
        heights either side) proposes too: it sees a step's whole height at
        a fraction of eq (11)'s spread, so small steps are still proposed.
        """
        cx, cz = self._chain_x, self._chain_z
        floor = PROPOSE_LEVEL * self.step_threshold
        quiet = self.noise.quiet(floor)  # (then neither level rises: sigma <= threshold / 3; nobody reads it)
        level = floor if quiet else self.noise.propose_level(floor)
        out = []
        noisy = level > floor
        big = 2.0 * self.step_threshold if quiet else self.noise.jump_level(2.0 * self.step_threshold)
        jump = len(cz) >= 2 and abs(cz[-1] - cz[-2]) > big and (len(cz) < 4 or not noisy)
        if abs(dy) > level or jump:
            out.append(self._jump_bracket() if len(cz) >= 4 else (min(cx[-2], cx[-1]), max(cx[-2], cx[-1])))
        if noisy and len(cz) == 2 * WIDE_HALF:
            k = WIDE_HALF
            if abs(statistics.fmean(cz[k:]) - statistics.fmean(cz[:k])) > self.noise.wide_level():
                out.append((min(cx[k - 1], cx[k]), max(cx[k - 1], cx[k])))
        return out

    def _jump_bracket(self) -> tuple[float, float]:
        """The x [m] of the two samples either side of the largest jump in eq (11)'s window, sorted."""
        if _K is not None:  # (in C: maps.c; None where the Python code must say it)
            bracket: tuple[float, float] | None = _K.jump_bracket(self._chain_x, self._chain_z)
            if bracket is not None:
                return bracket
        return jump_bracket(self._chain_x, self._chain_z)

    def _bands(self, lo: float, hi: float) -> IntervalSet:
        """The inhibited areas, confirmed and proposed, that meet [lo, hi] [m]."""
        return IntervalSet._normalised(tuple(self._bands_near(lo, hi)))

    def _bands_near(self, lo: float, hi: float) -> Sequence[tuple[float, float]]:
        """``_bands`` as plain intervals [m], sorted and merged (what the local refresh of M subtracts)."""
        r = self._r
        pending = [(a - r, b + r) for a, b in self._steps.pending if a - r <= hi and b + r >= lo]  # inhibited_band
        confirmed = self._inhibited.overlapping(lo, hi)  # sorted, disjoint and apart already (``Cover``)
        if not pending:
            return confirmed
        return merge_sorted(sorted(confirmed + pending))  # as IntervalSet(...) would: floats

    def _refresh(self, lo: float, hi: float) -> None:
        """Recompute M on [lo, hi] [m] (padded) after the scanned or inhibited ground changed inside it."""
        lo, hi, r = lo - PAD, hi + PAD, self._r
        if _K is not None:  # all of it, the bands near included, in C (maps.c's ``refresh``); None: the code below
            scanned, inhibited = self._scanned.columns(), self._inhibited.columns()
            changed = _K.refresh(self._m, *scanned, lo, hi, r, *inhibited, self._steps.pending)
            if changed is not None:
                if changed:
                    self.landing_changes += 1
                return
        eroded = []
        for a, b in self._scanned.overlapping(lo - r, hi + r):
            a, b = max(a + r, lo), min(b - r, hi)
            if a <= b:
                eroded.append((a, b))
        if self._steps.pending or self._inhibited.meets(lo, hi):
            bands = self._bands_near(lo, hi)
            if bands:
                eroded = subtract(eroded, bands)  # ``IntervalSet.difference`` on the lists
        if splice(self._m, lo, hi, eroded):
            self.landing_changes += 1

    def judged_points(self) -> tuple[list[float], list[float]]:
        """The sensed points (x, z) [m] sorted by x the step judge reads: every point within ``StepJudge.reach``
        of a proposal (its windows) and on (the lists change with the map: read them, do not keep them)."""
        pending = self._steps.pending
        return self._points.view(min(pending)[0] - self._steps.reach(0.0) - PAD if pending else math.inf)

    def _frozen_below(self, x: float) -> float:
        """How far [m] the sorted points may be frozen after a point at x [m]: ``map_points.KEEP`` behind it, and
        behind every proposal's windows (the judge reads the live points only)."""
        upto = x - KEEP
        pending = self._steps.pending
        if pending:
            upto = min(upto, min(pending)[0] - self._steps.reach(0.0) - KEEP)
        return upto

    def inhibited(self) -> IntervalSet:
        """The landing-inhibited areas of eq (12), widened by the margin [m] (open intervals, stored closed).

        Steps eq (11) proposed and the judge has not yet confirmed are included.
        """
        changes = self._inhibited.changes + self._steps.changes
        hit = self._cache.get("inhibited")  # (as ``_cached``, inline: the batch path asks on every run)
        if hit is None or hit[0] != changes:
            fresh = self._all_bands()
            if hit is not None and fresh.intervals == hit[1].intervals:
                fresh = hit[1]  # the same areas, the same object: the map log sees nothing new (``MapLog.reading``)
            hit = self._cache["inhibited"] = (changes, fresh)
        return hit[1]

    def _all_bands(self) -> IntervalSet:
        """``_bands`` over the whole axis; without proposals the confirmed areas as they are (O(n) in C). The
        confirmed areas ending before every proposal's band are apart from all the rest: merged, they stay."""
        if not self._steps.pending:
            return self._inhibited.to_set()
        r = self._r
        pending = sorted([(a - r, b + r) for a, b in self._steps.pending])  # inhibited_band
        head, tail = self._inhibited.split(pending[0][0])
        return IntervalSet._normalised(head + merge_sorted(sorted(tail + pending)))
