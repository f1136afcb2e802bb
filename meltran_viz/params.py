"""Walk parameters: one frozen dataclass with units, Table 2 defaults (§6.2).

Lengths of the robot itself (foot half-length d, sensor offset S_x, S_y, links,
masses) live only in the URDF; ``d`` here is the eq (12) half-width, ``None``
meaning "take it from the robot model".
"""

from __future__ import annotations

import dataclasses
import difflib
import math
from dataclasses import dataclass
from decimal import ROUND_CEILING, ROUND_FLOOR, Decimal
from typing import Any

from .errors import ParameterError, safe_text

GRAVITY = 9.81  # [m/s^2]
PLANT_NAMES = ("point_mass", "multibody")  # the bodies a walk can simulate (plant.py's make_plant)
MAX_BRIDGE_GAP = 0.022  # [m] widest bridge_gap: the referee's 2.5 cm crack, less the 2 mm beam and 1 mm
MAX_LANDING_MARGIN = 0.03  # [m] largest landing_margin (wider, most treads of HC terrain would vanish from M)


# (low, high, low open, high open, unit): the physical range of each parameter. Combinations
# (s_min < s_max, d < s_min/2, v_bar below eq (4)'s limit, ...) are checked after these.
RANGES: dict[str, tuple[float, float, bool, bool, str]] = {
    "s_max": (0.0, 0.40, True, False, "[m]"),
    "s_min": (0.0, 0.40, True, False, "[m]"),
    "s_d": (0.0, 0.40, True, False, "[m]"),
    "s_step": (0.0, 0.40, True, False, "[m]"),
    "d": (0.0, 0.20, True, False, "[m]"),
    "landing_margin": (0.0, MAX_LANDING_MARGIN, False, False, "[m]"),
    "bridge_gap": (0.0, MAX_BRIDGE_GAP, False, False, "[m]"),
    "step_threshold": (0.0, 0.05, True, False, "[m]"),
    "max_step_height": (0.0, 0.10, True, False, "[m]"),
    "y_c": (0.0, 1.0, True, False, "[m]"),
    "v_bar": (0.0, 2.0, True, False, "[m/s]"),
    "x_turn": (0.001, 0.20, False, False, "[m]"),
    "k_p": (0.0, 1e5, False, False, "[N m/m]"),
    "k_d": (0.0, 1e4, False, False, "[N m s/m]"),
    "k_i": (0.0, 1e6, False, False, "[N m/(m s)]"),
    "dt_control": (1e-4, 0.005, False, False, "[s]"),
    "dt_sense": (1e-4, 0.02, False, False, "[s] (samples about 1 cm apart at most)"),
    "swing_clearance": (0.0, 0.10, True, False, "[m]"),
    "rest_swing_time": (0.0, 5.0, True, False, "[s]"),
    "double_support_fraction": (0.0, 0.5, True, True, "[-]"),
    "sensor_noise": (0.0, 0.01, False, False, "[m]"),
    "sensor_dropout": (0.0, 1.0, False, True, "[-]"),
    "pitch_error": (0.0, math.radians(5), False, False, "[rad] (5 deg at most)"),
    "pitch_period": (0.1, 60.0, False, False, "[s]"),
    "mass_error": (-0.5, 1.0, True, True, "[-]"),
    "y_c_error": (-0.3, 0.3, True, True, "[-]"),
    "push_time": (-600.0, 600.0, False, False, "[s] (negative: no push)"),
    "push_impulse": (0.0, 20.0, False, False, "[N s]"),
    "max_stepping_cycles": (1, 100, False, False, "[-]"),
    "max_time": (0.0, 600.0, True, False, "[s] of simulated time"),
    "mu": (0.0, 5.0, False, False, "[-]"),
    "planner_time_limit": (0.0, 60.0, True, False, "[s]"),
    "swing_margin": (0.0, 0.10, False, False, "[m] (at most swing_clearance)"),
    "line_blend": (0.0, 0.2, False, False, "[s]"),
}


def _num(value: object) -> str:
    """A number as a message shows it (short), anything else as safe text."""
    if isinstance(value, float):
        return f"{value:.6g}"
    return safe_text(value, 40)


def bound_text(x: float, upper: bool) -> str:
    """``x`` in at most 6 significant digits, rounded into the range it bounds (down for an upper bound): a
    value typed as shown is allowed. (radians(5) = 0.08726646... showed as 0.0872665, which was refused.)"""
    text = f"{x:g}"
    if float(text) == x:
        return text
    d = Decimal(x)
    step = Decimal(1).scaleb(d.adjusted() - 5)
    return f"{float(d.quantize(step, rounding=ROUND_FLOOR if upper else ROUND_CEILING)):g}"


def span_text(lo: float, hi: float, lo_open: bool, hi_open: bool) -> str:
    """An interval as messages and the README's table show it: ``[0, 0.0872664]``, ``(0, 0.4]``."""
    return f"{'(' if lo_open else '['}{bound_text(lo, False)}, {bound_text(hi, True)}{')' if hi_open else ']'}"


def _span(name: str, lo: float, hi: float) -> str:
    _, _, lo_open, hi_open, _ = RANGES[name]
    return span_text(lo, hi, lo_open, hi_open)


def _within(name: str, value: float, lo: float, hi: float) -> bool:
    _, _, lo_open, hi_open, _ = RANGES[name]
    above = value > lo if lo_open else value >= lo
    below = value < hi if hi_open else value <= hi
    return above and below


def _checked(name: str, value: object, default: object, kind: object) -> object:
    """``value`` of the field ``name`` in the type of its default (ints become floats), or a ParameterError."""
    if isinstance(default, bool) or isinstance(value, bool):
        if not isinstance(value, bool) or not isinstance(default, bool):
            raise ParameterError(name, f"must be {'true or false' if isinstance(default, bool) else 'a number'}")
        return value
    if isinstance(default, int):
        if isinstance(value, float) and math.isfinite(value) and value.is_integer():
            return int(value)
        if not isinstance(value, int):
            raise ParameterError(name, f"must be a whole number, got {_num(value)}")
        return value
    if isinstance(default, float) or (value is not None and "float" in str(kind)):
        if not isinstance(value, int | float):
            raise ParameterError(name, f"must be a number, got {safe_text(type(value).__name__)}")
        try:
            number = float(value)
        except OverflowError:
            raise ParameterError(name, "must be a finite number, got an integer too large for a float") from None
        if not math.isfinite(number):
            raise ParameterError(name, f"must be a finite number, got {number}")
        return number
    if isinstance(default, str) and not isinstance(value, str):
        raise ParameterError(name, f"must be text, got {safe_text(type(value).__name__)}")
    return value


@dataclass(frozen=True)
class WalkParams:
    """Every tunable of one walk. Units in brackets; SI throughout."""

    # Table 2: step-length control (§6.2).
    s_max: float = 0.16  # [m] maximum step length
    s_min: float = 0.10  # [m] minimum step length
    s_d: float = 0.12  # [m] default step length
    s_step: float = 0.02  # [m] stepping-gait pitch
    # Landing-area map (§5.2).
    d: float | None = None  # [m] eq (12) half-width; None = half foot length from the URDF
    landing_margin: float = 0.01  # [m] sensing tolerance kept on top of d from every sensed edge and end of M
    bridge_gap: float = 0.022  # [m] a hole in the echoes (lost readings) up to this wide is ground the sole spans
    step_threshold: float = 0.002  # [m] |dy| of eq (11) above which a step is detected (finds steps > 2x this)
    max_step_height: float = 0.05  # [m] largest height difference between consecutive footholds the legs allow
    # LIPM (§4).
    y_c: float = 0.25  # [m] height of the constraint line above the footholds
    v_bar: float = 0.30  # [m/s] mid-stance speed of pattern II (and -v_bar for IV)
    x_turn: float = 0.02  # [m] |x_bar| of patterns I and III (turning point offset)
    # Ankle-torque PID, eq (2).
    k_p: float = 840.0  # [N m / m]
    k_d: float = 53.0  # [N m s / m]
    k_i: float = 4000.0  # [N m / (m s)]
    # Timing.
    dt_control: float = 0.001  # [s] servo cycle (§3)
    dt_sense: float = 0.01  # [s] sensor sampling period (§5.1)
    # Swing leg.
    swing_clearance: float = 0.03  # [m] height of R above the highest of the three footholds
    rest_swing_time: float = 0.30  # [s] time to bring the swing foot beside the support foot at rest
    swing_margin: float = 0.015  # [m] the swing sole moves horizontally only this far above the highest sensed ground
    line_blend: float = 0.10  # [s] blend of the constraint lines' corner at mid-stance (0: a sharp corner)
    # Exchange.
    plant: str = "point_mass"  # "point_mass" (§4 model) or "multibody"
    double_support: bool = False  # exchange legs through a short double support (§7)
    double_support_fraction: float = 0.15  # [-] share of a step spent on both feet
    # Sensor (§5.1).
    sensor_noise: float = 0.0  # [m] standard deviation of range noise
    sensor_dropout: float = 0.0  # [-] probability that a reading returns no echo
    # Body pitch and eqs (7)-(8).
    pitch_error: float = 0.0  # [rad] amplitude of the body-pitch deflection (about 1 deg in §5.1)
    pitch_period: float = 1.3  # [s] period of the body-pitch deflection
    pitch_correction: bool = True  # apply the theta_body terms of eqs (7)-(8)
    # Model errors of the plant, eq (1).
    mass_error: float = 0.0  # [-] relative error of the true mass (0.10 = +10 %)
    y_c_error: float = 0.0  # [-] relative error of the true pendulum height
    push_time: float = -1.0  # [s] time of a horizontal push (negative: none)
    push_impulse: float = 0.0  # [N s] horizontal impulse of the push
    # Walk ending.
    max_stepping_cycles: int = 2  # [-] stepping gaits in a row that gain no ground before stopping
    max_time: float = 120.0  # [s] simulated time limit (outcome "timeout")
    # Contact (multibody plant).
    mu: float = 0.8  # [-] friction coefficient sole-ground (rubber sheet on plywood)
    # Foothold planner (docs/formats.md §6): a built-in's name ("paper", "longest_step") or "MODULE:NAME".
    planner: str = "paper"
    planner_time_limit: float = 0.5  # [s] CPU time one planner call may take (10 times it of waiting)

    def __post_init__(self) -> None:
        """Refuse any value outside its physical range, naming that parameter; then the combinations."""
        for f in dataclasses.fields(self):
            object.__setattr__(self, f.name, _checked(f.name, getattr(self, f.name), f.default, f.type))
        for name, (lo, hi, _, _, unit) in RANGES.items():
            value = getattr(self, name)
            if value is not None and not _within(name, value, lo, hi):
                raise ParameterError(name, f"must be in {_span(name, lo, hi)} {unit}, got {_num(value)}")
        self._check_combinations()

    def _check_combinations(self) -> None:
        """Ranges that depend on other parameters (Table 2's order, eq (4)'s exchange point)."""
        if self.s_min >= self.s_max:
            raise ParameterError("s_min", f"must be < s_max = {_num(self.s_max)} [m], got {_num(self.s_min)}")
        if not self.s_min <= self.s_d <= self.s_max:
            raise ParameterError("s_d", f"must lie in [s_min, s_max] = [{self.s_min}, {self.s_max}] [m]")
        if self.s_step >= self.s_min:
            raise ParameterError("s_step", f"must be < s_min = {self.s_min} [m], got {_num(self.s_step)}")
        if self.d is not None and not self.d < self.s_min / 2:
            raise ParameterError("d", f"must be in (0, s_min/2) = (0, {self.s_min / 2}) [m], got {_num(self.d)}")
        if self.x_turn >= self.s_min / 2:
            raise ParameterError("x_turn", f"must be < s_min/2 = {self.s_min / 2} [m], got {_num(self.x_turn)}")
        if not self.dt_control <= self.dt_sense:
            raise ParameterError("dt_sense", f"must be >= dt_control = {self.dt_control} [s]")
        ratio = self.dt_sense / self.dt_control
        if abs(ratio - round(ratio)) > 1e-6:
            raise ParameterError("dt_sense", f"must be a whole multiple of dt_control = {self.dt_control} s")
        if self.swing_margin > self.swing_clearance:
            raise ParameterError(
                "swing_margin", f"must be at most swing_clearance = {self.swing_clearance} m, got {self.swing_margin}"
            )
        v_limit = self.omega * math.sqrt(self.s_min**2 - self.x_turn**2)
        if self.v_bar >= v_limit:
            raise ParameterError(
                "v_bar",
                f"must be < {v_limit:.3f} m/s for s_min = {self.s_min} m: faster, the exchange point of eq (4)"
                " falls outside the step",
            )
        if self.plant not in PLANT_NAMES:
            names = ", ".join(PLANT_NAMES)
            raise ParameterError("plant", f"must be one of {names}, got {safe_text(self.plant, 40)!r}")
        if not isinstance(self.planner, str) or not self.planner.strip():
            raise ParameterError(
                "planner", f"must be a built-in's name or MODULE:NAME, got {safe_text(self.planner, 60)!r}"
            )

    @property
    def omega(self) -> float:
        """Natural frequency sqrt(g / y_c) of eq (3), in [1/s]."""
        return math.sqrt(GRAVITY / self.y_c)

    @property
    def t_c(self) -> float:
        """Time constant T_c = sqrt(y_c / g) of eq (6), in [s]."""
        return math.sqrt(self.y_c / GRAVITY)

    def replace(self, **changes: Any) -> WalkParams:
        """A copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)

    def with_text(self, name: str, text: str) -> WalkParams:
        """A copy with one field set from text, as ``--set NAME=VALUE`` gives it."""
        return self.replace(**{name: parse_value(name, text)})

    def to_json(self) -> dict[str, Any]:
        """Every field by name, as the result's ``params``."""
        return dataclasses.asdict(self)


_FIELDS = {f.name: f for f in dataclasses.fields(WalkParams)}


def field_names() -> list[str]:
    """The names ``--set`` accepts, in declaration order."""
    return list(_FIELDS)


def parse_value(name: str, text: str) -> Any:
    """Parse the text of one parameter value by the type of the field ``name``."""
    if name not in _FIELDS:
        near = difflib.get_close_matches(name, list(_FIELDS), n=3)
        hint = f"did you mean {', '.join(near)}?" if near else "see --help or WalkParams for the names"
        raise ParameterError(name, f"unknown parameter; {hint}")
    default = _FIELDS[name].default
    if not isinstance(text, str):
        raise ParameterError(name, f"expected text, got {safe_text(type(text).__name__)}")
    text = text.strip()
    shown = f"'{safe_text(text, 40)}'"
    if isinstance(default, bool):
        if text.lower() in ("1", "true", "yes", "on"):
            return True
        if text.lower() in ("0", "false", "no", "off"):
            return False
        raise ParameterError(name, f"expected true or false, got {shown}")
    if isinstance(default, str):
        return text
    if isinstance(default, int):
        try:
            return int(text) if len(text) <= 40 else int("x")
        except ValueError:
            raise ParameterError(name, f"expected a whole number, got {shown}") from None
    if name == "d" and text.lower() in ("none", "model", ""):
        return None
    try:
        value = float(text) if len(text) <= 400 else float("x")
    except ValueError:
        raise ParameterError(name, f"expected a number, got {shown}") from None
    if not math.isfinite(value):
        raise ParameterError(name, f"must be a finite number, got {shown}")
    return value


__all__ = ["GRAVITY", "PLANT_NAMES", "WalkParams", "field_names", "parse_value"]
