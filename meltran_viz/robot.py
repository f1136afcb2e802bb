"""The Pinocchio model of Meltran II (§3): leg IK, FK, CoM, sensor head pose, joint torques.

Every length and mass comes from ``static/meltran2/meltran2.urdf``; nothing here
repeats a number of the robot. The base is a composite PX-PZ-RY joint (side view
in the world x-z plane), so the configuration is

    q = [x, z, pitch, left_hip_pitch, left_knee, left_ankle,
         right_hip_pitch, right_knee, right_ankle]        # [m, m, rad, rad ...]

(the joint order is read from the model: see ``MeltranModel.joint_names``) and
``v``, ``a`` follow the same order ([m/s], [rad/s] ...). ``x, z`` place the body
frame, ``pitch`` is its RY angle: positive when the body's up axis tilts forward,
the paper's clockwise-positive theta_body of eqs (7)-(8).
"""

from __future__ import annotations

import functools
import math
import threading
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from .errors import MeltranError, ModelError, ParameterError, UnreachableError
from .resources import urdf_path

LEGS = ("left", "right")
_LEG_JOINTS = ("hip_pitch", "knee", "ankle")
_TOL = 1e-9  # [m], [rad] slack on reach and joint limits for round-off


@dataclass(frozen=True)
class SensorPose:
    """Where the ultrasonic sensor head is and where its beam points (§5.1)."""

    origin: tuple[float, float]  # [m] world (x, z) of the sensor head
    down: tuple[float, float]  # unit vector of the beam (the body's down axis), world (x, z)


@dataclass(frozen=True)
class _Leg:
    """Indices and hip-frame offset of one leg's planar chain."""

    name: str
    q_index: tuple[int, int, int]  # hip, knee, ankle positions in q
    joint_ids: tuple[int, int, int]  # hip, knee, ankle Pinocchio joint ids
    sole_frame: int
    hip_offset: tuple[float, float]  # [m] hip pitch axis from the hip frame, body (x, z)
    lower: tuple[float, ...]  # [rad] hip, knee, ankle lower limits
    upper: tuple[float, ...]  # [rad] upper limits


def _root_joint() -> pin.JointModelComposite:
    """Planar base in the x-z plane: translation x, translation z, then pitch about y."""
    root = pin.JointModelComposite(3)
    root.addJoint(pin.JointModelPX())
    root.addJoint(pin.JointModelPZ())
    root.addJoint(pin.JointModelRY())
    return root


def _xz(v: np.ndarray) -> tuple[float, float]:
    return float(v[0]), float(v[2])


def _extremes(a: np.ndarray) -> tuple[float, float]:
    """(min, max) of an array, NaN if it holds one (argmin/argmax find the first NaN), by index: cheaper than
    a.min() and a.max()."""
    flat = a.ravel()
    return flat.item(flat.argmin()), flat.item(flat.argmax())


def _columns(indices: object) -> slice | list[int]:
    """The q columns of a joint in both legs (left, right): a slice if they can be one (a view, not a copy)."""
    a, b = list(indices)  # type: ignore[call-overload]
    return slice(a, b + 1, b - a) if b > a else [a, b]


class MeltranModel:
    """Meltran II: 6-DoF planar biped on a PX-PZ-RY base, loaded from the URDF.

    IK convention: the knee bends forward (the knee point ahead of the hip-ankle
    line, knee angle in [0, pi)), like the paper's robot; feet are kept flat.
    """

    def __init__(self, urdf: str | Path | None = None) -> None:
        path = Path(urdf) if urdf is not None else urdf_path()
        if not path.is_file():
            raise ModelError(f"robot description {path}: no such file")
        try:
            self.model = pin.buildModelFromUrdf(str(path), _root_joint())
            self.visual_model = pin.buildGeomFromUrdf(self.model, str(path), pin.GeometryType.VISUAL)
            self.collision_model = pin.buildGeomFromUrdf(self.model, str(path), pin.GeometryType.COLLISION)
        except (RuntimeError, ValueError) as exc:
            raise ModelError(f"robot description {path}: {exc}") from exc
        self._local = threading.local()  # one Pinocchio workspace per thread: browser sessions share the model
        self.path = path
        self.nq: int = self.model.nq
        self.mass: float = float(pin.computeTotalMass(self.model))
        self._hip = self._body_frame("hip")
        self._sensor = self._body_frame("sensor_head")
        self._hip_in_body = _xz(self.model.frames[self._hip].placement.translation)  # [m] body (x, z)
        self.legs = {name: self._leg(name) for name in LEGS}
        left = self.legs["left"]
        self.thigh: float = self._segment(left.joint_ids[1], "thigh")
        self.shank: float = self._segment(left.joint_ids[2], "shank")
        self.ankle_height: float = self._sole_depth(left)
        self.d: float = self._half_foot_length(left)
        self._check_legs_alike()
        self.reach: tuple[float, float] = self._knee_reach()  # [m] (min, max) hip-ankle distance
        sensor = self.model.frames[self._hip].placement.inverse() * self.model.frames[self._sensor].placement
        self._sensor_in_hip = _xz(sensor.translation)  # [m] hip frame (x, z), z up
        beam = -sensor.rotation[:, 2]
        self._beam_in_hip = _xz(beam / math.hypot(beam[0], beam[2]))  # unit, hip frame (x, z)
        self.sensor_offset: tuple[float, float] = (self._sensor_in_hip[0], -self._sensor_in_hip[1])
        by_q = {leg.q_index[i]: f"{leg.name}_{j}" for leg in self.legs.values() for i, j in enumerate(_LEG_JOINTS)}
        self._joint_names = tuple(by_q[i] for i in sorted(by_q))

    # -- loading -------------------------------------------------------------------------------

    def _frame_id(self, name: str) -> int:
        if not self.model.existFrame(name):
            raise ModelError(f"robot description {self.path}: missing frame '{name}'")
        return int(self.model.getFrameId(name))

    def _body_frame(self, name: str) -> int:
        """A frame fixed to the body, with the body's axes."""
        fid = self._frame_id(name)
        frame = self.model.frames[fid]
        if frame.parentJoint != 1 or not np.allclose(frame.placement.rotation, np.eye(3)):
            raise ModelError(f"robot description {self.path}: frame '{name}' must be fixed to the body, unrotated")
        return fid

    def _check_legs_alike(self) -> None:
        """The IK uses one set of lengths and knee limits: both legs must share them."""
        left = self.legs["left"]
        for leg in self.legs.values():
            dims = (self._segment(leg.joint_ids[1], "thigh"), self._segment(leg.joint_ids[2], "shank"))
            if (
                not np.allclose(dims, (self.thigh, self.shank), rtol=0.0, atol=1e-12)
                or abs(self._sole_depth(leg) - self.ankle_height) > 1e-12
                or (leg.lower[1], leg.upper[1]) != (left.lower[1], left.upper[1])
            ):
                raise ModelError(f"robot description {self.path}: the {leg.name} leg differs from the left leg")

    def _leg(self, side: str) -> _Leg:
        ids, qs = [], []
        for joint in _LEG_JOINTS:
            name = f"{side}_{joint}"
            if not self.model.existJointName(name):
                raise ModelError(f"robot description {self.path}: missing joint '{name}'")
            jid = int(self.model.getJointId(name))
            if self.model.joints[jid].shortname() != "JointModelRY":
                raise ModelError(f"robot description {self.path}: joint '{name}' must be revolute about y")
            if not np.allclose(self.model.jointPlacements[jid].rotation, np.eye(3)):
                raise ModelError(f"robot description {self.path}: joint '{name}' must not be rotated")
            ids.append(jid)
            qs.append(int(self.model.joints[jid].idx_q))
        hip_joint = _xz(self.model.jointPlacements[ids[0]].translation)
        return _Leg(
            name=side,
            q_index=(qs[0], qs[1], qs[2]),
            joint_ids=(ids[0], ids[1], ids[2]),
            sole_frame=self._frame_id(f"{side}_sole"),
            hip_offset=(hip_joint[0] - self._hip_in_body[0], hip_joint[1] - self._hip_in_body[1]),
            lower=tuple(float(self.model.lowerPositionLimit[i]) for i in qs),
            upper=tuple(float(self.model.upperPositionLimit[i]) for i in qs),
        )

    def _segment(self, child_joint: int, what: str) -> float:
        """[m] length of a leg segment: the child joint lies straight below its parent."""
        x, y, z = self.model.jointPlacements[child_joint].translation
        if abs(x) > 1e-12 or abs(y) > 1e-12 or z >= 0:
            raise ModelError(f"robot description {self.path}: the {what} must point straight down (-z)")
        return float(-z)

    def _sole_depth(self, leg: _Leg) -> float:
        """[m] height of the ankle axis above the sole frame, which must lie straight below it."""
        frame = self.model.frames[leg.sole_frame]
        x, _, z = frame.placement.translation
        if frame.parentJoint != leg.joint_ids[2] or abs(x) > 1e-12 or z >= 0:
            raise ModelError(f"robot description {self.path}: '{leg.name}_sole' must lie below the ankle")
        return float(-z)

    def _half_foot_length(self, leg: _Leg) -> float:
        """[m] d: half the length of the foot's contact box, which must be centred below the ankle."""
        for geom in self.collision_model.geometryObjects:
            if geom.parentJoint == leg.joint_ids[2] and hasattr(geom.geometry, "halfSide"):
                if abs(geom.placement.translation[0]) > 1e-12:
                    raise ModelError(f"robot description {self.path}: foot box not centred below the ankle")
                return float(geom.geometry.halfSide[0])
        raise ModelError(f"robot description {self.path}: no collision box on the {leg.name} foot")

    # -- kinematics ------------------------------------------------------------------------------

    @property
    def joint_names(self) -> tuple[str, ...]:
        """The six leg joints in the order they occupy q[3:], v[3:] and joint_torques()."""
        return self._joint_names

    @property
    def data(self) -> pin.Data:
        """The calling thread's Pinocchio workspace (the model is shared, its scratch data is not)."""
        data = getattr(self._local, "data", None)
        if data is None:
            data = self._local.data = self.model.createData()
        return data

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
        self, leg: _Leg, hip: tuple[float, float], c: float, s: float, pitch: float, sole: tuple[float, float]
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

    def _check_limits(self, leg: _Leg, angles: tuple[float, float, float], sole: tuple[float, float]) -> None:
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

    def standing(self, x: float, z: float, hip_height: float = 0.25) -> np.ndarray:
        """q standing upright on both feet with soles at world (x, z) [m], hip ``hip_height`` [m] above."""
        return self.configuration((x, z + hip_height), 0.0, (x, z), (x, z))

    def frame_positions(self, q: np.ndarray) -> dict[str, tuple[float, float]]:
        """World (x, z) [m] of hip, sensor_head, left/right_sole, left/right_knee and left/right_ankle."""
        pin.framesForwardKinematics(self.model, self.data, q)
        oMf, oMi = self.data.oMf, self.data.oMi
        out = {
            "hip": _xz(oMf[self._hip].translation),
            "sensor_head": _xz(oMf[self._sensor].translation),
        }
        for leg in self.legs.values():
            out[f"{leg.name}_sole"] = _xz(oMf[leg.sole_frame].translation)
            out[f"{leg.name}_knee"] = _xz(oMi[leg.joint_ids[1]].translation)
            out[f"{leg.name}_ankle"] = _xz(oMi[leg.joint_ids[2]].translation)
        return out

    def hip_position(self, q: np.ndarray) -> tuple[float, float]:
        """[m] world (x, z) of the hip frame, from the base coordinates q[:3] alone."""
        c, s = math.cos(q[2]), math.sin(q[2])
        hx, hz = self._hip_in_body
        return float(q[0] + c * hx + s * hz), float(q[1] - s * hx + c * hz)

    def com(self, q: np.ndarray) -> np.ndarray:
        """[m] world centre of mass (3,) of the whole robot."""
        return np.array(pin.centerOfMass(self.model, self.data, q, False))

    def com_offset(self, q: np.ndarray) -> tuple[float, float]:
        """[m] centre of mass minus hip, world (x, z)."""
        c = pin.centerOfMass(self.model, self.data, q, False)
        hx, hz = self.hip_position(q)
        return float(c[0] - hx), float(c[2] - hz)

    def sensor_poses(self, hip: np.ndarray, pitch: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``sensor_pose`` for N instants: (origins (N, 2), beam directions (N, 2)), bit for bit the same numbers.

        An upright body (every pitch 0: cos 1, sin 0) turns nothing: the same sums with scalar 1.0 and 0.0,
        and the beam is one direction for all."""
        pitch = np.asarray(pitch, dtype=float)
        px, pz = self._sensor_in_hip
        bx, bz = self._beam_in_hip
        n = len(pitch)
        origins, downs = np.empty((n, 2)), np.empty((n, 2))
        if not pitch.any():
            c, s = 1.0, 0.0
            origins[:, 0] = hip[:, 0] + c * px + s * pz
            origins[:, 1] = hip[:, 1] - s * px + c * pz
            downs[:] = (c * bx + s * bz, -s * bx + c * bz)
            return origins, downs
        angles = pitch.tolist()
        cs = np.array([math.cos(a) for a in angles])
        sn = np.array([math.sin(a) for a in angles])
        origins[:, 0] = hip[:, 0] + cs * px + sn * pz
        origins[:, 1] = hip[:, 1] - sn * px + cs * pz
        downs[:, 0] = cs * bx + sn * bz
        downs[:, 1] = -sn * bx + cs * bz
        return origins, downs

    def sensor_pose(self, hip: tuple[float, float], pitch: float) -> SensorPose:
        """Sensor head origin and beam direction for hip world (x, z) [m] and body pitch [rad].

        The fixed hip->sensor transform is read from the model's ``sensor_head``
        frame once; here it is turned by the pitch: (S_x, -S_y) becomes
        (S_x - S_y theta, -S_y - S_x theta) to first order, the geometry of eqs (7)-(8).
        """
        c, s = math.cos(pitch), math.sin(pitch)
        px, pz = self._sensor_in_hip
        bx, bz = self._beam_in_hip
        return SensorPose(
            origin=(hip[0] + c * px + s * pz, hip[1] - s * px + c * pz),
            down=(c * bx + s * bz, -s * bx + c * bz),
        )

    # -- dynamics --------------------------------------------------------------------------------

    def contact_wrench(self, q: np.ndarray, v: np.ndarray, a: np.ndarray, support: str) -> np.ndarray:
        """Ground reaction (F_x [N], F_z [N], M_y [N m]) at the support sole, world axes, for (q, v, a).

        The floating-base RNEA gives the generalized force the motion needs; the
        base has no actuator, so the contact wrench f alone supplies its three
        rows: J_base^T f = rnea[:3], with J the sole Jacobian (rows x, z, pitch).
        """
        return self._contact(q, v, a, support)[2]

    def joint_torques(self, q: np.ndarray, v: np.ndarray, a: np.ndarray, support: str) -> np.ndarray:
        """[N m] the six joint torques (``joint_names`` order) for the motion (q, v, a) on ``support``.

        M a + h = S^T tau + J^T f with the support sole as the only contact:
        f from the base rows (``contact_wrench``), then tau = rnea[3:] - J_joints^T f.
        The swing foot carries no load.
        """
        full, jac, f = self._contact(q, v, a, support)
        return np.asarray(full[3:] - jac[:, 3:].T @ f)

    def _contact(
        self, q: np.ndarray, v: np.ndarray, a: np.ndarray, support: str
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(rnea (nv,), sole Jacobian rows x, z, pitch (3, nv), contact wrench f (3,))."""
        sole = self._support(support).sole_frame
        full = pin.rnea(self.model, self.data, q, v, a)
        jac = pin.computeFrameJacobian(self.model, self.data, q, sole, pin.LOCAL_WORLD_ALIGNED)[[0, 2, 4], :]
        return full, jac, np.linalg.solve(jac[:, :3].T, full[:3])

    def zmp(self, q: np.ndarray, v: np.ndarray, a: np.ndarray, support: str) -> float:
        """[m] world x of the zero-moment point on the support sole's plane for the motion (q, v, a).

        The point where the ground reaction has no pitch moment: x_sole - M_y / F_z.
        """
        fx, fz, my = self.contact_wrench(q, v, a, support)
        if fz <= 0.0:
            raise MeltranError(f"zmp: vertical ground reaction {fz:.3f} N <= 0 on the {support} sole (foot lifts)")
        sole = pin.updateFramePlacement(self.model, self.data, self._support(support).sole_frame)
        sole_x = float(sole.translation[0])
        return sole_x - float(my) / float(fz)

    def _support(self, support: str) -> _Leg:
        if support not in self.legs:
            raise ParameterError("support", f"must be 'left' or 'right', got {support!r}")
        return self.legs[support]
