"""Typed values in a real browser: the Time box keeps every typed time; a segment's two fields are independent."""

from __future__ import annotations

from typing import Any

import pytest
from viser_client import callbacks_held

from meltran_viz.viz.editing import NEW_STEP_LENGTH
from meltran_viz.viz.server import Playground
from tests.browser.pages import STATUS, TIMEOUT, text_field
from tests.browser.test_app import button, session_of, updates_after, wait_status, wait_until


def time_box(tab: Any) -> Any:
    """The number box of the Time scrubber (the slider's own input is hidden)."""
    return text_field(tab, "Time [s]").and_(tab.locator("input[type=text]"))


def test_typed_times_are_applied_even_while_callbacks_run_late(tab: Any, playground: Playground) -> None:
    """Each time typed into the Time box moves the playhead there (clamped at 0) and stays in the box,
    even when viser's callback threads run late while the session keeps writing the playhead into the slider:
    the value the tab sent is the one applied, never the session's stale playhead (the race of review item 4)."""
    session = session_of(tab, playground)
    wait_until(lambda: session.runner.walker.done, what="the walk simulated to its end")
    box = time_box(tab)
    # An out-of-range value comes last: what the page sends after one is test_page_script.py's.
    for typed, expected, shown in (
        ("3.3", "3.300", "3.3"), ("1.5", "1.500", "1.5"), ("5.5", "5.500", "5.5"), ("2.5", "2.500", "2.5"),
        ("-5", "0.000", "0"),
    ):  # fmt: skip
        with callbacks_held(playground.server, TIMEOUT / 1000):
            box.fill(typed)
            box.press("Tab")
            updates_after(session, 5)  # the session loop ran (and moved the slider) while the callback waited
        s = wait_status(tab, f"s.t === '{expected}'")
        assert s["playing"] == "0"
        if shown is not None:
            tab.wait_for_function("([e, v]) => e.value === v", arg=[box.element_handle(), shown], timeout=TIMEOUT)


def test_a_refused_length_does_not_hold_back_the_height(tab: Any, playground: Playground) -> None:
    """A refused length (1e9) and then a height typed into the same segment: the height is applied with the
    length in force, the length field gets its value in force back and its message goes (review item 3)."""
    session = session_of(tab, playground)
    tab.get_by_role("tab", name="Terrain").click()
    length, height = text_field(tab, "2: length [m]"), text_field(tab, "2: height [m]")
    before = session.runner.terrain.segments[1]
    length.fill("1e9")
    tab.wait_for_selector(".meltran-message >> text=segment 2 length", timeout=TIMEOUT)
    assert length.input_value() == "1e9"
    height.fill("ditch")
    wait_until(lambda: session.runner.terrain.segments[1].height is None, what="segment 2 a ditch")
    assert session.runner.terrain.segments[1].length == before.length
    tab.wait_for_function("e => e.value === '" + f"{before.length:.4g}" + "'", arg=length.element_handle())
    tab.wait_for_selector(".meltran-message >> text=segment 2 length", state="detached", timeout=TIMEOUT)
    assert height.input_value() == "ditch"
    button(tab, "Reset").click()
    wait_status(tab, "s.t === '0.000'")
    assert tab.locator(STATUS).is_visible()


def test_a_segment_number_out_of_range_is_refused_not_changed(tab: Any, playground: Playground) -> None:
    """Segment # 99 on a 4-segment ground stays 99 and "Add step after #" is refused with the range (the box
    clamped it to 4 and added a step after segment 4 unasked); 2 then adds a step after segment 2."""
    session = session_of(tab, playground)
    tab.get_by_role("tab", name="Terrain").click()
    box = text_field(tab, "Segment #")
    n = len(session.runner.terrain.segments)
    box.fill("99")
    box.press("Tab")
    wait_until(lambda: session.terrain_panel.gui_segment.value == 99, what="99 at the server")
    button(tab, "Add step after #").click()
    tab.wait_for_selector(f".meltran-message >> text=a segment number 1..{n}, got 99", timeout=TIMEOUT)
    assert box.input_value() == "99" and len(session.runner.terrain.segments) == n
    box.fill("2")
    box.press("Tab")
    wait_until(lambda: session.terrain_panel.gui_segment.value == 2, what="2 at the server")
    button(tab, "Add step after #").click()
    wait_until(lambda: len(session.runner.terrain.segments) == n + 1, what="a step added")
    assert session.runner.terrain.segments[2].length == pytest.approx(NEW_STEP_LENGTH)
