"""meltran_viz: Kajita & Tani's adaptive biped walking over sensed ground, headless and in the browser.

``from meltran_viz import Terrain, WalkParams, simulate`` (docs/formats.md §3).
The engine (numpy, Pinocchio) is imported when first used, so that commands
that do not walk (``meltran-viz --help``) start fast.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from .errors import MeltranError, ParameterError, PlannerError, TerrainError
from .params import WalkParams

if TYPE_CHECKING:
    from .result import WalkResult
    from .terrain import Terrain
    from .walk import Walker, simulate

_LAZY = {"WalkResult": ".result", "Terrain": ".terrain", "Walker": ".walk", "simulate": ".walk"}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name], __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "MeltranError",
    "ParameterError",
    "PlannerError",
    "Terrain",
    "TerrainError",
    "WalkParams",
    "WalkResult",
    "Walker",
    "simulate",
]
