"""Records made fast: the event loop builds a few dataclass records per stretch and per step.

A frozen dataclass's generated ``__init__`` stores each field through ``object.__setattr__`` (2-4 us for
the 8-15 fields of a ``Motion``, ``Trace``, ``View`` or ``Phase``; a dozen records a step made them a fifth
of the event loop's cost). ``fast`` builds the same record from fields the caller knows complete and
valid: every field given (checked: a missing or misspelt name raises), no ``__post_init__`` to run. The
record is the one ``cls(**fields)`` makes (equal, hashed, copied and frozen alike).
"""

from __future__ import annotations

import dataclasses
from typing import Any, TypeVar

T = TypeVar("T")

_NAMES: dict[type, frozenset[str]] = {}  # the init fields of each class seen


def fast(cls: type[T], /, **fields: Any) -> T:
    """``cls(**fields)`` for a dataclass ``cls`` without ``__post_init__``, every init field given by name."""
    names = _NAMES.get(cls)
    if names is None:
        if hasattr(cls, "__post_init__"):
            raise TypeError(f"{cls.__name__} has a __post_init__: build it with {cls.__name__}(...)")
        names = _NAMES[cls] = frozenset(f.name for f in dataclasses.fields(cls) if f.init)  # type: ignore[arg-type]
    if fields.keys() != names:
        wrong = sorted(names.symmetric_difference(fields))
        raise TypeError(f"{cls.__name__} needs exactly its fields; wrong or missing: {', '.join(wrong)}")
    record = object.__new__(cls)
    record.__dict__.update(fields)
    return record
