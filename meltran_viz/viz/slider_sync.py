"""A slider that both the user and the session loop move (Time, Speed), without losing what the user sent.

viser sets a handle's value from the tab's message on its event loop and then
runs a plain callback later, in its thread pool. The session loop writes the
playhead into the Time slider 40 times a second from its own thread: when it
wrote between the two (a busy machine delays the pool), the callback read the
session's value, not the user's, and the typed time was lost. Here:

- the user's value is read by an async callback, which viser awaits on its
  event loop in the same step that set the value (nothing runs in between);
- the session's writes are posted to that event loop too, so they never land
  between viser setting a value and this callback reading it;
- a write is skipped while a value the user sent has not yet been applied by
  the session (it was computed before the session saw it).
"""

from __future__ import annotations

import asyncio
import contextlib
from collections.abc import Callable

import viser

from .inputs import Input

MakeInput = Callable[[float, int], Input]  # (value, its sequence number) -> the input to emit


class SyncedSlider:
    """``handle`` moved by the user (emitting ``make(value, seq)``) and by ``show`` (from the session)."""

    def __init__(
        self,
        handle: viser.GuiSliderHandle[float],
        emit: Callable[[Input], None],
        make: MakeInput,
        loop: asyncio.AbstractEventLoop,
    ) -> None:
        self.handle, self._emit, self._make, self._loop = handle, emit, make, loop
        self._sent = 0  # values the user sent (counted on the event loop)
        self._applied = 0  # the sequence number of the last one the session applied (session thread)
        self._posted: tuple[float | None, float, int] | None = None  # the last write posted
        handle.on_update(self._moved)

    async def _moved(self, event: viser.GuiEvent) -> None:
        """On viser's event loop, right after it set the value the tab sent."""
        if event.client is None:  # the server's own write
            return
        self._sent += 1
        self._emit(self._make(float(self.handle.value), self._sent))

    def applied(self, seq: int) -> None:
        """The session applied the user's value number ``seq`` (session thread)."""
        self._applied = max(self._applied, seq)

    def show(self, value: float, top: float | None = None) -> None:
        """Move the slider to ``value`` (and its maximum to ``top``), from the session thread."""
        key = (top, value, self._applied)
        if key == self._posted:
            return
        self._posted = key
        with contextlib.suppress(RuntimeError):  # the event loop is closed: the server is stopping
            self._loop.call_soon_threadsafe(self._write, value, top, self._applied)

    def _write(self, value: float, top: float | None, applied: int) -> None:
        """On the event loop: write, unless the user sent a value the session had not applied yet."""
        if top is not None and abs(self.handle.max - top) > 1e-9:
            self.handle.max = top
        if self._sent != applied:
            return  # the session will apply it and post again
        if abs(float(self.handle.value) - value) > 1e-9:
            self.handle.value = value  # type: ignore[misc]
