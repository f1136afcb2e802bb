"""Walk parameters: one frozen dataclass with units, Table 2 defaults (§6.2).

Lengths of the robot itself (foot half-length d, sensor offset S_x, S_y, links,
masses) live only in the URDF; ``d`` here is the eq (12) half-width, ``None``
meaning "take it from the robot model".
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

from .errors import ParameterError

GRAVITY = 9.81  # [m/s^2]
PLANT_NAMES = ("point_mass", "multibody")  # the bodies a walk can simulate (plant.py's make_plant)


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
    planner_time_limit: float = 0.5  # [s] wall time one planner call may take

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if isinstance(value, float) and not math.isfinite(value):
                raise ParameterError(f.name, f"must be a finite number, got {value}")
        positive = [
            "s_max",
            "s_min",
            "s_d",
            "s_step",
            "step_threshold",
            "max_step_height",
            "y_c",
            "v_bar",
            "x_turn",
            "dt_control",
            "dt_sense",
            "swing_clearance",
            "rest_swing_time",
            "max_time",
        ]
        for name in positive:
            if getattr(self, name) <= 0:
                raise ParameterError(name, f"must be > 0, got {getattr(self, name)}")
        non_negative = ["k_p", "k_d", "k_i", "sensor_noise", "pitch_error", "push_impulse", "mu"]
        for name in non_negative:
            if getattr(self, name) < 0:
                raise ParameterError(name, f"must be >= 0, got {getattr(self, name)}")
        if self.d is not None and not (0 < self.d < self.s_min / 2):
            raise ParameterError("d", f"must be in (0, s_min/2) = (0, {self.s_min / 2}), got {self.d}")
        if self.s_min >= self.s_max:
            raise ParameterError("s_min", f"must be < s_max = {self.s_max}, got {self.s_min}")
        if not self.s_min <= self.s_d <= self.s_max:
            raise ParameterError("s_d", f"must lie in [s_min, s_max] = [{self.s_min}, {self.s_max}]")
        if self.s_step >= self.s_min:
            raise ParameterError("s_step", f"must be < s_min = {self.s_min}, got {self.s_step}")
        if self.x_turn >= self.s_min / 2:
            raise ParameterError("x_turn", f"must be < s_min/2 = {self.s_min / 2}, got {self.x_turn}")
        if not 0 <= self.sensor_dropout < 1:
            raise ParameterError("sensor_dropout", f"must be in [0, 1), got {self.sensor_dropout}")
        if not 0 < self.double_support_fraction < 0.5:
            raise ParameterError("double_support_fraction", "must be in (0, 0.5)")
        if not -0.5 < self.mass_error < 1.0:
            raise ParameterError("mass_error", f"must be in (-0.5, 1.0), got {self.mass_error}")
        if not -0.3 < self.y_c_error < 0.3:
            raise ParameterError("y_c_error", f"must be in (-0.3, 0.3), got {self.y_c_error}")
        if self.pitch_error > math.radians(5):
            raise ParameterError("pitch_error", "must be at most 5 deg (0.0873 rad)")
        if not 1e-4 <= self.dt_control <= 0.005:
            raise ParameterError("dt_control", f"must be in [0.0001, 0.005] s, got {self.dt_control}")
        if not self.dt_control <= self.dt_sense <= 0.02:
            raise ParameterError(
                "dt_sense", f"must be in [dt_control, 0.02] s (samples 1 cm apart), got {self.dt_sense}"
            )
        ratio = self.dt_sense / self.dt_control
        if abs(ratio - round(ratio)) > 1e-6:
            raise ParameterError("dt_sense", f"must be a whole multiple of dt_control = {self.dt_control} s")
        if self.max_time > 600.0:
            raise ParameterError("max_time", f"must be at most 600 s of simulated time, got {self.max_time}")
        if self.swing_clearance > 0.10:
            raise ParameterError("swing_clearance", f"must be at most 0.10 m, got {self.swing_clearance}")
        if self.max_step_height > 0.10:
            raise ParameterError("max_step_height", f"must be at most 0.10 m, got {self.max_step_height}")
        v_limit = self.omega * math.sqrt(self.s_min**2 - self.x_turn**2)
        if self.v_bar >= v_limit:
            raise ParameterError(
                "v_bar",
                f"must be < {v_limit:.3f} m/s for s_min = {self.s_min} m: faster, the exchange point of eq (4)"
                " falls outside the step",
            )
        if self.plant not in PLANT_NAMES:
            raise ParameterError("plant", f"must be one of {', '.join(PLANT_NAMES)}, got {self.plant!r}")
        if not isinstance(self.planner, str) or not self.planner.strip():
            raise ParameterError("planner", f"must be a built-in's name or MODULE:NAME, got {self.planner!r}")
        if not 0 < self.planner_time_limit <= 60.0:
            raise ParameterError("planner_time_limit", f"must be in (0, 60] s, got {self.planner_time_limit}")
        if self.max_stepping_cycles < 1:
            raise ParameterError("max_stepping_cycles", "must be >= 1")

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
        raise ParameterError(name, f"unknown parameter; known: {', '.join(_FIELDS)}")
    default = _FIELDS[name].default
    text = text.strip()
    if isinstance(default, bool):
        if text.lower() in ("1", "true", "yes", "on"):
            return True
        if text.lower() in ("0", "false", "no", "off"):
            return False
        raise ParameterError(name, f"expected true or false, got '{text}'")
    if isinstance(default, str):
        return text
    if isinstance(default, int):
        try:
            return int(text)
        except ValueError:
            raise ParameterError(name, f"expected a whole number, got '{text}'") from None
    if name == "d" and text.lower() in ("none", "model", ""):
        return None
    try:
        value = float(text)
    except ValueError:
        raise ParameterError(name, f"expected a number, got '{text}'") from None
    if not math.isfinite(value):
        raise ParameterError(name, f"must be a finite number, got '{text}'")
    return value


__all__ = ["GRAVITY", "PLANT_NAMES", "WalkParams", "field_names", "parse_value"]
