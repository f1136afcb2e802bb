"""The result of one walk, as the JSON document of docs/formats.md (format ``meltran-walk/1``)."""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np

from .log import Interval, WalkLog
from .params import WalkParams

if TYPE_CHECKING:
    from .dynamics import Verdict
    from .terrain import Terrain

FORMAT = "meltran-walk/1"
DIGITS = 6  # decimals kept in the JSON: 1 µs on times (the servo tick is 1 ms), 1 µm on positions
OUTCOMES = ("goal", "stopped", "fell", "timeout")


@dataclass(frozen=True)
class WalkResult:
    """How a walk ended and everything it logged."""

    terrain: str  # terrain name
    outcome: str  # one of OUTCOMES
    reason: str  # one line, for people
    params: WalkParams  # resolved (d filled in from the model)
    log: WalkLog
    stepping_gait_uses: int
    landing_area_map: tuple[Interval, ...]  # M at the end [m]
    inhibited: tuple[Interval, ...]  # eq (12) areas at the end [m]
    sim_time: float  # [s] simulated
    wall_time: float  # [s] spent by simulate()
    max_tracking_error: float  # [m] largest |x_ref - x| of the eq (2) PID
    truth: Terrain | None = None  # the true ground at the end of the walk (for the verdict's clearance)

    @cached_property
    def dynamics(self) -> Verdict | None:
        """The full-body verdict (``dynamics.judge``), computed when first read; None without traces or truth."""
        if self.truth is None or not self.log.traces:
            return None
        from .dynamics import judge
        from .walk import default_model

        return judge(self.log, self.params, default_model(), self.truth, plant=self.plant)

    @property
    def plant(self) -> str:
        """``params.plant``: which plant moved the robot (``point_mass`` until the field exists)."""
        return str(getattr(self.params, "plant", "point_mass"))

    @property
    def real_time_factor(self) -> float:
        """Simulated seconds per wall-clock second."""
        return self.sim_time / self.wall_time if self.wall_time > 0 else float("inf")

    def summary(self) -> str:
        """One line for people (the CLI prints it to stderr)."""
        n, k = len(self.log.footholds), self.stepping_gait_uses
        return (
            f"{self.terrain}: {self.outcome} after {self.sim_time:.2f} s, {n} foothold{'' if n == 1 else 's'}, "
            f"{k} stepping gait{'' if k == 1 else 's'} ({self.reason})"
        )

    def to_json(self) -> dict[str, Any]:
        """The ``meltran-walk/1`` document of docs/formats.md."""
        log = self.log
        column = log.frames.column
        t, com, left, right = column("t"), column("com").reshape(-1, 2), *_soles(column)
        verdict = self.dynamics
        params = self.params.to_json()
        params.setdefault("plant", self.plant)
        doc = {
            "format": FORMAT,
            "terrain": self.terrain,
            "outcome": self.outcome,
            "reason": self.reason,
            "params": params,
            "footholds": [f.to_json() for f in log.footholds],
            "stepping_gait_uses": self.stepping_gait_uses,
            "landing_area_map": [list(i) for i in self.landing_area_map],
            "inhibited": [list(i) for i in self.inhibited],
            "profile": {
                "t": [s.t for s in log.profile],
                "x": [s.x for s in log.profile],
                "z": [s.z for s in log.profile],
                "dy": [s.dy for s in log.profile],
                "step": [s.step for s in log.profile],
            },
            "com": {
                "t": t,
                "x": com[:, 0],
                "z": com[:, 1],
                "vx": column("com_vx"),
                "x_ref": column("x_ref"),
                "u1": column("u1"),
            },
            "feet": {
                "t": t,
                "left_x": left[:, 0],
                "left_z": left[:, 1],
                "right_x": right[:, 0],
                "right_z": right[:, 1],
            },
            "decisions": [
                {"t": d.t, "phase": d.phase, "kind": d.kind, "reason": d.reason, "p1": _x(d.p1), "p2": _x(d.p2)}
                for d in log.decisions
            ],
            "max_tracking_error": self.max_tracking_error,
            **({} if verdict is None else {"zmp": verdict.zmp_json(), "dynamics": verdict.to_json()}),
            "sim_time": self.sim_time,
            "wall_time": self.wall_time,
        }
        return {**rounded(doc), "params": doc["params"]}  # parameters exactly as given


def _x(value: object) -> float | None:
    """A decision's P1 or P2 as the document holds it: a finite number [m], else null (a refused plan's NaN or
    text is logged as the planner gave it; NaN made the whole document fail to serialise)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        return None
    try:
        number = float(value)
    except (OverflowError, ValueError, TypeError):  # an int of 400 digits
        return None
    return number if math.isfinite(number) else None


def _soles(column: Any) -> tuple[np.ndarray, np.ndarray]:
    """(n, 2) world (x, z) of the left and right soles of every frame [m]."""
    return column("left").reshape(-1, 2), column("right").reshape(-1, 2)


def rounded(value: Any, digits: int = DIGITS) -> Any:
    """``value`` with every float rounded to ``digits`` decimals (lists and dicts walked through).

    The walk adds 1 ms ticks, so its times carry float noise (2.6390000000000002);
    the document keeps what the numbers mean, not the noise. The simulation itself
    is untouched: only its JSON is rounded.
    """
    if isinstance(value, float):
        return round(value, digits)
    if isinstance(value, np.ndarray):
        return np.round(value.astype(float), digits).tolist()
    if isinstance(value, dict):
        return {k: rounded(v, digits) for k, v in value.items()}
    if isinstance(value, list | tuple):
        if value and type(value[0]) is float:  # a column of numbers: rounded at once
            try:
                return np.round(np.asarray(value, dtype=float), digits).tolist()
            except (TypeError, ValueError):
                pass
        return [rounded(v, digits) for v in value]
    return value
