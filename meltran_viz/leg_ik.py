"""The leg IK of Meltran II (§3): closed-form planar two-link inverse kinematics from the hip pitch axis to
the ankle, knee bent forward, foot flat, and the URDF's joint limits; for one instant (``configuration``,
``leg_angles``) and for N instants at once (``configurations``, ``within_limits``: the same arithmetic with numpy).

``LegIK`` is a part of ``robot.MeltranModel`` (a mixin): it reads the lengths, limits and leg indices the model
loads from the URDF, and changes nothing. Lengths in [m], angles in [rad].
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from .errors import ParameterError, UnreachableError

LEGS = ("left", "right")
_LEG_JOINTS = ("hip_pitch", "knee", "ankle")
_TOL = 1e-9  # [m], [rad] slack on reach and joint limits for round-off


@dataclass(frozen=True)
class Leg:
    """Indices and hip-frame offset of one leg's planar chain."""

    name: str
    q_index: tuple[int, int, int]  # hip, knee, ankle positions in q
    joint_ids: tuple[int, int, int]  # hip, knee, ankle Pinocchio joint ids
    sole_frame: int
    hip_offset: tuple[float, float]  # [m] hip pitch axis from the hip frame, body (x, z)
    lower: tuple[float, ...]  # [rad] hip, knee, ankle lower limits
    upper: tuple[float, ...]  # [rad] upper limits


def _extremes(a: np.ndarray) -> tuple[float, float]:
    """(min, max) of an array, NaN if it holds one (argmin/argmax find the first NaN), by index: cheaper than
    a.min() and a.max()."""
    flat = a.ravel()
    return flat.item(flat.argmin()), flat.item(flat.argmax())


def _columns(indices: object) -> slice | list[int]:
    """The q columns of a joint in both legs (left, right): a slice if they can be one (a view, not a copy)."""
    a, b = list(indices)  # type: ignore[call-overload]
    return slice(a, b + 1, b - a) if b > a else [a, b]


class LegIK:
    """The legs' IK and limits of ``MeltranModel`` (see the module docstring)."""

    nq: int
    legs: dict[str, Leg]
    thigh: float  # [m]
    shank: float  # [m]
    ankle_height: float  # [m]
    reach: tuple[float, float]  # [m]
    _hip_in_body: tuple[float, float]  # [m]

    def configuration(
        self,
        hip: tuple[float, float],
        pitch: float,
        left_sole: tuple[float, float],
        right_sole: tuple[float, float],
        *,
        check_limits: bool = True,
    ) -> np.ndarray:
        """q (9,) from hip world (x, z) [m], body pitch [rad] and the two soles' world (x, z) [m].

        Closed-form planar two-link IK from the hip pitch axis to the ankle (the
        ankle axis lies ``ankle_height`` above the sole), knee bent forward, foot
        flat. Raises UnreachableError naming the leg when the ankle is out of
        reach or (``check_limits``) a joint would leave its URDF limits.
        """
        q = np.zeros(self.nq)
        c, s = math.cos(pitch), math.sin(pitch)
        hx, hz = self._hip_in_body
        q[0] = hip[0] - (c * hx + s * hz)
        q[1] = hip[1] - (-s * hx + c * hz)
        q[2] = pitch
        for leg, sole in ((self.legs["left"], left_sole), (self.legs["right"], right_sole)):
            angles = self._leg_ik(leg, hip, c, s, pitch, sole)
            if check_limits:
                self._check_limits(leg, angles, sole)
            q[list(leg.q_index)] = angles
        return q

    def configurations(
        self, hip: np.ndarray, pitch: np.ndarray, left_sole: np.ndarray, right_sole: np.ndarray
    ) -> tuple[np.ndarray, int]:
        """``configuration`` for N instants at once: (q (N, 9), index of the first unreachable instant or N).

        ``hip``, ``left_sole``, ``right_sole`` are (N, 2) world (x, z) [m], ``pitch`` (N,) [rad];
        the same closed-form IK and limit checks, vectorised with numpy (rows from the
        first unreachable one on are left as computed: call ``configuration`` on it for the error).
        """
        n = len(pitch)
        q = np.zeros((n, self.nq))
        if n == 0:
            return q, 0
        hx, hz = self._hip_in_body
        c = s = None
        if self._offsets_zero and hx == 0.0 and hz == 0.0:  # the body frame is the hip: no pitch turns an offset
            q[:, 0], q[:, 1] = hip[:, 0], hip[:, 1]  # hip - (c 0 + s 0) is the hip (but the sign of a zero)
        else:
            c, s = np.cos(pitch), np.sin(pitch)
            q[:, 0] = hip[:, 0] - (c * hx + s * hz)
            q[:, 1] = hip[:, 1] - (-s * hx + c * hz)
        q[:, 2] = pitch
        sx = np.empty((2, n))
        sx[0], sx[1] = left_sole[:, 0], right_sole[:, 0]
        sz = np.empty((2, n))
        sz[0], sz[1] = left_sole[:, 1], right_sole[:, 1]
        ndx, ndz = self._hip_to_ankle(hip[:, 0], hip[:, 1], c, s, sx, sz)
        r = np.hypot(ndx, ndz)
        r_min, r_max = _extremes(r)
        knee, thigh = self._knee_thigh(r, ndx, ndz, r_min, r_max)
        angles = (thigh - pitch, knee, -(thigh + knee))
        for columns, angle in zip(self._both_legs[4], angles, strict=True):
            q[:, columns] = angle.T
        if self._within(r_min, r_max, angles):
            return q, n
        each = np.asarray(self._each_within(r, angles).all(axis=0))
        bad = int(each.argmin())  # the first False (some row is)
        return q, n if each[bad] else bad

    def within_limits(
        self, hip_x: np.ndarray, hip_z: np.ndarray, pitch: np.ndarray, sole_x: np.ndarray, sole_z: np.ndarray
    ) -> bool:
        """Do the legs reach the soles within the URDF's limits at every instant? ``configurations``' verdict
        (its index == N), bit for bit, for arrays that broadcast to (..., 2, N): axis -2 the leg (0 left),
        ``hip_x``, ``hip_z`` (..., 1, N), ``pitch`` [rad] (..., 1, 1) or (..., 1, N); no q is built, and the
        distances are tested before any angle is computed."""
        c, s = (None, None) if self._offsets_zero else (np.cos(pitch), np.sin(pitch))
        ndx, ndz = self._hip_to_ankle(hip_x, hip_z, c, s, sole_x, sole_z)
        r = np.hypot(ndx, ndz)
        r_min, r_max = _extremes(r)
        if not self.reach[0] - _TOL <= r_min or not r_max <= self.reach[1] + _TOL:  # NaN: not within either
            return False
        knee, thigh = self._knee_thigh(r, ndx, ndz, r_min, r_max)
        return self._within(r_min, r_max, (thigh - pitch, knee, -(thigh + knee)))

    def _hip_to_ankle(
        self,
        hip_x: np.ndarray,
        hip_z: np.ndarray,
        c: np.ndarray | None,
        s: np.ndarray | None,
        sx: np.ndarray,
        sz: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray]:
        """(x, z) [m] from each leg's ankle axis to its hip pitch axis, broadcasting to (..., 2, N) (c, s: the
        cosine and sine of the body pitch): ``_leg_ik``'s -(dx, dz) exactly (IEEE subtraction is antisymmetric).
        Hip pitch axes on the hip (offsets 0): the turned offsets are zeros, and adding a zero changes no number
        (but the sign of a zero), so they are not added (and c, s may be None)."""
        ox, oz = self._both_legs[0], self._both_legs[1]
        if self._offsets_zero or c is None or s is None:
            return hip_x - sx, hip_z - (sz + self.ankle_height)
        return hip_x + c * ox + s * oz - sx, hip_z - s * ox + c * oz - (sz + self.ankle_height)

    def _knee_thigh(
        self, r: np.ndarray, ndx: np.ndarray, ndz: np.ndarray, r_min: float, r_max: float
    ) -> tuple[np.ndarray, np.ndarray]:
        """(knee angle, thigh's world angle) [rad] by the law of cosines, ``_leg_ik``'s arithmetic operation
        for operation. The knee's cosine is clamped into [-1, 1] unless the distances r_min..r_max [m] keep
        it inside by far more than its rounding (then the clamp changes nothing)."""
        l1, l2 = self.thigh, self.shank
        ck = r * r
        ck -= l1 * l1
        ck -= l2 * l2
        ck /= 2.0 * l1 * l2
        if not (abs(l1 - l2) + 1e-6 * (l1 + l2) <= r_min and r_max <= (l1 + l2) * (1.0 - 1e-9)):
            np.minimum(np.maximum(ck, -1.0, out=ck), 1.0, out=ck)
        knee = np.arccos(ck)
        return knee, np.arctan2(ndx, ndz) - np.arctan2(l2 * np.sin(knee), l1 + l2 * np.cos(knee))

    def _within(self, r_min: float, r_max: float, angles: tuple[np.ndarray, np.ndarray, np.ndarray]) -> bool:
        """Are the hip-ankle distances r_min..r_max [m] within reach and every (hip, knee, ankle) angle [rad]
        within its limits (plus the slack)? ``_each_within(r, angles).all()``, by each array's extremes
        (a NaN fails both, as it fails each comparison); per element if the legs' limits differ."""
        if not (self.reach[0] - _TOL <= r_min and r_max <= self.reach[1] + _TOL):
            return False
        alike = self._limits_alike
        if alike is None:
            _, _, lower, upper, _ = self._both_legs
            return all(bool(((lo <= a) & (a <= hi)).all()) for lo, hi, a in zip(lower, upper, angles, strict=True))
        for (lo, hi), angle in zip(alike, angles, strict=True):
            a_min, a_max = _extremes(angle)
            if not (lo <= a_min and a_max <= hi):
                return False
        return True

    def _each_within(self, r: np.ndarray, angles: tuple[np.ndarray, np.ndarray, np.ndarray]) -> np.ndarray:
        """Per element: the distance within reach and the three angles within their limits plus the slack."""
        ok = self.reach[0] - _TOL <= r
        ok &= r <= self.reach[1] + _TOL
        _, _, lower, upper, _ = self._both_legs
        for j, angle in enumerate(angles):
            ok &= lower[j] <= angle
            ok &= angle <= upper[j]
        return ok

    @functools.cached_property
    def _offsets_zero(self) -> bool:
        """Do both legs' hip pitch axes lie on the hip frame (zero offsets)?"""
        return all(leg.hip_offset == (0.0, 0.0) for leg in self.legs.values())

    @functools.cached_property
    def _limits_alike(self) -> tuple[tuple[float, float], ...] | None:
        """Per joint (hip, knee, ankle) its (lower - slack, upper + slack) [rad] if both legs share them, else None."""
        _, _, lower, upper, _ = self._both_legs
        if any(lo[0, 0] != lo[1, 0] or hi[0, 0] != hi[1, 0] for lo, hi in zip(lower, upper, strict=True)):
            return None
        return tuple((float(lo[0, 0]), float(hi[0, 0])) for lo, hi in zip(lower, upper, strict=True))

    @functools.cached_property
    def _both_legs(self) -> tuple[np.ndarray, np.ndarray, tuple[np.ndarray, ...], tuple[np.ndarray, ...], tuple]:
        """What ``configurations`` needs of the left and right legs, as (2, 1) columns: hip offsets x and z [m],
        per joint (hip, knee, ankle) its lower and upper limit less/plus the slack [rad], and its two q indices."""
        legs = (self.legs["left"], self.legs["right"])
        ox = np.array([[leg.hip_offset[0]] for leg in legs])
        oz = np.array([[leg.hip_offset[1]] for leg in legs])
        lower = tuple(np.array([[leg.lower[j] - _TOL] for leg in legs]) for j in range(3))
        upper = tuple(np.array([[leg.upper[j] + _TOL] for leg in legs]) for j in range(3))
        columns = tuple(_columns(leg.q_index[j] for leg in legs) for j in range(3))
        return ox, oz, lower, upper, columns

    def leg_angles(
        self, side: str, hip: tuple[float, float], pitch: float, sole: tuple[float, float]
    ) -> tuple[float, float, float]:
        """(hip, knee, ankle) angles [rad] of one leg putting its sole flat at ``sole`` (world, [m]).

        The IK of ``configuration`` for one leg, limits unchecked; raises UnreachableError out of reach.
        """
        return self._leg_ik(self._support(side), hip, math.cos(pitch), math.sin(pitch), pitch, sole)

    def _leg_ik(
        self, leg: Leg, hip: tuple[float, float], c: float, s: float, pitch: float, sole: tuple[float, float]
    ) -> tuple[float, float, float]:
        """(hip, knee, ankle) angles [rad] putting the sole at ``sole`` with the foot flat."""
        ox, oz = leg.hip_offset
        dx = sole[0] - (hip[0] + c * ox + s * oz)
        dz = sole[1] + self.ankle_height - (hip[1] - s * ox + c * oz)
        r = math.hypot(dx, dz)
        l1, l2 = self.thigh, self.shank
        r_min, r_max = self.reach
        if not r_min - _TOL <= r <= r_max + _TOL:
            raise UnreachableError(
                f"{leg.name} leg: hip-ankle distance {r:.4f} m outside the reachable range "
                f"[{r_min:.4f}, {r_max:.4f}] m (hip at ({hip[0]:.4f}, {hip[1]:.4f}), "
                f"sole at ({sole[0]:.4f}, {sole[1]:.4f}))"
            )
        cos_knee = (r * r - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)
        knee = math.acos(min(1.0, max(-1.0, cos_knee)))
        # u(phi) = (-sin phi, -cos phi) is "down" turned by phi about +y; the ankle is r u(psi)
        psi = math.atan2(-dx, -dz)
        thigh_world = psi - math.atan2(l2 * math.sin(knee), l1 + l2 * math.cos(knee))
        return thigh_world - pitch, knee, -(thigh_world + knee)

    def _check_limits(self, leg: Leg, angles: tuple[float, float, float], sole: tuple[float, float]) -> None:
        for name, angle, lo, hi in zip(_LEG_JOINTS, angles, leg.lower, leg.upper, strict=True):
            if not lo - _TOL <= angle <= hi + _TOL:
                raise UnreachableError(
                    f"{leg.name} leg: {name} angle {angle:.4f} rad outside its limits "
                    f"[{lo:.3f}, {hi:.3f}] rad (sole at ({sole[0]:.4f}, {sole[1]:.4f}))"
                )

    def _knee_reach(self) -> tuple[float, float]:
        """[m] (min, max) hip-axis-to-ankle-axis distance allowed by the knee limits."""
        l1, l2 = self.thigh, self.shank
        leg = self.legs["left"]
        lo, hi = (min(max(k, 0.0), math.pi) for k in (leg.lower[1], leg.upper[1]))

        def dist(k: float) -> float:
            return math.sqrt(l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * math.cos(k))

        return dist(hi), dist(lo)

    def _support(self, support: str) -> Leg:
        if support not in self.legs:
            raise ParameterError("support", f"must be 'left' or 'right', got {support!r}")
        return self.legs[support]
