"""The engine's compiled kernels (meltran_viz/_c/*.c, built by setup.py at install) and their switch.

Each kernel does one hot loop of the walk in C, with the same IEEE operations in the same order as the Python
code it mirrors (setup.py forbids fused multiply-adds and reassociation), so a walk on the kernels is the walk
on the Python code; ``tests/test_native.py`` and each kernel's own tests compare the two. The Python code stays
the reference and the fallback: a machine without a C compiler installs the package without kernels and walks
on it, as does anyone who sets ``MELTRAN_NATIVE=0`` (read at import). ``load(name)`` gives the kernel module
``meltran_viz._c_<name>`` or None.
"""

from __future__ import annotations

import importlib
import os
from types import ModuleType

ENABLED = os.environ.get("MELTRAN_NATIVE", "1").strip() not in ("0", "off", "no", "false")
# every meltran_viz/_c/<name>.c (tests/test_native.py checks the list against the folder)
_KERNELS = ("loop", "maps", "probe", "recorder", "swing")


def load(name: str) -> ModuleType | None:
    """The compiled kernel ``meltran_viz._c_<name>``, or None (switched off, or not built on this machine)."""
    if not ENABLED:
        return None
    try:
        return importlib.import_module(f"meltran_viz._c_{name}")
    except ImportError:
        return None


def status() -> str:
    """One line for ``meltran-viz --version`` and the benchmarks: which kernels this install walks on."""
    if not ENABLED:
        return "kernels: off (MELTRAN_NATIVE=0), pure Python"
    built = [name for name in _KERNELS if load(name) is not None]
    if len(built) == len(_KERNELS):
        return f"kernels: compiled ({', '.join(built)})"
    missing = [name for name in _KERNELS if name not in built]
    return f"kernels: missing {', '.join(missing)} (no C compiler at install?), pure Python for those"
