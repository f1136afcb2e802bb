"""The support exchange (Fig 4, eqs 4-6) and the reference each support phase gives the plant.

``Exchanges`` is a part of ``walk.Walker`` (a mixin): at the exchange the event loop calls ``_exchange``:
the landing is checked on the true ground (``referee.py``), the new phase's eq (3) orbit goes through
the exchange state of eqs (4)-(5), the closed phase goes into the log, the swing leg lifts off
(``swing_legs.py``) and the plant re-bases on the new foothold. ``_make_motion`` turns the current
phase (``support.py``) into the plant's ``Motion`` (plant.py); ``_close_phase`` logs a phase.
"""

from __future__ import annotations

import math

from . import lipm
from .log import Foothold, Phase, Point, WalkLog
from .params import WalkParams
from .plant import Motion, Plant
from .records import maker
from .referee import landing_problem
from .robot import MeltranModel
from .support import Support
from .swing_legs import SwingLegs
from .terrain import Terrain

_new_motion = maker(Motion)  # Motion(...) without the frozen __init__ (records.py)
_new_phase = maker(Phase)  # Phase(...) without the frozen __init__ (records.py)
_new_support = maker(Support)  # Support(...) without the frozen __init__ (records.py)
_new_foothold = maker(Foothold)  # Foothold(...) without the frozen __init__ (records.py)


class Exchanges(SwingLegs):
    """The support exchange and each phase's reference for the plant (see the module docstring)."""

    params: WalkParams
    model: MeltranModel
    terrain: Terrain
    plant: Plant
    log: WalkLog
    t: float  # [s]
    _support: Support
    _motion: Motion
    _swing_rest: Point  # [m]
    _t_ds: float  # [s]

    def _finish(self, outcome: str, reason: str) -> None:
        raise NotImplementedError  # the event loop's (walk.Walker)

    def _make_motion(self) -> Motion:
        """The current support phase as the plant's reference (plant.py)."""
        sp, t_ds = self._support, self._t_ds
        window = None
        if t_ds > 0 and sp.next is not None:
            window = (sp.next.t_ex - t_ds / 2, sp.next.t_ex + t_ds / 2)
        return _new_motion(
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
        new = _new_support(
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
            line_out=None,
            next=None,
            planned=False,
            rest_until=None,
            swing=None,
            t_plan=0.0,
        )
        new.swing = self._lift(old, new)
        new.r = (new.x, new.swing.apex)
        self._support = new
        self._motion = self._make_motion()
        self.plant.exchange(self._motion)
        foothold = _new_foothold(index=new.index, x=new.x, z=new.z, t=self.t, pattern=new.pattern.value, foot=new.foot)
        self.log.footholds.append(foothold)
        self.log.exchanges.append(self.t)

    def _close_phase(self, sp: Support, t_end: float | None) -> None:
        nxt = sp.next
        self.log.phases.append(
            _new_phase(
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

    def _double_support_time(self) -> float:
        """Length [s] of the double support: a share of the nominal step period at s_d (§7)."""
        p = self.params
        if not p.double_support:
            return 0.0
        step_period = 2.0 * p.t_c * math.asinh(p.s_d / 2.0 / (p.t_c * p.v_bar))
        return p.double_support_fraction * step_period
