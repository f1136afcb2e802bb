"""Planar kinematics and Newton-Euler inverse dynamics of Meltran II's seven links, over all samples at once.

The model (``robot.py``) moves in the x-z plane: a PX-PZ-RY base (the body) and
two legs of three revolute joints about y. Every array here is (links, N) or
(N,) over N samples, so a whole walk costs a few hundred numpy operations:

- ``flat_feet_links``: the links' origins, angles and centres of mass when the
  hip, the body pitch and both soles are given and the feet are flat (the leg IK
  of ``MeltranModel.configurations`` written with unit vectors instead of
  angles: one arccos and two arctan2 per leg, no cos or sin of link angles);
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

from .params import GRAVITY
from .robot import LEGS, MeltranModel


@dataclass(frozen=True)
class Pose:
    """One link's pose at N samples, world (x, z) [m] and pitch [rad], (N,) arrays."""

    origin_x: np.ndarray  # its joint's axis
    origin_z: np.ndarray
    com_x: np.ndarray  # its centre of mass
    com_z: np.ndarray
    angle: np.ndarray | None  # its pitch; None: it stays level (a flat foot)
    joint: np.ndarray  # its joint's angle (the body: its pitch)


@dataclass(frozen=True)
class Links:
    """Every link's pose at N samples, in the chain's order (body, then each leg from the hip down)."""

    poses: tuple[Pose, ...]

    @property
    def q(self) -> np.ndarray:
        """(9, N) the Pinocchio configuration, rows in q order."""
        body = self.poses[0]
        return np.stack([body.origin_x, body.origin_z, body.joint, *(p.joint for p in self.poses[1:])])

    def angle(self, i: int) -> np.ndarray:
        """(N,) [rad] link i's pitch."""
        a = self.poses[i].angle
        return np.zeros_like(self.poses[i].joint) if a is None else a


class PlanarChain:
    """The seven links of the model as a planar tree (x-z plane, rotations about y), read from Pinocchio."""

    def __init__(self, model: MeltranModel) -> None:
        pm = model.model
        self.parents = [int(pm.parents[j]) for j in range(1, pm.njoints)]  # joint j+1's parent joint id
        self.offsets = np.array([pm.jointPlacements[j].translation[[0, 2]] for j in range(1, pm.njoints)])
        inertias = [pm.inertias[j] for j in range(1, pm.njoints)]
        self.mass = np.array([float(i.mass) for i in inertias])  # (L,) [kg]
        self.lever = np.array([np.asarray(i.lever)[[0, 2]] for i in inertias])  # (L, 2) [m] link CoM, local
        self.inertia = np.array([float(i.inertia[1, 1]) for i in inertias])  # (L,) [kg m^2] about the CoM
        self.q_index = [int(pm.joints[j].idx_q) for j in range(1, pm.njoints)]
        self.effort = np.asarray(pm.effortLimit[3:], dtype=float)  # (6,) [N m]
        self.velocity = np.asarray(pm.velocityLimit[3:], dtype=float)  # (6,) [rad/s]
        self.names = model.joint_names
        # per leg: the link (= joint) indices of hip, knee, ankle, and their columns among the six joints
        self.leg_links = {leg: tuple(j - 1 for j in model.legs[leg].joint_ids) for leg in LEGS}
        self.leg_joints = {leg: tuple(i - 3 for i in model.legs[leg].q_index) for leg in LEGS}
        self.foot_link = {leg: self.leg_links[leg][2] for leg in LEGS}
        self.leg_of = {link: (leg, depth) for leg in LEGS for depth, link in enumerate(self.leg_links[leg])}
        self.sole_offset = {leg: _sole_offset(model, leg) for leg in LEGS}  # (x, z) [m] in the foot link
        self.hip_in_body = model._hip_in_body
        self.thigh, self.shank, self.ankle_height, self.d = model.thigh, model.shank, model.ankle_height, model.d

    def links(self, q: np.ndarray) -> Links:
        """Every link's pose for configurations q (N, 9), any foot orientation."""
        qt = np.ascontiguousarray(q.T)
        poses: list[Pose] = []
        trig: list[tuple[np.ndarray, np.ndarray]] = []
        for i, parent in enumerate(self.parents):
            if parent == 0:  # the PX-PZ-RY root: origin (q0, q1), angle q2
                ox, oz, ang = qt[0], qt[1], qt[2]
            else:
                p = parent - 1
                ox, oz = _turn(*trig[p], self.offsets[i], poses[p].origin_x, poses[p].origin_z)
                ang = poses[p].angle + qt[self.q_index[i]]  # type: ignore[operator]
            trig.append((np.cos(ang), np.sin(ang)))
            cx, cz = _turn(*trig[i], self.lever[i], ox, oz)
            poses.append(Pose(ox, oz, cx, cz, ang, qt[2] if parent == 0 else qt[self.q_index[i]]))
        return Links(tuple(poses))

    def soles(self, links: Links) -> np.ndarray:
        """(2, 2, N) [m] world (x, z) of the left [0] and right [1] sole centres."""
        out = np.empty((2, 2, len(links.poses[0].joint)))
        for k, leg in enumerate(LEGS):
            f = self.foot_link[leg]
            ang = links.angle(f)
            c, s = np.cos(ang), np.sin(ang)
            out[k] = _turn(c, s, self.sole_offset[leg], links.poses[f].origin_x, links.poses[f].origin_z)
        return out


@functools.lru_cache(maxsize=8)
def chain_of(model: MeltranModel) -> PlanarChain:
    """The model's planar chain (read from Pinocchio once per model)."""
    return PlanarChain(model)


def _sole_offset(model: MeltranModel, leg: str) -> np.ndarray:
    frame = model.model.frames[model.legs[leg].sole_frame]
    return np.asarray(frame.placement.translation)[[0, 2]]


def _turn(c: np.ndarray, s: np.ndarray, v: np.ndarray, x0: np.ndarray, z0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(x0, z0) + R_y(theta) v with c = cos theta, s = sin theta: (x0 + c vx + s vz, z0 - s vx + c vz)."""
    vx, vz = float(v[0]), float(v[1])
    if vx == 0.0 and vz == 0.0:
        return x0, z0
    if vx == 0.0:
        return x0 + s * vz, z0 + c * vz
    return x0 + c * vx + s * vz, z0 - s * vx + c * vz


def flat_feet_poses(chain: PlanarChain, hip: np.ndarray, pitch: np.ndarray, soles: np.ndarray) -> Iterator[Pose]:
    """Every link's pose, one after the other in the chain's order, with the hip (2, N) [m], body pitch (N,)
    [rad] and flat soles (2, 2, N) [m] given.

    The IK of ``MeltranModel.configurations`` (knee bent forward, foot flat): the
    thigh's direction is the hip-ankle direction turned back by the angle beta of
    the knee triangle, the shank's is the thigh's turned by the knee angle.
    """
    cp, sp = np.cos(pitch), np.sin(pitch)
    bx, bz = _turn(cp, sp, -np.asarray(chain.hip_in_body), hip[0], hip[1])
    yield Pose(bx, bz, *_turn(cp, sp, chain.lever[0], bx, bz), pitch, pitch)
    l1, l2 = chain.thigh, chain.shank
    for k, leg in enumerate(LEGS):
        th, sh, ft = chain.leg_links[leg]
        hx, hz = _turn(cp, sp, chain.offsets[th], bx, bz)
        dx, dz = soles[k, 0] - hx, soles[k, 1] + chain.ankle_height - hz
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
        yield Pose(hx, hz, *_turn(c_t, s_t, chain.lever[th], hx, hz), thigh, thigh - pitch)
        kx, kz = _turn(c_t, s_t, chain.offsets[sh], hx, hz)
        c_s, s_s = c_t * ck - s_t * sk, s_t * ck + c_t * sk
        yield Pose(kx, kz, *_turn(c_s, s_s, chain.lever[sh], kx, kz), thigh + knee, knee)
        ax, az = _turn(c_s, s_s, chain.offsets[ft], kx, kz)
        yield Pose(ax, az, ax + chain.lever[ft, 0], az + chain.lever[ft, 1], None, -(thigh + knee))


def flat_feet_links(chain: PlanarChain, hip: np.ndarray, pitch: np.ndarray, soles: np.ndarray) -> Links:
    """``flat_feet_poses``, all kept."""
    return Links(tuple(flat_feet_poses(chain, hip, pitch, soles)))


def second_difference(a: np.ndarray, scale: float) -> np.ndarray:
    """scale * (a[k+1] - 2 a[k] + a[k-1]) at the interior samples k = 1 .. N-2 (N-2 values)."""
    d = a[1:] - a[:-1]
    out = d[1:] - d[:-1]
    out *= scale
    return out


@dataclass(frozen=True)
class Loads:
    """What the links need at N samples, summed: the ground must supply fx, fz [N] and the moment about the
    world origin [N m]; each joint's torque before the ground's push on its leg, and where the joints are."""

    fx: np.ndarray  # (N,)
    fz: np.ndarray  # (N,)
    moment: np.ndarray  # (N,)
    tau_free: np.ndarray  # (6, N) [N m] joint order
    joints: dict[str, tuple[tuple[np.ndarray, np.ndarray], ...]]  # per leg, (x, z) of hip, knee, ankle axes
    dq: np.ndarray  # (6, N) [rad/s] joint speeds


def newton_euler(chain: PlanarChain, poses: Iterable[Pose], dt: float) -> Loads:
    """Newton-Euler per link: f = m (a - g), moment about the origin z f_x - x f_z + I alpha (3-point second
    differences; the end samples take their neighbour's values). A joint's torque (before the ground's push)
    balances the moment, about its axis, of what the links below it in its leg need."""
    h2 = 1.0 / (dt * dt)
    it = iter(poses)
    fx, fz, mo = _link_loads(chain, 0, next(it), h2)  # the body
    n = len(fx) + 2
    total = np.empty((3, n))
    tau, dq = np.empty((6, n)), np.empty((6, n))
    total[0, 1:-1], total[1, 1:-1], total[2, 1:-1] = fx, fz, mo
    joints: dict[str, tuple[tuple[np.ndarray, np.ndarray], ...]] = {}
    for leg in LEGS:
        links = chain.leg_links[leg]
        legs = [(i, next(it)) for i in links]
        loads = [_link_loads(chain, i, pose, h2) for i, pose in legs]
        sfx, sfz, smo = (x.copy() for x in loads[-1])
        for depth in (2, 1, 0):  # from the ankle up: add the link, then balance about its joint
            if depth < 2:
                sfx += loads[depth][0]
                sfz += loads[depth][1]
                smo += loads[depth][2]
            pose, col = legs[depth][1], chain.leg_joints[leg][depth]
            row = tau[col, 1:-1]
            np.multiply(pose.origin_x[1:-1], sfz, out=row)
            row += smo
            row -= pose.origin_z[1:-1] * sfx
            np.subtract(pose.joint[2:], pose.joint[:-2], out=dq[col, 1:-1])
        total[0, 1:-1] += sfx
        total[1, 1:-1] += sfz
        total[2, 1:-1] += smo
        joints[leg] = tuple((pose.origin_x, pose.origin_z) for _, pose in legs)
    dq[:, 1:-1] *= 0.5 / dt
    for a in (total, tau, dq):
        a[:, 0], a[:, -1] = a[:, 1], a[:, -2]
    return Loads(total[0], total[1], total[2], tau, joints, dq)


def _link_loads(chain: PlanarChain, i: int, pose: Pose, h2: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(m a_x, m (a_z + g), moment about the origin) [N], [N m] link i needs at the interior samples."""
    m = float(chain.mass[i])
    fx = second_difference(pose.com_x, m * h2)
    fz = second_difference(pose.com_z, m * h2)
    fz += m * GRAVITY
    mo = pose.com_z[1:-1] * fx
    mo -= pose.com_x[1:-1] * fz
    if pose.angle is not None:
        mo += second_difference(pose.angle, float(chain.inertia[i]) * h2)
    return fx, fz, mo


def joint_torques(
    chain: PlanarChain, loads: Loads, ground: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]
) -> np.ndarray:
    """(6, N) [N m] joint torques: ``loads.tau_free`` less the moment of the ground's push on each leg,
    ``ground`` = per sole (2, N) the force x, z and the (x, z) of its point of action."""
    gx, gz, px, pz = ground
    tau = loads.tau_free
    for k, leg in enumerate(LEGS):
        for col, (ox, oz) in zip(chain.leg_joints[leg], loads.joints[leg], strict=True):
            tau[col] -= (pz[k] - oz) * gx[k] - (px[k] - ox) * gz[k]
    return tau
