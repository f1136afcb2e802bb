"""The playground in a real browser (Chromium via Playwright): controls, walking, editing, tabs, pixels."""

from __future__ import annotations

import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import imageio.v3 as iio
import numpy as np
import pytest

from meltran_viz.viz.server import Playground

TIMEOUT = 30_000  # [ms] for anything the tab must show
STATUS = "#meltran-status"


@pytest.fixture
def tab(chromium: Any, playground: Playground) -> Iterator[Any]:
    """A fresh browser tab on the playground, its status readout shown."""
    context = chromium.new_context(viewport={"width": 1280, "height": 800})
    tab = context.new_page()
    tab.goto(f"http://127.0.0.1:{playground.port}/", timeout=TIMEOUT)
    tab.wait_for_selector(STATUS, timeout=TIMEOUT)
    yield tab
    context.close()


def status(tab: Any) -> dict[str, str]:
    """The data-* attributes of the status readout (pattern, footholds, t, playing, exchange, outcome)."""
    return tab.eval_on_selector(STATUS, "e => Object.assign({}, e.dataset)")


def wait_status(tab: Any, condition: str, timeout: int = TIMEOUT) -> dict[str, str]:
    """Wait until the JS ``condition`` on ``s`` (the status dataset) holds; return the status."""
    tab.wait_for_function(
        f"() => {{ const e = document.querySelector('{STATUS}'); if (!e) return false; const s = e.dataset; "
        f"return {condition}; }}",
        timeout=timeout,
    )
    return status(tab)


def button(tab: Any, label: str) -> Any:
    return tab.get_by_role("button", name=label, exact=True)


def text_field(tab: Any, label: str) -> Any:
    """The input of a viser text field, found by its label."""
    row = f"xpath=//label[normalize-space(.)='{label}']/ancestor::div[contains(@class,'mantine-Flex-root')][1]"
    return tab.locator(f"{row}//input")


def m_at_end(tab: Any) -> str:
    tab.get_by_role("tab", name="Explain").click()
    return tab.locator("#meltran-map").get_attribute("data-m-end", timeout=TIMEOUT)


def test_controls_and_status_readout(tab: Any) -> None:
    """The four buttons and the status readout are there; a new tab stands at t = 0 on pattern I."""
    for label in ("Walk", "Pause", "Step", "Reset"):
        assert button(tab, label).is_visible()
    text = tab.locator(STATUS).inner_text()
    assert "Pattern: I" in text and "Footholds: 1" in text
    s = status(tab)
    assert (s["pattern"], s["footholds"], s["t"], s["playing"]) == ("I", "1", "0.000", "0")


def test_walk_grows_the_footholds_and_changes_the_pattern(tab: Any) -> None:
    """After Walk the foothold count grows and the pattern leaves I (start) for II (walking)."""
    button(tab, "Walk").click()
    s = wait_status(tab, "Number(s.footholds) >= 3 && s.pattern !== 'I'")
    assert s["playing"] == "1" and s["pattern"] in ("II", "III", "IV")
    later = wait_status(tab, f"Number(s.footholds) > {s['footholds']}")
    assert float(later["t"]) > float(s["t"])
    button(tab, "Pause").click()
    paused = wait_status(tab, "s.playing === '0'")
    time.sleep(0.5)
    assert status(tab)["t"] == paused["t"]


def test_step_pauses_at_each_exchange(tab: Any) -> None:
    """Step runs to the next support exchange and pauses there; the next Step to the one after."""
    for k in (1, 2):
        button(tab, "Step").click()
        s = wait_status(tab, f"s.playing === '0' && s.exchange === '{k}'")
        assert s["footholds"] == str(k + 1)
    assert "paused at support exchange 2" in tab.locator(STATUS).inner_text()
    button(tab, "Reset").click()
    s = wait_status(tab, "s.t === '0.000'")
    assert s["footholds"] == "1"


def test_editing_a_segment_changes_the_landing_area_map(tab: Any) -> None:
    """A longer second tread moves its step edges: M at the end of the simulated walk changes."""
    before = m_at_end(tab)
    assert before.startswith("[")
    tab.get_by_role("tab", name="Terrain").click()
    field = text_field(tab, "2: length [m]")
    field.fill("0.30")
    tab.get_by_role("tab", name="Explain").click()
    tab.wait_for_function(
        "before => { const e = document.querySelector('#meltran-map'); return e && e.dataset.mEnd !== before; }",
        arg=before,
        timeout=TIMEOUT,
    )
    assert m_at_end(tab) != before
    tab.get_by_role("tab", name="Terrain").click()
    text_field(tab, "2: length [m]").fill("-1")  # refused: a message by the field, the map as it was
    tab.wait_for_selector(".meltran-message", timeout=TIMEOUT)
    assert "length" in tab.locator(".meltran-message").first.inner_text()


def test_a_bad_parameter_is_refused_next_to_its_field(tab: Any) -> None:
    """s_min above s_max gets a message under its field and the walk keeps the old value."""
    tab.get_by_role("tab", name="Params").click()
    text_field(tab, "s_min [m]").fill("0.2")
    tab.wait_for_selector(".meltran-param-error", timeout=TIMEOUT)
    message = tab.locator(".meltran-param-error").first.inner_text()
    assert "s_min" in message and "keeping 0.1" in message


def test_two_tabs_are_independent_and_closing_one_frees_it(tab: Any, chromium: Any, playground: Playground) -> None:
    """Walking and editing in one tab leaves another tab at rest with its own map; a closed tab's session ends."""
    context = chromium.new_context(viewport={"width": 1280, "height": 800})
    other = context.new_page()
    other.goto(f"http://127.0.0.1:{playground.port}/", timeout=TIMEOUT)
    other.wait_for_selector(STATUS, timeout=TIMEOUT)
    assert len(playground.sessions) >= 2
    m_other = m_at_end(other)
    button(tab, "Walk").click()
    wait_status(tab, "Number(s.footholds) >= 3")
    tab.get_by_role("tab", name="Terrain").click()
    text_field(tab, "3: length [m]").fill("0.35")
    time.sleep(1.0)
    s = status(other)
    assert (s["t"], s["footholds"], s["playing"]) == ("0.000", "1", "0")
    assert m_at_end(other) == m_other
    count = len(playground.sessions)
    context.close()
    deadline = time.monotonic() + 15
    while len(playground.sessions) >= count and time.monotonic() < deadline:
        time.sleep(0.1)
    assert len(playground.sessions) == count - 1


def test_screenshot_shows_the_robot_and_the_terrain(tab: Any, tmp_path: Path) -> None:
    """A screenshot mid-walk has tread colours and the robot's dark body and blue/red feet in the 3D view."""
    button(tab, "Walk").click()
    wait_status(tab, "Number(s.footholds) >= 4")
    button(tab, "Pause").click()
    wait_status(tab, "s.playing === '0'")
    time.sleep(1.0)  # let the renderer catch up
    shot = tmp_path / "walk.png"
    tab.screenshot(path=str(shot))
    rgb = iio.imread(shot)[..., :3].astype(int)
    view = rgb[:, : int(rgb.shape[1] * 0.7)]  # the 3D view, left of the control panel
    r, g, b = view[..., 0], view[..., 1], view[..., 2]
    tread = (r > 120) & (r > g + 8) & (g > b + 8) & (b > 60)  # beige to brown wood
    body = (r < 90) & (g < 95) & (b < 110) & (np.abs(r - b) < 40)  # dark grey body and black motors
    left_foot = (b > r + 60) & (b > 120)  # blue sole (and the blue landing-area map)
    area = view.shape[0] * view.shape[1]
    assert tread.sum() > 0.05 * area, f"terrain: {tread.sum()} pixels"
    assert body.sum() > 0.002 * area, f"robot: {body.sum()} pixels"
    assert left_foot.sum() > 50, f"blue: {left_foot.sum()} pixels"


def test_save_asks_before_overwriting(tab: Any, terrains: Path) -> None:
    """Save writes NAME.json into the terrains folder; an existing name needs the Overwrite confirmation."""
    tab.get_by_role("tab", name="Terrain").click()
    text_field(tab, "Name").fill("../outside")
    button(tab, "Save to terrains/").click()
    tab.wait_for_selector("text=no '/'", timeout=TIMEOUT)
    assert not (terrains.parent / "outside.json").exists()
    text_field(tab, "Name").fill("browser_walk")
    button(tab, "Save to terrains/").click()
    tab.wait_for_selector("text=saved", timeout=TIMEOUT)
    saved = terrains / "browser_walk.json"
    first = saved.read_text()
    text_field(tab, "2: length [m]").fill("0.25")
    button(tab, "Save to terrains/").click()
    confirm = button(tab, "Overwrite browser_walk.json")
    confirm.wait_for(timeout=TIMEOUT)
    assert saved.read_text() == first  # not replaced without the confirmation
    confirm.click()
    tab.wait_for_selector("text=saved", timeout=TIMEOUT)
    assert '"length": 0.25' in saved.read_text()
