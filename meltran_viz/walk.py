"""One walk of Meltran II: the event loop (sense every 10 ms, plan at mid-stance, control every 1 ms).

``Walker`` is steppable (the browser plays it back and edits the ground while
it walks); ``simulate`` runs a whole walk and returns a ``WalkResult``
(docs/formats.md §3). The robot knows only what its sensor saw: the true terrain
is read by the sensor and by the plant (where a foot really lands), never by
the maps or the planner.

The walk is driven from event to event: planning at mid-stance (§6.3), the
support exchange (Fig 4, eqs 4-6), the end of a rest, a push, the time limit
(and the caller's stop time). Between two events the plant (``plant.py``)
advances the whole stretch at once against the phase's ``Motion``; the
recorder (``recorder.py``) then senses and logs the stretch's 10 ms samples in
one batch (sensing changes the maps, which are read only at events, never the
plant). Every event happens at a servo tick and in the order of the 1 kHz loop
this replaces: (tracking lost) or plan, or exchange, or rest over; then the time
limit; then the sample of that tick. Who does what:

- the event loop and the walk's state: here (``Walker``); a checkpoint copy for the browser: ``checkpoint.py``;
- the decisions at mid-stance (§6.3 through the map, Fig 10, eqs 4-6, the safe stop of §6.1):
  ``decisions.py``, a part of ``Walker``; the support exchange (Fig 4) and each phase's ``Motion`` for the
  plant: ``exchange.py``, a part of ``Walker``; the swing leg's paths (§4(c)) through the sensed ground:
  ``swing_legs.py`` (over ``swing.py``); the support phase's working state: ``support.py``;
- the body: ``plant.py`` (``make_plant``; the point mass in ``point_mass.py``); the samples of each
  stretch handed to the recorder in one batch: ``sampling.py``, a part of ``Walker``; sensing, maps and
  the log: ``recorder.py``; the landing check: ``referee.py``; what a walk refuses before it starts: ``checks.py``.
"""

from __future__ import annotations

import functools
import math
import time
from typing import Any

import numpy as np

from .checkpoint import copy_walker
from .checks import check_motors, check_params, check_terrain, default_model
from .controller import ConstraintLine
from .decisions import Decisions
from .errors import ParameterError, PlannerError
from .exchange import Exchanges
from .ground_map import GroundMap
from .lipm import Orbit, Pattern
from .log import Foothold, FrameLog, Point, WalkLog
from .params import WalkParams
from .planning import load_planner
from .plant import PitchDeflection, first_tick, make_plant
from .recorder import Recorder, RowPhase, Rows
from .result import WalkResult
from .robot import MeltranModel
from .sampling import Sampling
from .sensor import SensorParams, UltrasonicSensor
from .support import Support
from .terrain import Terrain

_NO_SAMPLES = np.empty(0)  # [s] the walker reads a stretch's samples from its trace (sampling.py)
__all__ = ["Walker", "simulate", "default_model", "check_terrain", "check_params", "check_motors"]


class Walker(Decisions, Exchanges, Sampling):
    """The whole walk of one robot on one terrain, advanced from event to event (see the module docstring).

    ``reference=True`` runs the same walk the slow way, for the regression
    tests: the plant one servo tick at a time, one stretch per sensing sample,
    and the map log compared in full at every change.
    """

    def __init__(
        self,
        terrain: Terrain,
        params: WalkParams | None = None,
        seed: int = 0,
        model: MeltranModel | None = None,
        *,
        reference: bool = False,
    ) -> None:
        params = params or WalkParams()
        if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
            raise ParameterError("seed", f"must be a whole number >= 0, got {seed!r}")
        _check_arguments(terrain, params)
        self.model = model or default_model()
        self._planner = load_planner(params.planner)  # PlannerError: unknown name, no module, not callable
        self.error: PlannerError | None = None  # why the planner ended the walk (outcome "error")
        self._stop_note: str | None = None  # the referee's reason for a safe stop, kept to the end
        d = params.d if params.d is not None else self.model.d
        self.params = params if params.d == d else _with_d(params, d)
        reach = check_terrain(terrain, self.params, self.model)
        self.terrain = terrain
        self.seed = seed
        self.reference = reference
        p = self.params
        self.t = 0.0
        self._k = 0  # [-] servo ticks so far: t = k dt_control
        self._sense_every = max(1, round(p.dt_sense / p.dt_control))
        self.done = False
        self.outcome: str | None = None
        self.reason = ""
        self.log = WalkLog(frames=FrameLog(self.model, p.dt_sense))
        self.stepping_uses = 0
        self.max_tracking_error = 0.0  # [m] largest |x_ref - x| so far
        self._stepping_in_row = 0  # stepping gaits in a row that gained no ground
        self._stepping_best = -math.inf  # [m] farthest P2 of the stepping gaits in a row
        rng = np.random.default_rng(seed)
        self._pitch = PitchDeflection(p.pitch_error, p.pitch_period, float(rng.uniform(0.0, 2.0 * math.pi)))
        self.sensor = UltrasonicSensor(
            terrain,
            SensorParams(noise=p.sensor_noise, dropout=p.sensor_dropout, period=p.dt_sense),
            seed=seed,
        )
        z0 = terrain.height_at(terrain.start)
        assert z0 is not None  # check_start guarantees ground under the start
        known = (terrain.start - d, terrain.start + reach, z0)
        self.map = GroundMap(d, p.step_threshold, known=known, max_gap=p.bridge_gap, margin=p.landing_margin)
        self.log.profile = self.map.profile  # the append-only profile map, shared
        self.recorder = Recorder(self.log, self.model, self.sensor, self.map, p.pitch_correction, exact=reference)
        self._t_ds = self._double_support_time()
        x0 = terrain.start
        q0 = (x0, z0 + p.y_c)
        self._support = Support(
            index=0,
            foot="right",
            x=x0,
            z=z0,
            z_true=z0,
            pattern=Pattern.I,
            orbit=Orbit(p.x_turn, 0.0, 0.0, p.t_c),
            t_start=0.0,
            line_in=ConstraintLine((x0 - 1.0, q0[1]), q0),
            r=(x0, z0 + p.swing_clearance),
        )
        self._swing_rest: Point = (x0, z0)  # the swing sole stands here until it first moves
        self._phase_row: tuple[Support, RowPhase] | None = None  # (support phase, what the log needs of it)
        self._pending: Rows | None = None  # the sample of an event's tick, logged with the next stretch's
        self._phase_ends: tuple[Any, ...] | None = None  # (the phase's state it was found for, its first event tick)
        self._k_limits = first_tick(p.max_time, p.dt_control, -1)  # [-] the tick of the time limit
        push = first_tick(p.push_time, p.dt_control, -1) if p.push_time >= 0.0 else self._k_limits
        self._k_limits_push = min(self._k_limits, push)  # [-] ... or of the push, while it is to come
        known_x = np.arange(self.map.known[0], self.map.known[1] + 1e-9, 0.005)  # [m] the known tread, as points
        self._sensed = (known_x, np.full(len(known_x), self.map.known[2]))  # (x, z) [m] for the swing's ground
        self._motion = self._make_motion()
        self.plant = make_plant(
            self.params, self.model, self._motion, self._pitch, tick_by_tick=reference, terrain=terrain
        )
        self._pushed = False
        self.log.footholds.append(Foothold(0, x0, z0, 0.0, "I", "right"))
        self.log.exchanges.append(0.0)
        self._plan()
        self._motion = self._make_motion()
        self._sample_now(defer=False)

    # ------------------------------------------------------------------ public
    def advance(self, until: float) -> None:
        """Simulate up to time ``until`` [s], or until the walk ends."""
        if not self.done and self.t < until - 1e-9:
            self._run(until - 1e-9, stop_on_exchange=False)

    def run(self) -> None:
        """Simulate to the end of the walk (goal, stopped, fell or timeout)."""
        self._run(math.inf, stop_on_exchange=False)

    def advance_to_exchange(self, limit: float = 30.0) -> None:
        """Simulate until the next support exchange (or the end, or ``limit`` [s] more)."""
        t_end = self.t + limit
        if not self.done and self.t < t_end:
            self._run(t_end, stop_on_exchange=True)

    def set_terrain(self, terrain: Terrain) -> None:
        """The true ground changes from now on; the robot knows only what it senses next."""
        self.log.ground_changed(self.t, self.terrain, terrain)  # the verdict judges each time on its ground
        self.terrain = terrain
        self.sensor.terrain = terrain
        set_ground = getattr(self.plant, "set_terrain", None)  # a plant that stands on the ground (multibody)
        if set_ground is not None:
            set_ground(terrain)

    def result(self, wall_time: float = 0.0) -> WalkResult:
        """The walk so far as a ``WalkResult`` (docs/formats.md §3)."""
        return WalkResult(
            terrain=self.terrain.name,
            outcome=self.outcome or "timeout",
            reason=self.reason,
            params=self.params,
            log=self.log,
            stepping_gait_uses=self.stepping_uses,
            landing_area_map=self.map.landing_area_map().intervals,
            inhibited=self.map.inhibited().intervals,
            sim_time=self.t,
            wall_time=wall_time,
            max_tracking_error=self.max_tracking_error,
            truth=self.terrain,
        )

    # ---------------------------------------------------------- the event loop
    def _run(self, stop: float, stop_on_exchange: bool) -> None:
        """Stretches and events until the first tick at or after ``stop`` [s] (or an exchange, or the end)."""
        dt = self.params.dt_control
        stop = math.inf if stop > self.params.max_time else stop  # the walk ends by then (advance(1e300) hung)
        k_stop = first_tick(stop, dt, self._k) if math.isfinite(stop) else None
        exchanges = len(self.log.exchanges)
        while not self.done:
            k_end = self._next_event(k_stop)
            if self._stretch(k_end):
                self._events()
            if (k_stop is not None and self._k >= k_stop) or (stop_on_exchange and len(self.log.exchanges) > exchanges):
                break
        self._flush()

    def _next_event(self, k_stop: int | None) -> int:
        """The next servo tick at which something may happen (the 1 kHz loop's checks, in ticks)."""
        sp, ends = self._support, self._phase_ends
        if (
            ends is None
            or ends[0] is not sp
            or ends[1] != sp.planned
            or ends[2] is not sp.next
            or ends[3] != sp.rest_until
            or ends[4] != self._pushed
        ):  # the phase's thresholds changed (a new phase, a plan, a rest, the push): their first ticks once
            ends = self._phase_ends = (sp, sp.planned, sp.next, sp.rest_until, self._pushed, self._first_event())
        k = self._k
        k_end = max(ends[5] if k_stop is None else min(ends[5], k_stop), k + 1)  # first_tick(threshold, dt, k)
        if self.reference:  # one stretch per sensing sample at most
            k_end = min(k_end, (k // self._sense_every + 1) * self._sense_every)
        return k_end

    def _first_event(self) -> int:
        """The first servo tick whose time is >= one of the phase's thresholds [s] (as the servo loop compares)."""
        sp, dt = self._support, self.params.dt_control
        k = self._k_limits if self._pushed else self._k_limits_push
        if not sp.planned:
            k = min(k, first_tick(sp.orbit.t_bar - 1e-9, dt, -1))
        if sp.next is not None:
            k = min(k, first_tick(sp.next.t_ex - 1e-9, dt, -1))
        return k if sp.rest_until is None else min(k, first_tick(sp.rest_until, dt, -1))

    def _stretch(self, k_end: int) -> bool:
        """The plant to tick ``k_end`` and the samples before it; False if the walk ended inside the stretch."""
        p, k0, every = self.params, self._k, self._sense_every
        stretch = self.plant.advance(k_end * p.dt_control, self._motion, _NO_SAMPLES)
        trace = stretch.trace
        k1 = k0 + len(trace.t)
        first = (k0 // every + 1) * every  # the samples before the stretch's last tick: first, first + every, ...
        rows, pending = self._samples(trace, first - k0 - 1, k1 - k0 - 1)
        done, problem = self.recorder.record(self._motion, self._row_phase(), rows, False)
        if problem:  # the legs could not reach at a sample: the walk ends there
            k1 = k0 if pending and done == 1 else first + (done - 1 - pending) * every
            trace = trace.upto(k1 - k0)
        self._keep_trace(trace, stretch.tracking if trace is stretch.trace else None)
        self._k, self.t = k1, k1 * p.dt_control
        if problem:
            self._finish("fell", problem)
            return False
        if not self._pushed and p.push_time >= 0.0 and self.t >= p.push_time:
            self._pushed = True
            self.plant.push(p.push_impulse)
        if stretch.fall is not None:
            self._finish("fell", stretch.fall.reason)
        return True

    def _events(self) -> None:
        """What the 1 kHz loop did after the tick at self.t: one event, the time limit, the sample."""
        sp, p = self._support, self.params
        if self.done:
            pass
        elif not sp.planned and self.t >= sp.orbit.t_bar - 1e-9:
            self._plan()
            self._motion = self._make_motion()  # the plan changed the phase (the exchange makes its own)
        elif sp.next is not None and self.t >= sp.next.t_ex - 1e-9:
            self._exchange()
        elif sp.rest_until is not None and self.t >= sp.rest_until:
            self._finish_at_rest()
        if not self.done and self.t >= p.max_time:
            self._finish("timeout", f"max_time = {p.max_time:g} s of simulated time reached")
        if self._k % self._sense_every == 0 or self.done:
            self._sample_now()

    def _finish(self, outcome: str, reason: str) -> None:
        if self.done:
            return
        self.done, self.outcome, self.reason = True, outcome, reason
        self._close_phase(self._support, None)

    def __deepcopy__(self, memo: dict[int, Any]) -> Walker:
        """A copy for a checkpoint (``checkpoint.py``): the log's records and blocks, the model and the terrain
        are shared."""
        return copy_walker(self, memo, shared=(self.model, self.terrain, self.sensor.terrain), maps=self.map)


@functools.lru_cache(maxsize=64)
def _with_d(params: WalkParams, d: float) -> WalkParams:
    """``params`` with eq (12)'s d [m] set (validated once per parameter set)."""
    return params.replace(d=d)


def _check_arguments(terrain: object, params: object) -> None:
    """A ``Terrain`` and a ``WalkParams``, or a ParameterError saying how to make them (a path, a preset's
    name or a dict failed deep inside with an AttributeError)."""
    if not isinstance(terrain, Terrain):
        got = type(terrain).__name__
        raise ParameterError("terrain", f"must be a Terrain: Terrain.load(path or preset_path(name)), got {got}")
    if not isinstance(params, WalkParams):
        raise ParameterError("params", f"must be a WalkParams (WalkParams(s_max=0.14)), got {type(params).__name__}")


def simulate(terrain: Terrain, params: WalkParams | None = None, seed: int = 0) -> WalkResult:
    """Simulate a whole walk headless; ``wall_time`` is the time this call took [s].

    Raises ``PlannerError`` when the planner (``params.planner``) cannot be loaded, raises, returns
    something other than a ``Plan`` or exceeds ``params.planner_time_limit``.
    """
    start = time.perf_counter()
    walker = Walker(terrain, params, seed)
    walker.run()
    if walker.error is not None:
        raise walker.error
    return walker.result(wall_time=time.perf_counter() - start)
