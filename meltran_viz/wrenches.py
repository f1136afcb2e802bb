"""The whole robot's motion along a logged walk and the wrenches it takes (README "Physics").

For a point-mass walk (§4, eq 1 moves only the centre of mass) the planned
motion (hip on its constraint line, the body pitch, both soles) is rebuilt at
every sample (``motion_samples.py``), turned into the seven links' poses by the
leg IK, and the planar Newton-Euler equations (``planar.py``) give the ground
reaction, its centre of pressure (the ZMP) and the joint torques the motion
needs (``inverse_dynamics``). A multibody walk brings its own: the simulated
contact forces at heel and toe, the applied motor torques and the joint speeds
(``contact_wrenches``). ``dynamics.py`` judges either against the limits.

Everything is numpy over all samples at once. Units: [m], [s], [N], [N m], [rad/s].
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from .log import WalkLog
from .motion_samples import MotionSamples, sample_motion
from .params import WalkParams
from .planar import Links, PlanarChain, Pose, chain_of, flat_feet_links, joint_rows, joint_torques, newton_euler
from .plant import Trace
from .robot import MeltranModel

Point = tuple[float, float]  # (x, z) [m] or (F_x, F_z) [N]
PUSH_WINDOW = 0.003  # [s] ticks this close to a push are not judged: the push, not the ground, moves the body then


@dataclass(frozen=True)
class Kinematics:
    """The whole robot's motion at N samples (uniform step ``dt``)."""

    dt: float  # [s]
    t: np.ndarray  # (N,) [s]
    links: Links | None  # every link's pose (None: the judge streams them, see ``judge``)
    soles: np.ndarray  # (2, 2, N) [m] world (x [:, 0], z [:, 1]) of the left [0] and right [1] sole centres
    support: np.ndarray  # (N,) 0: left, 1: right
    double: np.ndarray  # (N,) bool: both soles on the ground
    judged: np.ndarray  # (N,) bool: False during a push

    @property
    def q(self) -> np.ndarray:
        """(N, 9) the Pinocchio configurations."""
        assert self.links is not None  # kept by kinematics_from_traces
        return self.links.q.T


def judged_ticks(t: np.ndarray, params: WalkParams) -> np.ndarray:
    judged = np.ones(len(t), dtype=bool)
    if params.push_time >= 0.0 and params.push_impulse > 0.0:
        judged &= np.abs(t - params.push_time) > PUSH_WINDOW
    return judged


def kept(traces: list[Trace], samples: MotionSamples, every: int, name: str) -> np.ndarray:
    """The traces' ``name`` column (multibody) at the kept ticks, concatenated."""
    cols = [getattr(tr, name)[o::every] for tr, o in zip(traces, samples.offsets, strict=True)]
    return np.concatenate(cols)


def kinematics_from_traces(
    traces: list[Trace],
    model: MeltranModel,
    params: WalkParams,
    pitch: tuple[np.ndarray, np.ndarray],
    every: int = 1,
) -> Kinematics:
    """Rebuild every kept tick's pose from the plant's traces (hip from x_rel and the lines, soles from the
    swing paths, feet flat); ``pitch`` = (t, pitch) samples of the body pitch [s], [rad], interpolated.
    Multibody traces carry the simulated q and are used as they are. ``every``: keep one tick in this many."""
    s = sample_motion(traces, params.dt_control, every)
    return kinematics_at(traces, s, chain_of(model), params, None if simulated(traces) else pitch, every)


def kinematics_at(
    traces: list[Trace],
    s: MotionSamples,
    chain: PlanarChain,
    params: WalkParams,
    pitch: tuple[np.ndarray, np.ndarray] | None,
    every: int,
) -> Kinematics:
    """The poses at the samples ``s``: from the simulated q (``pitch`` None), else by the flat-feet IK."""
    if pitch is None:
        links = chain.links(kept(traces, s, every, "q"))
        soles = chain.soles(links)
    else:
        links = flat_feet_links(chain, s.hip, np.interp(s.t, pitch[0], pitch[1]), s.soles)
        soles = s.soles
    return Kinematics(params.dt_control * every, s.t, links, soles, s.support, s.double, judged_ticks(s.t, params))


@dataclass(frozen=True)
class Wrenches:
    """What the ground and the motors supply along the motion (N samples)."""

    fx: np.ndarray  # (N,) [N] total ground reaction, x
    fz: np.ndarray  # (N,) [N] ... and z
    zmp: np.ndarray  # (N,) [m] world x of the centre of pressure
    cop: np.ndarray  # (2, N) [m] centre of pressure of each sole (x), NaN where the sole carries nothing
    share: np.ndarray  # (2, N) [-] share of the vertical reaction each sole carries
    tau: np.ndarray  # (6, N) [N m] joint torques
    dq: np.ndarray  # (6, N) [rad/s] joint speeds

    @property
    def force(self) -> np.ndarray:
        """(N, 2) [N] (F_x, F_z)."""
        return np.stack([self.fx, self.fz], axis=1)


def inverse_dynamics(kin: Kinematics, chain: PlanarChain, poses: Iterable[Pose] | None = None) -> Wrenches:
    """Planar Newton-Euler: the ground reaction and joint torques the motion ``kin`` needs (its link poses,
    or ``poses`` streamed in the chain's order).

    The ground supplies the sum of what the links need. In single support it acts
    on the support sole at the ZMP (the moment about it vanishes); in double
    support it is shared between the soles, each at its centre if that balances
    the moment, else the nearer sole carries it all at the ZMP.
    """
    if poses is None:
        assert kin.links is not None
        poses = (kin.links.body, *kin.links.legs)
    loads = newton_euler(chain, poses, kin.dt)
    fx, fz = loads.fx, loads.fz
    share, cop, zmp = _contacts(kin, fx, fz, loads.moment)
    px = np.where(share > 0.0, cop, 0.0)
    tau = joint_torques(chain, loads, (share * fx, share * fz, px, kin.soles[:, 1]))
    return Wrenches(fx, fz, zmp, cop, share, tau, joint_rows(chain, loads.dq))


def _contacts(
    kin: Kinematics, fx: np.ndarray, fz: np.ndarray, moment: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(share (2, N), cop (2, N), zmp (N,)) of the ground reaction (fx, fz) whose moment about the origin is
    ``moment``: a force share w at sole point (x, z) gives w (z F_x - x F_z)."""
    safe_fz = np.where(np.abs(fz) > 1e-9, fz, 1e-9)
    sole_x, sole_z = kin.soles[:, 0], kin.soles[:, 1]  # (2, N)
    shifted = sole_z * fx  # (2, N) the ZMP if sole k carried the whole reaction
    shifted -= moment
    shifted /= safe_fz
    left = kin.support == 0
    share = np.stack([left, ~left]).astype(float)  # single support: the support sole carries it all
    cop, zmp = np.where(share > 0.0, shifted, np.nan), np.where(left, shifted[0], shifted[1])
    both = np.flatnonzero(kin.double)
    if len(both):  # shared: each sole at its centre if that balances the moment, else the nearer one alone
        x, z, f_x, f_z, m = sole_x[:, both], sole_z[:, both], fx[both], fz[both], moment[both]
        own = z * f_x - x * f_z  # (2, n) moment if a sole carried it all at its centre
        denom = own[0] - own[1]
        split = np.where(np.abs(denom) > 1e-12, (m - own[1]) / np.where(denom == 0, 1.0, denom), 0.5)
        alpha = np.clip(split, 0.0, 1.0)
        part = np.stack([alpha, 1.0 - alpha])
        c = np.where(part >= 1.0, shifted[:, both], x)
        c[part <= 0.0] = np.nan
        share[:, both], cop[:, both] = part, c
        zmp[both] = np.where(part > 0.0, part * c, 0.0).sum(0)
    return share, cop, zmp


def contact_wrenches(
    traces: list[Trace], s: MotionSamples, kin: Kinematics, chain: PlanarChain, every: int
) -> Wrenches:
    """The multibody plant's own wrenches: its simulated contact forces at heel and toe (``multibody.
    CONTACT_POINTS`` order), its applied (saturated) motor torques and its simulated joint speeds.

    The ZMP is the centre of pressure of the vertical contact forces, sum f_z x / sum f_z (the plant's
    sole-end forces carry a force on a tread corner by the lever rule, so this is its centre too)."""
    forces = kept(traces, s, every, "forces")  # (N, 4, 2) [N]
    fx, fz = forces[..., 0].sum(1), forces[..., 1].sum(1)
    ends = sole_ends(kin, chain)  # (2 soles, 2 ends, N) world x
    pz = forces[..., 1].T.reshape(2, 2, -1)  # (2 soles, 2 ends, N) [N]
    sole_fz = pz.sum(1)
    moment = (pz * ends).sum(1)  # (2, N) sum f_z x per sole
    total = np.where(fz > 0.0, fz, 1.0)
    share = np.where(fz > 0.0, sole_fz / total, 0.0)
    cop = np.where(sole_fz > 0.0, moment / np.where(sole_fz > 0.0, sole_fz, 1.0), np.nan)
    support_x = np.where(kin.support == 0, kin.soles[0, 0], kin.soles[1, 0])
    zmp = np.where(fz > 0.0, moment.sum(0) / total, support_x)
    tau = kept(traces, s, every, "tau").T
    dq = kept(traces, s, every, "v")[:, 3:].T
    return Wrenches(fx, fz, zmp, cop, share, np.ascontiguousarray(tau), np.ascontiguousarray(dq))


def sole_ends(kin: Kinematics, chain: PlanarChain) -> np.ndarray:
    """(2, 2, N) [m] world x of the heel [:, 0] and toe [:, 1] of each sole (centre -+ d along the sole)."""
    assert kin.links is not None  # simulated q
    c = np.cos(kin.links.foot_angle())  # (2, N)
    out = np.empty((2, 2, len(kin.t)))
    out[:, 0], out[:, 1] = kin.soles[:, 0] - chain.d * c, kin.soles[:, 0] + chain.d * c
    return out


def pitch_samples(log: WalkLog) -> tuple[np.ndarray, np.ndarray]:
    """(t [s], body pitch [rad]) of the log's frames, read from the frame columns where the log keeps them."""
    blocks = getattr(log.frames, "blocks", None)
    if blocks:
        return np.concatenate([b.cols["t"] for b in blocks]), np.concatenate([b.cols["pitch"] for b in blocks])
    frames = list(log.frames)
    return np.array([f.t for f in frames]), np.array([f.pitch for f in frames])


def simulated(traces: list[Trace]) -> bool:
    """Do the traces carry what a multibody plant simulated (q, v, applied torques, contact forces)?"""
    return all(tr.q is not None and tr.v is not None and tr.tau is not None and tr.forces is not None for tr in traces)


def contact_forces_at(log: WalkLog, t: float, model: MeltranModel) -> tuple[tuple[Point, Point], ...]:
    """((point, force), ...) [m], [N] of the simulated contacts (heel, toe of each sole) at time t [s].

    Only a plant that simulates contacts (multibody) logs them in its traces; otherwise (). The points are
    the soles' heel and toe (sole centre -+ d along the sole) of the simulated configuration.
    """
    for tr in log.traces:
        if tr.forces is None or tr.q is None or len(tr.t) == 0 or not tr.t[0] <= t <= tr.t[-1]:
            continue
        i = min(int(np.searchsorted(tr.t, t)), len(tr.t) - 1)
        frames = model.frame_positions(tr.q[i])
        out = []
        for k, (leg, end) in enumerate((("left", -1), ("left", 1), ("right", -1), ("right", 1))):
            fx, fz = (float(a) for a in tr.forces[i, k])
            if fz <= 0.0 and fx == 0.0:
                continue
            x, z = frames[f"{leg}_sole"]
            joints = [3 + model.joint_names.index(f"{leg}_{j}") for j in ("hip_pitch", "knee", "ankle")]
            foot = float(tr.q[i, 2] + tr.q[i, joints].sum())  # [rad] the sole's pitch in the world
            c, s = np.cos(foot), np.sin(foot)
            out.append(((float(x + end * model.d * c), float(z - end * model.d * s)), (fx, fz)))
        return tuple(out)
    return ()
