"""Cheap conclusive bounds on the leg IK of Meltran II (§3): does a leg surely reach its sole within the URDF's
joint limits for every hip in a box or along rows, without computing an angle per instant? True only if the
exact check (``leg_ik.LegIK.configurations``, ``within_limits``) says so; False says nothing.

``LegBounds`` is a part of ``robot.MeltranModel`` (a mixin over ``LegIK``): the recorder's reach check
(``surely_reach``) and the swing search's joint-limit checks (``bounds_within``, ``box_within``) ask it first.
Lengths in [m], angles in [rad].
"""

from __future__ import annotations

import functools
import math

import numpy as np

from .leg_ik import _TOL, LegIK, _extremes

_ANGLE_MARGIN = 1e-6  # [rad] a bound clears a limit by this much: >> the ~1e-7 rad the law of cosines can round off
_GROW = (0.02, 0.005)  # [m], [rad] how far _box_surely grows a box (and a pitch range off 0) before bounding it
_SURE_BOXES = 8  # [-] the boxes _box_surely keeps
_FAR = 1e4  # [m] offsets up to this long round off by less than 1e-11 m (4 ulp)
_LENGTH_MARGIN = 1e-10  # [m] a bound on a length covers this much rounding (> a few ulp of coordinates up to 10 km)


class LegBounds(LegIK):
    """The legs' reach bounds of ``MeltranModel`` (see the module docstring)."""

    def surely_reach(
        self,
        hip: np.ndarray,
        pitch: tuple[float, float],
        left_sole: np.ndarray | tuple[float, float],
        right_sole: np.ndarray | tuple[float, float],
    ) -> bool:
        """A cheap sufficient condition for ``configurations`` finding every instant reachable (its index == N):
        True only if it is; False says nothing. ``hip`` (N, 2) world (x, z) [m]; each sole (N, 2), or one
        point (x, z) [m] for a foot that stands; ``pitch`` the (min, max) body pitch [rad] over the instants.

        Per leg a box of the hip-to-sole offsets goes through ``box_within`` (its corners bound the hip-ankle
        distance and direction, hence the angles: ``bounds_within``): the hips' box less a standing sole, or
        the box of the hip-minus-sole rows of a moving one (its ankle height is taken off the box: a rounding
        _LENGTH_MARGIN covers). The extremes come from one maximum over the rows and their negatives (-max(-a)
        is min(a) exactly), no angle is computed per instant."""
        return self.surely_reach_over(hip, pitch, left_sole, right_sole)[0]

    def surely_reach_over(
        self,
        hip: np.ndarray,
        pitch: tuple[float, float],
        left_sole: np.ndarray | tuple[float, float],
        right_sole: np.ndarray | tuple[float, float],
        slack: float = 0.0,
    ) -> tuple[bool, tuple[float, float, float, float] | None]:
        """(``surely_reach``, the hips' box (x_min, x_max, z_min, z_max) [m] it bounded them by, or None when
        it made none): the box comes at no cost with the bounds, and the sensor's footprints take it
        (``UltrasonicSensor.read_many``). A NaN hip makes the box NaN.

        ``slack`` [m]: the rows of a moving sole may lie up to that far (in x and in z) from those the exact
        check takes, less the rounding of the offsets to them (a few ulp of offsets up to _FAR: beyond it the
        bounds say nothing); each such box is widened by it, so it holds the offsets to the true rows."""
        if not self._bounded:
            return False, None
        hip_t, soles = hip.T, (left_sole, right_sole)
        paths = [sole for sole in soles if isinstance(sole, np.ndarray)]
        m = 2 + 2 * len(paths)
        rows = np.empty((2 * m, len(hip)))  # the offsets, then their negatives: one maximum gives both extremes
        rows[:2] = hip_t
        for k, path in enumerate(paths):
            np.subtract(hip_t, path.T, out=rows[2 + 2 * k : 4 + 2 * k])
        np.negative(rows[:m], out=rows[m:])
        top = np.maximum.reduce(rows, axis=1).tolist()  # (NaN: no box)
        hips = (-top[m], top[0], -top[m + 1], top[1])
        k = 2
        for sole in soles:
            if isinstance(sole, np.ndarray):
                box = (-top[m + k] - slack, top[k] + slack, -top[m + k + 1] - slack, top[k + 1] + slack)
                k += 2
                if slack and not max(box[1], box[3], -box[0], -box[2]) <= _FAR:
                    return False, hips
            else:  # the exact check's offsets hip - sole from the hips' extremes (rounding is monotone)
                box = (hips[0] - sole[0], hips[1] - sole[0], hips[2] - sole[1], hips[3] - sole[1])
            if not self._box_surely(box, pitch):
                return False, hips
        return True, hips

    def _box_surely(self, box: tuple[float, float, float, float], pitch: tuple[float, float]) -> bool:
        """``box_within`` for hip-minus-sole offsets anywhere in box = (x_lo, x_hi, z_lo, z_hi) [m] and body
        pitch in ``pitch`` = (min, max) [rad], deciding first by the boxes it said True for before (kept in
        ``_sure_boxes``, each grown beyond the box asked about): a box inside one of them is surely reachable
        as well (each point of it is a point of the larger), and the walk's stretches mostly fall inside."""
        x_lo, x_hi, z_lo, z_hi = box
        p_lo, p_hi = pitch
        sure = self._sure_boxes
        for k, (bx_lo, bx_hi, bz_lo, bz_hi, bp_lo, bp_hi) in enumerate(sure):
            if bx_lo <= x_lo and x_hi <= bx_hi and bz_lo <= z_lo and z_hi <= bz_hi and bp_lo <= p_lo and p_hi <= bp_hi:
                if k:  # to the front: the next stretch's box is likely inside it again
                    sure.insert(0, sure.pop(k))
                return True
        g, gp = _GROW
        grown = (x_lo - g, x_hi + g, z_lo - g, z_hi + g, p_lo - gp if p_lo else 0.0, p_hi + gp if p_hi else 0.0)
        if self._offsets_within(grown[:4], grown[4:]):
            sure.insert(0, grown)
            del sure[_SURE_BOXES:]
            return True
        return self._offsets_within(box, pitch)

    def _offsets_within(self, box: tuple[float, ...], pitch: tuple[float, float]) -> bool:
        """``box_within`` for hip-minus-sole offsets in box = (x_lo, x_hi, z_lo, z_hi) [m]."""
        bounds = self.box_bounds((box[0], box[1]), (box[2], box[3]), (0.0, 0.0))
        return bounds is not None and self._bounds_of(*bounds, 0.0, pitch)

    @functools.cached_property
    def _sure_boxes(self) -> list[tuple[float, float, float, float, float, float]]:
        """Boxes of (x_lo, x_hi, z_lo, z_hi) [m] hip-minus-sole offsets and (min, max) pitch [rad] that
        ``box_within`` said True for, newest first (at most _SURE_BOXES): what ``_box_surely`` asks first.
        (Shared by the threads using the model: each box stays true, a lost insertion only costs time.)"""
        return []

    def surely_within(
        self,
        hip_x: np.ndarray,
        hip_z: np.ndarray,
        sole_x: np.ndarray | float,
        sole_z: np.ndarray | float,
        shift: float,
        pitch: tuple[float, float],
    ) -> bool:
        """A cheap sufficient condition for ``within_limits`` on one leg: True only if, with the hips (N,) [m]
        moved in x by anything in [-shift, shift] [m] and any body pitch in ``pitch`` = (min, max) [rad], the
        leg reaches the soles (N,) (or one sole) [m] with every angle inside its limits by _ANGLE_MARGIN, so
        that the exact check says True as well; False says nothing (then ask ``within_limits``).

        Bounds instead of angles: the direction psi = atan(ndx / ndz) of the hip seen from the ankle (ndz > 0)
        and the distance r; r fixes the knee and the leg triangle's two other angles, alpha at the hip and beta
        at the ankle (knee = alpha + beta), each decreasing in r (``_bounded``). The hip angle is
        psi - alpha - pitch, the ankle's -(psi + beta): each is bounded by the extremes of psi and r."""
        ndx = hip_x - sole_x
        ndz = hip_z - (sole_z + self.ankle_height)  # the exact check's numbers (hip pitch axes on the hip)
        z_low = _extremes(ndz)[0]
        if not z_low > 0.0:  # NaN too
            return False
        return self.bounds_within(_extremes(np.hypot(ndx, ndz)), _extremes(ndx / ndz), z_low, shift, pitch)

    def bounds_within(
        self,
        r: tuple[float, float],
        ratio: tuple[float, float],
        z_low: float,
        shift: float,
        pitch: tuple[float, float],
    ) -> bool:
        """``surely_within`` from the extremes of one leg's hip-ankle distances r [m] and directions ndx / ndz
        [-] at the unshifted hips, and the lowest ndz [m] (the hip's height above the ankle)."""
        return self._bounds_of(r, ratio, z_low, shift, pitch)

    def _bounds_of(
        self, r: tuple[float, float], ratio: tuple[float, float], z_low: float, shift: float, pitch: tuple[float, float]
    ) -> bool:
        """``bounds_within`` (the recorder's checks call it here, the swing search's through the public name)."""
        if not self._bounded or not z_low > 0.0:
            return False
        dq = (shift + _LENGTH_MARGIN) / z_low  # what the shift and the rounding of ndx change in ndx / ndz
        q_low, q_high = ratio[0] - dq - 1e-12 * abs(ratio[0]), ratio[1] + dq + 1e-12 * abs(ratio[1])
        return self._bounds_within(
            (r[0] - shift - _LENGTH_MARGIN, r[1] + shift + _LENGTH_MARGIN), (q_low, q_high), pitch
        )

    def box_within(
        self,
        hip_x: tuple[float, float],
        hip_z: tuple[float, float],
        sole: tuple[float, float],
        shift: float,
        pitch: tuple[float, float],
    ) -> bool:
        """``surely_within`` for one sole (x, z) [m] and hips anywhere in the box hip_x x hip_z = (min, max) [m]."""
        box = self.box_bounds(hip_x, hip_z, sole)
        return box is not None and self.bounds_within(*box, shift, pitch)

    def box_bounds(
        self, hip_x: tuple[float, float], hip_z: tuple[float, float], sole: tuple[float, float]
    ) -> tuple[tuple[float, float], tuple[float, float], float] | None:
        """What ``bounds_within`` needs of hips anywhere in the box hip_x x hip_z = (min, max) [m] over one
        sole (x, z) [m]: the (min, max) distance and ndx / ndz, from the box's corners and its point nearest
        the ankle, and the lowest ndz; None if the box reaches down to the ankle's height."""
        x_lo, x_hi = hip_x[0] - sole[0], hip_x[1] - sole[0]
        z_lo, z_hi = hip_z[0] - (sole[1] + self.ankle_height), hip_z[1] - (sole[1] + self.ankle_height)
        if not (z_lo > 0.0 and x_lo <= x_hi and z_lo <= z_hi):  # NaN too
            return None
        near = 0.0 if x_lo <= 0.0 <= x_hi else min(abs(x_lo), abs(x_hi))
        r = (math.hypot(near, z_lo), math.hypot(max(abs(x_lo), abs(x_hi)), z_hi))
        return r, (x_lo / (z_lo if x_lo < 0.0 else z_hi), x_hi / (z_hi if x_hi < 0.0 else z_lo)), z_lo

    def _bounds_within(self, r: tuple[float, float], ratio: tuple[float, float], pitch: tuple[float, float]) -> bool:
        """Are the angles of every leg with hip-ankle distance in r [m], ndx / ndz in ratio and body pitch in
        ``pitch`` [rad] inside the limits (with the slack) by _ANGLE_MARGIN? (``surely_within``)"""
        r_bent, r_straight = r
        reach = self.reach
        if not (reach[0] - _TOL <= r_bent and r_straight <= reach[1] + _TOL):
            return False
        l1, l2 = self.thigh, self.shank  # (knee, alpha, beta = knee - alpha) at both ends, ``_knee_thigh``'s formulas
        c = (r_straight * r_straight - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)
        c = c if c > -1.0 else -1.0  # max(-1.0, c), then min(1.0, c): NaN goes to -1.0, then stays
        knee_s = math.acos(c if c < 1.0 else 1.0)  # the straightest leg: the smallest knee, alpha and beta
        alpha_s = math.atan2(l2 * math.sin(knee_s), l1 + l2 * math.cos(knee_s))
        beta_s = knee_s - alpha_s
        c = (r_bent * r_bent - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)
        c = c if c > -1.0 else -1.0
        knee_b = math.acos(c if c < 1.0 else 1.0)  # the most bent: the largest
        alpha_b = math.atan2(l2 * math.sin(knee_b), l1 + l2 * math.cos(knee_b))
        beta_b = knee_b - alpha_b
        psi_low, psi_high = math.atan(ratio[0]), math.atan(ratio[1])
        (h_lo, h_hi), (k_lo, k_hi), (a_lo, a_hi) = self._limits_alike or ((0.0, 0.0),) * 3
        m = _ANGLE_MARGIN
        return (
            h_lo + m <= psi_low - alpha_b - pitch[1]
            and psi_high - alpha_s - pitch[0] <= h_hi - m
            and (k_lo <= 0.0 or k_lo + m <= knee_s)  # an arc cosine is never below 0 nor above pi
            and (k_hi >= math.pi or knee_b <= k_hi - m)
            and a_lo + m <= -(psi_high + beta_b)
            and -(psi_low + beta_s) <= a_hi - m
        )

    @functools.cached_property
    def _bounded(self) -> bool:
        """Can ``surely_within`` bound the angles? The hip pitch axes on the hip, both legs' limits alike, and
        alpha and beta decreasing in r over the whole reach: r^2 >= |thigh^2 - shank^2| (the law of cosines)."""
        l1, l2 = self.thigh, self.shank
        r_low = self.reach[0] - 2.0 * _TOL
        return self._offsets_zero and self._limits_alike is not None and r_low > 0.0 and r_low**2 >= abs(l1**2 - l2**2)
