"""The Pinocchio model of Meltran II (§3): loading, frames, FK, CoM, sensor head pose; with the leg IK
(``leg_ik.LegIK``, its reach bounds ``leg_bounds.LegBounds``) and the dynamics quantities
(``robot_dynamics.RigidDynamics``) as parts of ``MeltranModel``.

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

import math
import threading
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from .errors import ModelError
from .leg_bounds import LegBounds
from .leg_ik import _LEG_JOINTS, _TOL, LEGS, Leg
from .resources import urdf_path
from .robot_dynamics import RigidDynamics

__all__ = ["LEGS", "_TOL", "Leg", "MeltranModel", "SensorPose", "_root_joint"]


@dataclass(frozen=True)
class SensorPose:
    """Where the ultrasonic sensor head is and where its beam points (§5.1)."""

    origin: tuple[float, float]  # [m] world (x, z) of the sensor head
    down: tuple[float, float]  # unit vector of the beam (the body's down axis), world (x, z)


def _root_joint() -> pin.JointModelComposite:
    """Planar base in the x-z plane: translation x, translation z, then pitch about y."""
    root = pin.JointModelComposite(3)
    root.addJoint(pin.JointModelPX())
    root.addJoint(pin.JointModelPZ())
    root.addJoint(pin.JointModelRY())
    return root


def _xz(v: np.ndarray) -> tuple[float, float]:
    return float(v[0]), float(v[2])


class MeltranModel(LegBounds, RigidDynamics):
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
        c, s, (px, pz), (bx, bz) = 1.0, 0.0, self._sensor_in_hip, self._beam_in_hip  # upright: sensor_poses
        self._upright_head = np.array((c * px + s * pz, -s * px + c * pz))  # [m] hip frame = world offset
        self.upright_head: tuple[float, float] = (float(self._upright_head[0]), float(self._upright_head[1]))  # [m]
        self.upright_heads: np.ndarray = self._upright_head  # [m] (2,) the same offset, read-only
        self.upright_heads.flags.writeable = False
        self._upright_beam = np.array((c * bx + s * bz, -s * bx + c * bz))  # unit (x, z)
        self._upright_beams: dict[int, np.ndarray] = {}  # n -> the beam broadcast to (n, 2) (read-only views)
        by_q = {leg.q_index[i]: f"{leg.name}_{j}" for leg in self.legs.values() for i, j in enumerate(_LEG_JOINTS)}
        self._joint_names = tuple(by_q[i] for i in sorted(by_q))

    def __getstate__(self) -> dict[str, object]:
        """Pickling (a log sent to another process: Dask, multiprocessing): everything but the per-thread
        Pinocchio workspaces, which the unpickled model makes afresh when first asked (``data``)."""
        state = dict(self.__dict__)
        del state["_local"]
        return state

    def __setstate__(self, state: dict[str, object]) -> None:
        self.__dict__.update(state)
        self._local = threading.local()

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

    def _leg(self, side: str) -> Leg:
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
        return Leg(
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

    def _sole_depth(self, leg: Leg) -> float:
        """[m] height of the ankle axis above the sole frame, which must lie straight below it."""
        frame = self.model.frames[leg.sole_frame]
        x, _, z = frame.placement.translation
        if frame.parentJoint != leg.joint_ids[2] or abs(x) > 1e-12 or z >= 0:
            raise ModelError(f"robot description {self.path}: '{leg.name}_sole' must lie below the ankle")
        return float(-z)

    def _half_foot_length(self, leg: Leg) -> float:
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

    def sensor_poses(
        self, hip: np.ndarray, pitch: np.ndarray, upright: bool | None = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """``sensor_pose`` for N instants: (origins (N, 2), beam directions (N, 2)), bit for bit the same numbers.

        An upright body (every pitch 0: cos 1, sin 0; ``upright`` says so if the caller knows) turns nothing:
        the same sums with scalar 1.0 and 0.0 (hip + (px, pz): adding 0 * pz or subtracting 0 * px changes no
        number but the sign of a zero, and no sum here is a zero of two negative zeros), and the beam is one
        direction for all: a read-only broadcast of one row (stride 0), which ``UltrasonicSensor.echo_ranges``
        works out once."""
        n = len(pitch)
        if upright if upright is not None else not np.asarray(pitch).any():
            return hip + self._upright_head, self.upright_beams(n)
        px, pz = self._sensor_in_hip
        bx, bz = self._beam_in_hip
        origins, downs = np.empty((n, 2)), np.empty((n, 2))
        angles = np.asarray(pitch, dtype=float).tolist()
        cs = np.array([math.cos(a) for a in angles])
        sn = np.array([math.sin(a) for a in angles])
        origins[:, 0] = hip[:, 0] + cs * px + sn * pz
        origins[:, 1] = hip[:, 1] - sn * px + cs * pz
        downs[:, 0] = cs * bx + sn * bz
        downs[:, 1] = -sn * bx + cs * bz
        return origins, downs

    def upright_beams(self, n: int) -> np.ndarray:
        """The beam of an upright body (unit, world (x, z)) for n instants: one row broadcast to (n, 2), read-only
        (stride 0: ``UltrasonicSensor.echo_ranges`` works it out once), kept per n."""
        beams = self._upright_beams.get(n)
        if beams is None:
            beams = self._upright_beams[n] = np.broadcast_to(self._upright_beam, (n, 2))
        return beams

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
