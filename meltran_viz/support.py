"""The walker's working state of one support phase (§4, §6.3): where it stands, its eq (3) orbit, the
constraint lines of §4(a), the swing, and the exchange planned at mid-stance into the next phase (eqs 4-6)."""

from __future__ import annotations

from dataclasses import dataclass

from . import lipm
from .controller import ConstraintLine, SwingPath
from .lipm import Orbit, Pattern
from .log import Point


@dataclass
class Next:
    """The exchange planned at mid-stance into the next support phase."""

    x: float  # [m] believed foothold
    z: float  # [m] believed tread height
    pattern: Pattern
    exchange: lipm.Exchange
    t_ex: float  # [s]
    committed: tuple[float, Pattern] | None  # stepping gait: P2 and its pattern, fixed together with P1
    final: bool  # the walk ends at rest on this foothold


@dataclass
class Support:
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
    next: Next | None = None
    planned: bool = False
    rest_until: float | None = None  # [s] resting: when the swing foot is down beside the support foot
    swing: SwingPath | None = None
    t_plan: float = 0.0  # [s] when it was planned (the hip switches to line_out then)
