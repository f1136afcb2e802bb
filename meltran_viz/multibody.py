"""The multibody plant: Meltran II as a Pinocchio multibody on frictional point contacts (README "Physics").

The robot of ``robot.py`` (PX-PZ-RY base, six leg joints) stands on four point
contacts, the heel and toe of each sole, against the terrain's treads and risers
(``contacts.py``: Pinocchio's ADMM constraint solver, time-stepped at the servo
cycle). The controller is the paper's (``multibody_servo.py``): §3's joint PD at
the 1 ms servo cycle and eq (2)'s ankle torque; falls are physical
(``multibody_falls.py``). After a fall the plant simulates ``FALL_SHOW`` more
seconds (servo still on, eq (2) off) so the trace shows the robot falling.

The joint PD is integrated implicitly (its stiffness and damping enter the step's
mass matrix), so the stiff servo on the light feet is stable at dt = 1 ms. A joint
whose torque over the step (the implicit PD's) would pass its effort limit gets
the limit instead and the step is redone: saturating from the explicit torque
estimate removed the implicit damping on a joint that did not need it and made
the light swing ankle chatter bang-bang at the servo cycle.

``Trace.tau`` logs the motor torques applied over each tick (the six joints, within
the URDF's effort), ``Trace.forces`` each contact point's mean world (x, z) force
over the tick (``CONTACT_POINTS`` order) and ``Trace.x_rel`` the hip (§4's CoM).

World (x, z) in [m], angles in [rad], times in [s], torques in [N m].
"""

from __future__ import annotations

import math
import operator
from collections.abc import Callable

import numpy as np
import pinocchio as pin

from .contacts import ContactStepper, Ground, StepResult
from .controller import AnklePID
from .multibody_falls import FallWatch
from .multibody_servo import DEFAULT_GAINS, Gains, JointServo, ServoGains, other_leg
from .params import WalkParams
from .plant import BodySample, Fall, Motion, Stretch, Trace
from .robot import LEGS, MeltranModel
from .terrain import Terrain

__all__ = ["CONTACT_POINTS", "FALL_SHOW", "MultibodyPlant", "ServoGains"]

CONTACT_POINTS = ("left_heel", "left_toe", "right_heel", "right_toe")  # the order of Trace.forces' contacts
FALL_SHOW = 0.5  # [s] simulated after a fall so the log shows the robot falling
SATURATION_PASSES = 3  # [-] steps redone at most per tick while a joint's implicit torque passes its limit


class MultibodyPlant(JointServo, FallWatch):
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
        gains: ServoGains = DEFAULT_GAINS,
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
        self._gain_cache: dict[tuple[str, ...], Gains] = {}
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

    def _initial(self, motion: Motion) -> np.ndarray:
        """q at rest at the start of ``motion``: CoM at its x_bar over the support sole, soles on the true ground."""
        x_rel = motion.reference(0.0)[0]
        hip_x = motion.support[0] + x_rel
        support = motion.support_true or motion.support
        soles = {motion.support_foot: support[0], other_leg(motion.support_foot): motion.swing_rest[0]}
        on_ground = {leg: (x, self.terrain.height_at(x) or 0.0) for leg, x in soles.items()}
        hip = (hip_x, motion.line_in.height(hip_x) + on_ground[motion.support_foot][1] - motion.support[1])
        return self.robot.configuration(hip, 0.0, on_ground["left"], on_ground["right"])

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
