"""The walker's decisions (§6): at mid-stance the planner's next footholds through the landing-area map
(§6.3, checked by the referee, a refused plan becoming the safe stop of §6.1), the pattern of Fig 10, the
support exchange of eqs (4)-(6), the stepping gait's committed P2, the rest, and the log of each decision.

``Decisions`` is a part of ``walk.Walker`` (a mixin): the event loop calls ``_plan`` at mid-stance; it
fixes the next support phase (``Support.next``) and the swing's landing half.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from . import lipm
from .controller import ConstraintLine
from .errors import ExchangeError, PlannerError
from .intervals import IntervalSet
from .lipm import Pattern
from .log import Decision, WalkLog
from .planning import Plan, Planner, View, as_floats, call_planner, exchange, referee, safe_stop
from .records import maker
from .support import Next, Support
from .swing_legs import SwingLegs
from .terrain import Terrain

_new_view = maker(View)  # View(...) without the frozen __init__ (records.py)
_new_decision = maker(Decision)  # Decision(...) without the frozen __init__ (records.py)
_new_line = maker(ConstraintLine, positional=True)  # ConstraintLine(a, b) without the frozen __init__
_new_next = maker(Next, positional=True)  # Next(...) without the dataclass __init__ (records.py)


class Decisions(SwingLegs):
    """Planning at mid-stance and what follows from it (see the module docstring)."""

    terrain: Terrain
    log: WalkLog
    reason: str
    error: PlannerError | None
    stepping_uses: int
    _planner: Planner
    _stop_note: str | None
    _stepping_in_row: int
    _stepping_best: float  # [m]

    def _finish(self, outcome: str, reason: str) -> None:
        raise NotImplementedError  # the event loop's (walk.Walker)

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
        decided = self._decide(sp)
        if decided is None:
            return
        plan, view = decided
        if plan.kind == "rest" and not sp.pattern.turns and "no foothold one step ahead" in plan.reason:
            plan = self._last_resort(sp, plan)
        self._apply(plan, view.height_at)

    def _last_resort(self, sp: Support, plan: Plan) -> Plan:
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

    def _view(self, sp: Support) -> View:
        """What the robot knows now (planning.View): the maps, never the true terrain."""
        scanned_set = self.map.scanned()
        scanned = scanned_set.intervals
        landing = self.map.landing_area_map()

        heights: dict[float, float | None] = {}  # the planner and the referee ask for the same footholds

        def height_at(x: float) -> float | None:  # nothing scanned after this instant, even if asked later
            if x not in heights:
                heights[x] = self.map.height_at(x) if scanned_set.contains(x) else None
            return heights[x]

        return _new_view(
            x=sp.x,
            z=sp.z,
            pattern=sp.pattern.value,
            landing=landing.intervals,
            height_at=height_at,
            params=self.params,
            goal=self.terrain.goal,
            turning=sp.pattern.turns,
            stepping_in_row=self._stepping_in_row,
            frontier=scanned[-1][1] if scanned else sp.x,
            inhibited=self.map.inhibited().intervals,
            t=self.t,
            index=sp.index,
            landing_map=landing,
        )

    def _decide(self, sp: Support) -> tuple[Plan, View] | None:
        """The planner's plan, checked by the referee (a refused plan becomes the safe stop of §6.1), and the
        view it was made from.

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
            return as_floats(plan), view
        why = f"planner '{name}' made an impossible plan ({plan.kind}): {problem}"
        stop = safe_stop(view, why)
        if stop is None or referee(stop, view, (sp.orbit.x_bar, sp.orbit.v_bar)):
            self._decide_log("fall", why, plan.p1, plan.p2, None)
            self._finish("fell", f"{why}; no safe stop was left")
            return None
        self._stop_note = stop.reason
        return stop, view

    def _apply(self, plan: Plan, height_at: Callable[[float], float | None]) -> None:
        """Carry out ``plan``; ``height_at`` [m] at x [m]: the sensed heights at this instant (the view's,
        which the planner and the referee asked already)."""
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
        if self._commit(plan.p1, pattern1, committed, plan.kind in ("stop", "goal"), height_at):
            self._decide_log(plan.kind, plan.reason, plan.p1, plan.p2, pattern1, plan)

    def _commit(
        self,
        x1: float,
        pattern1: Pattern,
        committed: tuple[float, Pattern] | None,
        final: bool,
        height_at: Callable[[float], float | None] | None = None,
    ) -> bool:
        """Fix the next foothold, its pattern and the exchange (eqs 4-6); False if the walk ended. ``height_at``:
        the sensed heights [m] now (the map's by default)."""
        sp, p = self._support, self.params
        z1 = (height_at or self.map.height_at)(x1)
        if z1 is None:  # a planner chose unsensed ground: the robot expects level ground, the landing tells
            z1 = sp.z
        xb1, vb1 = lipm.pattern_parameters(pattern1, p.v_bar, p.x_turn)
        try:
            ex = exchange(sp.orbit.x_bar, sp.orbit.v_bar, xb1, vb1, x1 - sp.x, p.t_c)
        except ExchangeError as err:
            self._finish("fell", f"impossible support exchange to x={x1:.3f} m: {err}")
            return False
        t_ex = sp.orbit.t_bar + ex.tau
        turn_x = sp.x + sp.orbit.x_bar
        sp.line_out = _new_line((turn_x, sp.line_in.height(turn_x)), (x1, z1 + p.y_c))
        sp.next = _new_next(x1, z1, pattern1, ex, t_ex, committed, final)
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
            _new_decision(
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
