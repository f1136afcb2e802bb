"""The swing path search of meltran_viz/swing.py as it was before issue 9 (commit 11e9b8e), kept verbatim as the
reference the faster search must reproduce bit for bit (tests/test_swing_search.py); and the walker's leg reach
(``reach``: the planned hip and the joint-limit check) as it was before the second round of issue 9."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

Point = tuple[float, float]
State = tuple[float, float, float]  # position [m], speed [m/s], acceleration [m/s^2]
_OBSTACLE = 0.002  # [m] sensed ground this much above the lift-off or landing tread is an obstacle
_TOUCH = 0.001  # [m] a sole may touch its own tread this much below the sensed height (sensing resolution)
_SAMPLES = 60  # samples per half swing for the clearance check


def minimum_jerk(s: float) -> float:
    """The quintic 10 s^3 - 15 s^4 + 6 s^5 on [0, 1], clamped: zero speed and acceleration at both ends."""
    s = min(1.0, max(0.0, s))
    return s * s * s * (10.0 + s * (-15.0 + 6.0 * s))


@dataclass(frozen=True)
class Quintic:
    """p(t) = sum c_k (t - t0)^k on [t0, t1], fixed by position, speed and acceleration at both ends."""

    t0: float  # [s]
    t1: float  # [s]
    c: tuple[float, float, float, float, float, float]

    @staticmethod
    def between(t0: float, t1: float, a: State, b: State) -> Quintic:
        """The quintic from state ``a`` at t0 to state ``b`` at t1 (a constant if t1 <= t0)."""
        h = t1 - t0
        if h <= 0.0:
            return Quintic(t0, t0, (b[0], 0.0, 0.0, 0.0, 0.0, 0.0))
        p0, v0, a0 = a
        p1, v1, a1 = b
        dp = p1 - p0
        c3 = (20 * dp - (8 * v1 + 12 * v0) * h - (3 * a0 - a1) * h * h) / (2 * h**3)
        c4 = (-30 * dp + (14 * v1 + 16 * v0) * h + (3 * a0 - 2 * a1) * h * h) / (2 * h**4)
        c5 = (12 * dp - 6 * (v1 + v0) * h + (a1 - a0) * h * h) / (2 * h**5)
        return Quintic(t0, t1, (p0, v0, a0 / 2, c3, c4, c5))

    def value(self, t: float) -> State:
        """(p, v, a) at one time t [s] (clamped into [t0, t1]), in plain floats."""
        tau = min(max(t, self.t0), self.t1) - self.t0
        c0, c1, c2, c3, c4, c5 = self.c
        p = c0 + tau * (c1 + tau * (c2 + tau * (c3 + tau * (c4 + tau * c5))))
        v = c1 + tau * (2 * c2 + tau * (3 * c3 + tau * (4 * c4 + tau * 5 * c5)))
        return p, v, 2 * c2 + tau * (6 * c3 + tau * (12 * c4 + tau * 20 * c5))

    def state(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(p, v, a) at times t (clamped into [t0, t1])."""
        tau = np.clip(t, self.t0, self.t1) - self.t0
        c = self.c
        p = c[0] + tau * (c[1] + tau * (c[2] + tau * (c[3] + tau * (c[4] + tau * c[5]))))
        v = c[1] + tau * (2 * c[2] + tau * (3 * c[3] + tau * (4 * c[4] + tau * 5 * c[5])))
        a = 2 * c[2] + tau * (6 * c[3] + tau * (12 * c[4] + tau * 20 * c[5]))
        return p, v, a


@dataclass(frozen=True)
class Profile:
    """Consecutive quintic pieces; before the first and after the last the value holds."""

    pieces: tuple[Quintic, ...]

    def value(self, t: float) -> State:
        """(p, v, a) at one time t [s]."""
        first, last = self.pieces[0], self.pieces[-1]
        if t < first.t0 or t > last.t1:
            return (first if t < first.t0 else last).value(t)[0], 0.0, 0.0
        piece = first
        for q in self.pieces:
            if q.t0 <= t:
                piece = q
        return piece.value(t)

    def state(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(p, v, a) at times t (N,)."""
        t = np.asarray(t, dtype=float)
        starts = np.array([q.t0 for q in self.pieces])
        k = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, len(self.pieces) - 1)
        p, v, a = np.empty_like(t), np.empty_like(t), np.empty_like(t)
        for i, piece in enumerate(self.pieces):
            sel = k == i
            if np.any(sel):
                p[sel], v[sel], a[sel] = piece.state(t[sel])
        hold = (t < self.pieces[0].t0) | (t > self.pieces[-1].t1)
        return p, np.where(hold, 0.0, v), np.where(hold, 0.0, a)


@dataclass(frozen=True)
class SwingPath:
    """Half a swing of the swing sole (§4(c)): from ``start`` to ``end`` between t0 and t1 [s]."""

    start: Point  # [m] sole centre at t0
    end: Point  # [m] sole centre at t1 (R for the first half)
    t0: float  # [s]
    t1: float  # [s]
    apex: float  # [m] the height the sole holds while it crosses the ground between
    x: Profile
    z: Profile

    def at(self, t: float) -> Point:
        """Sole centre [m] at time t [s]."""
        return self.x.value(t)[0], self.z.value(t)[0]

    def sample(self, t: np.ndarray) -> np.ndarray:
        """Sole centres (N, 2) [m] at times t (N,) [s]."""
        return np.stack([self.x.state(t)[0], self.z.state(t)[0]], axis=1)

    def state(self, t: float) -> tuple[State, State]:
        """((x, vx, ax), (z, vz, az)) at time t [s]."""
        return self.x.value(t), self.z.value(t)


@dataclass(frozen=True)
class Ground:
    """The sensed profile (x sorted) the swing must clear, and the sole's half length ``d`` [m]."""

    x: np.ndarray  # (M,) [m]
    z: np.ndarray  # (M,) [m]
    d: float  # [m]

    def top(self, lo: float, hi: float) -> float:
        """[m] the highest sensed point in [lo, hi] (-inf: none)."""
        i, j = np.searchsorted(self.x, lo), np.searchsorted(self.x, hi, side="right")
        return float(self.z[i:j].max()) if j > i else -np.inf

    def clears(self, sole: np.ndarray, above: float, margin: float, foothold: float) -> bool:
        """Does every sole position (N, 2) stay out of the sensed ground, and ``margin`` over the points higher
        than ``above`` (the lift-off and landing treads themselves are touched, not cleared)? The points
        under the sole standing on ``foothold`` [m] (where it lifts off or lands) are left out."""
        lo, hi = np.searchsorted(self.x, [sole[:, 0].min() - self.d, sole[:, 0].max() + self.d], side="left")
        px, pz = self.x[lo:hi], self.z[lo:hi]
        keep = np.abs(px - foothold) > self.d
        px, pz = px[keep], pz[keep]
        if len(px) == 0:
            return True
        under = np.abs(px[None, :] - sole[:, 0:1]) <= self.d  # (N, M)
        lift = np.where(pz > above, margin, -_TOUCH)
        need = np.where(under, (pz + lift)[None, :], -np.inf).max(axis=1)
        return bool(np.all(sole[:, 1] >= need - 1e-9))


_JUNCTION = 1.6  # [-] the sole passes R at this times the average speed of the first half's horizontal move
_RUN_ON = 0.1  # [s] the first half runs on past mid-stance until the second half takes over (at the next tick)


@dataclass(frozen=True)
class Reach:
    """The leg's reach along the planned hip motion: the swing must never ask for more."""

    hip: Callable[[np.ndarray], np.ndarray]  # times (N,) [s] -> planned hip (N, 2) [m]
    r_min: float  # [m] smallest hip-ankle distance
    r_max: float  # [m] largest hip-ankle distance
    ankle: float  # [m] height of the ankle axis above the sole
    joints: Callable[[np.ndarray, np.ndarray], bool] | None = None  # (hips, soles) (N, 2) -> within joint limits

    def ok(self, t: np.ndarray, sole: np.ndarray) -> bool:
        """Can the leg reach every sole position (N, 2) at times t (N,), within its joint limits?"""
        hip = self.hip(t)
        r = np.hypot(sole[:, 0] - hip[:, 0], sole[:, 1] + self.ankle - hip[:, 1])
        if not np.all((r >= self.r_min) & (r <= self.r_max)):
            return False
        return self.joints is None or self.joints(hip, sole)


def _fits(
    path: SwingPath, ts: np.ndarray, ground: Ground, above: float, margin: float, foothold: float, reach: Reach | None
) -> bool:
    sole = path.sample(ts)
    return ground.clears(sole, above, margin, foothold) and (reach is None or reach.ok(ts, sole))


def _first_half_x(t_start: float, t_mid: float, x0: float, x_r: float) -> tuple[Quintic, ...]:
    """x from rest at t_start to x_r at t_mid, arriving with speed ``_JUNCTION`` (x_r - x0) / (t_mid - t_start).

    A whole swing that is one minimum-jerk move passes its midpoint at 1.875 times
    the average speed with zero acceleration; a little less keeps the peak speed
    down at a small cost in acceleration. The second half starts from this state.
    """
    v_r = _JUNCTION * (x_r - x0) / max(t_mid - t_start, 1e-6)
    move = Quintic.between(t_start, t_mid, (x0, 0.0, 0.0), (x_r, v_r, 0.0))
    run_on = Quintic.between(t_mid, t_mid + _RUN_ON, (x_r, v_r, 0.0), (x_r + v_r * _RUN_ON, v_r, 0.0))
    return move, run_on


def lift_path(
    start: Point,
    x_r: float,
    t0: float,
    t_mid: float,
    ground: Ground,
    top: float,
    margin: float,
    clearance: float,
    reach: Reach | None = None,
    strict: bool = False,
) -> SwingPath | None:
    """The first half: lift off ``start`` at t0 and pass R = (x_r, apex) at t_mid, moving on.

    ``top`` [m] is the highest sensed ground the whole swing may cross (the
    caller includes where the next foothold may be); apex = top + clearance.
    The sole rises as slowly as it can (the leg's vertical acceleration moves
    the ZMP) and moves forward as early as the sensed obstacles allow (checked
    on samples): the first timing, in that order, that clears them. None if none does and ``strict``.
    """
    x0, z0 = start
    apex = top + max(clearance, margin)
    span = max(t_mid - t0, 1e-6)
    ts = np.linspace(t0, t_mid, _SAMPLES)
    for rise in (1.0, 0.8, 0.6, 0.4):
        t_rise = t0 + rise * span
        z = Profile((Quintic.between(t0, t_rise, (z0, 0.0, 0.0), (apex, 0.0, 0.0)),))
        for lead in (0.0, 0.3, 0.5, 0.7, 0.9):
            x = Profile(_first_half_x(t0 + lead * rise * span, t_mid, x0, x_r))
            path = SwingPath(start, (x_r, apex), t0, t_mid, apex, x, z)
            if _fits(path, ts, ground, z0 + _OBSTACLE, margin, x0, reach):
                return path
    return None if strict else path  # the most cautious timing; the verdict judges it against the true ground


def land_path(
    start: tuple[State, State],
    end: Point,
    t0: float,
    t1: float,
    ground: Ground,
    top: float,
    margin: float,
    clearance: float,
    reach: Reach | None = None,
) -> SwingPath:
    """The latter half: from the sole's state at t0 (x and z with speeds and accelerations) to rest on ``end`` at t1.

    The sole holds (or reaches) apex = top + clearance, x decelerates onto the
    foothold and the sole comes down as slowly as the sensed obstacles (points
    higher than the landing tread) allow: the first timing that clears them.
    """
    (x0, vx0, ax0), (z0, vz0, az0) = start
    x1, z1 = end
    moving = x1 != x0 or vx0 != 0.0
    apex = max(z0, top + max(clearance, margin)) if moving else max(z0, z1)
    grounded = vx0 == 0.0 and abs(z0 - ground.top(x0 - ground.d, x0 + ground.d)) < _OBSTACLE
    above = (max(z0, z1) if grounded else z1) + _OBSTACLE
    span = max(t1 - t0, 1e-6)
    ts = np.linspace(t0, t1, _SAMPLES)
    for fall in (0.5, 0.4, 0.3) if grounded else (1.0, 0.8, 0.6, 0.45, 0.3):
        t_fall = t1 - fall * span
        for overlap in (1.0, 0.7, 0.5, 0.3, 0.0):
            t_x = t_fall + overlap * fall * span
            x = Profile((Quintic.between(t0, t_x, (x0, vx0, ax0), (x1, 0.0, 0.0)),))
            hold = Quintic.between(t0, t_fall, (z0, vz0, az0), (apex, 0.0, 0.0))
            z = Profile(
                (
                    hold,
                    Quintic.between(
                        t_fall,
                        t1,
                        (apex if t_fall > t0 else z0, vz0 if t_fall <= t0 else 0.0, az0 if t_fall <= t0 else 0.0),
                        (z1, 0.0, 0.0),
                    ),
                )
            )
            path = SwingPath((x0, z0), end, t0, t1, apex, x, z)
            if _fits(path, ts, ground, above, margin, x1, reach):
                return path
    return path  # the most cautious timing; the verdict judges it against the true ground


_REACH_SLACK = 0.004  # [m] meltran_viz/swing_legs.py's


def reach(legs: Any, sp: Any) -> Reach:
    """``SwingLegs._reach`` of meltran_viz/swing_legs.py as it was before issue 9 (commit ca0f537), kept
    verbatim but for the joint check's IK, which is the reference IK (tests/ik_reference.py)."""
    from tests import ik_reference

    orbit, blend, line_out = sp.orbit, legs.params.line_blend, sp.line_out if sp.planned else None
    hold = orbit.t_bar if sp.rest_until is not None else math.inf
    t_mid = sp.t_plan

    line_in = sp.line_in
    cache: dict[tuple[float, float, int], np.ndarray] = {}

    def hip(t: np.ndarray) -> np.ndarray:  # hip_height, vectorised; the swing asks again for the same times
        key = (float(t[0]), float(t[-1]), len(t)) if len(t) else (0.0, 0.0, 0)
        hit = cache.get(key)
        if hit is not None:
            return hit
        tau = (np.minimum(t, hold) - orbit.t_bar) / orbit.t_c
        x = sp.x + orbit.x_bar * np.cosh(tau) + orbit.t_c * orbit.v_bar * np.sinh(tau)
        z = line_in.a[1] + line_in.slope * (x - line_in.a[0])
        if line_out is not None:
            after = t > t_mid
            s = np.ones(len(t)) if blend <= 0.0 else np.clip((t - t_mid) / blend, 0.0, 1.0)
            w = s * s * s * (10.0 + s * (-15.0 + 6.0 * s))
            z_out = line_out.a[1] + line_out.slope * (x - line_out.a[0])
            z = np.where(after, z + w * (z_out - z), z)
        cache[key] = out = np.stack([x, z], axis=1)
        return out

    def joints(hips: np.ndarray, soles: np.ndarray) -> bool:  # the legs' angles within the URDF's limits
        n = len(soles)
        tilt = legs.params.pitch_error
        cases = [(a, dx) for a in sorted({tilt, -tilt}) for dx in (-_REACH_SLACK, _REACH_SLACK)]
        support = np.tile((sp.x, sp.z_true), (n * len(cases), 1))
        many = np.tile(soles, (len(cases), 1))
        left, right = (many, support) if sp.foot == "right" else (support, many)
        shifted = np.concatenate([hips + np.array((dx, 0.0)) for _, dx in cases])
        pitch = np.repeat([a for a, _ in cases], n)
        return bool(ik_reference.configurations(legs.model, shifted, pitch, left, right)[1] == len(pitch))

    r_min, r_max = legs.model.reach
    return Reach(hip, r_min + _REACH_SLACK, r_max - _REACH_SLACK, legs.model.ankle_height, joints)
