"""The multibody plant: Meltran II as a Pinocchio multibody on frictional point contacts (README "Physics").

The robot of ``robot.py`` (PX-PZ-RY base, six leg joints) stands on four point
contacts, the heel and toe of each sole, against the terrain's treads and risers
(``contacts.py``: Pinocchio's ADMM constraint solver, time-stepped at the servo
cycle). The controller is the paper's:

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

The joint PD is integrated implicitly (its stiffness and damping enter the step's
mass matrix), so the stiff servo on the light feet is stable at dt = 1 ms. A joint
whose torque over the step (the implicit PD's) would pass its effort limit gets
the limit instead and the step is redone: saturating from the explicit torque
estimate removed the implicit damping on a joint that did not need it and made
the light swing ankle chatter bang-bang at the servo cycle.

``Trace.tau`` logs the motor torques applied over each tick (the six joints, within
the URDF's effort), ``Trace.forces`` each contact point's mean world (x, z) force
over the tick (``CONTACT_POINTS`` order) and ``Trace.x_rel`` the hip (§4's CoM).

Falls are physical (``Fall.kind``): ``tip_over`` (the support sole rotates past
``TIP_ANGLE`` about its toe or heel, still turning away from flat: a sole that
lands tilted and settles flat has not tipped), ``slip`` (the support sole slides more than
``SLIP_DISTANCE``), ``pitch`` (the body pitches past ``PITCH_LIMIT``), ``strike`` (a
swing-foot point hits a riser), ``collapse`` (the hip drops ``COLLAPSE`` below the
constraint line). After a fall the plant simulates ``FALL_SHOW`` more seconds
(servo still on, eq (2) off) so the trace shows the robot falling.

World (x, z) in [m], angles in [rad], times in [s], torques in [N m].
"""

from __future__ import annotations

import math
import operator
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .contacts import TREAD, ContactStepper, Ground, StepResult
from .controller import AnklePID
from .errors import UnreachableError
from .params import WalkParams
from .plant import BodySample, Fall, Motion, Stretch, Trace
from .robot import LEGS, MeltranModel
from .terrain import Terrain

CONTACT_POINTS = ("left_heel", "left_toe", "right_heel", "right_toe")  # the order of Trace.forces' contacts
TIP_ANGLE = math.radians(5.0)  # [rad] support-sole rotation that counts as tipping over
SLIP_DISTANCE = 0.005  # [m] support-sole sliding that counts as a slip
PITCH_LIMIT = math.radians(25.0)  # [rad] body pitch that counts as a fall
COLLAPSE = 0.06  # [m] hip this far below the constraint line counts as a collapse
STRIKE_IMPULSE = 2e-4  # [N s] a riser impulse on a swing-foot point above this is a strike (0.2 N over 1 ms)
FALL_SHOW = 0.5  # [s] simulated after a fall so the log shows the robot falling
GROUNDED_ANKLE_DAMPING = 0.05  # [N m s / rad] the only feedback on a grounded ankle besides eq (2)
ZMP_MARGIN = 0.8  # [-] share of the half sole d the eq (2) torque may move the ZMP
ANKLE_SIGN = -1.0  # the eq (2) torque u1 on the body is -1 x the ankle joint torque on the foot
SATURATION_PASSES = 3  # [-] steps redone at most per tick while a joint's implicit torque passes its limit

# per joint (kp, kd, speed limit, is a grounded ankle) as four 6-tuples, the grounded ankles, damping (nv,)
_Gains = tuple[tuple[tuple[float, ...], ...], list[int], np.ndarray]


@dataclass(frozen=True)
class ServoGains:
    """Local position feedback of §3 (the paper does not give its gains)."""

    k_leg: float = 250.0  # [N m / rad] hip and knee stiffness
    d_leg: float = 4.0  # [N m s / rad] hip and knee damping
    k_ankle: float = 30.0  # [N m / rad] ankle stiffness
    d_ankle: float = 0.6  # [N m s / rad] ankle damping


class MultibodyPlant:
    """The ``Plant`` of ``plant.py`` simulated as the Pinocchio multibody (module docstring)."""

    name = "multibody"

    def __init__(
        self,
        params: WalkParams,
        robot: MeltranModel,
        motion: Motion,
        terrain: Terrain,
        pitch: Callable[[float], float] | None = None,
        *,
        gains: ServoGains = ServoGains(),
        q0: np.ndarray | None = None,
    ) -> None:
        """At rest at the start of ``motion`` (or at ``q0``); ``pitch(t)`` [rad] offsets the upright reference."""
        self.robot, self.params, self.dt = robot, params, params.dt_control
        d = robot.d
        points = []
        for leg in LEGS:  # heel then toe of each sole, in the ankle joint's frame (CONTACT_POINTS)
            info = robot.legs[leg]
            sole = robot.model.frames[info.sole_frame].placement.translation
            points += [(info.joint_ids[2], sole + [-d, 0.0, 0.0]), (info.joint_ids[2], sole + [d, 0.0, 0.0])]
        self.terrain = terrain
        soles = ((0, 1), (2, 3))  # heel and toe of the left, then the right sole
        self.stepper = ContactStepper(robot.model, points, Ground(terrain), params.mu, self.dt, soles=soles)
        self.model, self.data = self.stepper.model, self.stepper.data
        self.pid = AnklePID(params.k_p, params.k_d, params.k_i, self.dt, robot.mass, d)
        self.pitch_ref = pitch
        self.q = self._initial(motion) if q0 is None else np.array(q0, float)
        self.v = np.zeros(self.model.nv)
        self.k, self.u1, self.support = 0, 0.0, motion.support_foot  # k: servo ticks so far (t = k dt)
        self._forces = np.zeros((len(points), 2))
        self._soles: dict[str, tuple[float, float, float]] = {}
        self._hip_x = self._hip_z = self._hip_v = 0.0
        self._path: tuple[Motion, int, list[list[float]]] | None = None  # the swing path of a stretch, per tick
        self._kp, self._kd = self._gain_vectors(gains)
        self._gain_cache: dict[tuple[str, ...], _Gains] = {}
        self._hip_in_body = self._hip_offset()
        self._limit = np.array(self.model.effortLimit[3:], float)  # [N m] URDF effort of the six joints
        self._speed = np.array(self.model.velocityLimit[3:], float)  # [rad/s] URDF speed of the six joints
        self._speeds = self._speed.tolist()
        self._limit_over = self._limit * (1.0 + 1e-9)  # [N m] an applied torque past this is over the limit
        self._limits_over = self._limit_over.tolist()
        self._q_ref_prev: list[float] | None = None
        self._q: list[float] = []
        self._v: list[float] = []
        self._pitch = 0.0  # [rad]
        self._measure()
        self._anchor = self._sole(self.support)[0]  # [m] support-sole x when it became the support
        self._ref: tuple[float, float] = (self._hip_x - self._anchor, 0.0)  # at rest: x_ref = x, as the point mass

    def _hip_offset(self) -> tuple[float, float]:
        """[m] body-frame (x, z) of the hip: its world position is q[:2] + R(pitch) of it."""
        zero = np.zeros(self.model.nq)
        return self.robot.hip_position(zero)

    @property
    def t(self) -> float:
        """[s] the time now."""
        return self.k * self.dt

    def _initial(self, motion: Motion) -> np.ndarray:
        """q at rest at the start of ``motion``: CoM at its x_bar over the support sole, soles on the true ground."""
        x_rel = motion.reference(0.0)[0]
        hip_x = motion.support[0] + x_rel
        support = motion.support_true or motion.support
        soles = {motion.support_foot: support[0], _other(motion.support_foot): motion.swing_rest[0]}
        on_ground = {leg: (x, self.terrain.height_at(x) or 0.0) for leg, x in soles.items()}
        hip = (hip_x, motion.line_in.height(hip_x) + on_ground[motion.support_foot][1] - motion.support[1])
        return self.robot.configuration(hip, 0.0, on_ground["left"], on_ground["right"])

    def _gain_vectors(self, gains: ServoGains) -> tuple[np.ndarray, np.ndarray]:
        kp, kd = np.zeros(6), np.zeros(6)
        for leg in LEGS:
            hip, knee, ankle = (i - 3 for i in self.robot.legs[leg].q_index)
            kp[[hip, knee]], kd[[hip, knee]] = gains.k_leg, gains.d_leg
            kp[ankle], kd[ankle] = gains.k_ankle, gains.d_ankle
        return kp, kd

    # -- measurements ------------------------------------------------------------------------

    def _measure(self) -> None:
        """Kinematics and dynamics terms at the current (q, v): the one Pinocchio pass of a tick."""
        self.stepper.prepare(self.q, self.v)
        self._q, self._v = q, v = self.q.tolist(), self.v.tolist()  # plain floats for the scalar code of the tick
        self._pitch = q[2]  # [rad] body pitch
        (hx, hz), c, s = self._hip_in_body, math.cos(q[2]), math.sin(q[2])
        self._hip_x = q[0] + c * hx + s * hz  # [m] world hip x (the CoM of §4)
        self._hip_z = q[1] - s * hx + c * hz  # [m] world hip z
        self._hip_v = v[0] + (-s * hx + c * hz) * v[2]  # [m/s] its speed
        points = self.stepper.positions  # heel and toe of each sole: the sole centre is their midpoint
        self._soles = {}
        for k, leg in enumerate(LEGS):
            (hx, hz), (tx, tz) = points[2 * k], points[2 * k + 1]
            angle = math.atan2(hz - tz, tx - hx)  # [rad] RY angle of the sole: positive toe down
            self._soles[leg] = (0.5 * (hx + tx), 0.5 * (hz + tz), angle)

    def _sole(self, leg: str) -> tuple[float, float, float]:
        """World (x, z) [m] and pitch [rad] of a sole frame at the current q."""
        return self._soles[leg]

    def _hip(self) -> tuple[float, float]:
        """World x [m] of the hip (the CoM of §4, module docstring) and its speed [m/s]."""
        return self._hip_x, self._hip_v

    def state(self) -> BodySample:
        """The state now."""
        hip_x, vx = self._hip()
        return BodySample(
            t=self.t,
            x_rel=hip_x - self._sole(self.support)[0],
            vx=vx,
            hip=self.robot.hip_position(self.q),
            pitch=float(self.q[2]),
            x_ref=self._ref[0],
            v_ref=self._ref[1],
            u1=self.u1,
            q=self.q.copy(),
            contact_forces=self._contact_list(),
        )

    def _contact_list(self) -> tuple[tuple[tuple[float, float], tuple[float, float]], ...]:
        points = self.stepper.positions
        return tuple(
            ((float(p[0]), float(p[1])), (float(f[0]), float(f[1])))
            for p, f in zip(points, self._forces, strict=True)
            if f[1] != 0.0 or f[0] != 0.0
        )

    # -- events ------------------------------------------------------------------------------

    def set_terrain(self, terrain: Terrain) -> None:
        """The ground changed under the robot (the playground's editor): contacts use ``terrain`` from now on."""
        self.terrain = terrain
        self.stepper.ground = Ground(terrain)

    def push(self, impulse: float) -> None:
        """A horizontal impulse [N s] at the body origin: dv = M^-1 e_x impulse."""
        mass = pin.crba(self.model, self.data, self.q)
        mass = np.triu(mass) + np.triu(mass, 1).T
        self.v = self.v + np.linalg.solve(mass, np.eye(self.model.nv)[0] * impulse)
        self._measure()

    def exchange(self, motion: Motion) -> None:
        """The swing foot becomes the support foot of ``motion``: eq (2) restarts from its sole. The reference
        is re-read against the new foothold, so a sample logged at the exchange instant has no x_ref jump."""
        self.support = motion.support_foot
        self.pid.reset()
        self._ref = motion.reference(self.k * self.dt)
        self._anchor = self._sole(self.support)[0]

    # -- the servo ---------------------------------------------------------------------------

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
        support, swing_leg = motion.support_foot, _other(motion.support_foot)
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
        grounded = (motion.support_foot, _other(motion.support_foot)) if both else (motion.support_foot,)
        joints, ankles, damping = self._gains_for(grounded)
        share = ANKLE_SIGN * self.u1 / len(ankles)  # eq (2), shared while both feet are down
        gen, dt = [0.0, 0.0, 0.0], self.dt
        rows = zip(*joints, q_ref[3:], prev[3:], self._q[3:], self._v[3:], strict=True)
        for k_p, k_d, speed, ankle, ref, last, q, v in rows:
            # the reference's speed, kept across events; bounded by the URDF's joint speed (a jump is not a speed)
            v_ref = min(speed, max(-speed, (ref - last) / dt))
            gen.append(k_p * (ref - q) + k_d * (v_ref - v) - k_p * dt * v + (share if ankle else 0.0))
        return np.array(gen), damping

    def _gains_for(self, grounded: tuple[str, ...]) -> _Gains:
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

    def _tick(self, motion: Motion, eq2: bool) -> tuple[StepResult, np.ndarray]:
        t = self.k * self.dt
        both = motion.swing is None or motion.both_feet(t)  # _both_feet, once a tick
        x_rel = self._hip_x - self._soles[motion.support_foot][0]
        self._ref = ref = motion.reference(t)
        u1 = self.pid.torque(ref[0], ref[1], x_rel, self._hip_v) if eq2 else 0.0
        limit = self._ankle_limit(motion, both)
        self.u1 = max(-limit, min(limit, u1))
        q_ref = self._reference(motion, both)
        if q_ref is None:
            q_ref = self._q_ref_prev if self._q_ref_prev is not None else list(self._q)
        tau, damping = self._servo(motion, q_ref, both)
        self._q_ref_prev = q_ref
        step = self.stepper.step(self.q, self.v, tau, damping, prepared=True)
        applied = tau[3:] - damping[3:] * step.dv[3:]
        for _ in range(SATURATION_PASSES):
            if not any(map(operator.gt, map(abs, applied.tolist()), self._limits_over)):  # six floats: no numpy
                break
            over = np.abs(applied) > self._limit_over
            # a joint past its effort: it gets the limit (explicitly, no damping) and the step is redone
            tau, damping = tau.copy(), damping.copy()
            tau[3:][over] = np.copysign(self._limit[over], applied[over])
            damping[3:][over] = 0.0
            step = self.stepper.step(self.q, self.v, tau, damping)
            applied = tau[3:] - damping[3:] * step.dv[3:]
        self.q, self.v, self._forces = step.q, step.v, step.forces
        self.k += 1
        self._measure()
        return step, applied

    # -- advancing ---------------------------------------------------------------------------

    def advance(self, until: float, motion: Motion, sample_times: np.ndarray) -> Stretch:
        """Follow ``motion`` to ``until`` [s] tick by tick; sample at ``sample_times``; stop at a fall.

        A fall ends the stretch: the trace then runs ``FALL_SHOW`` s past it so the
        log shows the fall, and no sample is taken after it.
        """
        self.support = motion.support_foot
        n = max(0, round(until / self.dt) - self.k)
        rows: list[tuple] = []
        samples: list[BodySample] = []
        times = list(np.asarray(sample_times, float))
        fall: Fall | None = None
        ticks_after = 0
        total = n + int(round(FALL_SHOW / self.dt))
        if motion.swing is not None:  # the swing sole's path at every tick of the stretch, in one call
            # (the ticks past a fall, if any, read SwingPath.at: the same numbers)
            path = motion.swing.sample((self.k + np.arange(n)) * self.dt).tolist()
            self._path = (motion, self.k, path)
        for _ in range(total):
            if fall is None and len(rows) >= n:
                break
            if fall is not None and ticks_after >= round(FALL_SHOW / self.dt):
                break
            step, tau = self._tick(motion, eq2=fall is None)
            rows.append(self._row(motion, tau))
            if fall is None:
                fall = self._check_fall(motion, step)
                while fall is None and times and times[0] <= self.t + 1e-9:
                    times.pop(0)
                    samples.append(self.state())
            else:
                ticks_after += 1
        return Stretch(samples=tuple(samples), end=self.state(), trace=self._trace(motion, rows), fall=fall)

    def _row(self, motion: Motion, tau: np.ndarray) -> tuple:
        x_rel = self._hip_x - self._soles[motion.support_foot][0]
        # q, v and the forces are new arrays every tick (the step's): kept without a copy
        ref = self._ref
        return (self.k * self.dt, x_rel, self._hip_v, self.u1, self.q, self.v, tau, self._forces, ref[0], ref[1])

    def _trace(self, motion: Motion, rows: list[tuple]) -> Trace:
        if not rows:
            empty = np.zeros(0)
            return Trace(motion, empty, empty, empty, empty)
        cols = list(zip(*rows, strict=True))
        return Trace(
            motion=motion,
            t=np.array(cols[0]),
            x_rel=np.array(cols[1]),
            vx=np.array(cols[2]),
            u1=np.array(cols[3]),
            q=np.array(cols[4]),
            v=np.array(cols[5]),
            tau=np.array(cols[6]),
            forces=np.array(cols[7]),
            x_ref=np.array(cols[8]),
            v_ref=np.array(cols[9]),
        )

    # -- falls -------------------------------------------------------------------------------

    def _check_fall(self, motion: Motion, step: StepResult) -> Fall | None:
        """The first physical failure of this tick, if any (module docstring)."""
        leg = motion.support_foot
        sx, sz, angle = self._soles[leg]
        hip, v = (self._hip_x, self._hip_z), self._v
        hip_i, knee_i, ankle_i = self.robot.legs[leg].q_index
        spin = v[2] + v[hip_i] + v[knee_i] + v[ankle_i]  # [rad/s] the sole's pitch rate
        if abs(angle) > TIP_ANGLE and angle * spin > 0.0:  # past the limit and still turning away from flat
            edge = "toe" if angle > 0 else "heel"
            return self._fall("tip_over", f"the {leg} sole tipped over its {edge} ({math.degrees(angle):+.1f} deg)", sx)
        if abs(sx - self._anchor) > SLIP_DISTANCE:
            return self._fall("slip", f"the {leg} sole slipped {1000 * (sx - self._anchor):+.1f} mm", sx)
        if abs(self._pitch) > PITCH_LIMIT:
            return self._fall("pitch", f"the body pitched {math.degrees(self._pitch):+.1f} deg", hip[0])
        swing_points = (2, 3) if leg == "left" else (0, 1)
        for c, impulse in zip(step.contacts, step.normal_impulses.tolist(), strict=True):
            if c.kind != TREAD and c.point in swing_points and impulse > STRIKE_IMPULSE:
                where = "toe" if c.point % 2 else "heel"
                return self._fall("strike", f"the {_other(leg)} {where} struck a riser ({impulse / self.dt:.1f} N)", sx)
        line = motion.line(self.t)
        drop = line.height(hip[0]) + sz - motion.support[1] - hip[1]
        if drop > COLLAPSE:
            return self._fall("collapse", f"the hip dropped {100 * drop:.1f} cm below its constraint line", hip[0])
        return None

    def _fall(self, kind: str, what: str, x: float) -> Fall:
        return Fall(t=self.t, kind=kind, reason=f"{what} at t={self.t:.3f} s, x={x:.3f} m", x=x)


def _other(leg: str) -> str:
    return "right" if leg == "left" else "left"
