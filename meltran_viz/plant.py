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
  is linear and time invariant between events).
- ``MultibodyPlant`` (``multibody``, ``multibody.py``): the Pinocchio model of
  Meltran II with frictional unilateral point contacts, stepped by Pinocchio's
  constraint solvers, its six joints under local position feedback (§3).

Times in [s], positions in world [m] (x forward, z up), angles in [rad].
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from .controller import ConstraintLine, SwingPath
from .lipm import Orbit

Point = tuple[float, float]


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

    def reference(self, t: float) -> tuple[float, float]:
        """(x_ref, v_ref) of eq (3) at time t [s], relative to the support foothold [m], [m/s]."""
        if self.hold_from is not None and t >= self.hold_from:
            return self.orbit.x_bar, 0.0
        return self.orbit.state(t)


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


@dataclass(frozen=True)
class Stretch:
    """What one ``Plant.advance`` produced."""

    samples: tuple[BodySample, ...]  # at the requested sensing instants reached (in order)
    end: BodySample  # the state at the end of the stretch (at ``until``, or at the fall)
    trace: Trace  # every servo tick of the stretch
    fall: Fall | None = None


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
