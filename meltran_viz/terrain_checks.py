"""The values of an HC terrain and their checks: finite, bounded numbers and short printable text.

A refusal is a ``TerrainError`` naming the field and what was expected
(docs/formats.md §1); ``show`` spells the offending value as a message shows
it. Used by ``terrain.py`` (the terrain as a whole) and ``terrain_file.py``
(the file format).
"""

from __future__ import annotations

import json
import math

from .errors import TerrainError, safe_text

X0_DEFAULT = -0.30  # [m]
START_DEFAULT = 0.0  # [m]
MAX_COORDINATE = 1000.0  # [m] no length or position in a terrain file may exceed this
MAX_HEIGHT = 10.0  # [m] no tread lies further than this above or below z = 0
MIN_LENGTH = 1e-4  # [m] shortest segment (well below the sensor's 1 cm sample spacing)
MAX_SEGMENTS = 1000  # [-] most segments a terrain may have
MAX_NAME = 120  # [chars] longest terrain name (one line)
MAX_DESCRIPTION = 4000  # [chars] longest description


def show(value: object) -> str:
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


def number(value: object, field: str, unit: str = "[m]", bound: float = MAX_COORDINATE) -> float:
    """``value`` as a finite float within +-``bound``, or a TerrainError; booleans are not numbers."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise TerrainError("<terrain>", field, f"a number {unit}, got {show(value)}")
    if isinstance(value, float) and not math.isfinite(value):
        raise TerrainError("<terrain>", field, f"a finite number {unit}, got {show(value)}")
    if abs(value) > bound:  # exact for ints of any size: no OverflowError
        raise TerrainError("<terrain>", field, f"a number within +-{bound:g} {unit}, got {show(value)}")
    return float(value)


def text(value: object, field: str, limit: int, one_line: bool) -> str:
    if not isinstance(value, str):
        raise TerrainError("<terrain>", field, f"a string, got {show(value)}")
    if len(value) > limit:
        raise TerrainError("<terrain>", field, f"at most {limit} characters, got {len(value)}")
    if one_line and not all(ch.isprintable() for ch in value):
        raise TerrainError("<terrain>", field, f"one line of printable text, got {show(value)}")
    return value
