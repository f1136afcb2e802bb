"""The physical verdict of a walk: full-body inverse dynamics of Meltran II along the logged motion.

The point-mass plant (§4, eq 1) moves only the centre of mass; the real robot
also swings 1.1 kg of legs. Here the whole motion (hip on its constraint line,
the body pitch, both soles) is turned into the model's configuration at every
servo tick by the leg IK, differentiated, and the planar Newton-Euler equations
of the seven links give what the ground and the motors would have to supply:

- the ground reaction (F_x, F_z) and its centre of pressure, the ZMP, against
  the support polygon (the support sole, or both soles in double support);
- F_z > 0 (the foot must not lift) and |F_x| / F_z <= mu (it must not slip);
- the six joint torques and speeds against the URDF's effort and velocity limits;
- the swing sole's clearance over the TRUE ground.

Nothing here changes the walk; it says whether Meltran II could have done it.
The planar equations are those of Pinocchio's RNEA restricted to the x-z plane
(tests/test_dynamics.py checks them against ``MeltranModel.joint_torques``);
being numpy over all ticks at once, they cost milliseconds, not one Pinocchio
call per tick. Units: [m], [s], [N], [N m], [rad/s].
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .log import WalkLog
from .params import GRAVITY, WalkParams
from .plant import Trace
from .robot import MeltranModel
from .terrain import Terrain

KINDS = ("zmp", "normal_force", "friction", "torque", "speed", "clearance")
Point = tuple[float, float]  # (x, z) [m] or (F_x, F_z) [N]
_PENETRATION = 0.002  # [m] a swing sole this far inside the true ground is a collision (sensing resolution slack)
_OBSTACLE = 0.002  # [m] true ground this much above a swing's lift-off and landing treads is an obstacle
_PUSH_WINDOW = 0.003  # [s] ticks this close to a push are not judged: the push, not the ground, moves the body then
_ZMP_SLACK = 1e-4  # [m] round-off allowed at the sole's edge


@dataclass(frozen=True)
class Kinematics:
    """The whole robot's motion at every servo tick (N ticks, uniform step ``dt``)."""

    dt: float  # [s]
    t: np.ndarray  # (N,) [s]
    q: np.ndarray  # (N, 9) Pinocchio configuration
    soles: np.ndarray  # (N, 2, 2) [m] world (x, z) of the left [:, 0] and right [:, 1] sole centres
    support: np.ndarray  # (N,) 0: left, 1: right
    double: np.ndarray  # (N,) bool: both soles on the ground
    judged: np.ndarray  # (N,) bool: False during a push


def kinematics_from_traces(
    traces: list[Trace],
    model: MeltranModel,
    params: WalkParams,
    pitch: tuple[np.ndarray, np.ndarray],
    every: int = 1,
) -> Kinematics:
    """Rebuild every tick's configuration from the plant's traces (hip from x_rel and the lines, soles from the
    swing paths); ``pitch`` = (t, pitch) samples of the body pitch [s], [rad], interpolated. Multibody traces
    carry the simulated q and are used as they are. ``every``: keep one servo tick in this many (2: every 2 ms)."""
    dt = params.dt_control
    picks = [np.flatnonzero(np.round(tr.t / dt).astype(np.int64) % every == 0) for tr in traces]
    t = np.concatenate([tr.t[p] for tr, p in zip(traces, picks, strict=True)])
    n = len(t)
    hip, soles = np.empty((n, 2)), np.empty((n, 2, 2))
    support, double = np.empty(n, dtype=np.int8), np.zeros(n, dtype=bool)
    qs: list[np.ndarray] = []
    i = 0
    for tr, pick in zip(traces, picks, strict=True):
        m, k, tt = tr.motion, len(pick), tr.t[pick]
        sl = slice(i, i + k)
        s = 0 if m.support_foot == "left" else 1
        support[sl] = s
        hip[sl, 0], hip[sl, 1] = m.hips(tt, tr.x_rel[pick])
        soles[sl, s] = m.support
        if m.swing is None:
            soles[sl, 1 - s] = m.swing_rest
        else:
            path = m.swing
            soles[sl, 1 - s] = path.sample(tt)
        if m.double_support is not None:
            double[sl] |= (tt >= m.double_support[0]) & (tt < m.double_support[1])
        if m.double_support_in is not None:
            double[sl] |= tt < m.double_support_in
        if tr.q is not None:
            qs.append(tr.q[pick])
        i += k
    switch = np.flatnonzero(np.diff(support) != 0)  # an instantaneous exchange: both soles touch at that tick
    double[switch] = double[np.minimum(switch + 1, n - 1)] = True
    theta = np.interp(t, pitch[0], pitch[1])
    q = np.concatenate(qs) if len(qs) == len(traces) else model.configurations(hip, theta, soles[:, 0], soles[:, 1])[0]
    judged = np.ones(n, dtype=bool)
    if params.push_time >= 0.0 and params.push_impulse > 0.0:
        judged &= np.abs(t - params.push_time) > _PUSH_WINDOW
    return Kinematics(dt * every, t, q, soles, support, double, judged)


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
        n = len(self.parents)
        self.subtree = np.zeros((n, n), dtype=bool)  # [j, i]: link i is in the subtree of joint j
        for i in range(n):
            j = i
            while j >= 0:
                self.subtree[j, i] = True
                j = self.parents[j] - 1
        self.foot_link = {leg: model.legs[leg].joint_ids[2] - 1 for leg in ("left", "right")}

    def links(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(joint origins (N, L, 2) [m], link angles (N, L) [rad], link CoMs (N, L, 2) [m]) for q (N, 9)."""
        n, count = len(q), len(self.parents)
        origin, angle = np.zeros((n, count, 2)), np.zeros((n, count))
        for i, parent in enumerate(self.parents):
            if parent == 0:  # the PX-PZ-RY root: origin (q0, q1), angle q2
                origin[:, i], angle[:, i] = q[:, :2], q[:, 2]
                continue
            p = parent - 1
            origin[:, i] = origin[:, p] + _rotate(angle[:, p], self.offsets[i])
            angle[:, i] = angle[:, p] + q[:, self.q_index[i]]
        com = origin + np.stack([_rotate(angle[:, i], self.lever[i]) for i in range(count)], axis=1)
        return origin, angle, com


def _rotate(theta: np.ndarray, v: np.ndarray) -> np.ndarray:
    """R_y(theta) (x, z) for each theta (N,): (c x + s z, -s x + c z), (N, 2)."""
    c, s = np.cos(theta), np.sin(theta)
    return np.stack([c * v[0] + s * v[1], -s * v[0] + c * v[1]], axis=-1)


@dataclass(frozen=True)
class Wrenches:
    """What the ground and the motors supply along the motion (N ticks)."""

    force: np.ndarray  # (N, 2) [N] total ground reaction (F_x, F_z)
    zmp: np.ndarray  # (N,) [m] world x of the centre of pressure
    cop: np.ndarray  # (N, 2) [m] centre of pressure of each sole (x), NaN where the sole carries nothing
    share: np.ndarray  # (N, 2) [-] share of the reaction each sole carries
    tau: np.ndarray  # (N, 6) [N m] joint torques
    dq: np.ndarray  # (N, 6) [rad/s] joint speeds


def inverse_dynamics(kin: Kinematics, chain: PlanarChain) -> Wrenches:
    """Planar Newton-Euler: the ground reaction and joint torques the motion ``kin`` needs.

    Each link needs m (a - g) and I alpha; the ground supplies the sum over all
    links. In single support it acts on the support sole at the ZMP (the moment
    about it vanishes); in double support it is shared between the soles, each
    at its centre if that balances the moment, else the nearer sole carries it
    all at the ZMP. A joint's torque balances the moment, about its axis, of
    what its distal links need less the ground force on them.
    """
    origin, angle, com = chain.links(kin.q)
    dt = kin.dt
    acc = np.gradient(np.gradient(com, dt, axis=0), dt, axis=0)  # (N, L, 2)
    alpha = np.gradient(np.gradient(angle, dt, axis=0), dt, axis=0)  # (N, L)
    fx = chain.mass * acc[..., 0]  # (N, L) [N] m (a - g), x
    fz = chain.mass * (acc[..., 1] + GRAVITY)
    mo = com[..., 1] * fx - com[..., 0] * fz + chain.inertia * alpha  # (N, L) [N m] moment needed, about the origin
    force = np.stack([fx.sum(1), fz.sum(1)], axis=1)
    share, cop, zmp = _contacts(kin, force, mo.sum(1), chain)
    s_fx, s_fz, s_mo = fx @ chain.subtree.T, fz @ chain.subtree.T, mo @ chain.subtree.T  # (N, L) per joint subtree
    tau = s_mo - origin[..., 1] * s_fx + origin[..., 0] * s_fz  # about each joint's axis
    for k, leg in enumerate(("left", "right")):
        foot = chain.foot_link[leg]
        w = share[:, k : k + 1]
        fkx, fkz = w * force[:, 0:1], w * force[:, 1:2]
        px = np.where(np.isnan(cop[:, k : k + 1]), 0.0, cop[:, k : k + 1])
        pz = kin.soles[:, k, 1:2]
        ground = (pz - origin[..., 1]) * fkx - (px - origin[..., 0]) * fkz
        tau -= np.where(chain.subtree[:, foot][None, :], ground, 0.0)
    dq = np.gradient(kin.q[:, 3:], dt, axis=0)
    return Wrenches(force, zmp, cop, share, tau[:, 1:], dq)


def _contacts(
    kin: Kinematics, force: np.ndarray, moment: np.ndarray, chain: PlanarChain
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(share (N, 2), cop (N, 2), zmp (N,)) of the ground reaction ``force`` whose moment about the origin is
    ``moment``: a force share w at sole point (x, z) gives w (z F_x - x F_z)."""
    n = len(kin.t)
    fx, fz = force[:, 0], force[:, 1]
    safe_fz = np.where(np.abs(fz) > 1e-9, fz, 1e-9)
    sole_x, sole_z = kin.soles[..., 0], kin.soles[..., 1]  # (N, 2)
    own = sole_z * fx[:, None] - sole_x * fz[:, None]  # (N, 2) moment if a sole carried it all at its centre
    denom = own[:, 0] - own[:, 1]
    alpha = np.where(np.abs(denom) > 1e-12, (moment - own[:, 1]) / np.where(denom == 0, 1.0, denom), 0.5)
    alpha = np.where(kin.double, np.clip(alpha, 0.0, 1.0), (kin.support == 0).astype(float))
    share = np.stack([alpha, 1.0 - alpha], axis=1)
    cop = np.full((n, 2), np.nan)
    for k in range(2):
        carries = share[:, k] > 0.0
        shifted = (sole_z[:, k] * fx - moment) / safe_fz  # the whole reaction on sole k
        alone = share[:, k] >= 1.0
        cop[:, k] = np.where(carries, np.where(alone, shifted, sole_x[:, k]), np.nan)
    zmp = np.nansum(share * np.nan_to_num(cop), axis=1)
    return share, cop, zmp


@dataclass(frozen=True)
class Violation:
    """The first physical impossibility of a walk."""

    t: float  # [s]
    kind: str  # one of KINDS
    detail: str  # one line, for people

    def to_json(self) -> dict[str, Any]:
        return {"t": self.t, "kind": self.kind, "detail": self.detail}


@dataclass(frozen=True)
class JointVerdict:
    """One actuated joint's largest speed and torque against its URDF limits."""

    speed_max: float  # [rad/s]
    speed_limit: float  # [rad/s]
    torque_max: float  # [N m]
    torque_limit: float  # [N m]


@dataclass(frozen=True)
class Verdict:
    """``dynamics`` of the result (CONTRACTS.md §2), plus the ZMP series for plots."""

    plant: str
    feasible: bool
    first_violation: Violation | None
    zmp_margin_min: float  # [m] smallest distance of the ZMP inside the support polygon (negative: outside)
    zmp_outside_time: float  # [s]
    normal_force_min: float  # [N]
    friction_ratio_max: float  # [-]
    swing_clearance_min: float  # [m] smallest gap between a swing sole in flight and the true ground
    joints: dict[str, JointVerdict]
    t: np.ndarray  # (N,) [s] tick times
    zmp: np.ndarray  # (N,) [m] world x of the ZMP
    support_x: np.ndarray  # (N,) [m] world x of the support sole centre
    polygon: np.ndarray  # (N, 2) [m] world x from and to of the support polygon
    ground_z: np.ndarray  # (N,) [m] height of the support sole
    tau: np.ndarray  # (N, 6) [N m]

    def to_json(self) -> dict[str, Any]:
        return {
            "plant": self.plant,
            "feasible": self.feasible,
            "first_violation": None if self.first_violation is None else self.first_violation.to_json(),
            "zmp_margin_min": self.zmp_margin_min,
            "zmp_outside_time": self.zmp_outside_time,
            "normal_force_min": self.normal_force_min,
            "friction_ratio_max": self.friction_ratio_max,
            "swing_clearance_min": self.swing_clearance_min,
            "joints": {name: vars(j) for name, j in self.joints.items()},
        }

    def zmp_json(self, every: int = 1) -> dict[str, list[float]]:
        """``zmp`` of the result: the ZMP's world x at every ``every``-th sample of the verdict (2 ms apart)."""
        lo, hi = self.polygon[::every, 0] - 1.0, self.polygon[::every, 1] + 1.0  # where F_z ~ 0 it runs away
        return {"t": self.t[::every].tolist(), "x": np.clip(self.zmp[::every], lo, hi).tolist()}

    def summary(self) -> str:
        """``Dynamics: feasible`` or the first violation, one line."""
        v = self.first_violation
        return "Dynamics: feasible" if v is None else f"Dynamics: {v.kind} at t={v.t:.2f} s: {v.detail}"


def ground_top(terrain: Terrain, x: np.ndarray, half: float) -> np.ndarray:
    """[m] the highest TRUE ground under a sole centred at each x (N,) with half length ``half`` (-inf: none)."""
    treads = terrain.tread_bounds()
    starts = np.array([a for a, _, _ in treads])
    ends = np.array([b for _, b, _ in treads])
    heights = np.array([-np.inf if h is None else h for _, _, h in treads])
    first = np.searchsorted(ends, x - half, side="right")  # the first tread ending after the sole's heel
    reach = int(np.ceil(2 * half / max(float((ends - starts).min()), 1e-6))) + 1  # treads one sole can cover
    top = np.full(len(x), -np.inf)
    for k in range(min(reach, len(treads))):
        i = np.minimum(first + k, len(treads) - 1)
        under = (first + k < len(treads)) & (starts[i] < x + half) & (ends[i] > x - half)
        top = np.where(under, np.maximum(top, heights[i]), top)
    return top


def _in_flight(sole: np.ndarray, swinging: np.ndarray, terrain: Terrain, d: float) -> np.ndarray:
    """(N,) bool: the swing sole is in flight, its centre more than d from where it lifted off and from where it
    lands, or over true ground higher than both those treads (an obstacle it must clear)."""
    out = np.zeros(len(sole), dtype=bool)
    edges = np.flatnonzero(np.diff(np.concatenate([[0], swinging.astype(np.int8), [0]])))
    for a, b in zip(edges[::2], edges[1::2], strict=True):  # one swing: ticks [a, b)
        x, (x_lift, z_lift), (x_land, z_land) = sole[a:b, 0], sole[a], sole[b - 1]
        away = (np.abs(x - x_lift) > d) & (np.abs(x - x_land) > d)
        out[a:b] = away | (ground_top(terrain, x, d) > max(z_lift, z_land) + _OBSTACLE)
    return out


def pitch_samples(log: WalkLog) -> tuple[np.ndarray, np.ndarray]:
    """(t [s], body pitch [rad]) of the log's frames, read from the frame columns where the log keeps them."""
    blocks = getattr(log.frames, "blocks", None)
    if blocks:
        return np.concatenate([b.cols["t"] for b in blocks]), np.concatenate([b.cols["pitch"] for b in blocks])
    frames = list(log.frames)
    return np.array([f.t for f in frames]), np.array([f.pitch for f in frames])


def judge(
    log: WalkLog, params: WalkParams, model: MeltranModel, terrain: Terrain, plant: str = "point_mass", every: int = 2
) -> Verdict:
    """The verdict of a logged walk: every check every ``every`` servo ticks (2 ms), the first violation in time."""
    kin = kinematics_from_traces(log.traces, model, params, pitch_samples(log), every)
    chain = PlanarChain(model)
    w = inverse_dynamics(kin, chain)
    return _verdict(kin, w, chain, model.d, params, terrain, plant)


def _verdict(
    kin: Kinematics, w: Wrenches, chain: PlanarChain, d: float, params: WalkParams, terrain: Terrain, plant: str
) -> Verdict:
    n = len(kin.t)
    idx = np.arange(n)
    sup_x = kin.soles[idx, kin.support, 0]
    lo = np.where(kin.double, kin.soles[..., 0].min(1), sup_x) - d
    hi = np.where(kin.double, kin.soles[..., 0].max(1), sup_x) + d
    margin = np.minimum(w.zmp - lo, hi - w.zmp)
    fz, fx = w.force[:, 1], w.force[:, 0]
    ratio = np.where(fz > 0, np.abs(fx) / np.where(fz > 0, fz, 1.0), np.inf)
    swinging = ~kin.double
    swing_sole = kin.soles[idx, 1 - kin.support]
    gap = swing_sole[:, 1] - ground_top(terrain, swing_sole[:, 0], d)
    flight = swinging & _in_flight(swing_sole, swinging, terrain, d)
    bad = {
        "normal_force": kin.judged & (fz <= 0.0),
        "zmp": kin.judged & (margin < -_ZMP_SLACK),
        "friction": kin.judged & (ratio > params.mu),
        "torque": kin.judged & (np.abs(w.tau) > chain.effort).any(1),
        "speed": kin.judged & (np.abs(w.dq) > chain.velocity).any(1),
        "clearance": swinging & ((flight & (gap < 0.0)) | (gap < -_PENETRATION)),
    }
    first = _first(kin, w, chain, bad, margin, ratio, gap, fz, params.mu)
    flight_gap = gap[flight]
    judged = kin.judged
    joints = {
        name: JointVerdict(
            float(np.abs(w.dq[judged, j]).max()),
            float(chain.velocity[j]),
            float(np.abs(w.tau[judged, j]).max()),
            float(chain.effort[j]),
        )
        for j, name in enumerate(chain.names)
    }
    return Verdict(
        plant=plant,
        feasible=first is None,
        first_violation=first,
        zmp_margin_min=float(margin[judged].min()),
        zmp_outside_time=float(np.count_nonzero(bad["zmp"]) * kin.dt),
        normal_force_min=float(fz[judged].min()),
        friction_ratio_max=float(min(ratio[judged & (fz > 0)].max(initial=0.0), 1e3)),
        swing_clearance_min=float(flight_gap.min()) if len(flight_gap) else 0.0,
        joints=joints,
        t=kin.t,
        zmp=w.zmp,
        support_x=sup_x,
        polygon=np.stack([lo, hi], axis=1),
        ground_z=kin.soles[idx, kin.support, 1],
        tau=w.tau,
    )


def _first(
    kin: Kinematics,
    w: Wrenches,
    chain: PlanarChain,
    bad: dict[str, np.ndarray],
    margin: np.ndarray,
    ratio: np.ndarray,
    gap: np.ndarray,
    fz: np.ndarray,
    mu: float,
) -> Violation | None:
    """The earliest violation (ties in the order of ``KINDS``), with its one-line detail."""
    hits = [(int(np.argmax(mask)), KINDS.index(kind), kind) for kind, mask in bad.items() if mask.any()]
    if not hits:
        return None
    i, _, kind = min(hits)
    t = float(kin.t[i])
    if kind == "zmp":
        detail = f"the ZMP left the support polygon by {-margin[i] * 1000:.1f} mm"
    elif kind == "normal_force":
        detail = f"the ground would have to pull the foot down ({fz[i]:.1f} N): the foot lifts"
    elif kind == "friction":
        detail = f"the sole needs a friction ratio |F_x|/F_z of {ratio[i]:.2f}, more than mu = {mu:g}: it slips"
    elif kind in ("torque", "speed"):
        values, limits = (w.tau, chain.effort) if kind == "torque" else (w.dq, chain.velocity)
        j = int(np.argmax(np.abs(values[i]) / limits))
        unit = "N m" if kind == "torque" else "rad/s"
        detail = f"{chain.names[j]} needs {abs(values[i, j]):.2f} {unit} > its limit {limits[j]:.2f} {unit}"
    else:
        x = kin.soles[i, 1 - kin.support[i], 0]
        detail = f"the swing sole at x={x:.3f} m is {-gap[i] * 1000:.1f} mm inside the true ground"
    return Violation(t, kind, detail)


def nominal_step(params: WalkParams, model: MeltranModel) -> Verdict:
    """The verdict of one nominal step on flat ground: pattern II at v_bar, step s_max, the swing leg from the
    foothold behind over R to the one ahead (eqs 3-6), judged like a walk (speeds, torques, ZMP).

    Parameters whose nominal step the motors cannot carry out are refused before a walk starts.
    """
    from .swing import Ground, land_path, lift_path  # noqa: PLC0415 (swing imports nothing of this module)

    s, t_c, v = params.s_max, params.t_c, params.v_bar
    tau = t_c * float(np.arcsinh(s / 2 / (t_c * v)))  # [s] mid-stance to exchange (eq 6, symmetric step)
    half_ds = 0.0
    if params.double_support:
        half_ds = 0.5 * params.double_support_fraction * 2.0 * t_c * float(np.arcsinh(params.s_d / 2 / (t_c * v)))
    xs = np.arange(-2 * s, 2 * s, 0.005)
    flat = Ground(xs, np.zeros(len(xs)), model.d)
    first = lift_path((-s, 0.0), 0.0, -tau + half_ds, 0.0, flat, 0.0, params.swing_margin, params.swing_clearance)
    assert first is not None  # not strict: always a path
    second = land_path(first.state(0.0), (s, 0.0), 0.0, tau - half_ds, flat, 0.0, params.swing_margin,
                       params.swing_clearance)  # fmt: skip
    dt = params.dt_control
    t = np.arange(-tau + half_ds, tau - half_ds, dt)
    n = len(t)
    hip = np.stack([t_c * v * np.sinh(t / t_c), np.full(n, params.y_c)], axis=1)
    swing = np.where((t < 0.0)[:, None], first.sample(t), second.sample(t))
    soles = np.zeros((n, 2, 2))
    soles[:, 0] = swing  # left swings, right supports at x = 0
    q = model.configurations(hip, np.zeros(n), soles[:, 0], soles[:, 1])[0]
    ones = np.ones(n, dtype=bool)
    judged = ones.copy()
    judged[:3] = judged[-3:] = False  # one-sided differences at the ends of the step
    kin = Kinematics(dt, t, q, soles, np.ones(n, dtype=np.int8), ~ones, judged)
    chain = PlanarChain(model)
    flat_terrain = Terrain(segments=(_flat_segment(),), goal=1.0, x0=-1.0, start=0.0)
    return _verdict(kin, inverse_dynamics(kin, chain), chain, model.d, params, flat_terrain, "point_mass")


def _flat_segment() -> Any:
    from .terrain import Segment  # noqa: PLC0415

    return Segment(2.0, 0.0)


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
