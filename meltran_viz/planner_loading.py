"""Finding a foothold planner by its name (docs/formats.md §6): a built-in's name or ``MODULE:NAME``, imported
from sys.path or the current folder; every failure is a one-line ``PlannerError`` a user can act on (a file's
path given for MODULE is told the module name to write)."""

from __future__ import annotations

import importlib
import os
import sys
import threading
from pathlib import PurePosixPath
from typing import TYPE_CHECKING, Any

from .errors import PlannerError

if TYPE_CHECKING:
    from .planning import Planner

IMPORT_TIMEOUT = 30.0  # [s] wall time a planner's module may take to import (a loop at import is an error, not a hang)

BUILTINS: dict[str, str] = {
    "paper": "meltran_viz.planner:paper",
    "longest_step": "meltran_viz.longest_step:longest_step",
}


def load_planner(name: str) -> Planner:
    """The planner called ``name``: a built-in (``paper``, ``longest_step``) or ``MODULE:NAME``.

    MODULE is imported from sys.path, else from the current folder. Raises
    ``PlannerError`` (one line, naming the planner) when the module
    cannot be imported, has no such name, or the name is not callable.
    """
    target = BUILTINS.get(name, name)
    module_name, sep, attr = target.partition(":")
    if not sep or not module_name or not attr:
        known = ", ".join(BUILTINS)
        raise PlannerError(name, f"not a built-in ({known}) and not MODULE:NAME")
    try:
        module = _import_bounded(module_name)
    except KeyboardInterrupt:
        raise
    except _ImportTimeout:
        raise PlannerError(
            name,
            f"importing '{module_name}' did not finish within {IMPORT_TIMEOUT:g} s (does it loop or wait at import?)",
        ) from None
    except BaseException as err:  # noqa: BLE001 - whatever the user's module does while importing (sys.exit too)
        raise _import_error(name, module_name, attr, err) from None
    planner = getattr(module, attr, None)
    if planner is None:
        raise PlannerError(name, f"module '{module_name}' has no '{attr}'")
    if not callable(planner):
        raise PlannerError(name, f"'{attr}' in '{module_name}' is not callable ({type(planner).__name__})")
    return planner  # type: ignore[no-any-return]


def _import_error(name: str, module_name: str, attr: str, err: BaseException) -> PlannerError:
    """Why the planner's module could not be imported, in one line a user can act on."""
    if isinstance(err, ImportError | TypeError) and (
        module_name.endswith(".py") or "/" in module_name or "\\" in module_name
    ):
        return PlannerError(name, f"MODULE is a module's name, not a file: try {_module_of(module_name, attr)}")
    if isinstance(err, ImportError):
        return PlannerError(name, f"module '{module_name}' not found ({err})")
    return PlannerError(name, f"importing '{module_name}' raised {type(err).__name__}: {err}")


def _module_of(path_text: str, attr: str) -> str:
    """What to write instead of a file's path as MODULE (``examples/my_planner.py`` -> ``examples.my_planner``)."""
    path = PurePosixPath(path_text.replace("\\", "/"))
    path = path.with_suffix("") if path.suffix == ".py" else path
    if path.is_absolute() or ".." in path.parts:
        return f"'{path.name}:{attr}' run from the folder {path.parent}"
    return f"'{'.'.join(path.parts)}:{attr}' (run from this folder)"


class _ImportTimeout(Exception):
    pass


def _import_bounded(module_name: str) -> Any:
    """``_import`` within ``IMPORT_TIMEOUT``: in a thread of its own (daemon: a module that never finishes
    importing keeps it, and the process can still end), whose exception, ``SystemExit`` included, is raised
    here. A module already imported is taken at once."""
    if module_name in sys.modules:
        return _import(module_name)
    box: dict[str, Any] = {}

    def run() -> None:
        try:
            box["module"] = _import(module_name)
        except BaseException as err:  # noqa: BLE001 - handed to the caller, whatever it is
            box["error"] = err

    worker = threading.Thread(target=run, name=f"import {module_name}", daemon=True)
    worker.start()
    worker.join(IMPORT_TIMEOUT)
    if worker.is_alive():
        raise _ImportTimeout(module_name)
    if "error" in box:
        raise box["error"]
    return box["module"]


def _import(module_name: str) -> Any:
    """Import ``module_name``; when it is not on sys.path, from the current folder too (as ``python -m`` would)."""
    try:
        return importlib.import_module(module_name)
    except ModuleNotFoundError as err:
        cwd = os.getcwd()
        if err.name != module_name.split(".")[0] or cwd in sys.path or "" in sys.path:
            raise
        sys.path.append(cwd)  # last: never shadows an installed module
        return importlib.import_module(module_name)
