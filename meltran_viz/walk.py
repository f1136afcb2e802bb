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

- the event loop and the walk's state: here (``Walker``);
- the planning glue (§6.3 through the map, Fig 10, eqs 4-6): ``Walker._plan`` ... ``_commit``, together below;
- the swing path: ``_swing`` (one helper); the landing check: ``referee.py``;
- the body: ``plant.py`` (``make_plant``); sensing, maps and the log: ``recorder.py``.
"""

from __future__ import annotations

import functools
import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import lipm
from .controller import ConstraintLine, SwingPath
from .dynamics import nominal_step
from .errors import ExchangeError, ParameterError, PlannerError, UnreachableError
from .ground_map import GroundMap
from .intervals import IntervalSet
from .lipm import Orbit, Pattern
from .log import Decision, Foothold, FrameLog, Phase, Point, WalkLog
from .params import WalkParams
from .planning import Plan, View, as_floats, call_planner, load_planner, referee, safe_stop
from .plant import Motion, PitchDeflection, Stretch, first_tick, make_plant
from .recorder import Phase as RowPhase
from .recorder import Recorder, Rows
from .referee import landing_problem
from .result import WalkResult
from .robot import MeltranModel
from .sensor import SensorParams, UltrasonicSensor
from .swing import Ground, Reach, land_path, lift_path
from .terrain import Terrain

_HEIGHT_SLACK = 0.002  # [m] sensed step heights may exceed max_step_height by this (sensing error)
_GROUND_WINDOW = 0.25  # [m] the swing looks at the sensed profile this far around its footholds
_REACH_SLACK = 0.004  # [m] a swing keeps the leg this much inside its reach (the CoM tracks within ~3 mm)


@functools.lru_cache(maxsize=1)
def default_model() -> MeltranModel:
    """The Meltran II model from the packaged URDF (loaded once per process)."""
    return MeltranModel()


def check_terrain(
    terrain: Terrain, params: WalkParams | None = None, model: MeltranModel | None = None, source: str = ""
) -> float:
    """Refuse a terrain the robot cannot start on (docs/formats.md §1); return the known reach [m].

    Standing at rest the CoM is x_turn ahead of P0 (pattern I), so the first
    reading is S_x + x_turn ahead of P0: the ground from start - d up to there
    must be one flat tread, which the robot takes as known.
    """
    params = params or WalkParams()
    model = model or default_model()
    check_params(params, model)
    d = params.d if params.d is not None else model.d
    reach = model.sensor_offset[0] + params.x_turn
    terrain.check_start(d, reach, source=source or terrain.name or "<terrain>")
    return reach


def check_params(params: WalkParams, model: MeltranModel) -> None:
    """Refuse parameters the legs of ``model`` cannot carry out (``ParameterError``).

    Three extreme poses of a walk, relative to the lower foot: standing at the
    start; the exchange onto a foot max_step_height lower, s_max/2 away; the
    swing sole at its apex over a foot max_step_height higher.
    """
    y_c, dz, clear = params.y_c, params.max_step_height + 2 * _HEIGHT_SLACK, params.swing_clearance
    poses = {
        "y_c": ((params.x_turn, y_c), (0.0, 0.0)),
        "max_step_height": ((params.s_max / 2, y_c + dz / 2), (0.0, 0.0)),
        "swing_clearance": ((0.0, y_c), (0.0, dz + clear)),
    }
    for name, (hip, sole) in poses.items():
        try:
            model.configuration(hip, 0.0, sole, (hip[0], 0.0) if name == "swing_clearance" else sole)
        except UnreachableError as err:
            raise ParameterError(
                name, f"the legs cannot carry it out (y_c = {y_c:.3f} m, steps up to {dz:.3f} m): {err}"
            ) from None
    check_motors(params, model)


def check_motors(params: WalkParams, model: MeltranModel) -> None:
    """Refuse parameters whose nominal step (pattern II at v_bar, step s_max, on flat ground) needs more joint
    speed or torque than the URDF's limits (derived from the paper's motors, §3): ``ParameterError`` on v_bar."""
    verdict = nominal_step(params, model)
    for name, joint in verdict.joints.items():
        for what, value, limit, unit in (
            ("speed", joint.speed_max, joint.speed_limit, "rad/s"),
            ("torque", joint.torque_max, joint.torque_limit, "N m"),
        ):
            if value > limit:
                raise ParameterError(
                    "v_bar",
                    f"a nominal step of s_max = {params.s_max} m at v_bar = {params.v_bar} m/s needs a {name} {what}"
                    f" of {value:.1f} {unit}, more than its motor's {limit:.1f} {unit}",
                )


@dataclass
class _Next:
    """The exchange planned at mid-stance into the next support phase."""

    x: float  # [m] believed foothold
    z: float  # [m] believed tread height
    pattern: Pattern
    exchange: lipm.Exchange
    t_ex: float  # [s]
    committed: tuple[float, Pattern] | None  # stepping gait: P2 and its pattern, fixed together with P1
    final: bool  # the walk ends at rest on this foothold


@dataclass
class _Support:
    """Working state of the current support phase."""

    index: int
    foot: str
    x: float  # [m] believed foothold x
    z: float  # [m] believed height (dead reckoning from sensed heights)
    z_true: float  # [m] where the foot really stands
    pattern: Pattern
    orbit: Orbit
    t_start: float  # [s]
    line_in: ConstraintLine
    r: Point
    committed: tuple[float, Pattern] | None = None
    final: bool = False
    line_out: ConstraintLine | None = None
    next: _Next | None = None
    planned: bool = False
    rest_until: float | None = None  # [s] resting: when the swing foot is down beside the support foot
    swing: SwingPath | None = None
    t_plan: float = 0.0  # [s] when it was planned (the hip switches to line_out then)


class Walker:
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
        self.params = params.replace(d=d)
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
        self.map = GroundMap(d, p.step_threshold, known=known, margin=p.landing_margin)
        self.log.profile = self.map.profile  # the append-only profile map, shared
        self.recorder = Recorder(self.log, self.model, self.sensor, self.map, p.pitch_correction, exact=reference)
        self._t_ds = self._double_support_time()
        x0 = terrain.start
        q0 = (x0, z0 + p.y_c)
        self._support = _Support(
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
        known_x = np.arange(self.map.known[0], self.map.known[1] + 1e-9, 0.005)  # [m] the known tread, as points
        self._known_points = len(known_x)
        self._sensed = (known_x, np.full(len(known_x), self.map.known[2]))  # (x, z) [m] of the profile, in time order
        self._motion = self._make_motion()
        self.plant = make_plant(
            self.params, self.model, self._motion, self._pitch, tick_by_tick=reference, terrain=terrain
        )
        self._pushed = False
        self.log.footholds.append(Foothold(0, x0, z0, 0.0, "I", "right"))
        self.log.exchanges.append(0.0)
        self._plan()
        self._motion = self._make_motion()
        self._sample_now()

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
                return

    def _next_event(self, k_stop: int | None) -> int:
        """The next servo tick at which something may happen (the 1 kHz loop's checks, in ticks)."""
        sp, p, k, dt = self._support, self.params, self._k, self.params.dt_control
        ticks = [first_tick(p.max_time, dt, k)]
        if k_stop is not None:
            ticks.append(k_stop)
        if not sp.planned:
            ticks.append(first_tick(sp.orbit.t_bar - 1e-9, dt, k))
        if sp.next is not None:
            ticks.append(first_tick(sp.next.t_ex - 1e-9, dt, k))
        if sp.rest_until is not None:
            ticks.append(first_tick(sp.rest_until, dt, k))
        if not self._pushed and p.push_time >= 0.0:
            ticks.append(first_tick(p.push_time, dt, k))
        k_end = min(ticks)
        if self.reference:  # one stretch per sensing sample at most
            k_end = min(k_end, (k // self._sense_every + 1) * self._sense_every)
        return k_end

    def _stretch(self, k_end: int) -> bool:
        """The plant to tick ``k_end`` and the samples before it; False if the walk ended inside the stretch."""
        p, k0, every = self.params, self._k, self._sense_every
        stretch = self.plant.advance(k_end * p.dt_control, self._motion, np.empty(0))
        trace = stretch.trace
        k1 = k0 + len(trace)
        first = (k0 // every + 1) * every
        ticks = np.arange(first, k1, every)  # the samples before the stretch's last tick
        done, problem = self.recorder.record(
            self._motion, self._row_phase(), self._rows(stretch, ticks - k0 - 1), False
        )
        if problem:  # the legs could not reach at a sample: the walk ends there
            k1 = int(ticks[done - 1])
            trace = trace.upto(k1 - k0)
        self._keep_trace(trace)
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
        elif sp.next is not None and self.t >= sp.next.t_ex - 1e-9:
            self._exchange()
        elif sp.rest_until is not None and self.t >= sp.rest_until:
            self._finish_at_rest()
        if not self.done and self.t >= p.max_time:
            self._finish("timeout", f"max_time = {p.max_time:g} s of simulated time reached")
        self._motion = self._make_motion()
        if self._k % self._sense_every == 0 or self.done:
            self._sample_now()

    def _keep_trace(self, trace: object) -> None:
        from .plant import Trace

        assert isinstance(trace, Trace)
        if len(trace):
            x_ref = trace.x_ref if trace.x_ref is not None else np.zeros(len(trace))
            self.max_tracking_error = max(self.max_tracking_error, float(np.max(np.abs(x_ref - trace.x_rel))))
            self.log.traces.append(trace)

    def _rows(self, stretch: Stretch, idx: np.ndarray) -> Rows:
        """The trace's states at the sample ticks ``idx`` (indices into the trace) as recorder rows."""
        tr = stretch.trace
        t = tr.t[idx]
        if tr.q is not None:
            q = tr.q[idx]
            hip = np.array([self.model.hip_position(row) for row in q]).reshape(-1, 2)
            pitch = q[:, 2]
        else:
            hx, hz = self._motion.hips(t, tr.x_rel[idx])
            hip, pitch = np.column_stack((hx, hz)), self._pitch.many(t)
        zero = np.zeros(len(idx))
        x_ref = tr.x_ref[idx] if tr.x_ref is not None else zero
        v_ref = tr.v_ref[idx] if tr.v_ref is not None else zero
        q_sim = None if tr.q is None else tr.q[idx]
        return Rows(t, hip, pitch, tr.vx[idx], x_ref, v_ref, tr.u1[idx], q_sim)

    def _sample_now(self) -> None:
        """The sample of the current tick, after its events (the support may have changed)."""
        s = self.plant.state()
        hip = s.hip if s.q is not None else self._motion.hip(s.t, s.x_rel)
        one = np.array
        q_sim = None if s.q is None else one([s.q])
        rows = Rows(
            one([self.t]), one([hip]), one([s.pitch]), one([s.vx]), one([s.x_ref]), one([s.v_ref]), one([s.u1]), q_sim
        )
        _, problem = self.recorder.record(self._motion, self._row_phase(), rows, self.done)
        if problem:
            self._finish("fell", problem)

    def _row_phase(self) -> RowPhase:
        sp = self._support
        return RowPhase(sp.index, sp.pattern.value, sp.foot, (sp.x, sp.z))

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

    # -------------------------------------------------------------- planning
    def _plan(self) -> None:
        """At mid-stance (or the turning point): ask the planner for the next footholds (§6.3, docs/formats.md §6)."""
        sp = self._support
        sp.planned, sp.t_plan = True, self.t
        if sp.committed is not None:
            x2, pattern2 = sp.committed
            if self.map.landing_area_map().contains(x2):
                if self._commit(x2, pattern2, None, final=False):
                    reason = f"stepping gait: back to P2 = {x2:.3f} m, committed with P1"
                    self._decide_log("step_back", reason, x2, None, pattern2)
                return
            # New data took the committed P2 out of M; at this turning point (speed zero) stop safely.
            self._decide_log(
                "rest", f"the committed P2 = {x2:.3f} m left M (newly sensed): stop safely", None, None, None
            )
            self._rest(f"the committed P2 = {x2:.3f} m left the landing-area map: stop safely here at x={sp.x:.3f} m")
            return
        if sp.final:
            self._rest(self._stop_note or f"last foothold at x={sp.x:.3f} m: come to rest")
            return
        plan = self._decide(sp)
        if plan is None:
            return
        if plan.kind == "rest" and not sp.pattern.turns and "no foothold one step ahead" in plan.reason:
            plan = self._last_resort(sp, plan)
        self._apply(plan)

    def _last_resort(self, sp: _Support, plan: Plan) -> Plan:
        """Moving on with no foothold in M one step ahead (new data took it away): a last step onto ground
        kept d, not d + margin, from confirmed edges, else onto the P2 planned a step ago, then rest; the
        fall stands if neither exists."""
        p = self.params
        reach = IntervalSet.of(sp.x + p.s_min - 1e-6, sp.x + p.s_max + 1e-6)  # the slack of planner._EPS_FIRST
        last = (self.map.relaxed_landing_area_map() & reach).closest(sp.x + p.s_d)
        how = "kept d from the confirmed edges"
        planned = next((d.p2 for d in reversed(self.log.decisions) if d.kind == "walk"), None)
        if last is None and planned is not None and reach.contains(planned) and self.map.height_at(planned) is not None:
            last, how = planned, "the P2 planned a step ago, now contradicted by newer samples"
        if last is None:
            return plan
        why = f"{plan.reason}; last step to {last:.3f} m ({how}), pattern III, then rest"
        return Plan("stop", last, None, why, s1=plan.s1, s2=plan.s2)

    def _view(self, sp: _Support) -> View:
        """What the robot knows now (planning.View): the maps, never the true terrain."""
        scanned_set = self.map.scanned()
        scanned = scanned_set.intervals

        def height_at(x: float) -> float | None:  # nothing scanned after this instant, even if asked later
            return self.map.height_at(x) if scanned_set.contains(x) else None

        return View(
            x=sp.x,
            z=sp.z,
            pattern=sp.pattern.value,
            landing=self.map.landing_area_map().intervals,
            height_at=height_at,
            params=self.params,
            goal=self.terrain.goal,
            turning=sp.pattern.turns,
            stepping_in_row=self._stepping_in_row,
            frontier=scanned[-1][1] if scanned else sp.x,
            inhibited=self.map.inhibited().intervals,
            t=self.t,
            index=sp.index,
        )

    def _decide(self, sp: _Support) -> Plan | None:
        """The planner's plan, checked by the referee; a refused plan becomes the safe stop of §6.1.

        None when the walk ended: the planner failed (outcome ``error``, ``self.error`` set) or a refused
        plan left no safe stop (``fell``).
        """
        name, view = self.params.planner, self._view(sp)
        try:
            plan = call_planner(self._planner, name, view, self.params.planner_time_limit)
        except PlannerError as err:
            self.error = err
            self._decide_log("error", str(err), None, None, None)
            self._finish("error", str(err))
            return None
        problem = referee(plan, view, (sp.orbit.x_bar, sp.orbit.v_bar))
        if not problem:
            return as_floats(plan)
        why = f"planner '{name}' made an impossible plan ({plan.kind}): {problem}"
        stop = safe_stop(view, why)
        if stop is None or referee(stop, view, (sp.orbit.x_bar, sp.orbit.v_bar)):
            self._decide_log("fall", why, plan.p1, plan.p2, None)
            self._finish("fell", f"{why}; no safe stop was left")
            return None
        self._stop_note = stop.reason
        return stop

    def _apply(self, plan: Plan) -> None:
        sp = self._support
        if plan.kind == "rest" and not sp.pattern.turns:  # the CoM passes over the foot: it cannot stop here
            self._decide_log("fall", plan.reason, None, None, None, plan)
            self._finish("fell", plan.reason)
            return
        if plan.kind == "rest":
            self._decide_log("rest", plan.reason, None, None, None, plan)
            self._rest(plan.reason)
            return
        assert plan.p1 is not None  # the referee saw to it
        forward = plan.kind == "walk"
        pattern1 = lipm.next_pattern(sp.pattern, s2_forward=forward)  # Fig 10
        committed = None
        if plan.kind == "stepping" and plan.p2 is not None:
            committed = (plan.p2, lipm.next_pattern(pattern1, s2_forward=True))
            self.stepping_uses += 1
            if plan.p2 <= self._stepping_best + 1e-3:
                self._stepping_in_row += 1
            self._stepping_best = max(self._stepping_best, plan.p2)
        elif forward:
            self._stepping_in_row, self._stepping_best = 0, -math.inf
        if self._commit(plan.p1, pattern1, committed, final=plan.kind in ("stop", "goal")):
            self._decide_log(plan.kind, plan.reason, plan.p1, plan.p2, pattern1, plan)

    def _commit(self, x1: float, pattern1: Pattern, committed: tuple[float, Pattern] | None, final: bool) -> bool:
        """Fix the next foothold, its pattern and the exchange (eqs 4-6); False if the walk ended."""
        sp, p = self._support, self.params
        z1 = self.map.height_at(x1)
        if z1 is None:  # a planner chose unsensed ground: the robot expects level ground, the landing tells
            z1 = sp.z
        xb1, vb1 = lipm.pattern_parameters(pattern1, p.v_bar, p.x_turn)
        try:
            ex = lipm.support_exchange(sp.orbit.x_bar, sp.orbit.v_bar, xb1, vb1, x1 - sp.x, p.t_c)
        except ExchangeError as err:
            self._finish("fell", f"impossible support exchange to x={x1:.3f} m: {err}")
            return False
        t_ex = sp.orbit.t_bar + ex.tau
        turn_x = sp.x + sp.orbit.x_bar
        sp.line_out = ConstraintLine((turn_x, sp.line_in.height(turn_x)), (x1, z1 + p.y_c))
        sp.next = _Next(x1, z1, pattern1, ex, t_ex, committed, final)
        sp.swing = self._land((x1, z1), t_ex - self._t_ds / 2, p.swing_clearance)
        return True

    def _rest(self, reason: str) -> None:
        """Hold the CoM at the turning point and put the swing foot down beside the support foot."""
        sp, p = self._support, self.params
        sp.rest_until = self.t + p.rest_swing_time
        sp.swing = self._land((sp.x, sp.z), sp.rest_until, 0.5 * p.swing_clearance)
        self.reason = reason

    def _finish_at_rest(self) -> None:
        sp = self._support
        if sp.x >= self.terrain.goal:
            self._finish("goal", f"foothold {sp.index} reached the goal at x={sp.x:.3f} m; robot at rest")
        else:
            self._finish("stopped", f"{self.reason}; robot at rest at x={sp.x:.3f} m")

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
        new = _Support(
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

    # ------------------------------------------------------------ the swing (§4(c), swing.py)
    def _ground(self, a: float, b: float) -> Ground:
        """The sensed profile (and the tread known at the start) near [a, b] [m], as the swing's obstacle map."""
        profile = self.map.profile
        if len(profile) > len(self._sensed[0]) - self._known_points:
            new = profile[len(self._sensed[0]) - self._known_points :]
            self._sensed = (
                np.concatenate([self._sensed[0], [s.x for s in new]]),
                np.concatenate([self._sensed[1], [s.z for s in new]]),
            )
        xs, zs = self._sensed
        near = (xs >= min(a, b) - _GROUND_WINDOW) & (xs <= max(a, b) + _GROUND_WINDOW)
        order = np.argsort(xs[near], kind="stable")
        return Ground(xs[near][order], zs[near][order], self.model.d)

    def _land(self, end: Point, t1: float, clearance: float) -> SwingPath:
        """The latter half of the swing: from the sole's state now to rest on ``end`` at t1 [s]."""
        swing, t = self._support.swing, self.t
        start = ((self._swing_rest[0], 0.0, 0.0), (self._swing_rest[1], 0.0, 0.0)) if swing is None else swing.state(t)
        x0 = start[0][0]
        ground = self._ground(x0, end[0])
        top = max(ground.top(min(x0, end[0]) - ground.d, max(x0, end[0]) + ground.d), end[1])
        reach = self._reach(self._support)
        return land_path(start, end, t, t1, ground, top, self.params.swing_margin, clearance, reach)

    def _lift(self, old: _Support, new: _Support) -> SwingPath:
        """The first half of the new swing: from the old foothold over R, clearing the sensed ground on to where
        the next foothold may be (s_max on) if the leg can, else the ground between (the second half, planned at
        mid-stance, rises further if the ground on to the next foothold needs it)."""
        p = self.params
        far = new.x + (p.s_max if new.x >= old.x else -p.s_max)
        ground = self._ground(old.x, far)
        t0, reach, start = new.t_start + self._t_ds / 2, self._reach(new), (old.x, old.z)
        floor = max(old.z, new.z)
        for a, b, strict in ((old.x, far, True), (old.x, new.x, False)):
            top = max(ground.top(min(a, b) - ground.d, max(a, b) + ground.d), floor)
            path = lift_path(start, new.x, t0, new.orbit.t_bar, ground, top, p.swing_margin, p.swing_clearance, reach,
                             strict=strict)  # fmt: skip
            if path is not None:
                return path
        raise AssertionError("a lift path that is not strict is always returned")

    def _reach(self, sp: _Support) -> Reach:
        """The leg's reach along the hip's planned motion in support phase ``sp`` (eq 3 and the lines)."""
        orbit, blend, line_out = sp.orbit, self.params.line_blend, sp.line_out if sp.planned else None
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
            tilt = self.params.pitch_error
            cases = [(a, dx) for a in sorted({tilt, -tilt}) for dx in (-_REACH_SLACK, _REACH_SLACK)]
            support = np.tile((sp.x, sp.z_true), (n * len(cases), 1))
            many = np.tile(soles, (len(cases), 1))
            left, right = (many, support) if sp.foot == "right" else (support, many)
            shifted = np.concatenate([hips + np.array((dx, 0.0)) for _, dx in cases])
            pitch = np.repeat([a for a, _ in cases], n)
            return self.model.configurations(shifted, pitch, left, right)[1] == len(pitch)  # one numpy pass

        r_min, r_max = self.model.reach
        return Reach(hip, r_min + _REACH_SLACK, r_max - _REACH_SLACK, self.model.ankle_height, joints)

    # ------------------------------------------------------------ bookkeeping
    def _decide_log(
        self,
        kind: str,
        reason: str,
        p1: float | None,
        p2: float | None,
        pattern: Pattern | None,
        plan: Plan | None = None,
    ) -> None:
        self.log.decisions.append(
            Decision(
                t=self.t,
                phase=self._support.index,
                kind=kind,
                reason=reason,
                p1=p1,
                p2=p2,
                next_pattern=pattern.value if pattern else None,
                s1=plan.s1 if plan is not None else (),
                s2=plan.s2 if plan is not None else (),
            )
        )

    def _close_phase(self, sp: _Support, t_end: float | None) -> None:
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
