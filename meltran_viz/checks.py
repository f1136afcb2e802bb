"""What a walk refuses before it starts: a terrain the robot cannot stand on, legs or motors that cannot
carry the parameters out (docs/formats.md §1; README "Parameters"). And the packaged robot model, loaded once."""

from __future__ import annotations

import functools

import numpy as np

from .dynamics import nominal_step
from .errors import ParameterError, UnreachableError
from .params import WalkParams
from .point_mass import servo_tick
from .robot import MeltranModel
from .terrain import Terrain

_HEIGHT_SLACK = 0.002  # [m] sensed step heights may exceed max_step_height by this (sensing error)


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
    if _PASSED.get(params) is model:  # checked before, with this model: the same verdict
        return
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
            what = f"y_c = {y_c:.3f} m, steps up to {dz:.3f} m"
            what += f", s_max = {params.s_max:g} m" if name == "max_step_height" else ""
            problem = f"the legs cannot carry it out ({what}): {err}"
            raise ParameterError(_named(params, _POSE_FIELDS[name]), problem) from None
    check_servo_loop(params, model)
    check_motors(params, model)
    if len(_PASSED) >= _PASSED_MAX:
        _PASSED.clear()
    _PASSED[params] = model


# Each extreme pose of check_params and the fields that shape it, its own name first.
_POSE_FIELDS = {
    "y_c": ("y_c", "x_turn"),
    "max_step_height": ("max_step_height", "s_max", "y_c"),
    "swing_clearance": ("swing_clearance", "max_step_height", "y_c"),
}


def _named(params: WalkParams, fields: tuple[str, ...]) -> str:
    """The field a refusal names: the first of ``fields`` set away from its default (the one the user
    changed: `--set s_max=0.4` is refused as s_max, not as max_step_height), else the first."""
    defaults = WalkParams()
    return next((f for f in fields if getattr(params, f) != getattr(defaults, f)), fields[0])


_PASSED: dict[WalkParams, MeltranModel] = {}  # parameters that passed check_params, and the model they passed on
_PASSED_MAX = 256  # [-] remembered at most (a study's grid walks a few parameter sets many times)


_LOOP_FIELDS = ("k_d", "k_p", "k_i", "dt_control", "mass_error", "y_c_error", "y_c")  # what the servo loop has


def _factor(radius: float) -> str:
    """A spectral radius >= 1 as text that never rounds to "1" (1.0002 stays 1.0002)."""
    if radius < 1.01:
        return f"{radius:.6f}".rstrip("0")
    return f"{radius:.4g}"


def check_servo_loop(params: WalkParams, model: MeltranModel) -> None:
    """Refuse ankle gains under which eq (1) with eq (2)'s PID diverges at dt_control (``ParameterError``).

    One servo tick of the unsaturated loop is a linear map of (x, v, I), the
    point-mass plant's own (``point_mass.servo_tick``, with the true mass and
    pendulum height of the model errors); the loop holds the CoM on its
    reference only if that map's spectral radius is below 1. Too small gains
    leave the pendulum falling (radius e^(omega dt) for none at all); too large a
    k_d for dt_control overshoots every tick. Both plants run the same eq (2).
    """
    p = params
    mass, y_c = model.mass * (1.0 + p.mass_error), p.y_c * (1.0 + p.y_c_error)
    phi = servo_tick(p.k_p, p.k_d, p.k_i, p.dt_control, mass, y_c, p.t_c)
    radius = float(np.max(np.abs(np.linalg.eigvals(phi)))) if np.isfinite(phi).all() else float("inf")
    if radius < 1.0:
        return
    defaults = WalkParams()
    name = next((n for n in _LOOP_FIELDS if getattr(p, n) != getattr(defaults, n)), "k_d")
    raise ParameterError(
        name,
        f"the ankle PID of eq (2) (k_p = {p.k_p:g}, k_d = {p.k_d:g}, k_i = {p.k_i:g}) at dt_control ="
        f" {p.dt_control:g} s cannot hold eq (1)'s pendulum ({mass:.2f} kg, {y_c:.3f} m high): one servo tick"
        f" multiplies the error by up to {_factor(radius)} (spectral radius >= 1), so the loop diverges",
    )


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
