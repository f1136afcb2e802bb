"""The physical verdict of a walk: could Meltran II have done it (README "Physics")?

The motion and the wrenches it takes come from ``wrenches.py``: full-body
inverse dynamics of the planned motion for a point-mass walk (§4 moves only the
centre of mass; the real robot also swings 1.1 kg of legs), the simulated
contact forces, applied torques and joint speeds for a multibody walk. They are
judged here:

- the ground reaction (F_x, F_z) and its centre of pressure, the ZMP, against
  the support polygon (the support sole, or both soles in double support; for
  the multibody, the soles that touch);
- F_z > 0 (the foot must not lift) and |F_x| / F_z <= mu (it must not slip);
- the six joint torques and speeds against the URDF's effort and velocity limits;
- the swing sole's clearance over the TRUE ground, each sample over the ground in force at its time
  (the playground edits the ground mid-walk: ``WalkLog.grounds``).

Nothing here changes the walk; it says whether Meltran II could have done it.
Everything is numpy over all samples at once. Units: [m], [s], [N], [N m], [rad/s].
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .errors import MeltranError
from .log import WalkLog
from .motion_samples import sample_motion
from .params import WalkParams
from .planar import PlanarChain, chain_of, flat_feet_links, flat_feet_poses
from .robot import MeltranModel
from .terrain import Terrain
from .wrenches import (
    Kinematics,
    Point,
    Wrenches,
    contact_forces_at,
    contact_wrenches,
    inverse_dynamics,
    judged_ticks,
    kinematics_at,
    kinematics_from_traces,
    pitch_samples,
    simulated,
    sole_ends,
)

__all__ = [
    "Kinematics",
    "PlanarChain",
    "Point",
    "Verdict",
    "Violation",
    "Wrenches",
    "contact_forces_at",
    "contact_wrenches",
    "inverse_dynamics",
    "judge",
    "kinematics_from_traces",
    "nominal_step",
    "pitch_samples",
]

KINDS = ("zmp", "normal_force", "friction", "torque", "speed", "clearance")
_PENETRATION = 0.002  # [m] a swing sole this far inside the true ground is a collision (sensing resolution slack)
_OBSTACLE = 0.002  # [m] true ground this much above a swing's lift-off and landing treads is an obstacle
_ZMP_SLACK = 1e-4  # [m] round-off allowed at the sole's edge
_CONE_SLACK = 1e-3  # [-] relative slack on mu and the effort limits for simulated forces (solver tolerance)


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
    last = len(treads) - 1
    for k in range(min(reach, len(treads))):
        i = np.minimum(first + k, last)
        under = (first + k <= last) & (starts[i] < x + half)  # ends[i] > x - half by the choice of first
        top = np.where(under, np.maximum(top, heights[i]), top)
    return top


Grounds = Sequence[tuple[float, Terrain]]  # (t [s], the true ground from then on), in time order


def ground_top_at(grounds: Grounds, t: np.ndarray, x: np.ndarray, half: float) -> np.ndarray:
    """[m] ``ground_top`` of each sample (time t (N,), sole centre x (N,)) over the ground in force at its time:
    the last of ``grounds`` from at or before it (the first before them all)."""
    if len(grounds) == 1:
        return ground_top(grounds[0][1], x, half)
    starts = np.array([t_from for t_from, _ in grounds])
    which = np.maximum(np.searchsorted(starts, t, side="right") - 1, 0)  # (N,) the ground of each sample
    top = np.empty(len(x))
    for k in np.unique(which):
        at = which == k
        top[at] = ground_top(grounds[int(k)][1], x[at], half)
    return top


def _in_flight(sole: np.ndarray, top: np.ndarray, swinging: np.ndarray, d: float) -> np.ndarray:
    """(N,) bool: the swing sole (2, N) is in flight, its centre more than d from where it lifted off and from
    where it lands, or over true ground (``top``) higher than both those treads (an obstacle it must clear)."""
    edges = np.flatnonzero(np.diff(np.concatenate([[0], swinging.astype(np.int8), [0]])))
    a, b = edges[::2], edges[1::2]  # swings: ticks [a, b)
    if len(a) == 0:
        return np.zeros(len(swinging), dtype=bool)
    lengths = b - a
    x, z = sole[0][swinging], sole[1][swinging]
    x_lift, x_land = np.repeat(sole[0][a], lengths), np.repeat(sole[0][b - 1], lengths)
    z_high = np.repeat(np.maximum(sole[1][a], sole[1][b - 1]), lengths)
    away = (np.abs(x - x_lift) > d) & (np.abs(x - x_land) > d)
    out = np.zeros(len(swinging), dtype=bool)
    out[swinging] = away | (top[swinging] > z_high + _OBSTACLE)
    del z
    return out


def judge(
    log: WalkLog, params: WalkParams, model: MeltranModel, terrain: Terrain, plant: str = "point_mass", every: int = 2
) -> Verdict:
    """The verdict of a logged walk: every check every ``every`` servo ticks (2 ms), the first violation in time.

    Point-mass traces: inverse dynamics of the planned motion. Multibody traces: the simulated contact
    forces, applied torques and joint speeds (``contact_wrenches``), the soles where the simulation put them.
    ``terrain`` is the true ground of a walk whose ground never changed; where it did (``log.grounds``), each
    sample's clearance is judged over the ground of its time."""
    traces, chain = list(log.traces), chain_of(model)
    grounds: Grounds = list(log.grounds) or [(0.0, terrain)]
    s = sample_motion(traces, params.dt_control, every)
    if len(s.t) < 3 and every > 1:  # a walk of a few ticks: judge every tick
        s, every = sample_motion(traces, params.dt_control, 1), 1
    if len(s.t) == 0:
        raise MeltranError("the verdict needs at least one servo tick of the walk")
    if simulated(traces):
        kin = kinematics_at(traces, s, chain, params, None, every)
        return _verdict(kin, contact_wrenches(traces, s, kin, chain, every), chain, params, grounds, plant, True)
    kin = Kinematics(params.dt_control * every, s.t, None, s.soles, s.support, s.double, judged_ticks(s.t, params))
    pitch = pitch_samples(log)
    poses = flat_feet_poses(chain, s.hip, np.interp(s.t, pitch[0], pitch[1]), s.soles)  # streamed, not kept
    return _verdict(kin, inverse_dynamics(kin, chain, poses), chain, params, grounds, plant)


def _polygon(
    kin: Kinematics, w: Wrenches, chain: PlanarChain, simulated: bool, sup_x: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(from, to) [m] world x of the support polygon: the support sole (centre ``sup_x``), or both soles in
    double support; for simulated contacts the soles that carry a force (heel to toe as they lie)."""
    d, soles = chain.d, kin.soles[:, 0]
    lo, hi = sup_x - d, sup_x + d
    both = np.flatnonzero(kin.double)
    lo[both], hi[both] = soles[:, both].min(0) - d, soles[:, both].max(0) + d
    if simulated:
        ends = sole_ends(kin, chain)
        touching = (w.share > 0.0)[:, None, :]
        t_lo = np.where(touching, ends, np.inf).min((0, 1))
        t_hi = np.where(touching, ends, -np.inf).max((0, 1))
        lo, hi = np.where(np.isfinite(t_lo), t_lo, lo), np.where(np.isfinite(t_hi), t_hi, hi)
    return lo, hi


def _verdict(
    kin: Kinematics,
    w: Wrenches,
    chain: PlanarChain,
    params: WalkParams,
    grounds: Grounds,
    plant: str,
    simulated: bool = False,
) -> Verdict:
    d, judged = chain.d, kin.judged
    left = kin.support == 0
    sup_x, ground_z = np.where(left, kin.soles[0, 0], kin.soles[1, 0]), np.where(left, kin.soles[0, 1], kin.soles[1, 1])
    lo, hi = _polygon(kin, w, chain, simulated, sup_x)
    margin = np.minimum(w.zmp - lo, hi - w.zmp)
    fz, fx = w.fz, w.fx
    pushing = fz > 0.0
    ratio = np.where(pushing, np.abs(fx) / np.where(pushing, fz, 1.0), np.inf)
    slack = 1.0 + _CONE_SLACK if simulated else 1.0
    swinging = ~kin.double
    swing_sole = np.where(left, kin.soles[1], kin.soles[0])  # (2, N)
    top = ground_top_at(grounds, kin.t, swing_sole[0], d)
    gap = swing_sole[1] - top
    flight = _in_flight(swing_sole, top, swinging, d)
    tau, dq = np.abs(w.tau), np.abs(w.dq)
    everywhere = bool(judged.all())
    bad = {
        "normal_force": ~pushing,
        "zmp": margin < -_ZMP_SLACK,
        "friction": ratio > params.mu * slack,
        "torque": (tau > chain.effort[:, None] * slack).any(0),
        "speed": (dq > chain.velocity[:, None]).any(0),
    }
    if not everywhere:
        bad = {kind: mask & judged for kind, mask in bad.items()}
        margin_j, fz_j, ratio_j, tau, dq = (
            margin[judged],
            fz[judged],
            ratio[judged & pushing],
            tau[:, judged],
            dq[:, judged],
        )
    else:
        margin_j, fz_j, ratio_j = margin, fz, ratio[pushing]
    bad["clearance"] = swinging & ((flight & (gap < 0.0)) | (gap < -_PENETRATION))
    first = _first(kin, w, chain, bad, margin, ratio, gap, params.mu, simulated)
    flight_gap = gap[flight]
    speed_max, torque_max = dq.max(1), tau.max(1)
    joints = {
        name: JointVerdict(float(speed_max[j]), float(chain.velocity[j]), float(torque_max[j]), float(chain.effort[j]))
        for j, name in enumerate(chain.names)
    }
    return Verdict(
        plant=plant,
        feasible=first is None,
        first_violation=first,
        zmp_margin_min=float(margin_j.min()),
        zmp_outside_time=float(np.count_nonzero(bad["zmp"]) * kin.dt),
        normal_force_min=float(fz_j.min()),
        friction_ratio_max=float(min(ratio_j.max(initial=0.0), 1e3)),
        swing_clearance_min=float(flight_gap.min()) if len(flight_gap) else 0.0,
        joints=joints,
        t=kin.t,
        zmp=w.zmp,
        support_x=sup_x,
        polygon=np.stack([lo, hi], axis=1),
        ground_z=ground_z,
        tau=w.tau.T,
    )


def _first(
    kin: Kinematics,
    w: Wrenches,
    chain: PlanarChain,
    bad: dict[str, np.ndarray],
    margin: np.ndarray,
    ratio: np.ndarray,
    gap: np.ndarray,
    mu: float,
    simulated: bool = False,
) -> Violation | None:
    """The earliest violation (ties in the order of ``KINDS``), with its one-line detail (``simulated``: the forces
    are the multibody's own, so a normal force of zero is a robot off the ground, not a pull asked of it)."""
    hits = [(int(np.argmax(mask)), KINDS.index(kind), kind) for kind, mask in bad.items() if mask.any()]
    if not hits:
        return None
    i, _, kind = min(hits)
    t = float(kin.t[i])
    if kind == "zmp":
        detail = f"the ZMP left the support polygon by {-margin[i] * 1000:.1f} mm"
    elif kind == "normal_force" and simulated:
        detail = f"no foot presses on the ground ({w.fz[i]:.1f} N): the robot is off the ground (it hops)"
    elif kind == "normal_force":
        detail = f"the ground would have to pull the foot down ({w.fz[i]:.1f} N): the foot lifts"
    elif kind == "friction":
        detail = f"the sole needs a friction ratio |F_x|/F_z of {ratio[i]:.2f}, more than mu = {mu:g}: it slips"
    elif kind in ("torque", "speed"):
        values, limits = (w.tau[:, i], chain.effort) if kind == "torque" else (w.dq[:, i], chain.velocity)
        j = int(np.argmax(np.abs(values) / limits))
        unit = "N m" if kind == "torque" else "rad/s"
        detail = f"{chain.names[j]} needs {abs(values[j]):.2f} {unit} > its limit {limits[j]:.2f} {unit}"
    else:
        x = kin.soles[1 - kin.support[i], 0, i]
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
    hip = np.stack([t_c * v * np.sinh(t / t_c), np.full(n, params.y_c)])
    soles = np.zeros((2, 2, n))
    soles[0] = np.where(t < 0.0, first.sample(t).T, second.sample(t).T)  # left swings, right supports at x = 0
    chain = chain_of(model)
    links = flat_feet_links(chain, hip, np.zeros(n), soles)
    ones = np.ones(n, dtype=bool)
    judged = ones.copy()
    judged[:3] = judged[-3:] = False  # one-sided differences at the ends of the step
    kin = Kinematics(dt, t, links, soles, np.ones(n, dtype=np.int8), ~ones, judged)
    flat_terrain = Terrain(segments=(_flat_segment(),), goal=1.0, x0=-1.0, start=0.0)
    return _verdict(kin, inverse_dynamics(kin, chain), chain, params, [(0.0, flat_terrain)], "point_mass")


def _flat_segment() -> Any:
    from .terrain import Segment  # noqa: PLC0415

    return Segment(2.0, 0.0)
