"""The playground in a real browser (Chromium via Playwright): controls, walking, editing, tabs, pixels."""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

import imageio.v3 as iio
import numpy as np
import pytest
import waiting

from meltran_viz.viz.camera import camera_pose, framing
from meltran_viz.viz.server import Playground
from meltran_viz.viz.session import Session
from tests.browser.pages import STATUS, TIMEOUT, new_context, text_field
from tests.test_viz_export import scene_bytes

T = TypeVar("T")


def status(tab: Any) -> dict[str, str]:
    """The data-* attributes of the status readout (pattern, footholds, t, playing, exchange, outcome)."""
    return tab.eval_on_selector(STATUS, "e => Object.assign({}, e.dataset)")


def wait_status(tab: Any, condition: str, timeout: int = TIMEOUT) -> dict[str, str]:
    """Wait until the JS ``condition`` on ``s`` (the status dataset) holds; return that very status.

    The dataset is copied inside the check that found the condition true: reading it again
    afterwards could see a later state (the playhead moves on).
    """
    handle = tab.wait_for_function(
        f"() => {{ const e = document.querySelector('{STATUS}'); if (!e) return false; const s = e.dataset; "
        f"return ({condition}) ? Object.assign({{}}, s) : false; }}",
        timeout=timeout,
    )
    return handle.json_value()


def wait_until(check: Callable[[], T], timeout: float = TIMEOUT / 1000, what: str = "condition") -> T:
    """``waiting.wait_until`` with the browser tests' deadline (TIMEOUT)."""
    return waiting.wait_until(check, timeout, what)


def session_of(tab: Any, playground: Playground) -> Session:
    """The server-side session of this tab (its client id is in the status readout)."""
    client = int(tab.locator(STATUS).get_attribute("data-session", timeout=TIMEOUT))
    return wait_until(lambda: playground.sessions.get(client), what=f"the session of client {client}")


def updates_after(session: Session, n: int = 10) -> None:
    """Wait until the session's loop has sent ``n`` more scene updates."""
    start = session.updates
    wait_until(lambda: session.updates >= start + n, what=f"{n} scene updates")


def next_frame(tab: Any) -> None:
    """Wait until the browser has rendered two more animation frames (the scene it received is drawn)."""
    tab.evaluate("() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(() => r(true))))")


def button(tab: Any, label: str) -> Any:
    return tab.get_by_role("button", name=label, exact=True)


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


def test_walk_grows_the_footholds_and_changes_the_pattern(tab: Any, playground: Playground) -> None:
    """After Walk the foothold count grows and the pattern leaves I (start); Pause holds the playhead."""
    button(tab, "Walk").click()
    s = wait_status(tab, "Number(s.footholds) >= 3 && s.pattern !== 'I'")
    assert s["playing"] == "1" and s["pattern"] in ("II", "III", "IV")
    later = wait_status(tab, f"Number(s.footholds) > {s['footholds']}")
    assert float(later["t"]) > float(s["t"])
    button(tab, "Pause").click()
    paused = wait_status(tab, "s.playing === '0'")
    updates_after(session_of(tab, playground))  # the loop went on running: the playhead did not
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
    """A longer second tread moves its step edges: M at the end of the simulated walk changes.

    A refused value stays in its field with the message until the next, unrelated input, which
    puts the value in force back and clears the message.
    """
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
    assert field.input_value() == "-1"
    button(tab, "Pause").click()  # the user moved on
    tab.wait_for_function("e => e.value === '0.3'", arg=field.element_handle(), timeout=TIMEOUT)
    tab.wait_for_selector(".meltran-message", state="detached", timeout=TIMEOUT)


def segment_lengths(session: Session, index: int) -> list[float]:
    """The length of segment ``index`` in each ground the walk has had, in time order (one read)."""
    runner = session.runner
    grounds = [runner.ground_at(0.0)] + [g for _, g in list(runner._edits)]
    return [g.segments[index].length for g in grounds]


def test_typing_a_length_changes_the_ground_once(tab: Any, playground: Playground) -> None:
    """Typing "0.305" key by key while walking ends with the ground at 0.305 m, and every change on the
    way was a number typed so far (never a refused key's leftovers, never 1.305 or 15.0). How many
    changes the keys make depends on the machine's pauses between them (one per 0.4 s of stillness:
    tests/test_viz_inputs.py checks that); here only what was applied is checked."""
    session = session_of(tab, playground)
    button(tab, "Walk").click()
    wait_status(tab, "Number(s.footholds) >= 2")
    tab.get_by_role("tab", name="Terrain").click()
    field = text_field(tab, "4: length [m]")
    field.select_text()
    field.press_sequentially("0.305", delay=60)  # [ms] between keys, well under the debounce
    lengths = wait_until(
        lambda: (ls := segment_lengths(session, 3))[-1] == pytest.approx(0.305) and ls, what="the edit to 0.305"
    )
    # (if the walk ended while typing, the edit started a new walk: then the history begins at 0.305)
    assert all(any(x == pytest.approx(v) for v in (1.0, 0.3, 0.305)) for x in lengths), lengths


def test_a_refused_half_typed_value_keeps_what_was_typed(tab: Any, playground: Playground) -> None:
    """Typing 0, pausing until it is refused, then .305 gives 0.305 m: the refusal never rewrites the field."""
    session = session_of(tab, playground)
    tab.get_by_role("tab", name="Terrain").click()
    field = text_field(tab, "2: length [m]")
    field.select_text()
    field.press_sequentially("0")
    tab.wait_for_selector(".meltran-message >> text=keeping 0.16", timeout=TIMEOUT)
    assert field.input_value() == "0"  # the refused text stays while the user may still be typing
    field.press_sequentially(".305", delay=60)
    wait_until(lambda: segment_lengths(session, 1)[-1] == pytest.approx(0.305), what="the edit to 0.305")
    assert field.input_value() == "0.305"
    tab.wait_for_selector(".meltran-message", state="hidden", timeout=TIMEOUT)  # the refusal is gone
    tab.get_by_role("tab", name="Params").click()
    s_max = text_field(tab, "s_max [m]")
    s_max.select_text()
    s_max.press_sequentially("0")
    tab.wait_for_selector(".meltran-param-error >> text=keeping 0.16", timeout=TIMEOUT)
    s_max.press_sequentially(".15", delay=60)
    wait_until(lambda: session.runner.params.s_max == pytest.approx(0.15), what="s_max = 0.15")
    assert s_max.input_value() == "0.15"


def test_a_bad_parameter_is_refused_next_to_its_field(tab: Any, playground: Playground) -> None:
    """s_min above s_max gets a message under its field and the walk keeps the old value; the next
    unrelated input puts 0.1 back into the field and clears the message."""
    session = session_of(tab, playground)
    tab.get_by_role("tab", name="Params").click()
    text_field(tab, "s_min [m]").fill("0.2")
    tab.wait_for_selector(".meltran-param-error", timeout=TIMEOUT)
    message = tab.locator(".meltran-param-error").first.inner_text()
    assert "s_min" in message and "keeping 0.1" in message
    assert session.runner.params.s_min == pytest.approx(0.1)
    field = text_field(tab, "s_min [m]")
    button(tab, "Pause").click()
    tab.wait_for_function("e => e.value === '0.1'", arg=field.element_handle(), timeout=TIMEOUT)
    tab.wait_for_selector(".meltran-param-error", state="detached", timeout=TIMEOUT)


def test_two_tabs_are_independent_and_closing_one_frees_it(tab: Any, chromium: Any, playground: Playground) -> None:
    """Walking and editing in one tab leaves another tab at rest with its own map; a closed tab's session ends."""
    context = new_context(chromium, 1280, 800)
    other = context.new_page()
    other.goto(f"http://127.0.0.1:{playground.port}/", timeout=TIMEOUT)
    other.wait_for_selector(STATUS, timeout=TIMEOUT)
    wait_until(lambda: len(playground.sessions) >= 2, what="both tabs' sessions filed")  # filed after the GUI
    m_other = m_at_end(other)
    button(tab, "Walk").click()
    wait_status(tab, "Number(s.footholds) >= 3")
    tab.get_by_role("tab", name="Terrain").click()
    text_field(tab, "3: length [m]").fill("0.35")
    mine = session_of(tab, playground)
    wait_until(lambda: mine.runner.terrain.segments[2].length == pytest.approx(0.35), what="the edit")
    updates_after(session_of(other, playground))
    s = status(other)
    assert (s["t"], s["footholds"], s["playing"]) == ("0.000", "1", "0")
    assert m_at_end(other) == m_other
    gone = int(other.locator(STATUS).get_attribute("data-session"))
    context.close()
    wait_until(lambda: gone not in playground.sessions, what="the closed tab's session to end")


def _pixels(tab: Any, path: Path) -> np.ndarray:
    """A screenshot's masks (3, h, w) of the robot's body, its sensor head and the treads."""
    tab.screenshot(path=str(path))
    rgb = iio.imread(path)[..., :3].astype(int)
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    # The body's slate blue-grey (URDF 0.30 0.33 0.38, shaded) is used by nothing else in the scene.
    body = (b > r + 10) & (b >= g) & (b < g + 30) & (r < 70) & (b > 40) & (b < 100)
    head = (r > 140) & (g > 70) & (g < 125) & (b < 50) & (r > 1.6 * g)  # the orange sensor head, shaded
    tread = (r > 120) & (r > g + 8) & (g > b + 8) & (b > 60)  # beige to brown wood
    return np.stack([body, head, tread])


def _framed(masks: np.ndarray, panel_left: float) -> str:
    """'' when the robot and the ground ahead of its beam are left of the panel, else what is wrong."""
    body, head, tread = masks[:, :, : int(panel_left)]  # the panel has its own blues and oranges
    if body.sum() < 2000 or head.sum() < 100:
        return f"robot not seen: body {body.sum()} px, head {head.sum()} px"
    body_right = np.nonzero(body.any(axis=0))[0].max()
    head_x = np.nonzero(head.any(axis=0))[0].mean()
    if body_right > 0.6 * panel_left or head_x > 0.75 * panel_left:
        return f"robot at x <= {body_right} px, sensor head at {head_x:.0f} px: too near the panel at {panel_left:.0f}"
    ahead = tread[:, int(head_x) : int(panel_left) - 10].any(axis=0).mean()
    return "" if ahead > 0.9 else f"ground ahead of the beam shown in only {ahead:.0%} of the columns"


BLANK_RELOAD = 30.0  # [s] a canvas with nothing of the scene on it this long is reloaded, once
BLANK_PX = 500  # [px] fewer tread and body pixels left of the panel than this: nothing of the scene is drawn


def _blank(masks: np.ndarray, panel_left: float) -> bool:
    """No ground and no robot left of the panel (viser's orange toast bar and axes gizmo alone give ~20 px)."""
    body, _, tread = masks[:, :, : int(panel_left)]
    return int(body.sum()) + int(tread.sum()) < BLANK_PX


def wait_framed(tab: Any, path: Path, panel_left: float, timeout: float = TIMEOUT / 1000) -> None:
    """Poll screenshots until the view is framed (the camera is set once the tab reported its size).

    On a loaded machine headless Chromium's software WebGL now and then leaves the canvas blank
    (no ground or robot; the session had framed the camera for the tab's canvas; about 1 tab in
    25 with both cores busy; cause inside the browser not found): such a tab is reloaded once. A scene
    that is drawn but framed wrong, or covered, still fails.
    """
    start = time.monotonic()
    deadline, reloaded = start + timeout, False
    while problem := _framed(masks := _pixels(tab, path), panel_left):
        blank = _blank(masks, panel_left)
        if blank and not reloaded and time.monotonic() - start > BLANK_RELOAD:
            tab.reload()
            tab.wait_for_selector(STATUS, state="attached")
            reloaded = True
        if time.monotonic() > deadline:
            pytest.fail(problem + (" (after a reload of a blank canvas)" if reloaded else ""))


def assert_camera_framed(session: Session, size: tuple[int, int]) -> None:
    """The tab's camera comes to stand where camera.py puts it for this canvas and looks at the point it gives
    (waited for: the browser's own camera reports, sent before it heard of the framing, may still arrive and
    overwrite the server's copy until the browser reports the new pose)."""
    position, look_at = camera_pose(session.scene.anchor, framing(*size))
    camera = session.client.camera

    def framed() -> bool:
        at, aim = camera.position, camera.look_at
        return bool(np.allclose(at, position, atol=1e-3) and np.allclose(aim, look_at, atol=1e-3))

    try:
        wait_until(framed, what=f"the camera framed for {size}: at {position}, looking at {look_at}")
    except AssertionError as err:  # say where the browser's camera was instead
        raise AssertionError(f"{err}; its last report: at {camera.position}, looking at {camera.look_at}") from None


@pytest.mark.parametrize("size", [(1280, 800), (1024, 640)])
def test_the_camera_frames_the_robot_beside_the_panel(chromium: Any, playground: Playground, tmp_path: Path,
                                                     size: tuple[int, int]) -> None:  # fmt: skip
    """At 1280x800 and 1024x640 the camera is framed for the tab's own canvas, and the robot (slate body,
    orange sensor head) and the ground ahead of its beam are in the part of the canvas the panel leaves
    free, covered by nothing: at t = 0 and mid-walk (camera following)."""
    context = new_context(chromium, *size)
    tab = context.new_page()
    try:
        tab.goto(f"http://127.0.0.1:{playground.port}/", timeout=TIMEOUT)
        tab.wait_for_selector(STATUS, state="attached", timeout=TIMEOUT)
        session = session_of(tab, playground)  # the tab's size report may precede its session: still framed
        wait_until(lambda: session.framed == size, what=f"the camera framed for {size} (framed {session.framed})")
        assert_camera_framed(session, size)
        panel_left = button(tab, "Walk").bounding_box()["x"] - 10
        wait_framed(tab, tmp_path / "start.png", panel_left)
        for k in (1, 2, 3):  # Step pauses mid-walk whatever the machine's speed
            button(tab, "Step").click()
            wait_status(tab, f"s.playing === '0' && s.exchange === '{k}'")
        wait_framed(tab, tmp_path / "walking.png", panel_left)
    finally:
        context.close()


def name_then_save(tab: Any, session: Session, name: str) -> None:
    """Type a save name, wait until the server has it, then press Save."""
    text_field(tab, "Name").fill(name)
    wait_until(lambda: session.terrain_panel.gui_name.value == name, what=f"the name {name!r} on the server")
    button(tab, "Save to terrains/").click()


def test_save_asks_before_overwriting(tab: Any, terrains: Path, playground: Playground) -> None:
    """Save writes NAME.json into the terrains folder; an existing name needs the Overwrite confirmation."""
    session = session_of(tab, playground)
    tab.get_by_role("tab", name="Terrain").click()
    name_then_save(tab, session, "../outside")
    tab.wait_for_selector("text=no '/'", timeout=TIMEOUT)
    assert not (terrains.parent / "outside.json").exists()
    name_then_save(tab, session, "browser_walk")
    tab.wait_for_selector("text=saved", timeout=TIMEOUT)
    saved = terrains / "browser_walk.json"
    first = saved.read_text()
    text_field(tab, "2: length [m]").fill("0.25")
    wait_until(lambda: session.terrain_panel._rows[1].length.value == "0.25", what="the length on the server")
    button(tab, "Save to terrains/").click()
    confirm = button(tab, "Overwrite browser_walk.json")
    confirm.wait_for(timeout=TIMEOUT)
    assert saved.read_text() == first  # not replaced without the confirmation
    text_field(tab, "Name").fill("browser_walk2")  # any other input withdraws the question
    confirm.wait_for(state="hidden", timeout=TIMEOUT)
    name_then_save(tab, session, "browser_walk")
    confirm.wait_for(timeout=TIMEOUT)
    confirm.click()
    tab.wait_for_selector("text=saved", timeout=TIMEOUT)
    assert '"length": 0.25' in saved.read_text()
    assert '"description": "edited from ' in saved.read_text()


def test_an_edit_after_the_walk_ended_walks_the_new_ground(tab: Any, playground: Playground) -> None:
    """Editing once the walk has ended says so and starts a new walk on the edited ground from t = 0;
    the description tells the ground as it is now, the preset list names what is in force."""
    session = session_of(tab, playground)
    button(tab, "Walk").click()
    wait_status(tab, "s.outcome !== ''", timeout=4 * TIMEOUT)
    tab.get_by_role("tab", name="Terrain").click()
    text_field(tab, "2: length [m]").fill("0.30")
    tab.wait_for_selector("text=The walk had ended", timeout=TIMEOUT)
    s = wait_status(tab, "s.t === '0.000' && s.outcome === ''")
    assert s["footholds"] == "1"
    assert session.runner.ground_at(0.0).segments[1].length == pytest.approx(0.30)  # from the start, not the end
    description = tab.locator(".meltran-description").inner_text()
    assert description.startswith("edited from paper_stairs:") and "Two 1.9 cm" not in description
    assert "0.3 m tread" in description
    preset = tab.get_by_role("combobox", name="Preset")
    tab.wait_for_function("e => e.value === '(edited from paper_stairs)'", arg=preset.element_handle(), timeout=TIMEOUT)
    button(tab, "Random terrain").click()
    tab.wait_for_function("e => e.value === '(random seed 0)'", arg=preset.element_handle(), timeout=TIMEOUT)


def wait_lesson(tab: Any, moment: int) -> dict[str, str]:
    """Wait until the lesson box shows ``moment`` and the playhead is paused; the status and lesson data."""
    handle = tab.wait_for_function(
        f"""() => {{
            const s = document.querySelector('{STATUS}'), l = document.querySelector('#meltran-lesson');
            if (!s || !l || s.dataset.playing !== '0' || l.dataset.moment !== '{moment}') return false;
            return Object.assign({{}}, s.dataset, {{lesson: l.dataset.lesson, of: l.dataset.of,
                                                     lt: l.dataset.t, text: l.innerText}});
        }}""",
        timeout=4 * TIMEOUT,
    )
    return handle.json_value()


@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_each_lesson_plays_to_its_moments_and_back(tab: Any, n: int) -> None:
    """A lesson loads, pauses at each of its key moments with a text citing the paper (Next), and Back
    returns to the moment before, paused there."""
    tab.get_by_role("tab", name="Lessons").click()
    tab.get_by_role("button", name=f"Lesson {n}:").click()
    shown = wait_lesson(tab, 1)
    total = int(shown["of"])
    assert total >= 2
    for k in range(1, total + 1):
        if k > 1:
            button(tab, "Next").click()
            shown = wait_lesson(tab, k)
        assert abs(float(shown["t"]) - float(shown["lt"])) < 0.011  # paused at the moment itself
        assert any(w in shown["text"] for w in ("§", "eq", "Fig", "Table")) or k == total
    assert shown["outcome"] != ""  # the last moment is the end of the walk
    button(tab, "Back").click()
    back = wait_lesson(tab, total - 1)
    assert float(back["t"]) < float(shown["t"])


def test_the_downloaded_replay_plays_offline(tab: Any, chromium: Any, tmp_path: Path) -> None:
    """The page's "Download replay (HTML)" gives a file that, opened from file:// with the network off,
    shows the scene: the treads and the robot's body; it ends on the walk's outcome (simulated to its end)."""
    with tab.expect_download(timeout=4 * TIMEOUT) as download:
        button(tab, "Download replay (HTML)").click()
    page = tmp_path / "replay.html"
    download.value.save_as(page)
    assert b"Outcome: goal \xe2\x80\x94 " in scene_bytes(page.read_text())
    context = new_context(chromium, 1280, 800)
    context.set_offline(True)
    asked: list[str] = []
    context.route("**/*", lambda route: (asked.append(route.request.url), route.continue_()))
    try:
        replay = context.new_page()
        replay.goto(page.as_uri(), timeout=TIMEOUT)

        def seen() -> bool:
            body, _, tread = _pixels(replay, tmp_path / "replay.png")
            return body.sum() > 1000 and tread.sum() > 20_000

        wait_until(seen, what="the replayed scene")
        assert all(url.startswith(("file:", "data:", "blob:")) for url in asked), asked
    finally:
        context.close()


def test_title_intro_legend_and_restore_defaults(tab: Any, playground: Playground) -> None:
    """The tab is titled for the app, the panel opens with an introduction, Explain has a legend of
    swatches, and Restore defaults puts a changed parameter back (field and walk)."""
    tab.wait_for_function("() => document.title === 'Meltran II playground'")
    assert "Press Walk" in tab.locator("#meltran-intro").inner_text().replace("\n", " ")
    tab.get_by_role("tab", name="Explain").click()
    assert tab.locator("#meltran-legend .meltran-swatch").count() >= 12
    session = session_of(tab, playground)
    tab.get_by_role("tab", name="Params").click()
    text_field(tab, "s_max [m]").fill("0.15")
    wait_until(lambda: session.runner.params.s_max == pytest.approx(0.15), what="s_max = 0.15")
    button(tab, "Restore defaults").click()
    wait_until(lambda: session.runner.params.s_max == pytest.approx(0.16), what="s_max back to 0.16")
    field = text_field(tab, "s_max [m]")
    tab.wait_for_function("e => e.value === '0.16'", arg=field.element_handle())
