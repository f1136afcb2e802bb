"""The swing path search's checks (§4(c)): does a candidate half swing clear the sensed ground within the
leg's reach and joint limits, on its 60 samples, decided where possible by bounds (``swing_bounds``) without
them. ``swing.py``'s ``lift_path`` and ``land_path`` ask; the answers are the samples' answers, bit for bit.
World (x, z) in [m], times in [s].
"""

from __future__ import annotations

import bisect
import functools
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from . import swing_bounds as bounds
from .quintic import Profile
from .swing_bounds import Box

_TOUCH = 0.001  # [m] a sole may touch its own tread this much below the sensed height (sensing resolution)
_SAMPLES = 60  # samples per half swing for the clearance check


@dataclass(frozen=True)
class Ground:
    """The sensed profile (x sorted) the swing must clear, and the sole's half length ``d`` [m]."""

    x: np.ndarray | list[float]  # (M,) [m], an array or a list (then made an array only if one is asked for)
    z: np.ndarray | list[float]  # (M,) [m], likewise
    d: float  # [m]

    @property
    def xs(self) -> list[float]:
        """``x`` as a list [m] (bisect on it is the numpy searchsorted, at a fraction of its call cost)."""
        if isinstance(self.x, list):
            return self.x
        xs = self.__dict__.get("_xs")  # converted once (a plain property: no cached_property lock per ground)
        if xs is None:
            xs = self.__dict__["_xs"] = self.x.tolist()
        return xs

    @property
    def zs(self) -> list[float]:
        """``z`` as a list [m] (for Python max over a slice), converted once."""
        if isinstance(self.z, list):
            return self.z
        zs = self.__dict__.get("_zs")
        if zs is None:
            zs = self.__dict__["_zs"] = self.z.tolist()
        return zs

    @property
    def z_array(self) -> np.ndarray:
        """``z`` as an array (M,) [m], converted once (the samples' checks need it, the bounds do not)."""
        if not isinstance(self.z, list):
            return self.z
        z = self.__dict__.get("_z_array")
        if z is None:
            z = self.__dict__["_z_array"] = np.fromiter(self.z, float, len(self.z))
        return z

    @property
    def has_nan(self) -> bool:
        """Is any height NaN (then Python's max over them would not find it: the search's bounds stand aside)?
        (Or may be: a sum of +inf and -inf is NaN too.)"""
        nan = self.__dict__.get("_has_nan")
        if nan is None:
            total = sum(self.zs)  # NaN if any is
            nan = self.__dict__["_has_nan"] = total != total
        return nan

    @functools.cached_property
    def x_array(self) -> np.ndarray:
        """``x`` as an array (M,) [m]."""
        return np.asarray(self.x, dtype=float)

    def top(self, lo: float, hi: float) -> float:
        """[m] the highest sensed point in [lo, hi] (-inf: none): the first of the highest, as numpy's argmax
        finds it (Python's max over the list where no height is NaN, else argmax itself)."""
        i, j = bisect.bisect_left(self.xs, lo), bisect.bisect_right(self.xs, hi)
        if j <= i:
            return -np.inf
        if not self.has_nan:
            return max(self.zs[i:j])
        z = self.z_array
        return z.item(i + int(z[i:j].argmax()))

    def clears(self, sole: np.ndarray, above: float, margin: float, foothold: float) -> bool:
        """Does every sole position (N, 2) stay out of the sensed ground, and ``margin`` over the points higher
        than ``above`` (the lift-off and landing treads themselves are touched, not cleared)? The points
        under the sole standing on ``foothold`` [m] (where it lifts off or lands) are left out."""
        x = self.x_array
        lo, hi = np.searchsorted(x, [sole[:, 0].min() - self.d, sole[:, 0].max() + self.d], side="left")
        px, pz = x[lo:hi], self.z_array[lo:hi]
        keep = np.abs(px - foothold) > self.d
        px, pz = px[keep], pz[keep]
        if len(px) == 0:
            return True
        under = np.abs(px[None, :] - sole[:, 0:1]) <= self.d  # (N, M)
        lift = np.where(pz > above, margin, -_TOUCH)
        need = np.where(under, (pz + lift)[None, :], -np.inf).max(axis=1)
        return bool(np.all(sole[:, 1] >= need - 1e-9))


class Reach(NamedTuple):
    """The leg's reach along the planned hip motion: the swing must never ask for more. (A named tuple, not a
    frozen dataclass: immutable alike, built at a fraction of the cost, once per search.)"""

    hip: Callable[[np.ndarray], np.ndarray]  # times (N,) [s] -> planned hip (N, 2) [m]
    r_min: float  # [m] smallest hip-ankle distance
    r_max: float  # [m] largest hip-ankle distance
    ankle: float  # [m] height of the ankle axis above the sole
    joints: Callable[[np.ndarray, np.ndarray], bool] | None = None  # (hips, soles) (N, 2) -> within joint limits
    # a sufficient condition for ``joints`` by bounds: (hips (N, 2), the swing leg's (min, max) hip-ankle distance
    # [m] and (min, max) ratio (hip - ankle) x / z [-] over the samples, the lowest (hip - ankle) z [m]) -> True
    # only if ``joints`` says True (False says nothing)
    bounds: Callable[[np.ndarray, tuple[float, float], tuple[float, float], float], bool] | None = None
    # the planned hip's box (x_lo, x_hi, z_lo, z_hi) [m] over the times [a, b] [s], None if it cannot be had
    hip_box: Callable[[float, float], Box | None] | None = None
    # ``bounds`` for hips anywhere in a box (x_lo, x_hi, z_lo, z_hi) [m] instead of at samples: True only if
    # ``joints`` says True for any hips in it with the swing leg's distances, ratios and lowest z given
    box_joints: Callable[[Box, tuple[float, float], tuple[float, float], float], bool] | None = None

    def ok(self, t: np.ndarray, sole: np.ndarray) -> bool:
        """Can the leg reach every sole position (N, 2) at times t (N,), within its joint limits?"""
        hip = self.hip(t)
        r = np.hypot(sole[:, 0] - hip[:, 0], sole[:, 1] + self.ankle - hip[:, 1])
        if not np.all((r >= self.r_min) & (r <= self.r_max)):
            return False
        return self.joints is None or self.joints(hip, sole)


class _Search:
    """One path search's clearance and reach checks (§4(c)), with what depends only on the step computed once,
    when first asked for: the sample times, the height each sensed point asks of the sole, the planned hip at
    the samples and its boxes over parts of the half swing.

    ``fits`` answers exactly what ``Ground.clears`` and ``Reach.ok`` on the samples answer together, bit for
    bit: the clearance, the reach distances and the joint limits, each (their conjunction is the answer)
    first by bounds (``swing_bounds``: boxes of the sole and of the hip that prove every sample passes),
    then, where the bounds cannot say, on the samples. There the cheapest things first: whether any sensed
    point in the sole's x range asks more than the lowest sole sample (one max: rounding is monotone, so the
    max and the subtraction of the slack commute), only then the points against each sample; the joint
    limits by ``Reach.bounds`` from the reach check's own distances and directions, the exact
    ``Reach.joints`` only if the bounds cannot say.
    """

    __slots__ = ("ground", "t0", "t1", "above", "margin", "foothold", "reach", "xs", "d", "run", "_times", "_need",
                 "_hip", "_boxes", "_usable")  # fmt: skip

    def __init__(
        self, ground: Ground, t0: float, t1: float, above: float, margin: float, foothold: float, reach: Reach | None
    ) -> None:
        self.ground, self.t0, self.t1, self.above, self.margin, self.foothold = ground, t0, t1, above, margin, foothold
        self.reach, self.xs, self.d = reach, ground.xs, ground.d
        self.run = _run_under(self.xs, foothold, ground.d)  # the points under the standing sole: [i, j)
        self._times: tuple[np.ndarray, bool, list[float]] | None = None
        self._need: tuple[np.ndarray, float] | None = None
        self._hip: np.ndarray | None = None
        self._boxes: dict[tuple[float, float], Box | None] = {}  # the hip's boxes per interval [a, b] [s]
        self._usable: bool | None = None

    def times(self) -> tuple[np.ndarray, bool, list[float]]:
        """(the sample times [s], whether sorted (else as Profile.position), the times as a list)."""
        if self._times is None:
            ts, ordered = sample_times(self.t0, self.t1)
            self._times = ts, ordered, ts.tolist()
        return self._times

    def need(self) -> tuple[np.ndarray, float]:
        """(the sole height [m] each sensed point asks for, the most any point asks (or NaN))."""
        if self._need is None:
            z = self.ground.z_array
            need = z + np.where(z > self.above, self.margin, -_TOUCH)
            need -= 1e-9
            # the points under the standing sole (|x - foothold| <= d) are left out: x - foothold rounds
            # monotonically, so they are one run of the sorted points, and a point of -inf asks nothing
            i, j = self.run
            need[i:j] = -np.inf
            self._need = need, need.item(need.argmax()) if len(need) else -np.inf
        return self._need

    def hip(self) -> np.ndarray:
        """The planned hip (N, 2) [m] at the sample times."""
        if self._hip is None:
            assert self.reach is not None
            self._hip = self.reach.hip(self.times()[0])
        return self._hip

    def positions(self, p: Profile) -> np.ndarray:
        """``p.position(ts)``, bit for bit."""
        ts, ordered, times = self.times()
        return p.position_sorted(ts, times) if ordered else p.position(ts)

    def heights(self, z: Profile) -> _Heights:
        """The sole's height profile ``z`` with what the checks need of it, computed when asked for."""
        return _Heights(self, z)

    def fits(self, x: Profile, heights: _Heights) -> bool:
        """Do the sole samples (x of ``x``, z of ``heights``) at ``ts`` clear the sensed ground within the leg's
        reach and joint limits?"""
        box = self._whole_box(x, heights)
        sx = None
        if box is None or not self._box_clears(box[0], box[1], box[2]):
            if box is not None and self._fails_somewhere(x, heights.z):
                return False
            sx = self.positions(x)
            sz, z_low = heights.samples()
            if not self._clears(sx, sz, z_low):
                return False
        if self.reach is None:
            return True
        if box is not None and self._box_reaches(x, heights, box, halves=sx is None):
            return True  # (sampled already: the samples' reach costs less than the boxes over the halves)
        return self._reach_samples(self.positions(x) if sx is None else sx, heights)

    def _whole_box(self, x: Profile, heights: _Heights) -> Box | None:
        """The sole's box over the whole half swing, None if the bounds cannot be used or had."""
        if not self._bounded():
            return None
        x_hull, z_hull = bounds.profile_hull(x.pieces, self.t0, self.t1), heights.hull(self.t0, self.t1)
        if x_hull is None or z_hull is None:
            return None
        return x_hull[0], x_hull[1], z_hull[0], z_hull[1]

    def _box_reaches(self, x: Profile, heights: _Heights, sole: Box, halves: bool) -> bool:
        """True only if every sample is within the leg's reach and joint limits, by the sole's box ``sole`` [m]
        over the whole half swing against the hip's (``_offsets``) and the joint-limit bounds on them
        (``Reach.box_joints``); if those say nothing, by the boxes over its two halves (if ``halves``)."""
        reach = self.reach
        assert reach is not None
        hips = self._hip_box(self.t0, self.t1)
        whole = None if hips is None else self._offsets(sole, hips)
        if whole is None:
            return False
        if reach.joints is None:
            return True
        if reach.box_joints is None:
            return False
        near, far, q_lo, q_hi, dz_top = whole
        if reach.box_joints(hips, (near, far), (q_lo, q_hi), -dz_top):  # type: ignore[arg-type]
            return True
        return halves and self._halves_reach(x, heights, reach.box_joints)

    def _halves_reach(self, x: Profile, heights: _Heights, box_joints: Callable) -> bool:
        """``_box_reaches`` by the sole's and the hip's boxes over the two halves of the half swing, the joint
        limits' bounds on the union of their distances, directions and hips."""
        t0, t1 = self.t0, self.t1
        m = t0 + (t1 - t0) * 0.5  # any m in [t0, t1]: the halves cover it whatever its rounding
        parts = []
        for a, b in ((t0, m), (m, t1)):
            x_hull, z_hull, hips = bounds.profile_hull(x.pieces, a, b), heights.hull(a, b), self._hip_box(a, b)
            if x_hull is None or z_hull is None or hips is None:
                return False
            offsets = self._offsets((x_hull[0], x_hull[1], z_hull[0], z_hull[1]), hips)
            if offsets is None:
                return False
            parts.append((offsets, hips))
        (o1, h1), (o2, h2) = parts
        hips = (min(h1[0], h2[0]), max(h1[1], h2[1]), min(h1[2], h2[2]), max(h1[3], h2[3]))
        r = (min(o1[0], o2[0]), max(o1[1], o2[1]))
        return bool(box_joints(hips, r, (min(o1[2], o2[2]), max(o1[3], o2[3])), -max(o1[4], o2[4])))

    def _offsets(self, sole: Box, hips: Box) -> tuple[float, float, float, float, float] | None:
        """(nearest, farthest hip-ankle distance [m], lowest, highest dx / dz [-], highest dz [m]) for a sole
        in box ``sole`` and a hip in box ``hips`` [m] (the offset box sole - hip, ankle added: its nearest
        point and farthest corner; dx / dz is monotone in each where dz < 0, so from the corners), widened for
        rounding; None if a sole in it may be out of the leg's reach or the hip not above the ankle."""
        reach = self.reach
        assert reach is not None
        eps, (x_lo, x_hi, z_lo, z_hi), (hx_lo, hx_hi, hz_lo, hz_hi) = _EPS, sole, hips
        dx_lo, dx_hi = x_lo - hx_hi - eps, x_hi - hx_lo + eps
        dz_lo, dz_hi = z_lo + reach.ankle - hz_hi - eps, z_hi + reach.ankle - hz_lo + eps
        if not dz_hi < 0.0:  # the hip above the ankle throughout (else the bounds below do not hold)
            return None
        nx = 0.0 if dx_lo <= 0.0 <= dx_hi else min(abs(dx_lo), abs(dx_hi))  # |dx| in [nx, fx]
        fx = max(abs(dx_lo), abs(dx_hi))
        near, far = math.hypot(nx, -dz_hi) - eps, math.hypot(fx, -dz_lo) + eps
        if not (near >= reach.r_min and far <= reach.r_max):
            return None
        q = (dx_lo / dz_lo, dx_lo / dz_hi, dx_hi / dz_lo, dx_hi / dz_hi)
        q_lo, q_hi = min(q), max(q)
        q_lo, q_hi = q_lo - _REL * abs(q_lo) - 1e-15, q_hi + _REL * abs(q_hi) + 1e-15  # the ratios' rounding
        return near, far, q_lo, q_hi, dz_hi

    def _reach_samples(self, sx: np.ndarray, heights: _Heights) -> bool:
        """The reach distances and joint limits decided on the samples (sole x ``sx``)."""
        reach, hip, dz = self.reach, self.hip(), heights.reach_dz()
        assert reach is not None
        sz = heights.samples()[0]
        dx = sx - hip[:, 0]
        r = np.hypot(dx, dz)  # NaN: argmin finds it and fails the test, as np.all did
        r_low, r_high = r.item(r.argmin()), r.item(r.argmax())
        if not (r_low >= reach.r_min and r_high <= reach.r_max):
            return False
        if reach.joints is None:
            return True
        if reach.bounds is not None and len(dz):
            z_high = dz.item(dz.argmax())  # dz = -(hip - ankle) z, dx = -(hip - ankle) x, exactly
            if z_high < 0.0:
                ratio = dx / dz
                r, q = (r_low, r_high), (ratio.item(ratio.argmin()), ratio.item(ratio.argmax()))
                hips = self._hip_box(self.t0, self.t1) if reach.box_joints is not None and self._bounded() else None
                if hips is not None and reach.box_joints is not None:  # the support leg's bounds from the hip's box
                    if reach.box_joints(hips, r, q, -z_high):
                        return True
                elif reach.bounds(hip, r, q, -z_high):
                    return True
        soles = np.empty((2, len(sx)))
        soles[0], soles[1] = sx, sz
        return reach.joints(hip, soles.T)

    def _clears(self, sx: np.ndarray, sz: np.ndarray, z_low: float) -> bool:
        """``Ground.clears`` on the precomputed needs: max(need under a sample) - 1e-9 <= its z for every
        sample, the points in [min x - d, max x + d) of the samples considered; none of them if no point at all
        asks more than the lowest sample (the max over all is at least that over some)."""
        need_all, need_top = self.need()
        if need_top <= z_low:
            return True
        lo = bisect.bisect_left(self.xs, float(sx[sx.argmin()]) - self.d)
        hi = bisect.bisect_left(self.xs, float(sx[sx.argmax()]) + self.d)
        if hi <= lo:
            return True
        need = need_all[lo:hi]
        if not need[need.argmax()] > z_low:
            return True
        high = need > z_low
        px, need = np.array(self.xs[lo:hi])[high], need[high]  # the window's x as an array: only this run
        top = need.item(need.argmax())
        if top == top:  # not NaN: only the samples lower than the highest need can fail (the others pass)
            low = sz < top
            sx, sz = sx[low], sz[low]
        under = np.abs(px[None, :] - sx[:, None]) <= self.d  # (N, M)
        return bool((sz >= np.maximum.reduce(np.where(under, need[None, :], -np.inf), axis=1)).all())

    def _fails_somewhere(self, x: Profile, z: Profile) -> bool:
        """True only if the clearance check on the samples fails (``_clears`` says False), found at one of a
        few samples (``_PROBES``: where the walk's candidates fail most) computed as the samples are: a sensed
        point well inside the sole's reach d of it (so inside the window ``_clears`` considers, and under it
        by its test) asks more than its height. False says nothing. (Only where the bounds can be used.)"""
        t0, step = self.t0, (self.t1 - self.t0) / (_SAMPLES - 1)
        xs, zs, d, (i, j) = self.xs, self.ground.zs, self.d, self.run
        for k in _PROBES:
            t = k * step + t0  # sample_times' arithmetic
            sx, sz = bounds.value_at(x.pieces, t), bounds.value_at(z.pieces, t)
            if sx is None or sz is None:
                return False
            lo, hi = bisect.bisect_right(xs, sx - d + 2e-9), bisect.bisect_left(xs, sx + d - 2e-9)
            top = -math.inf
            if lo < min(hi, i):
                top = max(zs[lo : min(hi, i)])
            if max(lo, j) < hi:
                top = max(top, max(zs[max(lo, j) : hi]))
            if top > -math.inf and (top + (self.margin if top > self.above else -_TOUCH)) - 1e-9 > sz:
                return True
        return False

    def _bounded(self) -> bool:
        """Can the bounds be used? Not for times that sample_times would not sort (or not keep within [t0, t1]),
        NaN in the ground, a margin under -_TOUCH (what a point asks is then not monotone in its height), a sole
        length that is not a finite d >= 0, nor a reach without ``hip_box``."""
        if self._usable is None:
            t0, t1, reach = self.t0, self.t1, self.reach
            step = (t1 - t0) / (_SAMPLES - 1)  # sample_times' times are sorted and within [t0, t1] if:
            self._usable = bool(
                step > 0.0
                and math.isfinite(step)
                and (_SAMPLES - 2.0) * step + t0 <= t1
                and self.margin >= -_TOUCH
                and 0.0 <= self.d < math.inf  # NaN too
                and not self.ground.has_nan
                and (reach is None or reach.hip_box is not None)
            )
        return self._usable

    def _hip_box(self, a: float, b: float) -> Box | None:
        """The planned hip's box over [a, b] [s] (computed once per search and interval)."""
        boxes = self._boxes
        box = boxes.get((a, b), False)
        if box is False:
            reach = self.reach
            box = boxes[(a, b)] = None if reach is None or reach.hip_box is None else reach.hip_box(a, b)
        return box  # type: ignore[return-value]

    def _box_clears(self, x_lo: float, x_hi: float, z_lo: float) -> bool:
        """Does every sensed point that can be under a sole with x in [x_lo, x_hi] (within d, and a rounding
        slack) ask at most z_lo [m], the points under the standing sole left out? What a point asks is
        monotone in its height, so the highest point decides."""
        xs, zs, d = self.xs, self.ground.zs, self.d
        lo, hi = bisect.bisect_left(xs, x_lo - d - 2e-9), bisect.bisect_right(xs, x_hi + d + 2e-9)
        i, j = self.run
        top = -math.inf
        if lo < min(hi, i):
            top = max(zs[lo : min(hi, i)])
        if max(lo, j) < hi:
            top = max(top, max(zs[max(lo, j) : hi]))
        if top == -math.inf:
            return True
        return (top + (self.margin if top > self.above else -_TOUCH)) - 1e-9 <= z_lo


_EPS, _REL = bounds.EPS, bounds.REL  # [m], [-] the bounds' widening for rounding
_PROBES = (23.0, 36.0, 29.0)  # [-] sample indices ``_fails_somewhere`` tries (floats: sample_times' arithmetic)


class _Heights:
    """A candidate sole height profile of one search: its samples (the heights, the lowest), sole height +
    ankle - hip height at them for the reach, and its hulls over parts of the half swing, each computed
    when first asked for."""

    __slots__ = ("search", "z", "_samples", "_dz", "_hulls")

    def __init__(self, search: _Search, z: Profile) -> None:
        self.search, self.z = search, z
        self._samples: tuple[np.ndarray, float] | None = None
        self._dz: np.ndarray | None = None
        self._hulls: dict[tuple[float, float], tuple[float, float] | None] = {}

    def samples(self) -> tuple[np.ndarray, float]:
        """(the sole heights at ``ts`` [m], the lowest)."""
        if self._samples is None:
            zs = self.search.positions(self.z)
            self._samples = zs, zs.item(zs.argmin())
        return self._samples

    def reach_dz(self) -> np.ndarray:
        """sole height + ankle - hip height [m] at ``ts`` (the search has a reach)."""
        if self._dz is None:
            search = self.search
            assert search.reach is not None
            dz = self.samples()[0] + search.reach.ankle
            dz -= search.hip()[:, 1]
            self._dz = dz
        return self._dz

    def hull(self, a: float, b: float) -> tuple[float, float] | None:
        """The sole height's (lo, hi) [m] over [a, b] [s] (None if a bound cannot be had), computed once."""
        hulls = self._hulls
        hull = hulls.get((a, b), False)
        if hull is False:
            hull = hulls[(a, b)] = bounds.profile_hull(self.z.pieces, a, b)
        return hull  # type: ignore[return-value]


def _run_under(xs: list[float], f: float, d: float) -> tuple[int, int]:
    """The run [i, j) of sorted ``xs`` [m] under a sole at f [m] of half length d: i the first with
    x - f >= -d, j the first after it with x - f > d (x - f rounds monotonically in x, so they bound one run):
    bisections on the nearby values f - d and f + d, then a fix-up of the few points where rounding makes
    the tests differ from them (no key called at each bisection step)."""
    n = len(xs)
    i = bisect.bisect_left(xs, f - d)
    while i > 0 and xs[i - 1] - f >= -d:
        i -= 1
    while i < n and not xs[i] - f >= -d:
        i += 1
    j = bisect.bisect_right(xs, f + d, lo=i)  # the first past it: x - f > d
    while j > 0 and xs[j - 1] - f > d:
        j -= 1
    while j < n and not xs[j] - f > d:
        j += 1
    return i, j


def sample_times(t0: float, t1: float) -> tuple[np.ndarray, bool]:
    """(``np.linspace(t0, t1, _SAMPLES)`` [s], bit for bit, whether they are sorted), without linspace's call
    overhead: the same arithmetic (0, 1, 2 ... times the step (t1 - t0) / (_SAMPLES - 1), plus t0; the last
    one t1). With a step > 0 the times before the last are sorted (rounding is monotone)."""
    step = (t1 - t0) / (_SAMPLES - 1)
    if not step > 0.0 or not math.isfinite(step):
        ts = np.linspace(t0, t1, _SAMPLES)
        return ts, not bool((ts[1:] < ts[:-1]).any())
    ts = _GRID * step
    ts += t0
    ordered = float(ts[-2]) <= t1
    ts[-1] = t1
    return ts, ordered


_GRID = np.arange(_SAMPLES, dtype=float)
