"""benchmarks/compiled_modules.py's own parts: its augmenting .pxd files (benchmarks/pxd/) name modules of the
engine and what those modules define, and its bit-for-bit comparison names every part of a walk that differs.
(The compilation itself takes minutes: the script is run by hand, docs/performance.md.)"""

from __future__ import annotations

import importlib
import re
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "benchmarks"))
import compiled_modules as cm  # noqa: E402

_CLASS = re.compile(r"^cdef class (\w+)")
_FUNCTION = re.compile(r"^(\s*)c(?:p)?def\s+(?:[\w.]+\s+)?(\w+)\s*\(")


def test_every_pxd_augments_a_module_and_names_only_what_it_defines() -> None:
    """Each benchmarks/pxd/NAME.pxd (but the ``_cmath`` header) goes with meltran_viz/NAME.py, and each function,
    class and method it declares is one the module defines (a renamed one would fail the compilation or leave
    the new one untyped)."""
    names = cm.typed_modules()
    assert names and "_cmath" not in names
    for name in names:
        module = importlib.import_module(f"meltran_viz.{name}")
        owner: object = module
        for line in (cm.PXD / f"{name}.pxd").read_text().splitlines():
            if found := _CLASS.match(line):
                owner = getattr(module, found[1])  # (AttributeError: no such class)
            elif found := _FUNCTION.match(line):
                where = owner if found[1] else module
                assert hasattr(where, found[2]), f"{name}.pxd declares {found[2]}: not in {where}"
            elif line and not line[0].isspace():
                owner = module


def test_differences_name_each_part_that_differs_or_is_missing() -> None:
    """The comparison of two variants' digests is empty only when every course's every part is equal; else it
    names each differing or missing part as "course: part", with the exception's name where the variant failed
    to make that part (a compiled class that cannot be copied or pickled)."""
    base = {"a": {"end": "1", "maps": "2"}, "b": {"end": "3"}}
    assert cm.differences(base, {"a": {"end": "1", "maps": "2"}, "b": {"end": "3"}}) == []
    assert cm.differences(base, {"a": {"end": "1", "maps": "x"}, "b": {"end": "3"}}) == ["a: maps"]
    assert cm.differences(base, {"a": {"end": "1", "maps": "2"}}) == ["b: end"]
    assert cm.differences(base, {"a": {"maps": "2"}, "b": {"end": "4"}}) == ["a: end", "b: end"]
    failed = {"a": {"end": "1", "maps": "failed:TypeError"}, "b": {"end": "3"}}
    assert cm.differences(base, failed) == ["a: maps (failed:TypeError)"]
