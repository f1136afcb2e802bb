"""The terrain file, format ``meltran-terrain/1`` (docs/formats.md §1): reading, checking and writing it.

Segments are laid left to right from ``x0``, each a tread of some height or a
ditch (``height`` null), with a ``start`` foothold and a ``goal``. Unknown keys,
keys given twice and values of the wrong kind are refused with a
``TerrainError`` naming the file, the field and what was expected; a file is
written atomically (``files.write_atomic``).
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .errors import TerrainError, TerrainExistsError, safe_text
from .files import MAX_FILE_BYTES, FileTooLarge, NotRegularFile, read_bounded, write_atomic
from .terrain_checks import MAX_NAME, MAX_SEGMENTS, START_DEFAULT, X0_DEFAULT, show

if TYPE_CHECKING:
    from .terrain import Segment, Terrain

FORMAT = "meltran-terrain/1"
TOP_KEYS = ("format", "name", "description", "x0", "start", "goal", "segments")
SEGMENT_KEYS = ("length", "height")


class _Twice(dict):
    """A JSON object that names the key ``twice`` more than once (json would keep the last one silently)."""

    twice = ""


def _no_duplicate_keys(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    """json's object hook: the object, marked ``_Twice`` when a key repeats (linear: 90,000 keys hung it)."""
    data = dict(pairs)
    if len(data) == len(pairs):
        return data
    seen: set[str] = set()
    marked = _Twice(data)
    marked.twice = next(k for k, _ in pairs if k in seen or seen.add(k))  # type: ignore[func-returns-value]
    return marked


def _twice_field(data: object) -> str | None:
    """The field of the first key given twice (``segments[2].height``), in document order; None if none."""
    stack: list[tuple[object, str]] = [(data, "")]
    while stack:
        node, path = stack.pop()
        if isinstance(node, _Twice):
            return f"{path}.{_key(node.twice)}" if path else _key(node.twice)
        if isinstance(node, dict):
            stack += reversed([(v, f"{path}.{_key(k)}" if path else _key(k)) for k, v in node.items()])
        elif isinstance(node, list):
            stack += reversed([(v, f"{path}[{i}]") for i, v in enumerate(node)])
    return None


def terrain_from_dict(cls: type[Terrain], data: object, source: str = "<terrain>") -> Terrain:
    """Build and validate a terrain from a parsed ``meltran-terrain/1`` document."""
    if not isinstance(data, dict):
        raise TerrainError(source, "<top>", f"a JSON object with keys {', '.join(TOP_KEYS)}, got {show(data)}")
    _refuse_unknown(data, TOP_KEYS, "", source)
    if "format" not in data:
        raise TerrainError(source, "format", f'required: "{FORMAT}"')
    if data["format"] != FORMAT:
        raise TerrainError(source, "format", f'"{FORMAT}", got {show(data["format"])}')
    for key in ("goal", "segments"):
        if key not in data:
            raise TerrainError(source, key, "required" + (": a number [m]" if key == "goal" else ""))
    raw = data["segments"]
    if not isinstance(raw, list) or not raw:
        raise TerrainError(source, "segments", f"a non-empty list of segment objects, got {show(raw)}")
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


def load_terrain(cls: type[Terrain], path: str | Path) -> Terrain:
    """Read and validate a terrain file; any problem is a TerrainError naming the file."""
    source = str(path)
    try:
        text = read_bounded(path, MAX_FILE_BYTES).decode("utf-8-sig")  # a BOM (Windows editors) is no error
    except UnicodeDecodeError as err:
        raise TerrainError(source, "<file>", f"UTF-8 text: {err.reason} at byte {err.start}") from None
    except (NotRegularFile, FileTooLarge) as err:
        expected = f"a regular terrain file of at most {MAX_FILE_BYTES} bytes: {err}"
        raise TerrainError(source, "<file>", expected) from None
    except OSError as err:
        raise TerrainError(source, "<file>", f"a readable file: {err.strerror or err}") from None
    try:
        data = json.loads(text, object_pairs_hook=_no_duplicate_keys)
    except json.JSONDecodeError as err:
        expected = f"valid JSON: {err.msg} at line {err.lineno} column {err.colno}"
        raise TerrainError(source, "<json>", expected) from None
    except RecursionError:
        raise TerrainError(source, "<json>", "valid JSON: nested too deeply") from None
    except ValueError as err:  # an integer of more than 4300 digits
        raise TerrainError(source, "<json>", f"valid JSON numbers: {err}") from None
    twice = _twice_field(data)
    if twice is not None:
        raise TerrainError(source, twice, "each key once in its object (found it twice)")
    terrain = cls.from_dict(data, source)
    if not terrain.name:  # a file without a name is called after itself
        terrain = dataclasses.replace(terrain, name=safe_text(Path(path).stem, MAX_NAME))
    return terrain


def terrain_to_dict(terrain: Terrain) -> dict[str, Any]:
    """The ``meltran-terrain/1`` document of this terrain, "format" first."""
    return {
        "format": FORMAT,
        "name": terrain.name,
        "description": terrain.description,
        "x0": terrain.x0,
        "start": terrain.start,
        "goal": terrain.goal,
        "segments": [{"length": s.length, "height": s.height} for s in terrain.segments],
    }


def save_terrain(terrain: Terrain, path: str | Path, *, overwrite: bool = False) -> None:
    """Write the terrain file atomically (``files.write_atomic``): a temporary file, fsync, then a link or rename.

    A new file is created exclusively: if another writer creates ``path``
    first (or it exists), this raises ``TerrainExistsError`` and writes
    nothing; ``overwrite`` replaces it. A failed save leaves the old file as
    it was and no temporary file behind.
    """
    path, source = Path(path), str(path)
    try:
        write_atomic(path, _dumps(terrain_to_dict(terrain)), overwrite=overwrite)
    except FileExistsError:
        raise TerrainExistsError(source, "<file>", "a new file: it exists already (pass overwrite=True)") from None
    except OSError as err:
        raise TerrainError(source, "<file>", f"a writable file: {err.strerror or err}") from err


def _key(key: str) -> str:
    """A JSON key as a field name: as it is if it reads as a name, else in JSON quotes ("" for the empty key)."""
    return key if key.isidentifier() else json.dumps(key[:60])


def _refuse_unknown(data: dict, allowed: tuple[str, ...], prefix: str, source: str) -> None:
    for key in data:
        if key not in allowed:
            raise TerrainError(source, f"{prefix}{_key(key)}", f"no such key; allowed keys: {', '.join(allowed)}")


def _segment_from_dict(item: object, field: str, source: str) -> Segment:
    from .terrain import Segment  # noqa: PLC0415 (terrain.py imports this module)

    if not isinstance(item, dict):
        raise TerrainError(source, field, f'an object {{"length": ..., "height": ...}}, got {show(item)}')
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
