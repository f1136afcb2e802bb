"""meltran_viz: Kajita & Tani's adaptive biped walking over sensed ground, headless and in the browser.

``from meltran_viz import Terrain, WalkParams, simulate`` (CONTRACTS.md §3).
"""

from .errors import MeltranError, ParameterError, TerrainError
from .params import WalkParams
from .result import WalkResult
from .terrain import Terrain
from .walk import Walker, simulate

__all__ = [
    "MeltranError",
    "ParameterError",
    "Terrain",
    "TerrainError",
    "WalkParams",
    "WalkResult",
    "Walker",
    "simulate",
]
