"""HC terrain (§2 of the paper): flat treads joined by vertical steps, plus ditches.

This is the ground truth the plant and the sensor use; the maps and the planner
never read it. The file format is ``meltran-terrain/1`` (docs/formats.md §1):
segments laid left to right from ``x0``, each a tread of some height or a ditch
(``height`` null), a ``start`` foothold and a ``goal``. Every refusal is a
``TerrainError`` naming the source, the field and what was expected.
"""

from __future__ import annotations

import dataclasses
import json
import math
from bisect import bisect_left, bisect_right
from collections.abc import Iterable
from dataclasses import dataclass
from functools import cached_property
from itertools import accumulate
from pathlib import Path
from typing import Any

import numpy as np

from .errors import ParameterError, TerrainError, TerrainExistsError, safe_text
from .files import MAX_FILE_BYTES, FileTooLarge, NotRegularFile, read_bounded, write_atomic

FORMAT = "meltran-terrain/1"
TOP_KEYS = ("format", "name", "description", "x0", "start", "goal", "segments")
SEGMENT_KEYS = ("length", "height")
X0_DEFAULT = -0.30  # [m]
START_DEFAULT = 0.0  # [m]
MAX_COORDINATE = 1000.0  # [m] no length or position in a terrain file may exceed this
MAX_HEIGHT = 10.0  # [m] no tread lies further than this above or below z = 0
MIN_LENGTH = 1e-4  # [m] shortest segment (well below the sensor's 1 cm sample spacing)
MAX_SEGMENTS = 1000  # [-] most segments a terrain may have
MAX_NAME = 120  # [chars] longest terrain name (one line)
MAX_DESCRIPTION = 4000  # [chars] longest description
EDGE_TOLERANCE = 1e-9  # [m] an edge this close to an end of the check_start range counts as outside it
HEIGHT_LIMIT = 0.20  # [m] Terrain.random keeps tread heights within [-HEIGHT_LIMIT, HEIGHT_LIMIT]
RANDOM_LAST_TREAD = 0.60  # [m] length of the last tread of Terrain.random
_EDGE_WORDS = {"start": "the start edge", "end": "the end edge", "step": "a step edge", "ditch": "a ditch edge"}
RANDOM_GOAL_MARGIN = 0.30  # [m] Terrain.random puts the goal this far before the end


def _show(value: object) -> str:
    """A value as a message shows it: short JSON spelling and, for non-numbers, the JSON type."""
    if isinstance(value, list):
        return f"an array of {len(value)} items"
    if isinstance(value, dict):
        return f"an object with {len(value)} keys"
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) > 10**15:
        return f"an integer of {len(str(abs(value))) if abs(value) < 10**4000 else 'over 4000'} digits"
    try:
        text = json.dumps(value[:200] if isinstance(value, str) else value)
    except (TypeError, ValueError):
        text = repr(value)
    kind = {bool: "boolean", str: "string"}.get(type(value))
    return f"{safe_text(text, 60)} ({kind})" if kind else safe_text(text, 60)


class _DuplicateKey(Exception):
    """A JSON object names one key twice (json would keep the last one silently)."""


def _no_duplicate_keys(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    keys = [k for k, _ in pairs]
    for k in keys:
        if keys.count(k) > 1:
            raise _DuplicateKey(k)
    return dict(pairs)


def _number(value: object, field: str, unit: str = "[m]", bound: float = MAX_COORDINATE) -> float:
    """``value`` as a finite float within +-``bound``, or a TerrainError; booleans are not numbers."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise TerrainError("<terrain>", field, f"a number {unit}, got {_show(value)}")
    if isinstance(value, float) and not math.isfinite(value):
        raise TerrainError("<terrain>", field, f"a finite number {unit}, got {_show(value)}")
    if abs(value) > bound:  # exact for ints of any size: no OverflowError
        raise TerrainError("<terrain>", field, f"a number within +-{bound:g} {unit}, got {_show(value)}")
    return float(value)


def _text(value: object, field: str, limit: int, one_line: bool) -> str:
    if not isinstance(value, str):
        raise TerrainError("<terrain>", field, f"a string, got {_show(value)}")
    if len(value) > limit:
        raise TerrainError("<terrain>", field, f"at most {limit} characters, got {len(value)}")
    if one_line and not all(ch.isprintable() for ch in value):
        raise TerrainError("<terrain>", field, f"one line of printable text, got {_show(value)}")
    return value


@dataclass(frozen=True)
class Segment:
    """One piece of HC terrain: a flat tread, or a ditch where there is no ground."""

    length: float  # [m] > 0, along x
    height: float | None  # [m] world z of the tread top; None = ditch

    def __post_init__(self) -> None:
        length = _number(self.length, "length")
        if length <= 0:
            raise TerrainError("<terrain>", "length", f"a length > 0 [m], got {_show(self.length)}")
        if length < MIN_LENGTH:
            raise TerrainError("<terrain>", "length", f"a length >= {MIN_LENGTH:g} [m], got {_show(self.length)}")
        object.__setattr__(self, "length", length)
        if self.height is not None:
            object.__setattr__(self, "height", _number(self.height, "height", "[m] or null for a ditch", MAX_HEIGHT))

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
            raise TerrainError("<terrain>", "segments", f"a non-empty list of segments, got {_show(self.segments)}")
        for i, segment in enumerate(self.segments):
            if not isinstance(segment, Segment):
                raise TerrainError("<terrain>", f"segments[{i}]", f"a Segment, got {segment!r}")
        object.__setattr__(self, "segments", tuple(self.segments))
        for field in ("x0", "start", "goal"):
            object.__setattr__(self, field, _number(getattr(self, field), field))
        if len(self.segments) > MAX_SEGMENTS:
            raise TerrainError("<terrain>", "segments", f"at most {MAX_SEGMENTS} segments, got {len(self.segments)}")
        _text(self.name, "name", MAX_NAME, one_line=True)
        _text(self.description, "description", MAX_DESCRIPTION, one_line=False)
        if self.x_end - self.x0 > MAX_COORDINATE:
            raise TerrainError("<terrain>", "segments", f"a total length within {MAX_COORDINATE:g} [m]")
        span = f"[x0={self.x0:.4g}, x_end={self.x_end:.4g}] m"
        if not self.x0 <= self.goal <= self.x_end:
            raise TerrainError("<terrain>", "goal", f"a position within the terrain {span}, got {self.goal:.4g}")
        if not self.x0 <= self.start <= self.x_end:
            raise TerrainError("<terrain>", "start", f"a position within the terrain {span}, got {self.start:.4g}")
        if self.height_at(self.start) is None:
            raise TerrainError("<terrain>", "start", f"a position on a tread, got {self.start:.4g} over a ditch")

    # -- files ---------------------------------------------------------------------------------------

    @classmethod
    def from_dict(cls, data: object, source: str = "<terrain>") -> Terrain:
        """Build and validate a terrain from a parsed ``meltran-terrain/1`` document."""
        if not isinstance(data, dict):
            raise TerrainError(source, "<top>", f"a JSON object with keys {', '.join(TOP_KEYS)}, got {_show(data)}")
        _refuse_unknown(data, TOP_KEYS, "", source)
        if "format" not in data:
            raise TerrainError(source, "format", f'required: "{FORMAT}"')
        if data["format"] != FORMAT:
            raise TerrainError(source, "format", f'"{FORMAT}", got {_show(data["format"])}')
        for key in ("goal", "segments"):
            if key not in data:
                raise TerrainError(source, key, "required" + (": a number [m]" if key == "goal" else ""))
        raw = data["segments"]
        if not isinstance(raw, list) or not raw:
            raise TerrainError(source, "segments", f"a non-empty list of segment objects, got {_show(raw)}")
        if len(raw) > MAX_SEGMENTS:
            raise TerrainError(source, "segments", f"at most {MAX_SEGMENTS} segments, got {len(raw)}")
        segments = tuple(_segment_from_dict(item, f"segments[{i}]", source) for i, item in enumerate(raw))
        try:
            return cls(
                segments=segments,
                goal=data["goal"],
                x0=data.get("x0", X0_DEFAULT),
                start=data.get("start", START_DEFAULT),
                name=data.get("name", ""),
                description=data.get("description", ""),
            )
        except TerrainError as err:
            raise TerrainError(source, err.field, err.expected) from None

    @classmethod
    def load(cls, path: str | Path) -> Terrain:
        """Read and validate a terrain file; any problem is a TerrainError naming the file."""
        source = str(path)
        try:
            text = read_bounded(path, MAX_FILE_BYTES).decode("utf-8")
        except UnicodeDecodeError as err:
            raise TerrainError(source, "<file>", f"UTF-8 text: {err.reason} at byte {err.start}") from None
        except (NotRegularFile, FileTooLarge) as err:
            expected = f"a regular terrain file of at most {MAX_FILE_BYTES} bytes: {err}"
            raise TerrainError(source, "<file>", expected) from None
        except OSError as err:
            raise TerrainError(source, "<file>", f"a readable file: {err.strerror or err}") from None
        try:
            data = json.loads(text, object_pairs_hook=_no_duplicate_keys)
        except _DuplicateKey as err:
            raise TerrainError(source, _key(str(err)), "each key once in its object (found it twice)") from None
        except json.JSONDecodeError as err:
            expected = f"valid JSON: {err.msg} at line {err.lineno} column {err.colno}"
            raise TerrainError(source, "<json>", expected) from None
        except RecursionError:
            raise TerrainError(source, "<json>", "valid JSON: nested too deeply") from None
        except ValueError as err:  # an integer of more than 4300 digits
            raise TerrainError(source, "<json>", f"valid JSON numbers: {err}") from None
        terrain = cls.from_dict(data, source)
        if not terrain.name:  # a file without a name is called after itself
            terrain = dataclasses.replace(terrain, name=safe_text(Path(path).stem, MAX_NAME))
        return terrain

    def to_dict(self) -> dict[str, Any]:
        """The ``meltran-terrain/1`` document of this terrain, "format" first."""
        return {
            "format": FORMAT,
            "name": self.name,
            "description": self.description,
            "x0": self.x0,
            "start": self.start,
            "goal": self.goal,
            "segments": [{"length": s.length, "height": s.height} for s in self.segments],
        }

    def save(self, path: str | Path, *, overwrite: bool = False) -> None:
        """Write the terrain file atomically (``files.write_atomic``): a temporary file, fsync, then a link or rename.

        A new file is created exclusively: if another writer creates ``path``
        first (or it exists), this raises ``TerrainExistsError`` and writes
        nothing; ``overwrite`` replaces it. A failed save leaves the old file as
        it was and no temporary file behind.
        """
        path, source = Path(path), str(path)
        try:
            write_atomic(path, _dumps(self.to_dict()), overwrite=overwrite)
        except FileExistsError:
            raise TerrainExistsError(source, "<file>", "a new file: it exists already (pass overwrite=True)") from None
        except OSError as err:
            raise TerrainError(source, "<file>", f"a writable file: {err.strerror or err}") from err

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
        """A seeded random HC terrain of about ``length`` [m] from x0 = -0.30 m.

        The first tread, at height 0, runs from x0 to ``start_flat`` [m] past the
        start (so ``check_start`` passes for any reach <= start_flat and d <= 0.30 m).
        Then treads of length in ``tread`` [m], each a step of height in ``step``
        [m] up or down from the one before (heights kept in [-0.2, 0.2] m), are
        added until x0 + length - 0.60 m is passed; with ``ditch_probability`` a
        ditch of width in ``ditch_width`` [m] comes before a tread (never two
        ditches in a row). A last 0.60 m tread ends the terrain; the goal is
        0.30 m before its end.
        """
        _check_random_args(seed, length, tread, step, ditch_width, ditch_probability, start_flat)
        rng = np.random.default_rng(seed)
        x0, start = X0_DEFAULT, START_DEFAULT
        first = start + start_flat - x0
        segments, x, z = [Segment(first, 0.0)], x0 + first, 0.0
        while x < x0 + length - RANDOM_LAST_TREAD:
            if rng.random() < ditch_probability:
                segments.append(Segment(float(rng.uniform(*ditch_width)), None))
                x += segments[-1].length
            z = _next_height(rng, z, step)
            segments.append(Segment(float(rng.uniform(*tread)), z))
            x += segments[-1].length
        segments.append(Segment(RANDOM_LAST_TREAD, _next_height(rng, z, step)))
        x_end = x + RANDOM_LAST_TREAD
        description = (
            f"Random HC terrain, seed {seed}: treads {tread[0]}-{tread[1]} m, steps {step[0]}-{step[1]} m, "
            f"ditches {ditch_width[0]}-{ditch_width[1]} m with probability {ditch_probability}."
        )
        goal = x_end - RANDOM_GOAL_MARGIN
        return cls(tuple(segments), goal=goal, x0=x0, start=start, name=name, description=description)


def load_terrain_file(path: str | Path) -> Terrain:
    """Same as ``Terrain.load``."""
    return Terrain.load(path)


def _key(key: str) -> str:
    """A JSON key as a field name: as it is if it reads as a name, else in JSON quotes ("" for the empty key)."""
    return key if key.isidentifier() else json.dumps(key[:60])


def _refuse_unknown(data: dict, allowed: tuple[str, ...], prefix: str, source: str) -> None:
    for key in data:
        if key not in allowed:
            raise TerrainError(source, f"{prefix}{_key(key)}", f"no such key; allowed keys: {', '.join(allowed)}")


def _segment_from_dict(item: object, field: str, source: str) -> Segment:
    if not isinstance(item, dict):
        raise TerrainError(source, field, f'an object {{"length": ..., "height": ...}}, got {_show(item)}')
    _refuse_unknown(item, SEGMENT_KEYS, f"{field}.", source)
    if "length" not in item:
        raise TerrainError(source, f"{field}.length", "required: a number > 0 [m]")
    if "height" not in item:
        raise TerrainError(source, f"{field}.height", "required: a number [m], or null for a ditch")
    try:
        return Segment(length=item["length"], height=item["height"])
    except TerrainError as err:
        raise TerrainError(source, f"{field}.{err.field}", err.expected) from None


def _dumps(doc: dict[str, Any]) -> str:
    """The document as JSON text, one segment a line."""
    head = [f"  {json.dumps(k)}: {json.dumps(v, allow_nan=False)}" for k, v in doc.items() if k != "segments"]
    rows = ",\n".join(f"    {json.dumps(s, allow_nan=False)}" for s in doc["segments"])
    return "{\n" + ",\n".join(head) + ',\n  "segments": [\n' + rows + "\n  ]\n}\n"


def _check_random_args(
    seed: int,
    length: float,
    tread: tuple[float, float],
    step: tuple[float, float],
    ditch_width: tuple[float, float],
    ditch_probability: float,
    start_flat: float,
) -> None:
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ParameterError("seed", f"must be an integer >= 0, got {seed!r}")
    for name, (lo, hi) in (("tread", tread), ("step", step), ("ditch_width", ditch_width)):
        if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo <= hi):
            raise ParameterError(name, f"must be a range 0 < lo <= hi [m], got ({lo}, {hi})")
    if step[1] > HEIGHT_LIMIT:
        raise ParameterError("step", f"must not exceed {HEIGHT_LIMIT} m, got {step[1]}")
    if not 0 <= ditch_probability <= 1:
        raise ParameterError("ditch_probability", f"must be in [0, 1], got {ditch_probability}")
    if not (math.isfinite(start_flat) and start_flat > 0):
        raise ParameterError("start_flat", f"must be > 0 [m], got {start_flat}")
    shortest = start_flat - X0_DEFAULT + RANDOM_LAST_TREAD
    if not (math.isfinite(length) and length >= shortest):
        raise ParameterError("length", f"must be >= {shortest:.3g} m (first and last treads), got {length}")


def _next_height(rng: np.random.Generator, z: float, step: tuple[float, float]) -> float:
    """A tread height one step (random size and sign) from z [m], kept within +-HEIGHT_LIMIT."""
    rise = float(rng.uniform(*step)) * (1.0 if rng.random() < 0.5 else -1.0)
    return z + rise if abs(z + rise) <= HEIGHT_LIMIT else z - rise
