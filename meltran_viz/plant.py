"""The plant: what moves the robot between the event loop's events (DESIGN.md, "Two plants, one controller").

The event loop (``walk.py``) owns the plan. For each stretch between two events
(a plan at mid-stance, a support exchange, a push, the end of a rest, the time
limit) it hands the plant the reference ``Motion`` of the current support phase
and asks it to ``advance`` to the next event time. The plant answers with the
body's state at the sensing instants it was asked for and, if the robot fell for
a physical reason on the way, when and why. Sensing never changes the plant
between two events (the maps are read only when planning), so the loop senses a
whole stretch in one batch afterwards.

Two implementations sit behind ``Plant``:

- ``PointMassPlant`` (``point_mass``, the default): the paper's §4 model, eq (1)
  under the eq (2) ankle PID, advanced a whole stretch at once (the closed loop
  is linear and time invariant between events: see ``closed_loop``).
- ``MultibodyPlant`` (``multibody``, ``multibody.py``): the Pinocchio model of
  Meltran II with frictional unilateral point contacts, stepped by Pinocchio's
  constraint solvers, its six joints under local position feedback (§3).

Times in [s], positions in world [m] (x forward, z up), angles in [rad].
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol

import numpy as np

from . import native
from .controller import ConstraintLine, SwingPath, hip_height
from .errors import ParameterError
from .lipm import Orbit
from .params import WalkParams

if TYPE_CHECKING:
    from .point_mass import PointMassPlant, closed_loop  # noqa: F401  (re-exported: see __getattr__)
    from .robot import MeltranModel
    from .terrain import Terrain

Point = tuple[float, float]
_K = native.load("loop")  # the compiled hips (meltran_viz/_c/loop.c), or None: the numpy code of ``Motion.hips``
FALL_TRACKING = 0.05  # [m] the CoM is lost when it leaves its reference by more than this


@dataclass(frozen=True)
class Motion:
    """The reference of one support phase: everything the controller tracks until the next event."""

    support_foot: str  # "left" or "right"
    support: Point  # [m] the support foothold (x, z) as the robot believes it
    orbit: Orbit  # eq (3) reference of the CoM, x relative to the support foothold
    hold_from: float | None  # [s] at rest: from this time the reference holds x_bar with zero speed
    line_in: ConstraintLine  # hip height in the first half of the phase (§4(a))
    line_out: ConstraintLine | None  # ... and in the latter half, once planned
    t_mid: float  # [s] when the hip switches from line_in to line_out
    swing: SwingPath | None  # the swing sole's path; None: it stays where it is
    swing_rest: Point  # [m] where the swing sole is when ``swing`` is None
    double_support: tuple[float, float] | None = None  # [s] both feet down in [t0, t1) around an exchange
    double_support_in: float | None = None  # [s] both feet down until then, after the exchange into this phase
    support_true: Point | None = None  # [m] where the support sole really stands (None: at ``support``)
    blend: float = 0.0  # [s] the hip moves from line_in to line_out over this long after t_mid (``hip_height``)

    def reference(self, t: float) -> tuple[float, float]:
        """(x_ref, v_ref) of eq (3) at time t [s], relative to the support foothold [m], [m/s]."""
        if self.hold_from is not None and t >= self.hold_from:
            return self.orbit.x_bar, 0.0
        return self.orbit.state(t)

    def line(self, t: float) -> ConstraintLine:
        """The constraint line the hip follows at time t [s] (§4(a))."""
        return self.line_out if (self.line_out is not None and t >= self.t_mid) else self.line_in

    def hip(self, t: float, x_rel: float) -> Point:
        """[m] world hip (= CoM of §4) at time t [s] for the CoM at x_rel [m] from the support foothold."""
        x = self.support[0] + x_rel
        if self.blend <= 0.0:
            return x, self.line(t).height(x)
        return x, hip_height(self.line_in, self.line_out, self.t_mid, self.blend, t, x)

    def hips(self, t: np.ndarray, x_rel: np.ndarray, out: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """``hip`` for arrays of times [s] (ascending) and positions [m]: world hip x and z [m], the columns of
        ``out`` (n, 2) when given (filled in place: the same numbers, one step at a time)."""
        if out is None:
            out = np.empty((len(x_rel), 2))
        if _K is not None and _K.hips(self, t, x_rel, out) is None:  # the same numbers (loop.c mirrors the lines
            return out[:, 0], out[:, 1]  # below; they take what it does not: lists, other dtypes, a strided out)
        first, line = self.line_in, self.line_out
        x, z = out[:, 0], out[:, 1]
        np.add(x_rel, self.support[0], out=x)
        np.subtract(x, first.a[0], out=z)
        z *= first.slope
        z += first.a[1]  # a1 + slope (x - a0), as ``ConstraintLine.height``
        if line is None or not len(t):
            return x, z
        if self.blend <= 0.0:
            np.copyto(z, line.a[1] + line.slope * (x - line.a[0]), where=t >= self.t_mid)
            return x, z
        t_mid, blend = self.t_mid, self.blend
        if (t[-1] - t_mid) / blend <= 0.0:  # all before the blend (t is sorted): its weight is 0 (z + 0 = z)
            return x, z
        change = np.subtract(x, line.a[0])  # z_out - z, in place: the same operations in the same order
        change *= line.slope
        change += line.a[1]
        change -= z
        if (t[0] - t_mid) / blend < 1.0:  # else all after the blend: its weight is 1, as the polynomial at s = 1
            s = np.subtract(t, t_mid)
            s /= blend
            if s[0] < 0.0:  # clamped into [0, 1] (t is sorted: the ends are the extremes)
                np.maximum(s, 0.0, out=s)
            if s[-1] > 1.0:
                np.minimum(s, 1.0, out=s)
            w = s * s
            w *= s
            poly = s * 6.0  # s^3 (10 + s (-15 + 6 s)): + and * commute exactly in IEEE arithmetic
            poly += -15.0
            poly *= s
            poly += 10.0
            w *= poly
            change *= w
        z += change
        return x, z

    def tip(self, t: float) -> Point:
        """[m] the swing sole at time t [s] (§4(c))."""
        return self.swing_rest if self.swing is None else self.swing.at(t)

    def both_feet(self, t: float) -> bool:
        """True when both soles carry the body at time t [s] (the double support of §7)."""
        early = self.double_support_in is not None and t < self.double_support_in
        return early or (self.double_support is not None and t >= self.double_support[0])


@dataclass(frozen=True)
class BodySample:
    """The plant's state at one instant (what the sensor and the log need)."""

    t: float  # [s]
    x_rel: float  # [m] CoM x relative to the support foothold
    vx: float  # [m/s] CoM horizontal speed
    hip: Point  # [m] world hip (= CoM of §4)
    pitch: float  # [rad] real body pitch (forward positive)
    x_ref: float  # [m] eq (3) reference, relative to the support foothold
    v_ref: float  # [m/s]
    u1: float  # [N m] the eq (2) ankle torque last applied
    q: np.ndarray | None = None  # the Pinocchio configuration, if the plant simulates one (multibody)
    contact_forces: tuple[tuple[Point, Point], ...] = ()  # (point, force) [m], [N] of each active contact


@dataclass(frozen=True)
class Fall:
    """A physical failure found by the plant (the walk ends ``fell``)."""

    t: float  # [s]
    kind: str  # e.g. "tracking", "tip_over", "slip", "pitch", "strike"
    reason: str  # one line for people: what, where
    x: float  # [m] world x where it happened


@dataclass(frozen=True)
class Trace:
    """The servo-rate history of one stretch (every dt_control), for the full-body verdict and plots.

    Arrays of equal length N, one entry per servo tick after the stretch began.
    The hip, swing and support soles follow from ``motion`` and ``x_rel``; a
    plant that simulates the multibody also gives what it simulated.
    """

    motion: Motion
    t: np.ndarray  # (N,) [s]
    x_rel: np.ndarray  # (N,) [m] CoM x relative to the support foothold
    vx: np.ndarray  # (N,) [m/s]
    u1: np.ndarray  # (N,) [N m] eq (2) ankle torque
    q: np.ndarray | None = None  # (N, nq) simulated configuration (multibody only)
    v: np.ndarray | None = None  # (N, nv) simulated velocity (multibody only)
    tau: np.ndarray | None = None  # (N, 6) [N m] applied joint torques (multibody only)
    forces: np.ndarray | None = None  # (N, n_contacts, 2) [N] contact forces (x, z) (multibody only)
    x_ref: np.ndarray | None = None  # (N,) [m] the eq (3) reference each tick's torque tracked
    v_ref: np.ndarray | None = None  # (N,) [m/s]

    def __len__(self) -> int:
        return len(self.t)

    def upto(self, n: int) -> Trace:
        """The first n ticks (a walk that ended inside the stretch keeps only what happened)."""
        if n >= len(self.t):
            return self
        return dataclasses.replace(
            self,
            **{name: value[:n] for name, value in vars(self).items() if name != "motion" and value is not None},
        )


@dataclass(frozen=True)
class Stretch:
    """What one ``Plant.advance`` produced."""

    samples: tuple[BodySample, ...]  # at the requested sensing instants reached (in order)
    end: BodySample | None  # the state at the end of the stretch (at ``until``, or at the fall); None: the
    # plant's ``state()`` gives it until it advances again (the point mass: the walker rarely asks)
    trace: Trace  # every servo tick of the stretch
    fall: Fall | None = None
    tracking: float | None = None  # [m] the largest |x_ref - x| over the trace, if the plant measured it


class Plant(Protocol):
    """One robot body, advanced from event to event by the event loop."""

    name: str  # "point_mass" or "multibody"

    def state(self) -> BodySample:
        """The state now."""
        ...

    def advance(self, until: float, motion: Motion, sample_times: np.ndarray) -> Stretch:
        """Follow ``motion`` from now to ``until`` [s]; sample at ``sample_times`` (sorted, in (now, until])."""
        ...

    def push(self, impulse: float) -> None:
        """A horizontal impulse [N s] on the body, now."""
        ...

    def exchange(self, motion: Motion) -> None:
        """The swing foot has become the support foot of ``motion`` (Fig 4); re-base x on the new foothold."""
        ...


# ----------------------------------------------------------------------------- the point mass
@dataclass(frozen=True)
class PitchDeflection:
    """The body's pitch deflection of §5.1 (about +-1 deg): amplitude [rad], period [s], phase [rad]."""

    amplitude: float  # [rad]
    period: float  # [s]
    phase: float  # [rad]

    def at(self, t: float) -> float:
        """[rad] pitch at time t [s] (forward positive); the same numpy path as ``many``, bit for bit."""
        if self.amplitude == 0.0:
            return 0.0
        return float(self.many(np.array([t]))[0])

    def many(self, t: np.ndarray) -> np.ndarray:
        """``at`` for an array of times [s]."""
        if self.amplitude == 0.0:
            return np.zeros(len(t))
        return np.asarray(self.amplitude * np.sin(2.0 * math.pi * t / self.period + self.phase))


def first_tick(threshold: float, dt: float, after: int) -> int:
    """The first servo tick k > ``after`` whose time k dt [s] is >= ``threshold`` [s] (as the servo loop compares)."""
    if _K is not None:  # the same tick (loop.c's ``first_tick`` mirrors the lines below), None where it defers
        tick: int | None = _K.first_tick(threshold, dt, after)
        if tick is not None:
            return tick
    k = max(after + 1, math.ceil(threshold / dt) if math.isfinite(threshold) else after + 1)
    while k - 1 > after and (k - 1) * dt >= threshold:
        k -= 1
    while k * dt < threshold:
        k += 1
    return k


# ----------------------------------------------------------------------------- the factory
PlantFactory = Callable[..., Plant]  # (params, model, motion, pitch, *, terrain) -> Plant


def _multibody(
    params: WalkParams, model: MeltranModel, motion: Motion, pitch: PitchDeflection, *, terrain: Terrain | None
) -> Plant:
    """The multibody plant (``multibody.py``) on the true ``terrain``; its contact code loads only when asked for."""
    from .multibody import MultibodyPlant

    if terrain is None:
        raise ParameterError("plant", "the multibody plant needs the terrain it stands on")
    return MultibodyPlant(params, model, motion, terrain, pitch.at)


def _point_mass(
    params: WalkParams, model: MeltranModel, motion: Motion, pitch: PitchDeflection, *, terrain: Terrain | None
) -> Plant:
    """The point mass of §4 (``point_mass.py``)."""
    from .point_mass import PointMassPlant

    del terrain  # it stands on its footholds, wherever they are
    return PointMassPlant(params, model, motion, pitch)


PLANTS: dict[str, PlantFactory] = {"point_mass": _point_mass, "multibody": _multibody}


def make_plant(
    params: WalkParams,
    model: MeltranModel,
    motion: Motion,
    pitch: PitchDeflection,
    *,
    tick_by_tick: bool = False,
    terrain: Terrain | None = None,
) -> Plant:
    """The plant ``params.plant`` names, at rest at the start of ``motion`` (a ground plant on ``terrain``)."""
    name = params.plant
    if name not in PLANTS:
        raise ParameterError(
            "plant", f"the {name!r} plant is not available here; available: {', '.join(sorted(PLANTS))}"
        )
    if name == "point_mass" and tick_by_tick:
        from .point_mass import PointMassPlant

        return PointMassPlant(params, model, motion, pitch, tick_by_tick=True)
    return PLANTS[name](params, model, motion, pitch, terrain=terrain)


def __getattr__(name: str) -> object:
    """``plant.PointMassPlant`` and ``plant.closed_loop`` live in ``point_mass.py`` (which builds on this module)."""
    if name in ("PointMassPlant", "closed_loop"):
        from . import point_mass

        return getattr(point_mass, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = ["BodySample", "Fall", "Motion", "PitchDeflection", "Plant", "PointMassPlant", "Stretch", "Trace",
           "closed_loop", "first_tick", "make_plant"]  # fmt: skip
