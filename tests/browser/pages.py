"""What every browser test shares: the deadline, the status readout, and a fresh tab on the playground."""

from __future__ import annotations

import os
from typing import Any

TIMEOUT = 120_000  # [ms] for anything the tab must show (generous: CI machines are busy; a pass is quick)
STATUS = "#meltran-status"
THROTTLE = "MELTRAN_CPU_THROTTLE"  # env var: slow each tab's CPU this many times (CDP), to hunt flakes; off unset


def new_context(chromium: Any, width: int, height: int) -> Any:
    """A browser context of this viewport whose every action and wait may take up to TIMEOUT."""
    context = chromium.new_context(viewport={"width": width, "height": height})
    context.set_default_timeout(TIMEOUT)
    rate = float(os.environ.get(THROTTLE, "1") or "1")
    if rate > 1:  # a slow machine's browser: every page of this context runs its scripts ``rate`` times slower
        context.on("page", lambda page: _throttle(context, page, rate))
    return context


def _throttle(context: Any, page: Any, rate: float) -> None:
    """Slow ``page``'s CPU ``rate`` times (Chromium's DevTools emulation), as on a loaded machine; the
    DevTools session is kept with the page (the emulation ends with it)."""
    page.meltran_cdp = context.new_cdp_session(page)
    page.meltran_cdp.send("Emulation.setCPUThrottlingRate", {"rate": rate})


def open_tab(chromium: Any, port: int, width: int = 1280, height: int = 800) -> tuple[Any, Any]:
    """(context, page): a fresh tab of this viewport on the playground at ``port``, its status readout there."""
    context = new_context(chromium, width, height)
    page = context.new_page()
    page.goto(f"http://127.0.0.1:{port}/", timeout=TIMEOUT)
    page.wait_for_selector(STATUS, state="attached", timeout=TIMEOUT)
    return context, page


def text_field(tab: Any, label: str) -> Any:
    """The input of a viser text field, found by its label."""
    row = f"xpath=//label[normalize-space(.)='{label}']/ancestor::div[contains(@class,'mantine-Flex-root')][1]"
    return tab.locator(f"{row}//input")
