"""Checkpoints of a walk for the browser: a deep copy of a ``walk.Walker`` that shares what cannot change.

The browser keeps copies of the walker as it plays (to scrub back and to edit the ground from the
playhead on); a copy must cost O(1) or O(change), not O(walk so far): the log's records and column blocks,
the robot model, the terrain, the map's long lists of frozen records and the interval sets in its caches
are shared, everything else is copied.
"""

from __future__ import annotations

import copy
from collections.abc import Iterable
from typing import Any, TypeVar

from .intervals import IntervalSet

T = TypeVar("T")


def copy_walker(walker: T, memo: dict[int, Any], shared: Iterable[object], maps: object) -> T:
    """A deep copy of ``walker`` (recorded in ``memo``) sharing ``shared`` and the immutable parts of ``maps``."""
    twin = object.__new__(type(walker))
    memo[id(walker)] = twin
    for part in shared:
        memo.setdefault(id(part), part)
    _share_immutables(maps, memo)
    for name, value in vars(walker).items():
        setattr(twin, name, copy.deepcopy(value, memo))
    return twin


def _share_immutables(obj: object, memo: dict[int, Any]) -> None:
    """Let a deep copy of ``obj`` share what cannot change: its long lists of immutable records are copied
    as lists (not item by item), interval sets in its caches are shared (O(1) checkpoints for the browser)."""
    for value in vars(obj).values():
        if isinstance(value, list) and value and id(value) not in memo and _immutable(value[0], value[-1]):
            memo[id(value)] = list(value)
        elif isinstance(value, dict):
            for item in value.values():
                for part in item if isinstance(item, tuple) else (item,):
                    if isinstance(part, IntervalSet):
                        memo[id(part)] = part


def _immutable(*items: object) -> bool:
    """True for numbers, tuples of numbers and frozen records (what a copy may share)."""
    for item in items:
        frozen = getattr(getattr(type(item), "__dataclass_params__", None), "frozen", False)
        if not (isinstance(item, float | int) or frozen or (isinstance(item, tuple) and _immutable(*item))):
            return False
    return True
