"""The playground at a phone's width (390x844) in a real browser: the robot stands above viser's bottom panel."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from meltran_viz.viz.server import Playground
from tests.browser.test_app import (
    STATUS,
    TIMEOUT,
    _pixels,
    assert_camera_framed,
    new_context,
    session_of,
    wait_until,
)

SHOTS = Path(__file__).resolve().parents[2] / "build" / "screenshots"  # not committed (.gitignore: build/)
PHONE = (390, 844)  # [px] a phone's viewport


def _above_panel(masks: np.ndarray, panel_top: float) -> str:
    """'' when the robot's body and the ground it stands on are seen above the panel, else what is wrong."""
    body, _, tread = masks[:, : int(panel_top), :]
    if body.sum() < 500:
        return f"robot's body not seen above the panel: {body.sum()} px"
    rows = np.nonzero(tread.any(axis=1))[0]
    if len(rows) == 0 or rows.min() > panel_top - 20:
        return "the ground under the robot's feet is not seen above the panel"
    return ""


def test_at_phone_width_the_robot_and_its_ground_stand_above_the_panel(
    chromium: Any, playground: Playground, tmp_path: Path
) -> None:
    """At 390x844 the camera is framed for the narrow canvas (farther, looking lower), so the robot's body
    and the ground under its feet are drawn above viser's bottom panel, not under it."""
    context = new_context(chromium, *PHONE)
    tab = context.new_page()
    try:
        tab.goto(f"http://127.0.0.1:{playground.port}/", timeout=TIMEOUT)
        tab.wait_for_selector(STATUS, state="attached", timeout=TIMEOUT)
        session = session_of(tab, playground)
        wait_until(lambda: session.framed == PHONE, what=f"the camera framed for {PHONE}")
        assert_camera_framed(session, PHONE)
        panel_top = tab.locator("#meltran-intro").bounding_box()["y"] - 40  # the panel's title bar above it
        assert panel_top > 0.25 * PHONE[1]
        deadline = time.monotonic() + TIMEOUT / 1000
        while problem := _above_panel(_pixels(tab, tmp_path / "phone.png"), panel_top):  # drawn once received
            if time.monotonic() > deadline:
                pytest.fail(problem)
        SHOTS.mkdir(parents=True, exist_ok=True)
        tab.screenshot(path=str(SHOTS / "phone_390x844.png"))
    finally:
        context.close()
