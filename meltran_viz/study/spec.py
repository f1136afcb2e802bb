"""The study spec, format ``meltran-study/1`` (TOML; docs/study.md): what to run, as a list of walk jobs.

A spec names terrains (files, presets, generators), parameters (a scalar is
fixed; a list or a range ``{from, to, count}`` is a grid axis) and seeds. The
study is every combination of terrain x parameter values x seed, in a fixed
order, each with a stable key so that a re-run can skip what is done.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import MeltranError
from ..params import WalkParams, field_names

FORMAT = "meltran-study/1"
TOP_KEYS = ("format", "name", "description", "seeds", "terrains", "params")
TERRAIN_KEYS = ("files", "presets", "documents", "random", "ditch", "stairs")
RANDOM_KEYS = ("seeds", "length", "tread", "step", "ditch_width", "ditch_probability", "start_flat")
RANDOM_RANGES = ("tread", "step", "ditch_width")  # Terrain.random takes (lo, hi) for these
GENERATOR_AXES = {"ditch": {"width": "ditch_width"}, "stairs": {"height": "stair_height", "tread": "stair_tread"}}
GENERATOR_FIXED = {"ditch": {}, "stairs": {"count": "stair_count"}}
MAX_WALKS = 1_000_000  # a spec expanding to more walks than this is refused


class StudyError(MeltranError):
    """A study spec is malformed, or a study cannot run (one line, names the spec and the field)."""

    def __init__(self, source: str, field: str, problem: str) -> None:
        self.source, self.field, self.problem = source, field, problem
        super().__init__(f"{source}: field '{field}': {problem}")


@dataclass(frozen=True)
class TerrainSource:
    """How a worker gets one terrain: a document to load, or a generator and its arguments."""

    kind: str  # "file" (a preset or a file: the document travels), "random", "ditch" or "stairs"
    label: str  # the row's `terrain` column
    args: tuple[tuple[str, Any], ...]  # generator arguments, or (("document", {...}),)
    columns: tuple[tuple[str, Any], ...]  # the row's generator columns (e.g. ("ditch_width", 0.05))


@dataclass(frozen=True)
class WalkJob:
    """One walk of a study: a terrain, the parameter overrides, a seed; ``key`` identifies it across runs."""

    index: int  # position in the study's fixed order
    key: str  # stable hash of (terrain, params, seed, planner code is by name)
    terrain: TerrainSource
    params: tuple[tuple[str, Any], ...]  # every override of WalkParams, by name
    seed: int


@dataclass(frozen=True)
class StudySpec:
    """A parsed, checked spec."""

    name: str
    description: str
    source: Path  # the spec file
    axes: tuple[str, ...]  # grid axes (columns whose values vary by design), in spec order
    jobs: tuple[WalkJob, ...]
    digest: str  # hash of the expanded study (a folder holds one study)


def _seeds(value: Any, source: str, field: str) -> list[int]:
    """``[0, 1, 2]`` or ``{from = 0, count = 100}``: whole numbers >= 0."""
    if isinstance(value, dict):
        extra = set(value) - {"from", "count"}
        if extra or "count" not in value:
            raise StudyError(source, field, f"a list of seeds or {{from = N, count = N}}, got keys {sorted(value)}")
        start, count = value.get("from", 0), value["count"]
        for name, v in (("from", start), ("count", count)):
            if isinstance(v, bool) or not isinstance(v, int) or v < 0:
                raise StudyError(source, f"{field}.{name}", f"a whole number >= 0, got {v!r}")
        if count > MAX_WALKS:
            raise StudyError(source, f"{field}.count", f"at most {MAX_WALKS}, got {count}")
        return list(range(start, start + count))
    if not isinstance(value, list) or not value:
        raise StudyError(source, field, f"a non-empty list of seeds or {{from = N, count = N}}, got {value!r}")
    for v in value:
        if isinstance(v, bool) or not isinstance(v, int) or v < 0:
            raise StudyError(source, field, f"whole numbers >= 0, got {v!r}")
    return list(dict.fromkeys(value))


def _values(value: Any, source: str, field: str) -> list[Any]:
    """A grid axis from a list or a range ``{from, to, count}``; a scalar is one value."""
    if isinstance(value, dict):
        if set(value) != {"from", "to", "count"}:
            raise StudyError(source, field, f"a range {{from = A, to = B, count = N}}, got keys {sorted(value)}")
        a, b, n = value["from"], value["to"], value["count"]
        if not all(isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v) for v in (a, b)):
            raise StudyError(source, field, f"a range with finite numbers, got from = {a!r}, to = {b!r}")
        if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= 10_000:
            raise StudyError(source, f"{field}.count", f"a whole number in [1, 10000], got {n!r}")
        return [round(a + (b - a) * i / (n - 1), 12) if n > 1 else a for i in range(n)]
    if isinstance(value, list):
        if not value:
            raise StudyError(source, field, "a non-empty list of values")
        return value
    return [value]


def _check_params(params: dict[str, Any], source: str) -> dict[str, list[Any]]:
    """Every [params] entry: a known WalkParams field; each value valid beside the fixed ones."""
    known = set(field_names())
    grid: dict[str, list[Any]] = {}
    for name, raw in params.items():
        if name not in known:
            raise StudyError(source, f"params.{name}", "not a parameter; see `meltran-viz walk --help`")
        grid[name] = _values(raw, source, f"params.{name}")
    fixed = {n: v[0] for n, v in grid.items() if len(v) == 1}
    for name, values in grid.items():
        for v in values:
            try:
                WalkParams(**(fixed | {name: v}))
            except (MeltranError, TypeError) as err:
                raise StudyError(source, f"params.{name}", f"bad value {v!r}: {err}") from None
    return grid


def _random_sources(table: Any, source: str, limit: int) -> list[TerrainSource]:
    from ..terrain import Terrain

    field = "terrains.random"
    if not isinstance(table, dict):
        raise StudyError(source, field, f"a table of Terrain.random's arguments, got {table!r}")
    extra = set(table) - set(RANDOM_KEYS)
    if extra:
        raise StudyError(source, f"{field}.{sorted(extra)[0]}", f"unknown; known: {', '.join(RANDOM_KEYS)}")
    seeds = _seeds(table.get("seeds", [0]), source, f"{field}.seeds")
    if len(seeds) > limit:
        problem = f"{len(seeds)} terrains; at most {limit} with these seeds and params"
        raise StudyError(source, f"{field}.seeds", problem)
    args: dict[str, Any] = {}
    for key, value in table.items():
        if key == "seeds":
            continue
        if key in RANDOM_RANGES:
            if not (isinstance(value, list) and len(value) == 2):
                raise StudyError(source, f"{field}.{key}", f"a range [lo, hi] in m, got {value!r}")
            value = tuple(value)
        args[key] = value
    try:
        Terrain.random(seeds[0], **args)
    except (MeltranError, TypeError) as err:
        raise StudyError(source, field, str(err)) from None
    fixed = tuple(sorted(args.items()))
    return [TerrainSource("random", f"random_{s}", (("seed", s), *fixed), (("terrain_seed", s),)) for s in seeds]


def _generator_sources(kind: str, table: Any, source: str, limit: int) -> tuple[list[TerrainSource], list[str]]:
    """The terrains of a generator's grid (``terrain_gen.ditch``/``stairs``); more than ``limit`` is refused
    before any is built (a grid of two 10,000-value axes would otherwise build 10^8 terrains)."""
    from .. import terrain_gen

    field = f"terrains.{kind}"
    axes_names, fixed_names = GENERATOR_AXES[kind], GENERATOR_FIXED[kind]
    if not isinstance(table, dict):
        raise StudyError(source, field, f"a table with {', '.join(axes_names)}, got {table!r}")
    extra = set(table) - set(axes_names) - set(fixed_names)
    if extra:
        raise StudyError(
            source, f"{field}.{sorted(extra)[0]}", f"unknown; known: {', '.join([*axes_names, *fixed_names])}"
        )
    missing = set(axes_names) - set(table)
    if missing:
        raise StudyError(source, f"{field}.{sorted(missing)[0]}", "required")
    build = getattr(terrain_gen, kind)
    grid = {k: _values(table[k], source, f"{field}.{k}") for k in axes_names}
    fixed = {k: table[k] for k in fixed_names if k in table}
    count = math.prod(len(v) for v in grid.values())
    if count > limit:
        raise StudyError(source, field, f"a grid of {count} terrains; at most {limit} with these seeds and params")
    sources, axes = [], [axes_names[k] for k, v in grid.items() if len(v) > 1]
    for combo in itertools.product(*grid.values()):
        args = dict(zip(grid, combo, strict=True)) | fixed
        try:
            terrain = build(**args)
        except MeltranError as err:
            raise StudyError(source, field, str(err)) from None
        columns = tuple((axes_names[k], args[k]) for k in grid) + tuple((fixed_names[k], v) for k, v in fixed.items())
        sources.append(TerrainSource(kind, terrain.name, tuple(sorted(args.items())), columns))
    return sources, axes


def _file_sources(table: dict[str, Any], spec_dir: Path, source: str) -> list[TerrainSource]:
    from ..resources import preset_path
    from ..terrain import Terrain

    sources = []
    for key, resolve in (("files", lambda s: spec_dir / s), ("presets", preset_path)):
        names = table.get(key, [])
        if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
            raise StudyError(source, f"terrains.{key}", f"a list of strings, got {names!r}")
        for name in names:
            path = resolve(name)
            if key == "presets" and not path.is_file():
                raise StudyError(source, "terrains.presets", f"no preset called {name!r}")
            try:
                terrain = Terrain.load(path)
            except MeltranError as err:
                raise StudyError(source, f"terrains.{key}", str(err)) from None
            doc = terrain.to_dict()
            sources.append(TerrainSource("file", terrain.name, (("document", doc),), ()))
    documents = table.get("documents", [])
    if not isinstance(documents, list):
        raise StudyError(source, "terrains.documents", "a list of meltran-terrain/1 tables")
    for i, doc in enumerate(documents):
        try:
            terrain = Terrain.from_dict(doc, source=f"{source}: terrains.documents[{i}]")
        except MeltranError as err:
            raise StudyError(source, f"terrains.documents[{i}]", str(err)) from None
        sources.append(TerrainSource("file", terrain.name or f"terrain_{i}", (("document", terrain.to_dict()),), ()))
    return sources


def _terrain_sources(table: Any, spec_dir: Path, source: str, limit: int) -> tuple[list[TerrainSource], list[str]]:
    if not isinstance(table, dict) or not table:
        raise StudyError(source, "terrains", f"a table with one or more of {', '.join(TERRAIN_KEYS)}")
    extra = set(table) - set(TERRAIN_KEYS)
    if extra:
        raise StudyError(source, f"terrains.{sorted(extra)[0]}", f"unknown; known: {', '.join(TERRAIN_KEYS)}")
    sources, axes = _file_sources(table, spec_dir, source), []
    if len(sources) > 1:
        axes.append("terrain")
    if "random" in table:
        sources += _random_sources(table["random"], source, limit)
    for kind in ("ditch", "stairs"):
        if kind in table:
            more, more_axes = _generator_sources(kind, table[kind], source, limit)
            sources += more
            axes += more_axes
    if not sources:
        raise StudyError(source, "terrains", "names no terrain")
    return sources, axes


def _key(terrain: TerrainSource, params: tuple[tuple[str, Any], ...], seed: int) -> str:
    text = json.dumps([terrain.kind, terrain.args, params, seed], sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def _combination(grid: dict[str, list[Any]], combo: tuple[Any, ...], source: str) -> tuple[tuple[str, Any], ...]:
    """One grid cell's overrides, checked once as WalkParams checks them (not once per terrain and seed)."""
    overrides = tuple(zip(grid, combo, strict=True))
    try:
        WalkParams(**dict(overrides))
    except MeltranError as err:
        raise StudyError(source, "params", f"the combination {dict(overrides)} is refused: {err}") from None
    return overrides


def parse_spec(data: Any, source: str, spec_dir: Path, max_walks: int = MAX_WALKS) -> StudySpec:
    """Check a parsed TOML document and expand it into walk jobs (more than ``max_walks`` is refused, counted
    before any job is listed)."""
    if not isinstance(data, dict):
        raise StudyError(source, "<top>", "a TOML table")
    extra = set(data) - set(TOP_KEYS)
    if extra:
        raise StudyError(source, sorted(extra)[0], f"unknown; known: {', '.join(TOP_KEYS)}")
    if data.get("format") != FORMAT:
        raise StudyError(source, "format", f'"{FORMAT}", got {data.get("format")!r}')
    name = data.get("name")
    if not isinstance(name, str) or not name or not all(c.isalnum() or c in "_-" for c in name) or len(name) > 80:
        raise StudyError(source, "name", f"letters, digits, _ and - (at most 80), got {name!r}")
    description = data.get("description", "")
    if not isinstance(description, str):
        raise StudyError(source, "description", "a string")
    seeds = _seeds(data.get("seeds", [0]), source, "seeds")
    params = data.get("params", {})
    if not isinstance(params, dict):
        raise StudyError(source, "params", "a table of parameter names")
    grid = _check_params(params, source)
    per_terrain = len(seeds) * math.prod(len(v) for v in grid.values())  # counted, never listed, before the check
    if per_terrain > max_walks:
        raise StudyError(source, "<top>", f"expands to {per_terrain} walks per terrain; at most {max_walks}")
    terrains, axes = _terrain_sources(data.get("terrains"), spec_dir, source, max_walks // per_terrain)
    axes += [n for n, v in grid.items() if len(v) > 1]
    total = len(terrains) * per_terrain
    if total > max_walks:
        raise StudyError(source, "<top>", f"expands to {total} walks; at most {max_walks}")
    combos = [_combination(grid, combo, source) for combo in itertools.product(*grid.values())]
    jobs: list[WalkJob] = []
    for terrain, overrides, seed in itertools.product(terrains, combos, seeds):
        jobs.append(WalkJob(len(jobs), _key(terrain, overrides, seed), terrain, overrides, seed))
    digest = hashlib.sha256("".join(j.key for j in jobs).encode()).hexdigest()[:20]
    return StudySpec(name, description, Path(source), tuple(axes), tuple(jobs), digest)


def load_spec(path: str | Path) -> StudySpec:
    """Read a ``meltran-study/1`` TOML file; any problem is a StudyError naming the file and the field."""
    path = Path(path)
    source = str(path)
    if not path.is_file():
        raise StudyError(source, "<file>", "a readable regular file")
    if path.stat().st_size > 1_000_000:
        raise StudyError(source, "<file>", "at most 1 MB")
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError as err:
        raise StudyError(source, "<file>", f"UTF-8 text: {err.reason}") from None
    except tomllib.TOMLDecodeError as err:
        raise StudyError(source, "<toml>", f"valid TOML: {err}") from None
    except RecursionError:
        raise StudyError(source, "<toml>", "valid TOML: nested too deeply") from None
    return parse_spec(data, source, path.resolve().parent)
