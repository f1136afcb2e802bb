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
    field = text_field(tab, "2: length [m]")
    field.fill("-1")  # refused: a message by the field, the value in force back in it
    tab.wait_for_selector(".meltran-message", timeout=TIMEOUT)
    message = tab.locator(".meltran-message").first.inner_text()
    assert "length" in message and "keeping 0.3" in message
    tab.wait_for_function("e => e.value === '0.3'", arg=field.element_handle(), timeout=TIMEOUT)


def test_typing_a_length_changes_the_ground_once(tab: Any, playground: Playground) -> None:
    """Typing "0.305" key by key while walking is one ground change (debounced), not one per key."""
    button(tab, "Walk").click()
    wait_status(tab, "Number(s.footholds) >= 2")
    session = next(s for s in playground.sessions.values() if s.playback.playing)
    before = session.runner.generation
    tab.get_by_role("tab", name="Terrain").click()
    field = text_field(tab, "4: length [m]")
    field.select_text()
    field.press_sequentially("0.305", delay=60)  # [ms] between keys, well under the debounce
    deadline = time.monotonic() + 10
    while session.runner.generation == before and time.monotonic() < deadline:
        time.sleep(0.05)
    time.sleep(1.0)  # any further change would have been applied by now
    assert session.runner.generation == before + 1
    assert session.runner.terrain.segments[3].length == pytest.approx(0.305)


def test_a_bad_parameter_is_refused_next_to_its_field(tab: Any) -> None:
    """s_min above s_max gets a message under its field and the walk keeps the old value."""
    tab.get_by_role("tab", name="Params").click()
    text_field(tab, "s_min [m]").fill("0.2")
    tab.wait_for_selector(".meltran-param-error", timeout=TIMEOUT)
    message = tab.locator(".meltran-param-error").first.inner_text()
    assert "s_min" in message and "keeping 0.1" in message
    field = text_field(tab, "s_min [m]")
    tab.wait_for_function("e => e.value === '0.1'", arg=field.element_handle(), timeout=TIMEOUT)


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
    """A screenshot mid-walk has tread colours, and the robot's slate body and orange sensor head where
    the followed hip projects (the camera keeps the robot at the middle of the view, at y_c in height)."""
    button(tab, "Walk").click()
    wait_status(tab, "Number(s.footholds) >= 4")
    button(tab, "Pause").click()
    wait_status(tab, "s.playing === '0'")
    time.sleep(1.0)  # let the renderer catch up
    shot = tmp_path / "walk.png"
    tab.screenshot(path=str(shot))
    rgb = iio.imread(shot)[..., :3].astype(int)
    h, w = rgb.shape[:2]
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    view = np.zeros((h, w), dtype=bool)
    view[:, : int(w * 0.7)] = True  # the 3D view, left of the control panel
    tread = view & (r > 120) & (r > g + 8) & (g > b + 8) & (b > 60)  # beige to brown wood
    assert tread.sum() > 0.05 * view.sum(), f"terrain: {tread.sum()} pixels"
    # The body's slate blue-grey (URDF 0.30 0.33 0.38, shaded) is used by nothing else in the scene:
    # not the black profile dots and motors, the grey ditch floor, the labels or the bright blue map M.
    body = (b > r + 10) & (b < g + 30) & (r < 70) & (b > 40) & (b < 100)
    hip = np.zeros_like(view)
    hip[int(0.2 * h) : int(0.5 * h), w // 2 - 120 : w // 2 + 120] = True  # around the hip: 0.31 h down
    assert (body & hip).sum() > 2000, f"robot body by the hip: {(body & hip).sum()} pixels"
    head = (r > 140) & (g > 70) & (g < 125) & (b < 50) & (r > 1.6 * g)  # the orange sensor head, shaded
    ahead = np.zeros_like(view)
    ahead[int(0.3 * h) : int(0.5 * h), w // 2 : w // 2 + 300] = True  # in front of the hip, at its height
    assert (head & ahead).sum() > 150, f"sensor head: {(head & ahead).sum()} pixels"


SETTLE_MS = 700  # [ms] the browser may deliver a text field's value after a later click: let it arrive first


def name_then_save(tab: Any, name: str) -> None:
    """Type a save name, let its value reach the server, then press Save."""
    text_field(tab, "Name").fill(name)
    tab.wait_for_timeout(SETTLE_MS)
    button(tab, "Save to terrains/").click()


def test_save_asks_before_overwriting(tab: Any, terrains: Path) -> None:
    """Save writes NAME.json into the terrains folder; an existing name needs the Overwrite confirmation."""
    tab.get_by_role("tab", name="Terrain").click()
    name_then_save(tab, "../outside")
    tab.wait_for_selector("text=no '/'", timeout=TIMEOUT)
    assert not (terrains.parent / "outside.json").exists()
    name_then_save(tab, "browser_walk")
    tab.wait_for_selector("text=saved", timeout=TIMEOUT)
    saved = terrains / "browser_walk.json"
    first = saved.read_text()
    text_field(tab, "2: length [m]").fill("0.25")
    tab.wait_for_timeout(SETTLE_MS)
    button(tab, "Save to terrains/").click()
    confirm = button(tab, "Overwrite browser_walk.json")
    confirm.wait_for(timeout=TIMEOUT)
    assert saved.read_text() == first  # not replaced without the confirmation
    text_field(tab, "Name").fill("browser_walk2")  # any other input withdraws the question
    confirm.wait_for(state="hidden", timeout=TIMEOUT)
    name_then_save(tab, "browser_walk")
    confirm.wait_for(timeout=TIMEOUT)
    confirm.click()
    tab.wait_for_selector("text=saved", timeout=TIMEOUT)
    assert '"length": 0.25' in saved.read_text()
    assert '"description": "edited from ' in saved.read_text()
