"""Records made fast: the event loop builds a few dataclass records per stretch and per step.

A frozen dataclass's generated ``__init__`` stores each field through ``object.__setattr__`` (2-4 us for
the 8-15 fields of a ``Motion``, ``Trace``, ``View`` or ``Phase``; a dozen records a step made them a fifth
of the event loop's cost). ``maker(cls)`` returns a function that builds the same record from keyword
arguments, one for every field (a missing or misspelt one is the usual ``TypeError``), storing them straight
into the record's ``__dict__``; a class with a ``__post_init__`` (which checks or derives something) is
refused. The record is the one ``cls(**fields)`` makes: equal, hashed, copied and frozen alike.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any, TypeVar

T = TypeVar("T")

_MAKERS: dict[tuple[type, bool], Callable[..., Any]] = {}


def maker(cls: type[T], positional: bool = False) -> Callable[..., T]:
    """The builder of ``cls`` records: ``maker(cls)(**fields)`` is ``cls(**fields)`` with every init field given;
    ``maker(cls, positional=True)(*fields)`` takes them in the order of the class's fields."""
    made = _MAKERS.get((cls, positional))
    if made is None:
        if not dataclasses.is_dataclass(cls) or hasattr(cls, "__post_init__"):
            raise TypeError(f"{cls.__name__} is not a plain dataclass record: build it with {cls.__name__}(...)")
        names = [f.name for f in dataclasses.fields(cls) if f.init]
        if any(name.startswith("__") for name in names):
            raise TypeError(f"{cls.__name__} has a field named like the builder's own locals")
        stores = "".join(f"    __fields[{name!r}] = {name}\n" for name in names)
        star = "" if positional else "*, "
        head = f"def make_{cls.__name__}({star}{', '.join(names)}):\n    __record = __new(__cls)\n"
        source = f"{head}    __fields = __record.__dict__\n{stores}    return __record\n"
        scope: dict[str, Any] = {"__new": object.__new__, "__cls": cls}
        exec(source, scope)  # noqa: S102 - as dataclasses builds __init__: code from the class's own field names
        made = _MAKERS[cls, positional] = scope[f"make_{cls.__name__}"]
    return made
