"""One walk of Meltran II: sense every 10 ms, plan at mid-stance, control every 1 ms.

``Walker`` is steppable (the browser plays it back and edits the ground while
it walks); ``simulate`` runs a whole walk and returns a ``WalkResult``
(CONTRACTS.md §3). The robot knows only what its sensor saw: the true terrain
is read by the sensor and by the plant (where a foot really lands), never by
the maps or the planner.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import time
from dataclasses import dataclass

import numpy as np

from . import lipm
from .controller import AnklePID, ConstraintLine, Plant, SwingPath
from .errors import ExchangeError, ParameterError, UnreachableError
from .ground_map import GroundMap, absolute_point, detection_point
from .intervals import IntervalSet
from .lipm import Orbit, Pattern
from .log import Decision, Foothold, Frame, MapSnapshot, Phase, Point, WalkLog
from .params import WalkParams
from .planner import Plan, Selection, decide
from .result import WalkResult
from .robot import MeltranModel
from .sensor import SensorParams, UltrasonicSensor
from .terrain import Terrain

_FALL_TRACKING = 0.05  # [m] the CoM is lost when it leaves its reference by more than this
_LANDING_HEIGHT_TOLERANCE = 0.005  # [m] a foot finding the ground this far from where it expected it stumbles
_LANDING_OVERHANG = 0.005  # [m] a sole may overhang an edge by this much (the sensing tolerance) and still stand
_LANDING_STEP = 0.005  # [m] a sole rests across a step lower than this (eq 11 may not see it)
_LANDING_GAP = 0.01  # [m] and bridges a crack narrower than this (the map's max_gap)
_SNAPSHOT_RESOLUTION = 0.002  # [m] the log keeps a new M when an end moved farther than this
_HEIGHT_SLACK = 0.002  # [m] sensed step heights may exceed max_step_height by this (sensing error)


@functools.lru_cache(maxsize=1)
def default_model() -> MeltranModel:
    """The Meltran II model from the packaged URDF (loaded once per process)."""
    return MeltranModel()


def check_terrain(
    terrain: Terrain, params: WalkParams | None = None, model: MeltranModel | None = None, source: str = ""
) -> float:
    """Refuse a terrain the robot cannot start on (CONTRACTS.md §1); return the known reach [m].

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


class Walker:
    """The whole walk of one robot on one terrain, advanced a servo cycle at a time."""

    def __init__(
        self,
        terrain: Terrain,
        params: WalkParams | None = None,
        seed: int = 0,
        model: MeltranModel | None = None,
    ) -> None:
        params = params or WalkParams()
        if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
            raise ParameterError("seed", f"must be a whole number >= 0, got {seed!r}")
        self.model = model or default_model()
        d = params.d if params.d is not None else self.model.d
        self.params = params.replace(d=d)
        reach = check_terrain(terrain, self.params, self.model)
        self.terrain = terrain
        self.seed = seed
        p = self.params
        self.t = 0.0
        self._k = 0
        self._sense_every = max(1, round(p.dt_sense / p.dt_control))
        self.done = False
        self.outcome: str | None = None
        self.reason = ""
        self.log = WalkLog()
        self.stepping_uses = 0
        self.max_tracking_error = 0.0  # [m] largest |x_ref - x| so far
        self._stepping_in_row = 0  # stepping gaits in a row that gained no ground
        self._stepping_best = -math.inf  # [m] farthest P2 of the stepping gaits in a row
        rng = np.random.default_rng(seed)
        self._pitch_phase = float(rng.uniform(0.0, 2.0 * math.pi))
        self.sensor = UltrasonicSensor(
            terrain,
            SensorParams(noise=p.sensor_noise, dropout=p.sensor_dropout, period=p.dt_sense),
            seed=seed,
        )
        z0 = terrain.height_at(terrain.start)
        assert z0 is not None  # check_start guarantees ground under the start
        self.map = GroundMap(d, p.step_threshold, known=(terrain.start - d, terrain.start + reach, z0))
        self.log.profile = self.map.profile  # the append-only profile map, shared
        self._map_version = -1
        self.pid = AnklePID(p.k_p, p.k_d, p.k_i, p.dt_control, mass=self.model.mass, d=self.model.d)
        self.plant = Plant(self.model.mass * (1.0 + p.mass_error), p.y_c * (1.0 + p.y_c_error), p.dt_control)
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
        self._swing_tip: Point = (x0, z0)
        self.x_rel = p.x_turn  # [m] CoM relative to the support foothold
        self.v = 0.0  # [m/s]
        self._x_ref, self._v_ref, self._u1 = p.x_turn, 0.0, 0.0
        self._q_prev: np.ndarray | None = None
        self._dq_prev: np.ndarray | None = None
        self._pushed = False
        self.log.footholds.append(Foothold(0, x0, z0, 0.0, "I", "right"))
        self.log.exchanges.append(0.0)
        self._plan()
        self._sense_and_record()

    # ------------------------------------------------------------------ public
    def advance(self, until: float) -> None:
        """Simulate up to time ``until`` [s], or until the walk ends."""
        while not self.done and self.t < until - 1e-9:
            self._tick()

    def run(self) -> None:
        """Simulate to the end of the walk (goal, stopped, fell or timeout)."""
        self.advance(math.inf)

    def advance_to_exchange(self, limit: float = 30.0) -> None:
        """Simulate until the next support exchange (or the end, or ``limit`` [s] more)."""
        count, t_end = len(self.log.exchanges), self.t + limit
        while not self.done and len(self.log.exchanges) == count and self.t < t_end:
            self._tick()

    def set_terrain(self, terrain: Terrain) -> None:
        """The true ground changes from now on; the robot knows only what it senses next."""
        self.terrain = terrain
        self.sensor.terrain = terrain

    def result(self, wall_time: float = 0.0) -> WalkResult:
        """The walk so far as a ``WalkResult`` (CONTRACTS.md §3)."""
        return WalkResult(
            terrain=self.terrain.name,
            outcome=self.outcome or "timeout",
            reason=self.reason or "walk not finished",
            params=self.params,
            log=self.log,
            stepping_gait_uses=self.stepping_uses,
            landing_area_map=self.map.landing_area_map().intervals,
            inhibited=self.map.inhibited().intervals,
            sim_time=self.t,
            wall_time=wall_time,
            max_tracking_error=self.max_tracking_error,
        )

    # ------------------------------------------------------------- the servo
    def _tick(self) -> None:
        p, sp = self.params, self._support
        if sp.rest_until is not None and self.t >= sp.orbit.t_bar:
            x_ref, v_ref = sp.orbit.x_bar, 0.0
        else:
            x_ref, v_ref = sp.orbit.state(self.t)
        u1 = self.pid.torque(x_ref, v_ref, self.x_rel, self.v)  # eq (2)
        self.x_rel, self.v = self.plant.step(self.x_rel, self.v, u1)  # eq (1)
        self._k += 1
        self.t = self._k * p.dt_control
        if not self._pushed and p.push_time >= 0.0 and self.t >= p.push_time:
            self._pushed = True
            self.v += p.push_impulse / self.plant.mass
        self._x_ref, self._v_ref, self._u1 = x_ref, v_ref, u1
        error = abs(x_ref - self.x_rel)
        self.max_tracking_error = max(self.max_tracking_error, error)
        if error > _FALL_TRACKING:
            self._finish("fell", f"the centre of mass left its reference by {error * 100:.1f} cm")
        elif not sp.planned and self.t >= sp.orbit.t_bar - 1e-9:
            self._plan()
        elif sp.next is not None and self.t >= sp.next.t_ex - 1e-9:
            self._exchange()
        elif sp.rest_until is not None and self.t >= sp.rest_until:
            self._finish_at_rest()
        if not self.done and self.t >= p.max_time:
            self._finish("timeout", f"max_time = {p.max_time:g} s of simulated time reached")
        if self._k % self._sense_every == 0 or self.done:
            self._sense_and_record()

    # -------------------------------------------------------------- planning
    def _plan(self) -> None:
        """At mid-stance (or the turning point): choose the next footholds (§6.3)."""
        sp = self._support
        sp.planned = True
        if sp.committed is not None:
            x2, pattern2 = sp.committed
            if self._commit(x2, pattern2, None, final=False):
                reason = f"stepping gait: back to P2 = {x2:.3f} m, committed with P1"
                self._decide_log("step_back", reason, x2, None, pattern2)
            return
        if sp.final:
            self._rest(f"last foothold at x={sp.x:.3f} m: come to rest")
            return
        self._apply(self._decide(sp))

    def _decide(self, sp: _Support) -> Plan:
        """§6.3 on M, leaving out treads the legs cannot step onto (more than max_step_height up or down)."""
        p = self.params
        m = self.map.landing_area_map()
        left_out = 0
        while True:
            plan = decide(
                sp.x,
                m,
                p,
                goal=self.terrain.goal,
                turning=sp.pattern.turns,
                stepping_in_row=self._stepping_in_row,
                max_stepping=p.max_stepping_cycles,
            )
            steep = self._too_steep(sp.z, plan)
            if steep is None:
                break
            left_out += 1
            m = IntervalSet(i for i in m if not i[0] <= steep <= i[1])
        if left_out:
            note = f" ({left_out} landing area(s) left out: more than {p.max_step_height * 100:.1f} cm up or down)"
            plan = dataclasses.replace(plan, reason=plan.reason + note)
        return plan

    def _too_steep(self, z0: float, plan: Plan) -> float | None:
        """The first planned foothold [m] whose sensed height differs too much from the one before, if any.

        P1 gets twice the sensing slack P2 gets, so that a P2 accepted now is not refused as the next P1
        when more samples have moved its sensed height a little (the same idea as the planner's _EPS).
        """
        z_prev = z0
        for x, slack in ((plan.p1, 2 * _HEIGHT_SLACK), (plan.p2, _HEIGHT_SLACK)):
            if x is None:
                break
            z = self.map.height_at(x)
            if z is None or abs(z - z_prev) > self.params.max_step_height + slack:
                return x
            z_prev = z
        return None

    def _apply(self, plan: Plan) -> None:
        sp = self._support
        sel = plan.selection
        if plan.kind == "rest":
            self._decide_log("rest", plan.reason, None, None, None, sel)
            self._rest(plan.reason)
            return
        if plan.kind == "fall" or plan.p1 is None:
            self._decide_log("fall", plan.reason, None, None, None, sel)
            self._finish("fell", plan.reason)
            return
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
            self._decide_log(plan.kind, plan.reason, plan.p1, plan.p2, pattern1, sel)

    def _commit(self, x1: float, pattern1: Pattern, committed: tuple[float, Pattern] | None, final: bool) -> bool:
        """Fix the next foothold, its pattern and the exchange (eqs 4-6); False if the walk ended."""
        sp, p = self._support, self.params
        z1 = self.map.height_at(x1)
        if z1 is None:
            self._finish("fell", f"no sensed height at the chosen foothold x={x1:.3f} m")
            return False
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
        start = self._tip_now()
        apex = max(start[1], z1 + p.swing_clearance)
        sp.swing = SwingPath(start, (x1, z1), self.t, t_ex - self._t_ds / 2, apex, lift=False)
        return True

    def _rest(self, reason: str) -> None:
        """Hold the CoM at the turning point and put the swing foot down beside the support foot."""
        sp, p = self._support, self.params
        sp.rest_until = self.t + p.rest_swing_time
        target = (sp.x, sp.z)
        tip = self._tip_now()
        apex = max(tip[1], sp.z + 0.5 * p.swing_clearance)
        sp.swing = SwingPath(tip, target, self.t, sp.rest_until, apex, lift=False)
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
        problem = self._landing_problem(nxt.x, nxt.z)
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
        lift_from = (old.x, old.z_true)
        new.swing = SwingPath(lift_from, new.r, nxt.t_ex + self._t_ds / 2, orbit.t_bar, new.r[1], lift=True)
        self.x_rel -= s
        self.pid.reset()
        self._support = new
        self.log.footholds.append(Foothold(new.index, new.x, new.z, self.t, new.pattern.value, new.foot))
        self.log.exchanges.append(self.t)

    def _landing_problem(self, x: float, z_expected: float) -> str:
        """Why a foot put down at x cannot stand there on the true ground ('' if it can).

        The sole is the model's (half length d of the URDF, not the planner's eq 12
        d). It may overhang an edge by the sensing tolerance, rest across a step
        lower than ``_LANDING_STEP`` and bridge a crack narrower than ``_LANDING_GAP``.
        """
        half = self.model.d - _LANDING_OVERHANG
        lo, hi = x - half, x + half
        under = [(max(a, lo), min(b, hi), h) for a, b, h in self.terrain.tread_bounds() if a < hi and b > lo]
        covered = sum(b - a for a, b, h in under if h is not None)
        heights = [h for _, _, h in under if h is not None]
        gaps = [b - a for a, b, h in under if h is None]
        if not heights or covered < (hi - lo) - 2 * _LANDING_GAP or any(g >= _LANDING_GAP for g in gaps):
            return f"the foot landing at x={x:.3f} m found no ground under it (a ditch or the end of the terrain)"
        if max(heights) - min(heights) >= _LANDING_STEP:
            return f"the foot landing at x={x:.3f} m straddles a step edge"
        if abs(max(heights) - z_expected) > _LANDING_HEIGHT_TOLERANCE:
            met = max(heights)
            return f"the foot landing at x={x:.3f} m expected ground at z={z_expected:.3f} m but met z={met:.3f} m"
        return ""

    # ------------------------------------------------------- sensing and log
    def _tip_now(self) -> Point:
        swing = self._support.swing
        return self._swing_tip if swing is None else swing.at(self.t)

    def _hip(self) -> Point:
        sp = self._support
        x = sp.x + self.x_rel
        line = sp.line_out if (sp.planned and sp.line_out is not None) else sp.line_in
        return x, line.height(x)

    def _pitch(self) -> float:
        p = self.params
        if p.pitch_error == 0.0:
            return 0.0
        return p.pitch_error * math.sin(2.0 * math.pi * self.t / p.pitch_period + self._pitch_phase)

    def _sense_and_record(self) -> None:
        """One 10 ms sample: a sensor reading into the maps (eqs 7-12) and a log frame."""
        sp, p = self._support, self.params
        hip, pitch = self._hip(), self._pitch()
        pose = self.model.sensor_pose(hip, pitch)
        y_sens = self.sensor.read(pose)
        hit: Point | None = None
        if y_sens is None:
            self.map.add_no_echo(self.t)
        else:
            theta = pitch if p.pitch_correction else 0.0
            s_x, s_y = self.model.sensor_offset
            rel = detection_point(hip[0] - sp.x, hip[1] - sp.z, y_sens, theta, s_x, s_y)  # eqs (7)-(8)
            x_p, z_p = absolute_point((sp.x, sp.z), rel)  # eqs (9)-(10)
            self.map.add_echo(self.t, x_p, z_p)
            hit = (pose.origin[0] + y_sens * pose.down[0], pose.origin[1] + y_sens * pose.down[1])
        if self.map.version != self._map_version:
            self._map_version = self.map.version
            self._snapshot_map()
        self._record(hip, pitch, pose.origin, hit)

    def _snapshot_map(self) -> None:
        """Log M when it changed visibly: new or lost intervals, new inhibited areas, or ends moved > 2 mm."""
        m = self.map
        landing, inhibited = m.landing_area_map().intervals, m.inhibited().intervals
        last = self.log.maps[-1] if self.log.maps else None
        if last is not None and last.inhibited == inhibited and len(last.landing) == len(landing):
            pairs = zip(last.landing, landing, strict=True)
            moved = max((abs(a - b) for old, new in pairs for a, b in zip(old, new, strict=True)), default=0.0)
            if moved <= _SNAPSHOT_RESOLUTION:
                return
        known = dict(zip((a for a, _ in last.landing), last.heights, strict=True)) if last is not None else {}
        heights = tuple(known[a] if a in known else (m.height_at(0.5 * (a + b)) or 0.0) for a, b in landing)
        self.log.maps.append(MapSnapshot(self.t, landing, inhibited, m.scanned().intervals, heights))

    def _record(self, hip: Point, pitch: float, sensor_origin: Point, hit: Point | None) -> None:
        sp = self._support
        support = (sp.x, sp.z_true)
        if sp.swing is not None:
            self._swing_tip = sp.swing.at(self.t)
        double = self._t_ds > 0 and (
            self.t < sp.t_start + self._t_ds / 2 or (sp.next is not None and self.t >= sp.next.t_ex - self._t_ds / 2)
        )
        left, right = (self._swing_tip, support) if sp.foot == "right" else (support, self._swing_tip)
        try:
            q = self.model.configuration(hip, pitch, left, right)
        except UnreachableError as err:
            if not self.done:
                self._finish("fell", f"leg cannot reach: {err}")
            q = self._q_prev if self._q_prev is not None else self.model.standing(sp.x, sp.z_true)
        tau = self._torques(q, sp.foot)
        self.log.frames.append(
            Frame(
                t=self.t,
                phase=sp.index,
                pattern=sp.pattern.value,
                com=hip,
                com_vx=self.v,
                x_ref=sp.x + self._x_ref,
                vx_ref=self._v_ref,
                u1=self._u1,
                pitch=pitch,
                left=left,
                right=right,
                double_support=double,
                q=tuple(float(a) for a in q),
                tau=tuple(float(a) for a in tau),
                sensor_origin=sensor_origin,
                sensor_hit=hit,
            )
        )

    def _torques(self, q: np.ndarray, support: str) -> np.ndarray:
        """Joint torques by RNEA, with velocities and accelerations by finite differences of q."""
        dt = self.params.dt_sense
        dq = np.zeros(self.model.model.nv) if self._q_prev is None else (q - self._q_prev) / dt
        ddq = np.zeros_like(dq) if self._dq_prev is None else (dq - self._dq_prev) / dt
        self._q_prev, self._dq_prev = q, dq
        return self.model.joint_torques(q, dq, ddq, support)

    # ------------------------------------------------------------ bookkeeping
    def _decide_log(
        self,
        kind: str,
        reason: str,
        p1: float | None,
        p2: float | None,
        pattern: Pattern | None,
        sel: Selection | None = None,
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
                s1=sel.s1.intervals if sel is not None else (),
                s2=sel.s2.intervals if sel is not None else (),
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

    def _double_support_time(self) -> float:
        """Length [s] of the double support: a share of the nominal step period at s_d (§7)."""
        p = self.params
        if not p.double_support:
            return 0.0
        step_period = 2.0 * p.t_c * math.asinh(p.s_d / 2.0 / (p.t_c * p.v_bar))
        return p.double_support_fraction * step_period


def simulate(terrain: Terrain, params: WalkParams | None = None, seed: int = 0) -> WalkResult:
    """Simulate a whole walk headless; ``wall_time`` is the time this call took [s]."""
    start = time.perf_counter()
    walker = Walker(terrain, params, seed)
    walker.run()
    return walker.result(wall_time=time.perf_counter() - start)
