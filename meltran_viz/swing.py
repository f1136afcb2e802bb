"""The swing leg of §4(c): a smooth, collision-aware path of the swing sole.

The swing sole goes from its lift-off foothold over R (above the support foot,
reached at mid-stance) to the next foothold. The next foothold is chosen only
at mid-stance, so the swing is built in two halves: ``lift_path`` at the
exchange, ``land_path`` at mid-stance starting from the state the first half
has then. Both are quintic pieces in x and z, continuous in position, velocity
and acceleration everywhere (lift-off and touchdown at rest).

Collisions: the sole never comes within ``margin`` of the highest ground the
robot has SENSED under it (the caller passes the sensed profile; ground never
sensed is never assumed free of obstacles beyond what the map covers). Speed:
x accelerates, cruises through R and decelerates, which keeps the peak speed
about 30 % under a single minimum-jerk move of the same distance and time.
World (x, z) in [m], times in [s].
"""

from __future__ import annotations

import operator
from dataclasses import dataclass

import numpy as np

from . import native
from .quintic import Profile, Quintic, State, minimum_jerk
from .swing_search import Ground, Reach, _Search
from .swing_search import _run_under as _run_under  # re-exported: the tests' and benchmarks' names
from .swing_search import sample_times as sample_times

__all__ = ["Ground", "Profile", "Quintic", "Reach", "State", "SwingPath", "land_path", "lift_path", "minimum_jerk"]

Point = tuple[float, float]
_K = native.load("swing")  # SwingPath.state compiled, or None
_OBSTACLE = 0.002  # [m] sensed ground this much above the lift-off or landing tread is an obstacle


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
        """Sole centres (N, 2) [m] at times t (N,) [s]: x and z as ``Profile.position``, bit for bit, the
        times' order checked once for both."""
        t = np.asarray(t, dtype=float)
        out = np.empty((2, len(t)))
        times = t.tolist() if t.ndim == 1 else []
        if t.ndim == 1 and not any(map(operator.lt, times[1:], times[:-1])):  # (t[1:] < t[:-1]).any(), for few
            out[0], out[1] = self.x.position_sorted(t, times), self.z.position_sorted(t, times)
        else:
            out[0], out[1] = self.x.position(t), self.z.position(t)
        return out.T

    def state(self, t: float) -> tuple[State, State]:
        """((x, vx, ax), (z, vz, az)) at time t [s]."""
        if _K is not None:  # the same floats, compiled (_c/swing.c)
            return _K.state(self.x.pieces, self.z.pieces, t)  # type: ignore[no-any-return]
        return self.x.value(t), self.z.value(t)


_JUNCTION = 1.6  # [-] the sole passes R at this times the average speed of the first half's horizontal move
_RUN_ON = 0.1  # [s] the first half runs on past mid-stance until the second half takes over (at the next tick)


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
    search = _Search(ground, t0, t_mid, z0 + _OBSTACLE, margin, x0, reach)
    for rise in RISES:
        z = _lift_z(t0, span, rise, z0, apex)
        heights = search.heights(z)  # the same for every lead
        for lead in LEADS:
            x = _lift_x(t0, span, rise, lead, t_mid, x0, x_r)
            if search.fits(x, heights):
                return SwingPath(start, (x_r, apex), t0, t_mid, apex, x, z)
    # the most cautious timing; the verdict judges it against the true ground
    return None if strict else SwingPath(start, (x_r, apex), t0, t_mid, apex, x, z)


RISES = (1.0, 0.8, 0.6, 0.4)  # [-] lift_path's rise times, slowest first (a share of the first half)
LEADS = (0.0, 0.3, 0.5, 0.7, 0.9)  # [-] ... and its x leads, earliest first (a share of the rise)


def _lift_z(t0: float, span: float, rise: float, z0: float, apex: float) -> Profile:
    """A lift candidate's height: from rest at z0 at t0 up to rest at apex after ``rise`` of ``span`` [s]."""
    t_rise = t0 + rise * span
    return Profile((Quintic.between(t0, t_rise, (z0, 0.0, 0.0), (apex, 0.0, 0.0)),))


def _lift_x(t0: float, span: float, rise: float, lead: float, t_mid: float, x0: float, x_r: float) -> Profile:
    """A lift candidate's x: moving ``lead`` of the rise after t0 [s], through R at t_mid (``_first_half_x``)."""
    return Profile(_first_half_x(t0 + lead * rise * span, t_mid, x0, x_r))


def lift_candidate(start: Point, x_r: float, t0: float, t_mid: float, apex: float, k: int) -> SwingPath:
    """Candidate k (rise-major, as ``lift_path`` tries them: rise RISES[k // 5], lead LEADS[k % 5]) of a lift
    search whose apex [m] is ``apex``: the path ``lift_path`` returns when it chooses it, bit for bit (the
    compiled search, ``_c/swing.c``, chooses the index; this builds it)."""
    x0, z0 = start
    span = max(t_mid - t0, 1e-6)
    rise, lead = RISES[k // 5], LEADS[k % 5]
    z = _lift_z(t0, span, rise, z0, apex)
    return SwingPath(start, (x_r, apex), t0, t_mid, apex, _lift_x(t0, span, rise, lead, t_mid, x0, x_r), z)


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
    search = _Search(ground, t0, t1, above, margin, x1, reach)
    for fall in FALLS_GROUNDED if grounded else FALLS:
        z = _land_z(start[1], z1, t0, t1, span, fall, apex)
        heights = search.heights(z)  # the same for every overlap
        for overlap in OVERLAPS:
            x = _land_x(start[0], x1, t0, t1, span, fall, overlap)
            if search.fits(x, heights):
                return SwingPath((x0, z0), end, t0, t1, apex, x, z)
    return SwingPath((x0, z0), end, t0, t1, apex, x, z)  # the most cautious timing; the verdict judges it


FALLS = (1.0, 0.8, 0.6, 0.45, 0.3)  # [-] land_path's descents in the air, slowest first (a share of the half)
FALLS_GROUNDED = (0.5, 0.4, 0.3)  # [-] ... and from a sole at rest on its tread
OVERLAPS = (1.0, 0.7, 0.5, 0.3, 0.0)  # [-] ... and how far x's deceleration runs into the descent


def _land_z(start: State, z1: float, t0: float, t1: float, span: float, fall: float, apex: float) -> Profile:
    """A landing candidate's height: from the sole's (z, vz, az) at t0 to the apex, then down during ``fall`` of
    ``span`` [s] to rest at z1 at t1."""
    z0, vz0, az0 = start
    t_fall = t1 - fall * span
    hold = Quintic.between(t0, t_fall, (z0, vz0, az0), (apex, 0.0, 0.0))
    return Profile(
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


def _land_x(start: State, x1: float, t0: float, t1: float, span: float, fall: float, overlap: float) -> Profile:
    """A landing candidate's x: from the sole's (x, vx, ax) at t0 to rest on x1 at ``overlap`` of the descent."""
    x0, vx0, ax0 = start
    t_fall = t1 - fall * span
    t_x = t_fall + overlap * fall * span
    return Profile((Quintic.between(t0, t_x, (x0, vx0, ax0), (x1, 0.0, 0.0)),))


def land_candidate(
    start: tuple[State, State], end: Point, t0: float, t1: float, apex: float, grounded: bool, k: int
) -> SwingPath:
    """Candidate k (fall-major, as ``land_path`` tries them: fall k // 5 of FALLS_GROUNDED if ``grounded`` else
    of FALLS, overlap OVERLAPS[k % 5]) of a landing search whose apex [m] is ``apex``: the path ``land_path``
    returns when it chooses it, bit for bit (the compiled search chooses the index; this builds it)."""
    span = max(t1 - t0, 1e-6)
    fall = (FALLS_GROUNDED if grounded else FALLS)[k // 5]
    z = _land_z(start[1], end[1], t0, t1, span, fall, apex)
    x = _land_x(start[0], end[0], t0, t1, span, fall, OVERLAPS[k % 5])
    return SwingPath((start[0][0], start[1][0]), end, t0, t1, apex, x, z)


def candidate_fits(path: SwingPath, ground: Ground, above: float, margin: float, foothold: float,
                   reach: Reach | None) -> bool:  # fmt: skip
    """The Python search's verdict on one candidate half swing (``_Search.fits``, the reference's test on its
    samples): for a candidate the compiled search hands back undecided. ``above`` [m]: what lift_path and
    land_path take as their search's obstacle height, ``foothold`` [m] where the sole stands at either end."""
    search = _Search(ground, path.t0, path.t1, above, margin, foothold, reach)
    return search.fits(path.x, search.heights(path.z))
