"""The walker's swing leg (§4(c)): the sensed ground the swing must clear and the leg's reach along the
planned hip motion, handed to ``swing.py``'s two half paths (lift-off at the exchange, landing at mid-stance).

Where the swing kernel is built (``_c/swing.c``, see ``native``), ``_lift`` and ``_land`` hand the searches to
it whole: the map's points near the footholds and the numbers of the hip's orbit, lines and reach in, the chosen
path out (the Python search's, bit for bit; tests/test_swing_compiled.py); the rare candidate it cannot decide
goes to the Python's check (``swing.candidate_fits``), a search it cannot take to the Python search below.

``SwingLegs`` is a part of ``walk.Walker`` (a mixin): it reads the walker's support phase, the sensed
profile and the parameters, and changes nothing but its own caches: the sensed points, and the boxes of
support-leg hip offsets its joint-limit bounds passed (``SureStance``: what a later step asks is mostly inside).
"""

from __future__ import annotations

import functools
import math

import numpy as np

from . import native
from .controller import ConstraintLine, SwingPath
from .ground_map import GroundMap
from .log import Point
from .params import WalkParams
from .quintic import State
from .robot import MeltranModel
from .support import Support
from .swing import _OBSTACLE, Ground, Reach, candidate_fits, land_candidate, land_path, lift_candidate, lift_path
from .swing_bounds import Box, line_range, lipm_range

_K = native.load("swing")  # the searches compiled (``_c/swing.c``), or None: the Python search below
_UNDECIDED = 0  # the kernel's answer for a candidate it hands back (1: it fits; 2: none fits, the last)

_GROUND_WINDOW = 0.25  # [m] the swing looks at the sensed profile this far around its footholds
_KERNEL_WINDOW = 0.12  # [m] ... the compiled search this far (3 sole half lengths: the sole, some overshoot)
_REACH_SLACK = 0.004  # [m] a swing keeps the leg this much inside its reach (the CoM tracks within ~3 mm)
_GROW = 0.01  # [m] how far SureStance grows a box of offsets that passes before it keeps it
_SURE = 8  # [-] the boxes SureStance keeps


class SwingLegs:
    """The swing paths of the walker's legs through what the sensor saw (see the module docstring)."""

    model: MeltranModel
    params: WalkParams
    map: GroundMap
    t: float  # [s]
    _support: Support
    _swing_rest: Point  # [m] where the swing sole stands until it first moves
    _t_ds: float  # [s] double support time
    _sensed: tuple[np.ndarray, np.ndarray]  # (x, z) [m] of the tread known at the start, as points

    def _ground(self, a: float, b: float) -> Ground:
        """The sensed profile (and the tread known at the start) near [a, b] [m], as the swing's obstacle map.

        Sorted by x, equal x in the order known tread first, then as sensed; O(log n) plus the window.
        """
        lo, hi = min(a, b) - _GROUND_WINDOW, max(a, b) + _GROUND_WINDOW
        known_x, known_z = self._sensed
        px, pz = self.map.profile_between(lo, hi)
        if not len(known_x) or known_x[-1] < lo or known_x[0] > hi:  # no known point near (they are sorted):
            return Ground(px, pz, self.model.d)  # sorted already (the lists: an array made only if one is asked for)
        near = (known_x >= lo) & (known_x <= hi)
        xs = np.concatenate([known_x[near], np.array(px, dtype=float)])
        zs = np.concatenate([known_z[near], np.array(pz, dtype=float)])
        order = np.argsort(xs, kind="stable")
        return Ground(xs[order], zs[order], self.model.d)

    def _land(self, end: Point, t1: float, clearance: float) -> SwingPath:
        """The latter half of the swing: from the sole's state now to rest on ``end`` at t1 [s]."""
        swing, t = self._support.swing, self.t
        start = ((self._swing_rest[0], 0.0, 0.0), (self._swing_rest[1], 0.0, 0.0)) if swing is None else swing.state(t)
        if _K is not None:
            path = self._land_compiled(start, end, t1, clearance)
            if path is not None:
                return path
        x0 = start[0][0]
        ground = self._ground(x0, end[0])
        top = max(ground.top(min(x0, end[0]) - ground.d, max(x0, end[0]) + ground.d), end[1])
        reach = self._reach(self._support)
        return land_path(start, end, t, t1, ground, top, self.params.swing_margin, clearance, reach)

    def _lift(self, old: Support, new: Support) -> SwingPath:
        """The first half of the new swing: from the old foothold over R, clearing the sensed ground on to where
        the next foothold may be (s_max on) if the leg can, else the ground between (the second half, planned at
        mid-stance, rises further if the ground on to the next foothold needs it)."""
        p = self.params
        far = new.x + (p.s_max if new.x >= old.x else -p.s_max)
        if _K is not None:
            path = self._lift_compiled(old, new, far)
            if path is not None:
                return path
        ground = self._ground(old.x, far)
        t0, reach, start = new.t_start + self._t_ds / 2, self._reach(new), (old.x, old.z)
        floor = max(old.z, new.z)
        for a, b, strict in ((old.x, far, True), (old.x, new.x, False)):
            top = max(ground.top(min(a, b) - ground.d, max(a, b) + ground.d), floor)
            path = lift_path(start, new.x, t0, new.orbit.t_bar, ground, top, p.swing_margin, p.swing_clearance, reach,
                             strict=strict)  # fmt: skip
            if path is not None:
                return path
        raise AssertionError("a lift path that is not strict is always returned")

    def _lift_compiled(self, old: Support, new: Support, far: float) -> SwingPath | None:
        """``_lift`` by the compiled searches (``_c/swing.c``: both lift_path calls, the ground's tops, the samples'
        checks), the candidate it cannot decide by the Python's ``candidate_fits``; None if it cannot take them."""
        p, d, kernel = self.params, self.model.d, _K
        assert kernel is not None
        hip, reach, legs = self._reach_numbers(new)
        if legs is None:  # no joint bounds for this model: the kernel would hand every candidate back
            return None
        xs, zs, lo, hi = self._ground_points(old.x, far)
        t0, t_mid, start = new.t_start + self._t_ds / 2, new.orbit.t_bar, (old.x, old.z)
        first = 0
        while True:
            out = kernel.lift(xs, zs, hip, reach, legs, first, d, p.swing_margin, p.swing_clearance, new.x, new.z_true,
                              lo, hi, t0, t_mid, old.x, old.z, new.x, far, max(old.z, new.z), start)  # fmt: skip
            if out is None:
                return None
            status, k, apex, _, path = out
            if path is None:  # not built there (the Python raises, or its numbers are not finite)
                path = lift_candidate(start, new.x, t0, t_mid, apex, k % 20)
            if status != _UNDECIDED or k == 39:  # (the last, undecided, is the non-strict search's answer either way)
                return path
            ground = Ground(xs, zs, d)
            if candidate_fits(path, ground, old.z + _OBSTACLE, p.swing_margin, old.x, self._reach(new)):
                return path
            first = k + 1

    def _land_compiled(self, start: tuple[State, State], end: Point, t1: float, clearance: float) -> SwingPath | None:
        """``_land`` by the compiled search (as ``_lift_compiled``); None if it cannot take it."""
        p, d, sp, t, kernel = self.params, self.model.d, self._support, self.t, _K
        assert kernel is not None
        (x0, vx0, ax0), (z0, vz0, az0) = start
        hip, reach, legs = self._reach_numbers(sp)
        if legs is None:  # (as in _lift_compiled)
            return None
        xs, zs, lo, hi = self._ground_points(x0, end[0])
        first = 0
        while True:
            out = kernel.land(xs, zs, hip, reach, legs, first, d, p.swing_margin, clearance, sp.x, sp.z_true, lo, hi,
                              t, t1, x0, vx0, ax0, z0, vz0, az0, end[0], end[1], end)  # fmt: skip
            if out is None:
                return None
            status, k, apex, grounded, path = out
            if path is None:
                path = land_candidate(start, end, t, t1, apex, grounded, k)
            if status != _UNDECIDED or k == (14 if grounded else 24):
                return path
            above = (max(z0, end[1]) if grounded else end[1]) + _OBSTACLE  # land_path's
            if candidate_fits(path, Ground(xs, zs, d), above, p.swing_margin, end[0], self._reach(sp)):
                return path
            first = k + 1

    def _ground_points(self, a: float, b: float) -> tuple[list[float], list[float], float, float]:
        """The compiled search's ground: the points (x, z) [m] of ``_ground(a, b)`` with lo <= x <= hi [m], as
        lists (the map's own, unless the known tread is near), and lo, hi: within _KERNEL_WINDOW of a and b (the
        kernel declines a search that would look further; the Python search then takes _GROUND_WINDOW)."""
        window = max(_KERNEL_WINDOW, 3.0 * self.model.d)  # (a longer sole looks further)
        lo, hi = min(a, b) - window, max(a, b) + window
        known = self.__dict__.get("_known_span")
        if known is None or known[0] is not self._sensed:  # the known tread's span, as floats (once)
            known_x = self._sensed[0]
            span = (float(known_x[0]), float(known_x[-1])) if len(known_x) else (math.inf, -math.inf)
            known = self.__dict__["_known_span"] = (self._sensed, *span)
        if known[2] < lo or known[1] > hi:  # (none: inf < lo is False, inf > hi is True)
            return (*self.map.profile_between(lo, hi), lo, hi)
        ground = self._ground(a, b)  # with the known tread's points (window _GROUND_WINDOW)
        lo, hi = min(a, b) - _GROUND_WINDOW, max(a, b) + _GROUND_WINDOW
        return np.asarray(ground.x, dtype=float).tolist(), np.asarray(ground.z, dtype=float).tolist(), lo, hi

    def _reach_numbers(self, sp: Support) -> tuple[tuple[float, ...], tuple[float, float, float], tuple | None]:
        """``_reach(sp)`` as the compiled search takes it: the planned hip's numbers (the orbit of eq 3, its hold,
        the constraint lines and their blend), the reach (r_min, r_max, ankle) [m] and the joint-limit bounds'
        numbers (``_legs_numbers``)."""
        orbit, line_in, line_out = sp.orbit, sp.line_in, sp.line_out if sp.planned else None
        hold = orbit.t_bar if sp.rest_until is not None else math.inf
        out = (0.0, 0.0, 0.0, 0.0) if line_out is None else (1.0, line_out.a[0], line_out.a[1], line_out.slope)
        hip = (sp.x, orbit.x_bar, orbit.t_c * orbit.v_bar, orbit.t_bar, orbit.t_c, hold, line_in.a[0], line_in.a[1],
               line_in.slope, *out, sp.t_plan, self.params.line_blend)  # fmt: skip
        reach, legs = self._legs_numbers()
        return hip, reach, legs  # type: ignore[return-value]

    def _legs_numbers(self) -> tuple[tuple[float, float, float], tuple[float, ...] | None]:
        """The model's reach (r_min, r_max, ankle) [m] as ``_reach`` gives it, and what the compiled joint-limit
        bounds take (``LegBounds._bounds_of``'s numbers: thigh, shank [m], the reach [m], the joints' limits
        [rad], the hip shift _REACH_SLACK [m], the body pitch's range [rad]; None where the model's legs are not
        bounded so), once per walker and pitch error."""
        of = self.__dict__.setdefault("_legs_numbers_of", {})
        kept = of.get(self.params.pitch_error)
        if kept is None:
            model = self.model
            r_min, r_max = model.reach
            reach = (r_min + _REACH_SLACK, r_max - _REACH_SLACK, model.ankle_height)
            alike = model._limits_alike
            legs = None
            if model._bounded and alike is not None:
                tilt = _reach_cases(self.params.pitch_error)[2]
                limits = [v for pair in alike for v in pair]
                legs = (model.thigh, model.shank, *model.reach, *limits, _REACH_SLACK, *tilt)
            kept = of[self.params.pitch_error] = (reach, legs)
        return kept  # type: ignore[no-any-return]

    def _reach(self, sp: Support) -> Reach:
        """The leg's reach along the hip's planned motion in support phase ``sp`` (eq 3 and the lines)."""
        orbit, blend, line_out = sp.orbit, self.params.line_blend, sp.line_out if sp.planned else None
        hold = orbit.t_bar if sp.rest_until is not None else math.inf
        t_mid = sp.t_plan

        line_in = sp.line_in
        x_bar, t_bar, t_c, sinh_scale = orbit.x_bar, orbit.t_bar, orbit.t_c, orbit.t_c * orbit.v_bar
        k_in, k_out = line_in.slope, 0.0 if line_out is None else line_out.slope  # [-] (properties: once)

        def hip(t: np.ndarray) -> np.ndarray:  # hip_height, vectorised (each search asks once, at its samples)
            tau = np.subtract(np.minimum(t, hold) if hold < math.inf else t, t_bar)  # min(t, inf) is t
            tau /= t_c
            out = np.empty((2, len(t)))  # (N, 2) as its transpose: the x and z columns are contiguous
            # in place, the same operations in the same order (+ and * commute exactly in IEEE arithmetic):
            x = np.cosh(tau, out=out[0])  # x = sp.x + x_bar cosh(tau) + (t_c v_bar) sinh(tau), eq (3)
            x *= x_bar
            x += sp.x
            sinh = np.sinh(tau)
            sinh *= sinh_scale
            x += sinh
            z = _on_line(line_in, x, out[1])
            if line_out is not None and len(t) and t.item(t.argmax()) > t_mid:  # else the blend changes nothing
                _blend(z, _on_line(line_out, x, tau), t, t_mid, blend)  # tau is not needed any more
            return out.T

        def hip_box(a: float, b: float) -> Box | None:  # hip's box over [a, b] [s] (swing_bounds)
            blended = line_out is not None and b > t_mid  # by the time itself: a held x still blends (hip())
            if hold < math.inf:
                a, b = min(a, hold), min(b, hold)
            if not t_c > 0.0:
                return None
            x = lipm_range(sp.x, x_bar, sinh_scale, ((a - t_bar) / t_c, (b - t_bar) / t_c))
            if x is None:
                return None
            z = line_range(line_in.a, k_in, x)
            if z is not None and line_out is not None and blended:  # between the two lines
                out = line_range(line_out.a, k_out, x)
                z = None if out is None else (min(z[0], out[0]), max(z[1], out[1]))
            return None if z is None else (x[0], x[1], z[0], z[1])

        pitch, shift, tilt = _reach_cases(self.params.pitch_error)
        swing_row = 0 if sp.foot == "right" else 1  # row 0: the left leg
        within, stance_ok, foot = self.model.bounds_within, self._sure_stance(tilt), (sp.x, sp.z_true)

        # each leg by its own bounds (at least as conclusive as one bound on the union of their ranges): the
        # swing leg's first (it fails more often), the support leg's from the boxes it passed before (SureStance)
        def bounds(hips: np.ndarray, r: tuple[float, float], ratio: tuple[float, float], z_low: float) -> bool:
            box = (*_extremes(hips[:, 0]), *_extremes(hips[:, 1]))
            return within(r, ratio, z_low, _REACH_SLACK, tilt) and stance_ok(box, foot)  # type: ignore[arg-type]

        def box_joints(hips: Box, r: tuple[float, float], ratio: tuple[float, float], z_low: float) -> bool:
            return within(r, ratio, z_low, _REACH_SLACK, tilt) and stance_ok(hips, foot)

        def joints(hips: np.ndarray, soles: np.ndarray) -> bool:  # the legs' angles within the URDF's limits
            sx, sz = np.empty((2, len(soles))), np.empty((2, len(soles)))
            sx[swing_row], sx[1 - swing_row] = soles[:, 0], sp.x
            sz[swing_row], sz[1 - swing_row] = soles[:, 1], sp.z_true
            return self.model.within_limits(hips[:, 0] + shift, hips[:, 1], pitch, sx, sz)  # one numpy pass

        r_min, r_max = self.model.reach
        return Reach(
            hip,
            r_min + _REACH_SLACK,
            r_max - _REACH_SLACK,
            self.model.ankle_height,
            joints,
            bounds,
            hip_box,
            box_joints,
        )

    def _sure_stance(self, tilt: tuple[float, float]) -> SureStance:
        """The support leg's ``SureStance`` for body pitch within ``tilt`` = (min, max) [rad], one per walker
        (kept across its searches: the support leg's hip offsets are much the same step after step)."""
        kept = self.__dict__.setdefault("_sure_stance_of", {})
        sure = kept.get(tilt)
        if sure is None:
            sure = kept[tilt] = SureStance(self.model, tilt)
        return sure


class SureStance:
    """``MeltranModel.box_bounds`` and ``bounds_within`` (hip shifted by +-_REACH_SLACK, body pitch within
    ``tilt``) for a leg standing on ``foot`` under hips anywhere in a box, answered first from the boxes of hip
    minus foot offsets they said True for before: offsets inside one of those are offsets its bound covers, so
    True as well. A box that passes is kept grown by ``_GROW`` [m] if the bounds say True for the grown one
    (the next steps' boxes are likely inside it), else as it is; at most ``_SURE`` boxes, newest first. (A box
    lost or kept twice by a copy of the walker taken meanwhile costs only time: each box stays true.)"""

    def __init__(self, model: MeltranModel, tilt: tuple[float, float]) -> None:
        self.model, self.tilt = model, tilt
        self.sure: list[Box] = []

    def __call__(self, hips: Box, foot: Point) -> bool:
        """Is the standing leg within its joint limits for every hip in ``hips`` = (x_lo, x_hi, z_lo, z_hi)?"""
        base = foot[1] + self.model.ankle_height  # the offsets as box_bounds computes them (hip - ankle)
        x_lo, x_hi, z_lo, z_hi = hips[0] - foot[0], hips[1] - foot[0], hips[2] - base, hips[3] - base
        if not (x_lo <= x_hi and z_lo <= z_hi):  # out of order (or NaN): box_bounds says None, so do the bounds
            return False
        sure = self.sure
        for k, s in enumerate(sure):
            if s[0] <= x_lo and x_hi <= s[1] and s[2] <= z_lo and z_hi <= s[3]:
                if k:
                    sure.insert(0, sure.pop(k))
                return True
        g = _GROW
        if self._within((x_lo - g, x_hi + g, z_lo - g, z_hi + g)):
            sure.insert(0, (x_lo - g, x_hi + g, z_lo - g, z_hi + g))
        elif self._within((x_lo, x_hi, z_lo, z_hi)):
            sure.insert(0, (x_lo, x_hi, z_lo, z_hi))
        else:
            return False
        del sure[_SURE:]
        return True

    def _within(self, offsets: Box) -> bool:
        """The bounds for hip - ankle offsets in the box (box_bounds over a foot whose ankle is at 0: exactly
        these offsets, as -a + a is 0)."""
        model = self.model
        box = model.box_bounds((offsets[0], offsets[1]), (offsets[2], offsets[3]), (0.0, -model.ankle_height))
        return box is not None and model.bounds_within(*box, _REACH_SLACK, self.tilt)


def _blend(z: np.ndarray, z_out: np.ndarray, t: np.ndarray, t_mid: float, blend: float) -> None:
    """z [m] on the constraint line in blended into z_out (the line out, overwritten) over ``blend`` [s] after
    t_mid [s] (the lines' corner rounded, Fig 9): z + w (z_out - z), w the minimum-jerk weight of
    (t - t_mid) / blend clamped into [0, 1]; where w is 0, z + 0 (or -0) is z."""
    if blend <= 0.0:
        s = np.where(t > t_mid, 1.0, 0.0)
    else:
        s = t - t_mid
        s /= blend
        np.minimum(np.maximum(s, 0.0, out=s), 1.0, out=s)  # 0 up to t_mid
    w = s * 6.0  # w = s^3 (10 + s (-15 + 6 s)), minimum_jerk
    w += -15.0
    w *= s
    w += 10.0
    w *= s * s * s
    z_out -= z
    z_out *= w
    z += z_out


def _on_line(line: ConstraintLine, x: np.ndarray, out: np.ndarray) -> np.ndarray:
    """The heights [m] of the constraint line at the hip's x [m], ``a_z + slope (x - a_x)``, into ``out``."""
    np.subtract(x, line.a[0], out=out)
    out *= line.slope
    out += line.a[1]
    return out


def _extremes(a: np.ndarray) -> tuple[float, float]:
    """(min, max) of an array (NaN if it holds one: argmin and argmax find it)."""
    return a.item(a.argmin()), a.item(a.argmax())


@functools.lru_cache(maxsize=8)
def _reach_cases(tilt: float) -> tuple[np.ndarray, np.ndarray, tuple[float, float]]:
    """The cases the joint limits are checked in: body pitch +-tilt [rad] and the hip shifted by +-_REACH_SLACK
    [m], as (cases, 1, 1) arrays (not to be written to: they are shared), and the pitches' (min, max) [rad]."""
    cases = [(a, dx) for a in sorted({tilt, -tilt}) for dx in (-_REACH_SLACK, _REACH_SLACK)]
    pitch = np.array([a for a, _ in cases])[:, None, None]
    return pitch, np.array([dx for _, dx in cases])[:, None, None], (float(pitch.min()), float(pitch.max()))
