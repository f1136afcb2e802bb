"""The safety net of a browser tab: what a callback or the session loop raises is shown, not fatal.

viser runs plain GUI callbacks in a thread pool and prints the traceback of any
that raises; the tab learns nothing. ``guarded`` wraps a callback (run on viser's
event loop instead, in order: see its docstring) so that an
exception becomes one line in the server log (at most one a second per tab,
the rest counted) and one red notification in the tab that caused it (the
same line not again within a second), and the session goes on. ``report`` does the same for the
session loop.
"""

from __future__ import annotations

import contextlib
import functools
import sys
import threading
import time
from collections.abc import Callable
from typing import Any, TypeVar

import viser

from ..errors import MeltranError, one_line

NOTICE_SECONDS = 8.0  # [s] a notification closes itself after this long
LOG_EVERY = 1.0  # [s] at most one log line per tab and interval (the rest are counted)

F = TypeVar("F", bound=Callable[..., Any])
_lock = threading.Lock()
_last_logged: dict[tuple[int, int], tuple[float, int]] = {}  # tab -> (time of the last line [s], lines held back)
_last_shown: dict[tuple[int, int], tuple[str, float]] = {}  # tab -> (last line shown in the tab, when [s])


def describe(err: BaseException) -> str:
    """One printable line for an exception: a refusal as it reads, anything else with its type."""
    if isinstance(err, MeltranError):
        return one_line(err)
    return one_line(f"{type(err).__name__}: {err}")


def report(client: viser.ClientHandle | None, where: str, err: BaseException) -> str:
    """Log one line for ``err`` raised in ``where`` and show it in ``client``'s tab; returns the line."""
    line = one_line(f"{where}: {describe(err)}")
    client_id = client.client_id if client is not None else -1
    tab = (id(client), client_id)  # per tab: client ids restart at 0 in every server of the process
    _log(tab, line)
    if client is not None and _fresh(tab, line):
        with contextlib.suppress(Exception):  # the tab may be gone
            client.add_notification(
                "Refused", line, auto_close_seconds=NOTICE_SECONDS, color="red", with_close_button=True
            )
    return line


def _fresh(tab: tuple[int, int], line: str) -> bool:
    """False if this tab was shown this very line less than ``LOG_EVERY`` ago (a flood of one error)."""
    now = time.monotonic()
    with _lock:
        if len(_last_shown) > 1024:
            _last_shown.clear()
        last_line, at = _last_shown.get(tab, ("", -1e9))
        if line == last_line and now - at < LOG_EVERY:
            return False
        _last_shown[tab] = (line, now)
    return True


def _log(tab: tuple[int, int], line: str) -> bool:
    """Print ``line`` unless this tab had a line less than ``LOG_EVERY`` ago; True if printed."""
    now = time.monotonic()
    with _lock:
        last, held = _last_logged.get(tab, (-1e9, 0))
        if now - last < LOG_EVERY:
            _last_logged[tab] = (last, held + 1)
            return False
        if len(_last_logged) > 1024:  # ids of tabs long gone
            _last_logged.clear()
        _last_logged[tab] = (now, 0)
    more = f" ({held} more held back)" if held else ""
    print(f"meltran_viz: tab {tab[1]}: {line}{more}", file=sys.stderr)
    return True


def guarded(callback: F, where: str = "") -> F:
    """``callback`` for a viser GUI event, made safe: an exception is reported to the event's tab.

    It runs on viser's event loop (an async callback, which viser awaits in the step that set the
    control's value from the tab's message), not in viser's thread pool: there a busy machine ran
    callbacks late and in no set order, so two keys typed in a row, or a value typed and then a
    button, could reach the session out of order or with a later value. ``callback`` must be quick
    (the playground's only emit an input).
    """
    name = where or getattr(callback, "__name__", "callback")

    @functools.wraps(callback)
    async def safe(*args: Any, **kwargs: Any) -> Any:
        try:
            return callback(*args, **kwargs)
        except Exception as err:
            event = args[0] if args else None
            report(getattr(event, "client", None), name, err)
            return None

    return safe  # type: ignore[return-value]
