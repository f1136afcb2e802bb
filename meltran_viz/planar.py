"""Planar kinematics and Newton-Euler inverse dynamics of Meltran II's seven links, over all samples at once.

The model (``robot.py``) moves in the x-z plane: a PX-PZ-RY base (the body) and
two legs of three revolute joints about y. Every array here is (links, N) or
(N,) over N samples, so a whole walk costs a few hundred numpy operations:

- ``flat_feet_poses``: the links' origins, angles and centres of mass when the
  hip, the body pitch and both soles are given and the feet are flat (the leg IK
  of ``MeltranModel.configurations`` written with unit vectors instead of
  angles: one arccos and one arctan2, no cos or sin of link angles); both legs
  are computed together, as (2, N) arrays (row 0 left, row 1 right);
- ``PlanarChain.links``: the same from any configuration q (multibody traces);
- ``newton_euler``: each link needs m (a - g) and I alpha (second differences of
  the samples, 3-point stencil); the ground supplies their sum; a joint's torque
  balances the moment, about its axis, of what its distal links need less the
  ground force on them. These are Pinocchio's RNEA equations restricted to the
  plane (tests/test_dynamics.py checks them against ``MeltranModel.joint_torques``).

Units: [m], [s], [rad], [kg], [N], [N m], [rad/s].
"""

from __future__ import annotations

import functools
from collections.abc import Iterable, Iterator
from dataclasses import dataclass

import numpy as np

from .errors import MeltranError, ModelError
from .params import GRAVITY
from .robot import LEGS, MeltranModel

Vec = tuple[float, float] | tuple[np.ndarray, np.ndarray]  # (x, z) [m] in a link: one for both legs, or (2, 1) each


@dataclass(frozen=True)
class Pose:
    """One link's pose at N samples, world (x, z) [m] and pitch [rad]: (N,) arrays for the body, (2, N) for a
    link of both legs (row 0 left, row 1 right)."""

    origin_x: np.ndarray  # its joint's axis
    origin_z: np.ndarray
    com_x: np.ndarray  # its centre of mass
    com_z: np.ndarray
    angle: np.ndarray | None  # its pitch; None: it stays level (a flat foot)
    joint: np.ndarray  # its joint's angle (the body: its pitch)


@dataclass(frozen=True)
class Links:
    """Every link's pose at N samples: the body, then the thighs, shanks and feet of both legs."""

    body: Pose
    legs: tuple[Pose, Pose, Pose]

    @property
    def q(self) -> np.ndarray:
        """(9, N) the Pinocchio configuration, rows in q order (base x, z, pitch, then the joints)."""
        q = np.empty((9, len(self.body.joint)))
        q[0], q[1], q[2] = self.body.origin_x, self.body.origin_z, self.body.joint
        for depth, pose in enumerate(self.legs):
            for k, leg in enumerate(LEGS):
                q[_Q_INDEX[leg][depth]] = pose.joint[k]
        return q

    def foot_angle(self) -> np.ndarray:
        """(2, N) [rad] the pitch of each foot."""
        a = self.legs[2].angle
        return np.zeros_like(self.legs[2].joint) if a is None else a


_Q_INDEX = {"left": (3, 4, 5), "right": (6, 7, 8)}  # checked against the model in PlanarChain


class PlanarChain:
    """The seven links of the model as a planar tree (x-z plane, rotations about y), read from Pinocchio:
    the body (the PX-PZ-RY root) and each leg's hip, knee and ankle joints, straight down the leg."""

    def __init__(self, model: MeltranModel) -> None:
        pm = model.model
        legs = [model.legs[leg] for leg in LEGS]
        if any(tuple(leg.q_index) != _Q_INDEX[leg.name] for leg in legs) or any(
            int(pm.parents[leg.joint_ids[0]]) != 1
            or [int(pm.parents[j]) for j in leg.joint_ids[1:]] != list(leg.joint_ids[:2])
            for leg in legs
        ):
            raise ModelError("the planar chain needs the body as the root and each leg as a chain hip-knee-ankle")
        inertia = pm.inertias[1]
        self.body_mass, self.body_inertia = float(inertia.mass), float(inertia.inertia[1, 1])  # [kg], [kg m^2]
        self.body_lever = _xz(inertia.lever)  # [m] the body's CoM in the body frame
        ids = [[leg.joint_ids[d] for leg in legs] for d in range(3)]  # per depth: the left and right joint
        self.mass = [_pair([float(pm.inertias[j].mass) for j in js]) for js in ids]  # [kg] per depth
        self.inertia = [_pair([float(pm.inertias[j].inertia[1, 1]) for j in js]) for js in ids]  # [kg m^2]
        self.lever = [_vec([_xz(pm.inertias[j].lever) for j in js]) for js in ids]  # [m] link CoM, local
        self.offsets = [_vec([_xz(pm.jointPlacements[j].translation) for j in js]) for js in ids]  # [m] joint
        self.sole_offset = _vec([_xz(pm.frames[leg.sole_frame].placement.translation) for leg in legs])
        self.effort = np.asarray(pm.effortLimit[3:], dtype=float)  # (6,) [N m] in joint order
        self.velocity = np.asarray(pm.velocityLimit[3:], dtype=float)  # (6,) [rad/s]
        self.names = model.joint_names
        # the six joints in (depth, leg) order -> joint order: joint j is row ORDER[j] of a (3, 2, N) array
        self.order = np.array([2 * d + k for k in range(2) for d in range(3)])
        self.hip_in_body = model._hip_in_body
        self.thigh, self.shank, self.ankle_height, self.d = model.thigh, model.shank, model.ankle_height, model.d

    def links(self, q: np.ndarray) -> Links:
        """Every link's pose for configurations q (N, 9), any foot orientation."""
        qt = np.ascontiguousarray(q.T)
        ox, oz, pitch = qt[0], qt[1], qt[2]
        c, s = np.cos(pitch), np.sin(pitch)
        body = Pose(ox, oz, *_turn(c, s, self.body_lever, ox, oz), pitch, pitch)
        parent_x, parent_z = np.stack([ox, ox]), np.stack([oz, oz])
        angle, poses = np.stack([pitch, pitch]), []
        for depth in range(3):
            joint = qt[[_Q_INDEX[leg][depth] for leg in LEGS]]
            jx, jz = _turn(c, s, self.offsets[depth], parent_x, parent_z)
            angle = angle + joint
            c, s = np.cos(angle), np.sin(angle)
            poses.append(Pose(jx, jz, *_turn(c, s, self.lever[depth], jx, jz), angle, joint))
            parent_x, parent_z = jx, jz
        return Links(body, (poses[0], poses[1], poses[2]))

    def soles(self, links: Links) -> np.ndarray:
        """(2, 2, N) [m] world (x, z) of the left [0] and right [1] sole centres."""
        foot = links.legs[2]
        ang = links.foot_angle()
        out = np.empty((2, 2, ang.shape[1]))
        out[:, 0], out[:, 1] = _turn(np.cos(ang), np.sin(ang), self.sole_offset, foot.origin_x, foot.origin_z)
        return out


@functools.lru_cache(maxsize=8)
def chain_of(model: MeltranModel) -> PlanarChain:
    """The model's planar chain (read from Pinocchio once per model)."""
    return PlanarChain(model)


def _xz(v: np.ndarray) -> tuple[float, float]:
    return float(v[0]), float(v[2])


def _pair(values: list[float]) -> float | np.ndarray:
    """One value for both legs, or a (2, 1) column if they differ."""
    return values[0] if values[0] == values[1] else np.array(values)[:, None]


def _vec(values: list[tuple[float, float]]) -> Vec:
    """One (x, z) for both legs, or ((2, 1), (2, 1)) columns if they differ."""
    if values[0] == values[1]:
        return values[0]
    return np.array([v[0] for v in values])[:, None], np.array([v[1] for v in values])[:, None]


def _turn(
    c: np.ndarray | float, s: np.ndarray | float, v: Vec, x0: np.ndarray, z0: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(x0, z0) + R_y(theta) v with c = cos theta, s = sin theta: (x0 + c vx + s vz, z0 - s vx + c vz)."""
    vx, vz = v
    if isinstance(c, float) and c == 1.0 and s == 0.0:
        return (x0, z0) if vx == 0.0 and vz == 0.0 else (x0 + vx, z0 + vz)  # type: ignore[return-value]
    if isinstance(vx, float) and isinstance(vz, float):
        if vx == 0.0 and vz == 0.0:
            return x0, z0
        if vx == 0.0:
            return x0 + s * vz, z0 + c * vz
    return x0 + c * vx + s * vz, z0 - s * vx + c * vz


def flat_feet_poses(chain: PlanarChain, hip: np.ndarray, pitch: np.ndarray, soles: np.ndarray) -> Iterator[Pose]:
    """Every link's pose (the body, then the thighs, shanks and feet of both legs), with the hip (2, N) [m],
    body pitch (N,) [rad] and flat soles (2, 2, N) [m] given.

    The IK of ``MeltranModel.configurations`` (knee bent forward, foot flat): the
    thigh's direction is the hip-ankle direction turned back by the angle beta of
    the knee triangle, the shank's is the thigh's turned by the knee angle.
    """
    upright = not pitch.any()  # the point-mass plant keeps the body upright
    cp, sp = (1.0, 0.0) if upright else (np.cos(pitch), np.sin(pitch))
    bx, bz = _turn(cp, sp, (-chain.hip_in_body[0], -chain.hip_in_body[1]), hip[0], hip[1])
    yield Pose(bx, bz, *_turn(cp, sp, chain.body_lever, bx, bz), pitch, pitch)
    l1, l2 = chain.thigh, chain.shank
    hx, hz = _turn(cp, sp, chain.offsets[0], bx, bz)  # (N,) or (2, N)
    dx, dz = soles[:, 0] - hx, soles[:, 1] + chain.ankle_height - hz  # (2, N) hip to ankle
    hx, hz = np.broadcast_to(hx, dx.shape), np.broadcast_to(hz, dz.shape)  # (2, N) whatever the hip offsets
    ck = dx * dx
    ck += dz * dz  # the hip-ankle distance squared, then the cosine of the knee angle:
    r_inv = 1.0 / np.sqrt(ck)
    ck -= l1 * l1 + l2 * l2
    ck *= 0.5 / (l1 * l2)
    np.minimum(np.maximum(ck, -1.0, out=ck), 1.0, out=ck)
    sk = np.sqrt(1.0 - ck * ck)
    knee = np.arccos(ck)
    rho_inv = 1.0 / np.sqrt((l1 * l1 + l2 * l2) + (2.0 * l1 * l2) * ck)  # 1 / the hip-ankle distance
    s_psi, c_psi = dx * -r_inv, dz * -r_inv  # the hip-ankle direction is (-sin psi, -cos psi)
    c_b, s_b = (l1 + l2 * ck) * rho_inv, (l2 * rho_inv) * sk  # beta: the thigh's angle to it
    c_t, s_t = c_psi * c_b + s_psi * s_b, s_psi * c_b - c_psi * s_b
    thigh = np.arctan2(s_t, c_t)  # world angle of the thigh, psi - beta
    yield Pose(hx, hz, *_turn(c_t, s_t, chain.lever[0], hx, hz), thigh, thigh if upright else thigh - pitch)
    kx, kz = _turn(c_t, s_t, chain.offsets[1], hx, hz)
    c_s, s_s = c_t * ck - s_t * sk, s_t * ck + c_t * sk
    yield Pose(kx, kz, *_turn(c_s, s_s, chain.lever[1], kx, kz), thigh + knee, knee)
    ax, az = _turn(c_s, s_s, chain.offsets[2], kx, kz)
    lx, lz = chain.lever[2]
    yield Pose(ax, az, ax + lx, az + lz, None, -(thigh + knee))


def flat_feet_links(chain: PlanarChain, hip: np.ndarray, pitch: np.ndarray, soles: np.ndarray) -> Links:
    """``flat_feet_poses``, all kept."""
    body, thigh, shank, foot = flat_feet_poses(chain, hip, pitch, soles)
    return Links(body, (thigh, shank, foot))


def second_difference(a: np.ndarray, scale: float | np.ndarray) -> np.ndarray:
    """scale * (a[k+1] - 2 a[k] + a[k-1]) along the last axis at the interior samples k = 1 .. N-2."""
    d = a[..., 1:] - a[..., :-1]
    out = d[..., 1:] - d[..., :-1]
    out *= scale
    return out


@dataclass(frozen=True)
class Loads:
    """What the links need at N samples, summed: the ground must supply fx, fz [N] and the moment about the
    world origin [N m]; each joint's torque before the ground's push on its leg, and where the joints are."""

    fx: np.ndarray  # (N,)
    fz: np.ndarray  # (N,)
    moment: np.ndarray  # (N,)
    tau_free: np.ndarray  # (3, 2, N) [N m] per depth (hip, knee, ankle) and leg
    joints: tuple[tuple[np.ndarray, np.ndarray], ...]  # per depth, (x, z) (2, N) of the joint axes
    dq: np.ndarray  # (3, 2, N) [rad/s] joint speeds


def newton_euler(chain: PlanarChain, poses: Iterable[Pose], dt: float) -> Loads:
    """Newton-Euler per link: f = m (a - g), moment about the origin z f_x - x f_z + I alpha (3-point second
    differences; the end samples take their neighbour's values). A joint's torque (before the ground's push)
    balances the moment, about its axis, of what the links below it in its leg need."""
    h2 = 1.0 / (dt * dt)
    body, *legs = poses
    if body.com_x.shape[-1] < 3:  # too few samples to differentiate: the robot is judged at rest at each
        return _at_rest(chain, [body, *legs], dt)
    fx, fz, mo = _link_loads(body, chain.body_mass, chain.body_inertia, h2)
    n = len(fx) + 2
    total, tau, dq = np.empty((3, n)), np.empty((3, 2, n)), np.empty((3, 2, n))
    loads = [_link_loads(pose, chain.mass[d], chain.inertia[d], h2) for d, pose in enumerate(legs)]
    sfx, sfz, smo = loads[2]
    for depth in (2, 1, 0):  # from the ankle up: add the link, then balance about its joint
        if depth < 2:
            sfx, sfz, smo = sfx + loads[depth][0], sfz + loads[depth][1], smo + loads[depth][2]
        pose, row = legs[depth], tau[depth, :, 1:-1]
        np.multiply(pose.origin_x[:, 1:-1], sfz, out=row)
        row += smo
        row -= pose.origin_z[:, 1:-1] * sfx
        np.subtract(pose.joint[:, 2:], pose.joint[:, :-2], out=dq[depth, :, 1:-1])
    np.add(fx, sfx.sum(0), out=total[0, 1:-1])
    np.add(fz, sfz.sum(0), out=total[1, 1:-1])
    np.add(mo, smo.sum(0), out=total[2, 1:-1])
    dq[..., 1:-1] *= 0.5 / dt
    for a in (total, tau, dq):
        a[..., 0], a[..., -1] = a[..., 1], a[..., -2]
    return Loads(total[0], total[1], total[2], tau, tuple((p.origin_x, p.origin_z) for p in legs), dq)


def _at_rest(chain: PlanarChain, poses: list[Pose], dt: float) -> Loads:
    """``newton_euler`` of each of fewer than three samples held still (no accelerations, no speeds)."""
    fields = ("origin_x", "origin_z", "com_x", "com_z", "angle", "joint")

    def still(a: np.ndarray | None, k: int) -> np.ndarray | None:
        return None if a is None else np.repeat(a[..., k : k + 1], 3, axis=-1)

    each = [
        newton_euler(chain, [Pose(*(still(getattr(p, f), k) for f in fields)) for p in poses], dt)  # type: ignore[arg-type]
        for k in range(poses[0].com_x.shape[-1])
    ]
    if not each:
        raise MeltranError("newton_euler: no samples")
    joints = tuple(
        (
            np.concatenate([e.joints[d][0][..., :1] for e in each], -1),
            np.concatenate([e.joints[d][1][..., :1] for e in each], -1),
        )
        for d in range(3)
    )
    cat = [np.concatenate([getattr(e, f)[..., :1] for e in each], -1) for f in ("fx", "fz", "moment", "tau_free", "dq")]
    return Loads(cat[0], cat[1], cat[2], cat[3], joints, cat[4])


def _link_loads(
    pose: Pose, mass: float | np.ndarray, inertia: float | np.ndarray, h2: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(m a_x, m (a_z + g), moment about the origin) [N], [N m] a link needs at the interior samples."""
    fx = second_difference(pose.com_x, mass * h2)
    fz = second_difference(pose.com_z, mass * h2)
    fz += mass * GRAVITY
    mo = pose.com_z[..., 1:-1] * fx
    mo -= pose.com_x[..., 1:-1] * fz
    if pose.angle is not None:
        mo += second_difference(pose.angle, inertia * h2)
    return fx, fz, mo


def joint_torques(
    chain: PlanarChain, loads: Loads, ground: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]
) -> np.ndarray:
    """(6, N) [N m] joint torques in joint order: ``loads.tau_free`` less the moment of the ground's push on
    each leg, ``ground`` = per sole (2, N) the force x, z and the (x, z) of its point of action."""
    gx, gz, px, pz = ground
    tau = loads.tau_free
    for depth, (ox, oz) in enumerate(loads.joints):
        tau[depth] -= (pz - oz) * gx - (px - ox) * gz
    return tau.reshape(6, -1)[chain.order]


def joint_rows(chain: PlanarChain, a: np.ndarray) -> np.ndarray:
    """(6, N) in joint order from a (3, 2, N) per depth and leg."""
    return a.reshape(6, -1)[chain.order]
