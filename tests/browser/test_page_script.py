"""The page's script (viz/page_script.py) in a real browser: number boxes refuse what they would drop, and
inputs that come close together all reach the session."""

from __future__ import annotations

import queue
from typing import Any

from meltran_viz.viz.inputs import EditName, Input, Press, SaveTerrain
from meltran_viz.viz.server import Playground
from meltran_viz.viz.session import Session
from tests.browser.pages import TIMEOUT, text_field
from tests.browser.test_app import session_of, wait_status, wait_until
from tests.browser.test_typed_fields import time_box


class Recording(queue.SimpleQueue[tuple[float, Input]]):
    """A session's input queue that also keeps, in ``seen``, every input put into it."""

    def __init__(self) -> None:
        self.seen: list[Input] = []

    def put(self, item: tuple[float, Input], block: bool = True, timeout: float | None = None) -> None:
        self.seen.append(item[1])
        super().put(item, block, timeout)


def recorded(session: Session) -> list[Input]:
    """Every input the session receives from now on (the list grows as they come, from viser's loop)."""
    old, new = session._inputs, Recording()
    session._inputs = new
    while not old.empty():  # what came just before the swap is still applied
        new.put(old.get_nowait())
    return new.seen


def validation(box: Any) -> str:
    return str(box.evaluate("e => e.validationMessage"))


def test_a_letter_in_a_number_box_is_refused_with_a_message(tab: Any, playground: Playground) -> None:
    """Typing "1e9" into the Time box no longer gives 19: the "e" is refused with a message at the box, the
    box keeps the 1 typed before it (the value in force) until the user deletes; "1e-2" pasted or filled in
    is entered as 0.01 and applied as that."""
    session = session_of(tab, playground)
    wait_until(lambda: session.runner.walker.done, what="the walk simulated to its end")
    box = time_box(tab)
    box.click()
    box.press("Control+a")
    box.press_sequentially("1e9", delay=30)
    assert box.input_value() == "1"
    assert '"e" refused' in validation(box) and "1e-3" in validation(box)
    box.press("Tab")
    wait_status(tab, "s.t === '1.000'")
    assert validation(box) == ""  # left: the message goes with it
    box.fill("1e-2")
    assert box.input_value() == "0.01"
    box.press("Tab")
    wait_status(tab, "s.t === '0.010'")


def test_presses_close_together_all_reach_the_session(tab: Any, playground: Playground) -> None:
    """Three Step presses in one burst (as clicks queued while the page draws arrive) are three presses at the
    server, and a name typed just before Save reaches it before the Save: the client's sender, which keeps
    only the latest message of each 50 ms window, no longer drops the earlier ones."""
    session = session_of(tab, playground)
    wait_until(lambda: session.runner.walker.done, what="the walk simulated to its end")
    seen = recorded(session)
    tab.evaluate(
        """() => { const b = [...document.querySelectorAll('button')].find(e => e.innerText.trim() === 'Step');
        b.click(); b.click(); b.click(); }"""
    )
    wait_until(lambda: sum(isinstance(i, Press) and i.button == "step" for i in seen) == 3, what="3 Step presses")
    tab.get_by_role("tab", name="Terrain").click()
    name = text_field(tab, "Name")
    save = tab.get_by_role("button", name="Save to terrains/")
    name.evaluate(
        """(e, b) => { const set = Object.getOwnPropertyDescriptor(HTMLInputElement.prototype, 'value').set;
        set.call(e, 'burst_name'); e.dispatchEvent(new Event('input', { bubbles: true })); b.click(); }""",
        save.element_handle(),
    )
    wait_until(lambda: any(isinstance(i, SaveTerrain) for i in seen), what="the Save press")
    saves = [i for i in seen if isinstance(i, SaveTerrain)]
    assert [s.name for s in saves] == ["burst_name"]  # the server had the name when Save came
    assert any(isinstance(i, EditName) and i.text == "burst_name" for i in seen)


def test_a_time_typed_after_an_out_of_range_one_is_applied(tab: Any, playground: Playground) -> None:
    """After an out-of-range time (-5, 99) is shown clamped (0, the end), the next typed time is applied, even
    the one typed before it: the box no longer swallows it (its own clamp on leaving lost the next value).
    A box left empty, or with a lone "-", shows the time in force again (it stayed blank)."""
    session = session_of(tab, playground)
    wait_until(lambda: session.runner.walker.done, what="the walk simulated to its end")
    end = f"{session.runner.play_end:.2f}".rstrip("0").rstrip(".")
    box = time_box(tab)
    steps = (("3.3", "3.3"), ("-5", "0"), ("3.3", "3.3"), ("99", end), ("3.3", "3.3"), ("", "3.3"), ("-", "3.3"),
             ("-5", "0"))  # fmt: skip
    for typed, shown in steps:
        box.fill(typed)
        box.press("Tab")
        tab.wait_for_function("([e, v]) => e.value === v", arg=[box.element_handle(), shown], timeout=TIMEOUT)
        wait_status(tab, f"Math.abs(Number(s.t) - {float(shown)}) < 0.006 && s.playing === '0'")


def test_arrow_keys_on_the_time_slider_move_it_not_the_camera(tab: Any, playground: Playground) -> None:
    """ArrowRight on the Time slider's handle moves the playhead one step (0.01 s) and never reaches the
    document, where viser's keyboard camera control listens (it turned the camera as well)."""
    session = session_of(tab, playground)
    wait_until(lambda: session.runner.walker.done, what="the walk simulated to its end")
    tab.evaluate(
        """() => { window.arrowsAtDocument = 0;
        document.addEventListener('keydown', e => { if (e.key.startsWith('Arrow')) window.arrowsAtDocument++; }); }"""
    )
    handle = text_field(tab, "Time [s]").locator("xpath=ancestor::div[contains(@class,'mantine-Flex-root')][1]")
    thumb = handle.locator("[role=slider]")
    thumb.focus()
    thumb.press("ArrowRight")
    wait_status(tab, "s.t === '0.010'")
    assert tab.evaluate("() => window.arrowsAtDocument") == 0
