"""The ground map's checkpoint copy (the browser copies the walker every half second of simulated time).

O(1) in the length of the walk: the sorted points share their frozen chunks (``map_points.SortedPoints``),
the profile its full chunks (``ground_profile.SensedProfile``); the short lists are copied flat (in C, not item by
item), the step judge's and the noise gauge's too (their records are floats and tuples); the rest deep.
"""

from __future__ import annotations

import copy
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .ground_map import GroundMap

_FLAT = frozenset(("_m", "detections", "_chain_x", "_chain_z"))  # lists of floats or intervals


def copy_map(gm: GroundMap, memo: dict[int, Any]) -> GroundMap:
    """A copy of ``gm`` that goes its own way; the profile is the log's copy when the log was copied first."""
    twin = copy.copy(gm)
    memo[id(gm)] = twin
    for name, value in vars(gm).items():
        if name in _FLAT:
            setattr(twin, name, list(value))
        elif name == "_found":
            twin._found = set(value)
        elif name == "_cache":
            twin._cache = dict(value)  # of immutable interval sets
        elif name not in ("_steps", "noise"):
            setattr(twin, name, copy.deepcopy(value, memo))
    twin._steps, twin.noise = _copied(gm._steps, memo), _copied(gm.noise, memo)
    return twin


def _copied(part: Any, memo: dict[int, Any]) -> Any:
    """A copy of ``part`` (the step judge, the noise gauge): numbers and tuples shared, lists of them copied
    flat, anything else deep."""
    twin = copy.copy(part)
    memo[id(part)] = twin
    names = getattr(type(part), "__slots__", None) or list(vars(part))
    for name in names:
        value = getattr(part, name, None)
        if value is None or isinstance(value, float | int | str | tuple):
            continue
        if isinstance(value, list) and (not value or isinstance(value[0], float | tuple)):
            setattr(twin, name, list(value))  # floats or (x_lo, x_hi) brackets [m]
        else:
            setattr(twin, name, copy.deepcopy(value, memo))
    return twin
