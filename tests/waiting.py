"""Waiting on a condition with a deadline: the one way the tests wait (never a sleep, then a read)."""

from __future__ import annotations

import asyncio
import subprocess
import time
from collections.abc import Callable
from typing import TypeVar

T = TypeVar("T")
POLL = 0.02  # [s] between two checks


def wait_until(check: Callable[[], T], timeout: float = 30.0, what: str = "") -> T:
    """Poll ``check()`` until it returns something truthy; return that value (AssertionError after ``timeout`` [s])."""
    deadline = time.monotonic() + timeout
    while True:
        value = check()
        if value:
            return value
        if time.monotonic() > deadline:
            raise AssertionError(f"not within {timeout} s: {what or check}")
        time.sleep(POLL)


async def wait_until_async(check: Callable[[], T], timeout: float = 30.0, what: str = "") -> T:
    """:func:`wait_until` inside an event loop (the loop runs between two checks); TimeoutError after ``timeout``."""
    deadline = time.monotonic() + timeout
    while True:
        value = check()
        if value:
            return value
        if time.monotonic() > deadline:
            raise TimeoutError(f"waited {timeout} s for {what or check}")
        await asyncio.sleep(POLL)


def banner_line(app: subprocess.Popen[str], marker: str = "meltran_viz playground") -> str:
    """The first line of the app's stdout holding ``marker`` (viser prints its banner first), or '' at its end."""
    assert app.stdout is not None
    line = ""
    for _ in range(50):
        line = app.stdout.readline()
        if marker in line or not line:
            break
    return line
