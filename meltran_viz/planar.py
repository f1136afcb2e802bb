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
from dataclasses import dataclass

import numpy as np

from .params import GRAVITY
from .robot import LEGS, MeltranModel


@dataclass(frozen=True)
class Links:
    """Every link's pose at N samples: (L, N) arrays in world (x, z) [m] and pitch [rad]."""

    origin_x: np.ndarray
    origin_z: np.ndarray
    angle: np.ndarray
    com_x: np.ndarray
    com_z: np.ndarray
    q: np.ndarray  # (9, N) the Pinocchio configuration, rows in q order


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
        self.sole_offset = {leg: _sole_offset(model, leg) for leg in LEGS}  # (x, z) [m] in the foot link
        self.hip_in_body = model._hip_in_body
        self.thigh, self.shank, self.ankle_height, self.d = model.thigh, model.shank, model.ankle_height, model.d

    def links(self, q: np.ndarray) -> Links:
        """Every link's pose for configurations q (N, 9), any foot orientation."""
        count, qt = len(self.parents), np.ascontiguousarray(q.T)
        shape = (count, len(q))
        ox, oz, ang, cx, cz = (np.empty(shape) for _ in range(5))
        cos, sin = np.empty(shape), np.empty(shape)
        for i, parent in enumerate(self.parents):
            if parent == 0:  # the PX-PZ-RY root: origin (q0, q1), angle q2
                ox[i], oz[i], ang[i] = qt[0], qt[1], qt[2]
            else:
                p = parent - 1
                ox[i], oz[i] = _turn(cos[p], sin[p], self.offsets[i], ox[p], oz[p])
                ang[i] = ang[p] + qt[self.q_index[i]]
            cos[i], sin[i] = np.cos(ang[i]), np.sin(ang[i])
            cx[i], cz[i] = _turn(cos[i], sin[i], self.lever[i], ox[i], oz[i])
        return Links(ox, oz, ang, cx, cz, qt)

    def soles(self, links: Links) -> np.ndarray:
        """(2, 2, N) [m] world (x, z) of the left [0] and right [1] sole centres, and (2, N) their pitch [rad]."""
        out = np.empty((2, 2, links.angle.shape[1]))
        for k, leg in enumerate(LEGS):
            f = self.foot_link[leg]
            c, s = np.cos(links.angle[f]), np.sin(links.angle[f])
            out[k] = _turn(c, s, self.sole_offset[leg], links.origin_x[f], links.origin_z[f])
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
    if vx == 0.0:
        return x0 + s * vz, z0 + c * vz
    return x0 + c * vx + s * vz, z0 - s * vx + c * vz


def flat_feet_links(chain: PlanarChain, hip: np.ndarray, pitch: np.ndarray, soles: np.ndarray) -> Links:
    """Every link's pose with the hip (2, N) [m], body pitch (N,) [rad] and flat soles (2, 2, N) [m] given.

    The IK of ``MeltranModel.configurations`` (knee bent forward, foot flat): the
    thigh's direction is the hip-ankle direction turned back by the angle beta of
    the knee triangle, the shank's is the thigh's turned by the knee angle.
    """
    count, n = len(chain.parents), len(pitch)
    ox, oz, ang, cx, cz = (np.empty((count, n)) for _ in range(5))
    q = np.empty((9, n))
    cp, sp = np.cos(pitch), np.sin(pitch)
    ox[0], oz[0] = _turn(cp, sp, -np.asarray(chain.hip_in_body), hip[0], hip[1])
    ang[0] = q[2] = pitch
    q[0], q[1] = ox[0], oz[0]
    cx[0], cz[0] = _turn(cp, sp, chain.lever[0], ox[0], oz[0])
    l1, l2 = chain.thigh, chain.shank
    for k, leg in enumerate(LEGS):
        th, sh, ft = chain.leg_links[leg]
        ox[th], oz[th] = _turn(cp, sp, chain.offsets[th], ox[0], oz[0])
        dx, dz = soles[k, 0] - ox[th], soles[k, 1] + chain.ankle_height - oz[th]
        r2 = dx * dx + dz * dz
        ck = np.clip((r2 - (l1 * l1 + l2 * l2)) / (2.0 * l1 * l2), -1.0, 1.0)  # cos of the knee angle
        sk = np.sqrt(1.0 - ck * ck)
        knee = np.arccos(ck)
        thigh = np.arctan2(-dx, -dz) - np.arctan2(l2 * sk, l1 + l2 * ck)  # world angle of the thigh
        rho = np.sqrt(l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * ck)  # = the hip-ankle distance when reachable
        r = np.sqrt(r2)
        s_psi, c_psi, c_b, s_b = -dx / r, -dz / r, (l1 + l2 * ck) / rho, l2 * sk / rho
        c_t, s_t = c_psi * c_b + s_psi * s_b, s_psi * c_b - c_psi * s_b
        c_s, s_s = c_t * ck - s_t * sk, s_t * ck + c_t * sk
        ang[th], ang[sh], ang[ft] = thigh, thigh + knee, 0.0
        ox[sh], oz[sh] = _turn(c_t, s_t, chain.offsets[sh], ox[th], oz[th])
        ox[ft], oz[ft] = _turn(c_s, s_s, chain.offsets[ft], ox[sh], oz[sh])
        cx[th], cz[th] = _turn(c_t, s_t, chain.lever[th], ox[th], oz[th])
        cx[sh], cz[sh] = _turn(c_s, s_s, chain.lever[sh], ox[sh], oz[sh])
        cx[ft], cz[ft] = ox[ft] + chain.lever[ft, 0], oz[ft] + chain.lever[ft, 1]
        q[chain.q_index[th]], q[chain.q_index[sh]], q[chain.q_index[ft]] = thigh - pitch, knee, -(thigh + knee)
    return Links(ox, oz, ang, cx, cz, q)


def second_difference(a: np.ndarray, dt: float) -> np.ndarray:
    """d^2 a / dt^2 along the last axis (3-point stencil; the end samples take their neighbour's value)."""
    out = np.empty_like(a)
    out[..., 1:-1] = (a[..., 2:] + a[..., :-2] - 2.0 * a[..., 1:-1]) * (1.0 / (dt * dt))
    out[..., 0], out[..., -1] = out[..., 1], out[..., -2]
    return out


def first_difference(a: np.ndarray, dt: float) -> np.ndarray:
    """d a / dt along the last axis (central differences, one-sided at the ends)."""
    out = np.empty_like(a)
    out[..., 1:-1] = (a[..., 2:] - a[..., :-2]) * (0.5 / dt)
    out[..., 0] = (a[..., 1] - a[..., 0]) / dt
    out[..., -1] = (a[..., -1] - a[..., -2]) / dt
    return out


@dataclass(frozen=True)
class LinkLoads:
    """What each link needs at N samples: m (a - g) (x, z) [N] and its moment about the world origin [N m]."""

    fx: np.ndarray  # (L, N)
    fz: np.ndarray  # (L, N)
    moment: np.ndarray  # (L, N)


def link_loads(chain: PlanarChain, links: Links, dt: float) -> LinkLoads:
    """Newton-Euler per link: f = m (a - g), moment about the origin z f_x - x f_z + I alpha."""
    m = chain.mass[:, None]
    fx = m * second_difference(links.com_x, dt)
    fz = m * (second_difference(links.com_z, dt) + GRAVITY)
    mo = links.com_z * fx - links.com_x * fz + chain.inertia[:, None] * second_difference(links.angle, dt)
    return LinkLoads(fx, fz, mo)


def joint_torques(
    chain: PlanarChain, links: Links, loads: LinkLoads, ground: tuple[np.ndarray, np.ndarray, np.ndarray]
) -> np.ndarray:
    """(6, N) [N m] joint torques, in joint order; ``ground`` = per sole (2, N) the ground force x, z and its
    moment about the origin. Each joint carries its leg below it: what those links need less the ground's push."""
    gx, gz, gm = ground
    tau = np.empty((6, links.angle.shape[1]))
    for k, leg in enumerate(LEGS):
        sfx, sfz, smo = -gx[k], -gz[k], -gm[k]
        for link, col in reversed(tuple(zip(chain.leg_links[leg], chain.leg_joints[leg], strict=True))):
            sfx, sfz, smo = sfx + loads.fx[link], sfz + loads.fz[link], smo + loads.moment[link]
            tau[col] = smo - links.origin_z[link] * sfx + links.origin_x[link] * sfz
    return tau
