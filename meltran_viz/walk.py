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

- the event loop, the walk's state and the exchange: here (``Walker``);
- the decisions at mid-stance (§6.3 through the map, Fig 10, eqs 4-6, the safe stop of §6.1):
  ``decisions.py``, a part of ``Walker``; the swing leg's paths (§4(c)) through the sensed ground:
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

from . import lipm
from .checks import check_motors, check_params, check_terrain, default_model
from .controller import ConstraintLine
from .decisions import Decisions
from .errors import ParameterError, PlannerError
from .ground_map import GroundMap
from .intervals import IntervalSet
from .lipm import Orbit, Pattern
from .log import Foothold, FrameLog, Phase, Point, WalkLog
from .params import WalkParams
from .planning import load_planner
from .plant import Motion, PitchDeflection, first_tick, make_plant
from .recorder import Recorder, RowPhase, Rows
from .referee import landing_problem
from .result import WalkResult
from .robot import MeltranModel
from .sampling import Sampling
from .sensor import SensorParams, UltrasonicSensor
from .support import Support
from .terrain import Terrain

__all__ = ["Walker", "simulate", "default_model", "check_terrain", "check_params", "check_motors"]


class Walker(Decisions, Sampling):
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
        self._event_ticks: dict[float, int] = {}  # threshold [s] -> the first servo tick at or after it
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
        sp, p, k, at = self._support, self.params, self._k, self._tick_at
        ticks = [at(p.max_time)]
        if k_stop is not None:
            ticks.append(k_stop)
        if not sp.planned:
            ticks.append(at(sp.orbit.t_bar - 1e-9))
        if sp.next is not None:
            ticks.append(at(sp.next.t_ex - 1e-9))
        if sp.rest_until is not None:
            ticks.append(at(sp.rest_until))
        if not self._pushed and p.push_time >= 0.0:
            ticks.append(at(p.push_time))
        k_end = max(min(ticks), k + 1)  # first_tick(threshold, dt, k) for each
        if self.reference:  # one stretch per sensing sample at most
            k_end = min(k_end, (k // self._sense_every + 1) * self._sense_every)
        return k_end

    def _tick_at(self, threshold: float) -> int:
        """The first servo tick whose time is >= ``threshold`` [s] (as the servo loop compares), remembered for
        the thresholds of the phase (``first_tick``)."""
        k = self._event_ticks.get(threshold)
        if k is None:
            if len(self._event_ticks) > 16:  # the thresholds of past phases
                self._event_ticks.clear()
            k = self._event_ticks[threshold] = first_tick(threshold, self.params.dt_control, -1)
        return k

    def _stretch(self, k_end: int) -> bool:
        """The plant to tick ``k_end`` and the samples before it; False if the walk ended inside the stretch."""
        p, k0, every = self.params, self._k, self._sense_every
        stretch = self.plant.advance(k_end * p.dt_control, self._motion, np.empty(0))
        trace = stretch.trace
        k1 = k0 + len(trace)
        first = (k0 // every + 1) * every  # the samples before the stretch's last tick: first, first + every, ...
        rows, pending = self._samples(stretch, first - k0 - 1, k1 - k0 - 1)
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

    def _make_motion(self) -> Motion:
        """The current support phase as the plant's reference (plant.py)."""
        sp, t_ds = self._support, self._t_ds
        window = None
        if t_ds > 0 and sp.next is not None:
            window = (sp.next.t_ex - t_ds / 2, sp.next.t_ex + t_ds / 2)
        return Motion(
            support_foot=sp.foot,
            support=(sp.x, sp.z),
            orbit=sp.orbit,
            hold_from=sp.orbit.t_bar if sp.rest_until is not None else None,
            line_in=sp.line_in,
            line_out=sp.line_out if sp.planned else None,
            t_mid=sp.t_plan,
            blend=self.params.line_blend,
            swing=sp.swing,
            swing_rest=self._swing_rest,
            double_support=window,
            double_support_in=sp.t_start + t_ds / 2 if t_ds > 0 else None,
            support_true=(sp.x, sp.z_true),
        )

    # -------------------------------------------------------------- exchange
    def _exchange(self) -> None:
        """Support exchange (Fig 4): the swing foot lands on P1 and takes the support."""
        old, p = self._support, self.params
        nxt = old.next
        assert nxt is not None
        problem = landing_problem(self.terrain, self.model.d, nxt.x, nxt.z)
        if problem:
            self._finish("fell", problem)
            return
        s = nxt.x - old.x
        xb, vb = lipm.pattern_parameters(nxt.pattern, p.v_bar, p.x_turn)
        x_f_new = nxt.exchange.x_f - s
        orbit = lipm.orbit_through(xb, vb, x_f_new, nxt.exchange.v_f, nxt.t_ex, p.t_c)
        self._close_phase(old, nxt.t_ex)
        z_true = self.terrain.height_at(nxt.x)
        new = Support(
            index=old.index + 1,
            foot="left" if old.foot == "right" else "right",
            x=nxt.x,
            z=nxt.z,
            z_true=nxt.z if z_true is None else z_true,
            pattern=nxt.pattern,
            orbit=orbit,
            t_start=nxt.t_ex,
            line_in=old.line_out or old.line_in,
            r=(nxt.x, max(old.z, nxt.z) + p.swing_clearance),
            committed=nxt.committed,
            final=nxt.final,
        )
        new.swing = self._lift(old, new)
        new.r = (new.x, new.swing.apex)
        self._support = new
        self._motion = self._make_motion()
        self.plant.exchange(self._motion)
        self.log.footholds.append(Foothold(new.index, new.x, new.z, self.t, new.pattern.value, new.foot))
        self.log.exchanges.append(self.t)

    def _tip_now(self) -> Point:
        swing = self._support.swing
        return self._swing_rest if swing is None else swing.at(self.t)

    # ------------------------------------------------------------ bookkeeping
    def _close_phase(self, sp: Support, t_end: float | None) -> None:
        nxt = sp.next
        self.log.phases.append(
            Phase(
                index=sp.index,
                foot=sp.foot,
                x=sp.x,
                z=sp.z,
                pattern=sp.pattern.value,
                x_bar=sp.orbit.x_bar,
                v_bar=sp.orbit.v_bar,
                t_start=sp.t_start,
                t_mid=sp.orbit.t_bar,
                t_end=t_end,
                x_f=nxt.exchange.x_f if nxt else None,
                v_f=nxt.exchange.v_f if nxt else None,
                line_in=(sp.line_in.a, sp.line_in.b),
                line_out=(sp.line_out.a, sp.line_out.b) if sp.line_out else None,
                r=sp.r,
            )
        )

    def _finish(self, outcome: str, reason: str) -> None:
        if self.done:
            return
        self.done, self.outcome, self.reason = True, outcome, reason
        self._close_phase(self._support, None)

    def __deepcopy__(self, memo: dict[int, Any]) -> Walker:
        """A copy for a checkpoint: the log's records and blocks, the model and the terrain are shared."""
        import copy

        twin = object.__new__(Walker)
        memo[id(self)] = twin
        for part in (self.model, self.terrain, self.sensor.terrain):
            memo.setdefault(id(part), part)
        _share_immutables(self.map, memo)
        for name, value in vars(self).items():
            setattr(twin, name, copy.deepcopy(value, memo))
        return twin

    def _double_support_time(self) -> float:
        """Length [s] of the double support: a share of the nominal step period at s_d (§7)."""
        p = self.params
        if not p.double_support:
            return 0.0
        step_period = 2.0 * p.t_c * math.asinh(p.s_d / 2.0 / (p.t_c * p.v_bar))
        return p.double_support_fraction * step_period


def _share_immutables(obj: object, memo: dict[int, Any]) -> None:
    """Let a deep copy of ``obj`` share what cannot change: its long lists of immutable records are copied
    as lists (not item by item), interval sets in its caches are shared (O(1) checkpoints for the browser)."""
    for value in vars(obj).values():
        if isinstance(value, list) and value and id(value) not in memo and _immutable(value[0], value[-1]):
            memo[id(value)] = list(value)
        elif isinstance(value, dict):
            for item in value.values():
                for part in item if isinstance(item, tuple) else (item,):
                    if isinstance(part, IntervalSet):
                        memo[id(part)] = part


def _immutable(*items: object) -> bool:
    """True for numbers, tuples of numbers and frozen records (what a copy may share)."""
    for item in items:
        frozen = getattr(getattr(type(item), "__dataclass_params__", None), "frozen", False)
        if not (isinstance(item, float | int) or frozen or (isinstance(item, tuple) and _immutable(*item))):
            return False
    return True


@functools.lru_cache(maxsize=64)
def _with_d(params: WalkParams, d: float) -> WalkParams:
    """``params`` with eq (12)'s d [m] set (validated once per parameter set)."""
    return params.replace(d=d)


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
