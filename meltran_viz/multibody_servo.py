"""The joint servo of the multibody plant: §3's local position feedback and the eq (2) ankle torque.

- §3: local position feedback (PD) on each of the six joints at the 1 ms servo
  cycle, tracking the joint references of the leg IK of the planned motion,
  torques saturated at the URDF's effort limits. The references are computed
  from the measured body position relative to the support sole (proprioception):
  the hip height on the constraint line (§4(a)) at the measured x, the body
  upright, the swing sole on its path, the support sole where the robot believes it is.
- §4, eq (2): the support ankle adds the ankle torque u1 of the AnklePID, from the
  measured hip relative to the support sole. It is eq (2) alone that moves the
  body along x, as in the paper's point-mass model. §4 takes the hip as the CoM,
  and the planned motion (the orbit of eq (3), the swing path) puts the *hip* on
  the orbit, so the loop measures the hip: the robot's own CoM also carries the
  swing leg, which shifts it by up to a centimetre against the hip within a
  step, and a loop on it reads that shift as a tracking error (with kP = 840
  N m/m a few mm saturate the ankle at m g d, the ZMP on the heel: the sole tipped
  over on ``paper_stairs``' step down).

``JointServo`` is a part of ``multibody.MultibodyPlant`` (a mixin): it reads the
measurements the plant takes once a tick. Angles in [rad], torques in [N m].
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .errors import UnreachableError
from .plant import Motion
from .robot import LEGS, MeltranModel

GROUNDED_ANKLE_DAMPING = 0.05  # [N m s / rad] the only feedback on a grounded ankle besides eq (2)
ZMP_MARGIN = 0.8  # [-] share of the half sole d the eq (2) torque may move the ZMP
ANKLE_SIGN = -1.0  # the eq (2) torque u1 on the body is -1 x the ankle joint torque on the foot

# per joint (kp, kd, speed limit, is a grounded ankle) as four 6-tuples, the grounded ankles, damping (nv,)
Gains = tuple[tuple[tuple[float, ...], ...], list[int], np.ndarray]


@dataclass(frozen=True)
class ServoGains:
    """Local position feedback of §3 (the paper does not give its gains)."""

    k_leg: float = 250.0  # [N m / rad] hip and knee stiffness
    d_leg: float = 4.0  # [N m s / rad] hip and knee damping
    k_ankle: float = 30.0  # [N m / rad] ankle stiffness
    d_ankle: float = 0.6  # [N m s / rad] ankle damping


DEFAULT_GAINS = ServoGains()


class JointServo:
    """The joint PD and eq (2) of ``MultibodyPlant`` (module docstring), on the plant's measurements of a tick."""

    # the plant's (multibody.py): its model, servo cycle, and the measurements of the tick
    robot: MeltranModel
    model: pin.Model
    dt: float  # [s]
    k: int  # servo ticks so far
    u1: float  # [N m] the eq (2) torque of the tick
    pitch_ref: Callable[[float], float] | None
    _q: list[float]
    _v: list[float]
    _pitch: float  # [rad]
    _hip_x: float  # [m]
    _hip_z: float  # [m]
    _hip_in_body: tuple[float, float]  # [m]
    _soles: dict[str, tuple[float, float, float]]
    _forces: np.ndarray  # (4, 2) [N]
    _path: tuple[Motion, int, list[list[float]]] | None
    _kp: np.ndarray  # (6,)
    _kd: np.ndarray  # (6,)
    _gain_cache: dict[tuple[str, ...], Gains]
    _speeds: list[float]  # [rad/s]
    _q_ref_prev: list[float] | None  # the last tick's joint references

    @property
    def t(self) -> float:
        """[s] the time now."""
        return self.k * self.dt

    def _gain_vectors(self, gains: ServoGains) -> tuple[np.ndarray, np.ndarray]:
        kp, kd = np.zeros(6), np.zeros(6)
        for leg in LEGS:
            hip, knee, ankle = (i - 3 for i in self.robot.legs[leg].q_index)
            kp[[hip, knee]], kd[[hip, knee]] = gains.k_leg, gains.d_leg
            kp[ankle], kd[ankle] = gains.k_ankle, gains.d_ankle
        return kp, kd

    def _reference(self, motion: Motion, both: bool) -> list[float] | None:
        """Joint references q_ref (nq,) from the leg IK of the planned motion at the measured body pose.

        Positions are in the world as the body really is (the sensor, eqs 7-10,
        measures the ground from the real body, so the planned footholds are world
        positions): the grounded soles where they stand, the swing sole on its
        planned path. The support leg's reference puts the hip on the constraint
        line (§4(a), shifted by how far the support sole really stands above or
        below its believed foothold) with the body upright (plus the pitch
        deflection); the swing leg's reference puts the swing sole on its path
        from the body as it really is (measured height and pitch), so a body
        deflection does not throw the foot off its path. While both feet carry
        the body, both legs take the support leg's reference. A grounded ankle is
        torque controlled (``_servo``): eq (2) and a little damping. ``both``: both feet are down.
        """
        support, swing_leg = motion.support_foot, other_leg(motion.support_foot)
        sx, sz, _ = self._soles[support]
        hip_x, hip_z = self._hip_x, self._hip_z
        if both:
            ox, oz, _ = self._soles[swing_leg]
            swing = (ox, oz)
        else:
            swing = self._swing_at(motion)
        line_z = motion.line(self.t).height(hip_x) + sz - motion.support[1]
        pitch = 0.0 if self.pitch_ref is None else self.pitch_ref(self.t)
        c, s = math.cos(pitch), math.sin(pitch)
        hx, hz = self._hip_in_body
        body = [hip_x - (c * hx + s * hz), line_z - (-s * hx + c * hz), pitch] + [0.0] * 6
        legs = self.robot.legs
        try:
            for leg, sole, hip, body_pitch in (
                (support, (sx, sz), (hip_x, line_z), pitch),
                # the swing leg from the body as it is (a grounded one from the reference body)
                (swing_leg, swing, (hip_x, line_z), pitch) if both else (swing_leg, swing, (hip_x, hip_z), self._pitch),
            ):
                angles = self.robot.leg_angles(leg, hip, body_pitch, sole)
                for i, a in zip(legs[leg].q_index, angles, strict=True):
                    body[i] = a
        except UnreachableError:
            return None  # out of reach: the servo keeps its last reference
        q = self._q
        for leg in (support, swing_leg) if both else (support,):
            # a sole on the ground: its ankle's damping keeps it from rocking (eq (2) does the rest)
            hip_i, knee_i, ankle_i = legs[leg].q_index
            body[ankle_i] = -(q[2] + q[hip_i] + q[knee_i])
        return body

    def _swing_at(self, motion: Motion) -> tuple[float, float]:
        """[m] the swing sole's planned position now: from the stretch's path, sampled once per stretch."""
        if motion.swing is None:
            return motion.swing_rest
        path = self._path
        if path is not None and path[0] is motion and 0 <= self.k - path[1] < len(path[2]):
            x, z = path[2][self.k - path[1]]
            return x, z
        return motion.swing.at(self.t)

    def _both_feet(self, motion: Motion) -> bool:
        """True while both soles carry the body: the swing foot at rest, or the double support of §7."""
        return motion.swing is None or motion.both_feet(self.t)

    def _servo(self, motion: Motion, q_ref: list[float], both: bool) -> tuple[np.ndarray, np.ndarray]:
        """Generalized torque (nv,) and implicit damping (nv,) of the joint PD plus eq (2) at the ankles.

        The PD is implicit: the torque of joint j over the step is ``tau_j - damping_j dv_j``
        (``_tick`` saturates a joint whose torque that way passes its effort limit). Six
        joints: plain Python floats cost less than numpy's per-call overhead here.
        """
        prev = self._q_ref_prev if self._q_ref_prev is not None else q_ref
        grounded = (motion.support_foot, other_leg(motion.support_foot)) if both else (motion.support_foot,)
        joints, ankles, damping = self._gains_for(grounded)
        share = ANKLE_SIGN * self.u1 / len(ankles)  # eq (2), shared while both feet are down
        gen, dt = [0.0, 0.0, 0.0], self.dt
        rows = zip(*joints, q_ref[3:], prev[3:], self._q[3:], self._v[3:], strict=True)
        for k_p, k_d, speed, ankle, ref, last, q, v in rows:
            # the reference's speed, kept across events; bounded by the URDF's joint speed (a jump is not a speed)
            v_ref = min(speed, max(-speed, (ref - last) / dt))
            gen.append(k_p * (ref - q) + k_d * (v_ref - v) - k_p * dt * v + (share if ankle else 0.0))
        return np.array(gen), damping

    def _gains_for(self, grounded: tuple[str, ...]) -> Gains:
        """(kp, kd, speed, is-ankle per joint; ankles; implicit damping (nv,)): grounded ankles torque controlled.

        Cached per set of grounded legs (the damping array is shared: callers must not change it).
        """
        if grounded not in self._gain_cache:
            kp, kd = self._kp.copy(), self._kd.copy()
            ankles = [self.robot.legs[leg].q_index[2] - 3 for leg in grounded]
            kp[ankles], kd[ankles] = 0.0, GROUNDED_ANKLE_DAMPING  # a grounded ankle is torque controlled
            damping = np.zeros(self.model.nv)
            damping[3:] = kp * self.dt + kd
            joints = (tuple(kp.tolist()), tuple(kd.tolist()), tuple(self._speeds), tuple(j in ankles for j in range(6)))
            self._gain_cache[grounded] = (joints, ankles, damping)
        return self._gain_cache[grounded]

    def _ankle_limit(self, motion: Motion, both: bool) -> float:
        """[N m] the eq (2) torque that keeps the ZMP ``ZMP_MARGIN`` inside the grounded soles.

        The paper bounds |u1| by m g d; here the bound uses the normal force the
        soles really carry (last tick), which falls below m g while the body
        accelerates downwards or the other foot still carries part of it.
        """
        forces = self._forces.tolist()
        legs = (0, 1, 2, 3) if both else ((0, 1) if motion.support_foot == "left" else (2, 3))
        normal = sum(forces[k][1] for k in legs)
        return max(0.0, normal) * self.robot.d * ZMP_MARGIN


def other_leg(leg: str) -> str:
    """The other leg's name."""
    return "right" if leg == "left" else "left"
