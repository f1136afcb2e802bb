"""HC terrain (§2 of the paper): flat treads joined by vertical steps, plus ditches.

This is the ground truth the plant and the sensor use; the maps and the planner
never read it. Here: the terrain as a whole (its checks) and its geometry
(heights, treads, edges, the start condition). Its file, format
``meltran-terrain/1`` (docs/formats.md §1), is read and written by
``terrain_file.py``; the checks of single values are ``terrain_checks.py``;
random terrain is drawn by ``terrain_gen.py``. Every refusal is a
``TerrainError`` naming the source, the field and what was expected.
"""

from __future__ import annotations

import dataclasses
import math
from bisect import bisect_left, bisect_right
from collections.abc import Iterable
from dataclasses import dataclass
from functools import cached_property
from itertools import accumulate
from pathlib import Path
from typing import Any

from .errors import ParameterError, TerrainError
from .terrain_checks import (
    MAX_COORDINATE,
    MAX_DESCRIPTION,
    MAX_HEIGHT,
    MAX_NAME,
    MAX_SEGMENTS,
    MIN_LENGTH,
    START_DEFAULT,
    X0_DEFAULT,
    number,
    show,
    text,
)
from .terrain_file import FORMAT, load_terrain, save_terrain, terrain_from_dict, terrain_to_dict

__all__ = [
    "EDGE_TOLERANCE",
    "FORMAT",
    "MAX_COORDINATE",
    "MAX_DESCRIPTION",
    "MAX_HEIGHT",
    "MAX_NAME",
    "MAX_SEGMENTS",
    "MIN_LENGTH",
    "START_DEFAULT",
    "X0_DEFAULT",
    "Edge",
    "Segment",
    "Terrain",
    "load_terrain_file",
]

EDGE_TOLERANCE = 1e-9  # [m] an edge this close to an end of the check_start range counts as outside it
_EDGE_WORDS = {"start": "the start edge", "end": "the end edge", "step": "a step edge", "ditch": "a ditch edge"}


@dataclass(frozen=True)
class Segment:
    """One piece of HC terrain: a flat tread, or a ditch where there is no ground."""

    length: float  # [m] > 0, along x
    height: float | None  # [m] world z of the tread top; None = ditch

    def __post_init__(self) -> None:
        length = number(self.length, "length")
        if length <= 0:
            raise TerrainError("<terrain>", "length", f"a length > 0 [m], got {show(self.length)}")
        if length < MIN_LENGTH:
            raise TerrainError("<terrain>", "length", f"a length >= {MIN_LENGTH:g} [m], got {show(self.length)}")
        object.__setattr__(self, "length", length)
        if self.height is not None:
            object.__setattr__(self, "height", number(self.height, "height", "[m] or null for a ditch", MAX_HEIGHT))

    @property
    def is_ditch(self) -> bool:
        return self.height is None


@dataclass(frozen=True)
class Edge:
    """A vertical edge of the terrain at x, with the ground height either side (None: no ground).

    ``kind`` is "step" (two treads of different heights), "ditch" (a tread and a
    ditch segment), "start" (x0, where the first segment is a tread) or "end"
    (the end of the last segment, when it is a tread).
    """

    x: float  # [m]
    kind: str
    z_left: float | None  # [m]
    z_right: float | None  # [m]


@dataclass(frozen=True)
class Terrain:
    """An HC terrain: segments from x0 rightwards, the start foothold and the goal (all x in [m])."""

    segments: tuple[Segment, ...]
    goal: float  # [m] the walk succeeds once a foothold reaches x >= goal
    x0: float = X0_DEFAULT  # [m] where the first segment begins
    start: float = START_DEFAULT  # [m] x of the first foothold P0
    name: str = ""
    description: str = ""

    def __post_init__(self) -> None:
        """Check the terrain as a whole; errors name fields, with source "<terrain>"."""
        if not isinstance(self.segments, list | tuple) or not self.segments:
            raise TerrainError("<terrain>", "segments", f"a non-empty list of segments, got {show(self.segments)}")
        for i, segment in enumerate(self.segments):
            if not isinstance(segment, Segment):
                raise TerrainError("<terrain>", f"segments[{i}]", f"a Segment, got {segment!r}")
        object.__setattr__(self, "segments", tuple(self.segments))
        for field in ("x0", "start", "goal"):
            object.__setattr__(self, field, number(getattr(self, field), field))
        if len(self.segments) > MAX_SEGMENTS:
            raise TerrainError("<terrain>", "segments", f"at most {MAX_SEGMENTS} segments, got {len(self.segments)}")
        text(self.name, "name", MAX_NAME, one_line=True)
        text(self.description, "description", MAX_DESCRIPTION, one_line=False)
        if self.x_end - self.x0 > MAX_COORDINATE:
            raise TerrainError("<terrain>", "segments", f"a total length within {MAX_COORDINATE:g} [m]")
        span = f"[x0={self.x0:.4g}, x_end={self.x_end:.4g}] m"
        if not self.x0 <= self.goal <= self.x_end:
            raise TerrainError("<terrain>", "goal", f"a position within the terrain {span}, got {self.goal:.4g}")
        if not self.x0 <= self.start <= self.x_end:
            raise TerrainError("<terrain>", "start", f"a position within the terrain {span}, got {self.start:.4g}")
        if self.height_at(self.start) is None:
            raise TerrainError("<terrain>", "start", f"a position on a tread, got {self.start:.4g} over a ditch")

    # -- files (terrain_file.py) ---------------------------------------------------------------------

    @classmethod
    def from_dict(cls, data: object, source: str = "<terrain>") -> Terrain:
        """Build and validate a terrain from a parsed ``meltran-terrain/1`` document."""
        return terrain_from_dict(cls, data, source)

    @classmethod
    def load(cls, path: str | Path) -> Terrain:
        """Read and validate a terrain file; any problem is a TerrainError naming the file."""
        return load_terrain(cls, path)

    def to_dict(self) -> dict[str, Any]:
        """The ``meltran-terrain/1`` document of this terrain, "format" first."""
        return terrain_to_dict(self)

    def save(self, path: str | Path, *, overwrite: bool = False) -> None:
        """Write the terrain file atomically (``terrain_file.save_terrain``): a new file exclusively
        (``TerrainExistsError`` if it exists) unless ``overwrite``; a failed save leaves the old file as it was."""
        save_terrain(self, path, overwrite=overwrite)

    # -- geometry ------------------------------------------------------------------------------------

    @cached_property
    def _boundaries(self) -> tuple[float, ...]:
        """x of every segment boundary, x0 first and x_end last [m]."""
        # Rounded to 1e-12 m so that edges written as decimals (0.40) do not land at 0.39999999999999997.
        return tuple(round(x, 12) for x in accumulate((s.length for s in self.segments), initial=self.x0))

    @property
    def x_end(self) -> float:
        """[m] the end of the last segment; no ground beyond it."""
        return self._boundaries[-1]

    def tread_bounds(self, lo: float = -math.inf, hi: float = math.inf) -> list[tuple[float, float, float | None]]:
        """(x_start [m], x_end [m], height [m] or None for a ditch) of every segment reaching into (lo, hi) [m]
        (all of them by default); O(log n) plus the segments returned."""
        b, segments = self._boundaries, self.segments
        first = max(bisect_right(b, lo) - 1, 0) if lo > -math.inf else 0
        last = min(bisect_left(b, hi), len(segments)) if hi < math.inf else len(segments)
        return [(b[i], b[i + 1], segments[i].height) for i in range(first, last) if b[i] < hi and b[i + 1] > lo]

    def _sides(self, i: int) -> tuple[float | None, float | None]:
        """Ground heights left and right of boundary i (None: ditch or outside)."""
        left = self.segments[i - 1].height if i > 0 else None
        right = self.segments[i].height if i < len(self.segments) else None
        return left, right

    def height_at(self, x: float) -> float | None:
        """Ground height at x [m]; None over a ditch or off the terrain. On a boundary, the higher side."""
        b = self._boundaries
        if not b[0] <= x <= b[-1]:
            return None
        i = bisect_right(b, x) - 1
        if x != b[i]:
            return self.segments[i].height
        sides = [z for z in self._sides(i) if z is not None]
        return max(sides) if sides else None

    def edges(self) -> list[Edge]:
        """Every vertical edge, left to right: steps, ditch edges, the start at x0 and the end."""
        return list(self._edges)

    @cached_property
    def _edges(self) -> tuple[Edge, ...]:
        out = []
        last = len(self.segments)
        for i, x in enumerate(self._boundaries):
            left, right = self._sides(i)
            if left == right:
                continue
            if i in (0, last):
                kind = "start" if i == 0 else "end"
            else:
                kind = "ditch" if left is None or right is None else "step"
            out.append(Edge(x=x, kind=kind, z_left=left, z_right=right))
        return tuple(out)

    def check_start(self, d: float, reach: float, source: str = "<terrain>") -> None:
        """docs/formats.md §1: the ground from start - d to start + reach must be one flat tread.

        ``d`` is the half foot length [m] and ``reach`` the sensor's look-ahead S_x
        [m], both from the robot model: the robot takes this stretch as known.
        """
        for name, value in (("d", d), ("reach", reach)):
            if not (math.isfinite(value) and value >= 0):
                raise ParameterError(name, f"must be a finite number >= 0 [m], got {value}")
        if not self.goal > self.start:
            raise TerrainError(source, "goal", f"a position ahead of start={self.start:.4g} m, got {self.goal:.4g}")
        lo, hi = self.start - d, self.start + reach
        for edge in self.edges():
            if lo + EDGE_TOLERANCE < edge.x < hi - EDGE_TOLERANCE:
                raise TerrainError(
                    source,
                    "start",
                    f"the ground on one flat tread from start-d={lo:.4g} to start+reach={hi:.4g} m "
                    f"(the robot takes it as known); found {_EDGE_WORDS[edge.kind]} at x={edge.x:.4g} m",
                )

    def with_segments(self, segments: Iterable[Segment]) -> Terrain:
        """A copy with other segments (same x0, start, goal, name); validated like any terrain."""
        return dataclasses.replace(self, segments=tuple(segments))

    # -- random terrain ------------------------------------------------------------------------------

    @classmethod
    def random(
        cls,
        seed: int,
        *,
        length: float = 4.0,
        tread: tuple[float, float] = (0.10, 0.40),
        step: tuple[float, float] = (0.005, 0.04),
        ditch_width: tuple[float, float] = (0.02, 0.07),
        ditch_probability: float = 0.15,
        start_flat: float = 0.50,
        name: str = "random",
    ) -> Terrain:
        """A seeded random HC terrain of about ``length`` [m] (``terrain_gen.random_terrain``: the arguments,
        their units and how the terrain is drawn)."""
        from .terrain_gen import random_terrain  # noqa: PLC0415 (terrain_gen builds on this module)

        return random_terrain(
            seed,
            length=length,
            tread=tread,
            step=step,
            ditch_width=ditch_width,
            ditch_probability=ditch_probability,
            start_flat=start_flat,
            name=name,
        )


def load_terrain_file(path: str | Path) -> Terrain:
    """Same as ``Terrain.load``."""
    return Terrain.load(path)
