"""Fuzzed GUI values sent as the page sends them: the tab's session refuses in one line and keeps going.

A real playground on 127.0.0.1 and one raw viser tab (``viser_client``);
values go in through viser exactly as a browser's would (GUI update
messages), including what a page never sends but a hostile client can.
"""

from __future__ import annotations

import asyncio
import html
import math
import shutil
import threading
from collections.abc import Coroutine, Iterator
from pathlib import Path
from typing import Any

import pytest
from fuzzing import EXAMPLES, FUZZ, assert_one_line
from hypothesis import given, settings
from hypothesis import strategies as st
from viser_client import RawTab
from waiting import wait_until

from meltran_viz.errors import MAX_MESSAGE
from meltran_viz.resources import terrains_dir
from meltran_viz.terrain import Terrain
from meltran_viz.viz.gui_params import GROUPS
from meltran_viz.viz.server import Playground
from meltran_viz.viz.session import Session
from meltran_viz.walk import default_model

TEXT_FIELDS = [
    label for _, fields in GROUPS for name, label in fields if name not in ("pitch_correction", "double_support")
]
TEXT_FIELDS += ["Goal x [m]", "Name", "1: length [m]", "1: height [m]", "2: height [m]"]
NUMBERS = ["Segment #", "Seed"]
SLIDERS = ["Speed ×", "Time [s]"]
BUTTONS = [
    "Walk",
    "Pause",
    "Step",
    "Reset",
    "Add step after #",
    "Add ditch after #",
    "Remove segment #",
    "Random terrain",
]
FLOATS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 1e30, -1e30, 1e308, 5e-324, 2.0, 1.0, 0.5, 3.0, 10**18]),
)
TEXTS = st.one_of(
    FLOATS.map(repr),
    st.sampled_from(
        ["0", "nan", "inf", "1e308", "5e-324", "", "ditch", "model", "0.017", "\x1b[31m", "a\nb", "9" * 400]
    ),
    st.text(max_size=12),
)
ACTION = st.one_of(
    st.tuples(st.sampled_from(TEXT_FIELDS), TEXTS),
    st.tuples(st.sampled_from(NUMBERS + SLIDERS), FLOATS),
    st.tuples(st.sampled_from(BUTTONS), st.just(True)),
)


class Tab:
    """A playground and one raw tab, driven from synchronous test code through a loop in a thread."""

    def __init__(self, tmp: Path) -> None:
        folder = tmp / "terrains"
        shutil.copytree(terrains_dir(), folder)
        self.pg = Playground(
            Terrain.load(folder / "paper_stairs.json"), host="127.0.0.1", port=0, model=default_model(), folder=folder
        )
        self.loop = asyncio.new_event_loop()
        self.thread = threading.Thread(target=self.loop.run_forever, daemon=True)
        self.thread.start()
        self.tab = self.run(RawTab(f"ws://127.0.0.1:{self.pg.port}").__aenter__())
        self.run(self.tab.wait_for(lambda: "Walk" in self.tab.gui and "1: length [m]" in self.tab.gui))
        # the tab sees its controls before the server files the session: wait for that too
        sessions = wait_until(lambda: list(self.pg.sessions.values()), 60.0, "the tab's session registered")
        self.session: Session = sessions[0]
        self.follow = True

    def run(self, coroutine: Coroutine[Any, Any, Any], timeout: float = 60.0) -> Any:
        return asyncio.run_coroutine_threadsafe(coroutine, self.loop).result(timeout)

    def send(self, label: str, value: object) -> None:
        if label in self.tab.gui:
            self.run(self.tab.set(label, value))

    def settle(self) -> None:
        """Wait until the session has applied everything sent (a toggle sent last has come through, queues empty)."""
        s = self.session
        self.follow = not s.panel.gui_follow.value  # a change, so the callback runs
        self.run(self.tab.set("Camera follows", self.follow))
        last = s._update_times[-1] if s._update_times else 0.0  # [s] time of the last update (the deque is bounded)

        def done() -> bool:
            quiet = s._inputs.empty() and len(s._debounce) == 0 and s.follow == self.follow
            times = s._update_times
            return quiet and bool(times) and times[-1] > last or not s._thread.is_alive()

        state = lambda: (s._inputs.empty(), len(s._debounce), s.follow, self.follow, s._thread.is_alive())  # noqa: E731
        try:
            self.run(self.tab.wait_for(done, 30.0, "the session to apply the inputs"))
        except TimeoutError:
            raise AssertionError(f"session did not settle: {state()}, live: {list(self.pg.sessions)}") from None

    def close(self) -> None:
        self.run(self.tab.__aexit__(None, None, None))
        self.loop.call_soon_threadsafe(self.loop.stop)
        self.thread.join(10)
        self.pg.stop()


@pytest.fixture
def tab(tmp_path: Path) -> Iterator[Tab]:
    t = Tab(tmp_path)
    try:
        yield t
    finally:
        t.close()


def assert_alive_and_clean(t: Tab) -> None:
    """The session still runs and answers; what it shows is finite and every message one bounded line."""
    assert t.session._thread.is_alive()
    assert t.pg.sessions.get(t.session.client.client_id) is t.session
    time_value = t.tab.values.get(t.tab.gui["Time [s]"])
    assert isinstance(time_value, float | int) and math.isfinite(time_value)
    assert math.isfinite(t.session.playback.t) and math.isfinite(t.session.playback.speed)
    status = t.tab.html("Pattern")[-1]
    assert "nan" not in status.lower().replace("nominal", "") and "inf" not in status.lower()
    for note in t.tab.notifications():
        assert_one_line(note, MAX_MESSAGE)


def test_fuzzed_gui_values_are_refused_and_the_session_keeps_going(tab: Tab, capfd: pytest.CaptureFixture[str]) -> None:
    """Any value in any field, number, slider or button, in any order: the tab answers on, nothing crashes."""

    @settings(FUZZ, max_examples=max(EXAMPLES // 3, 10))
    @given(actions=st.lists(ACTION, min_size=1, max_size=4))
    def drive(actions: list[tuple[str, object]]) -> None:
        for label, value in actions:
            tab.send(label, value)
        tab.settle()
        assert_alive_and_clean(tab)

    drive()
    err = capfd.readouterr().err
    assert "Traceback" not in err, err[-3000:]


def test_a_callback_that_raises_is_reported_in_one_line_and_the_session_answers(
    tab: Tab, capfd: pytest.CaptureFixture[str]
) -> None:
    """Segment # = nan, then Add step: the callback raises; the tab gets one red line, the log one line, and goes on."""
    tab.send("Segment #", float("nan"))
    tab.send("Add step after #", True)
    refusals = lambda: [n for n in tab.tab.notifications() if "add_step" in n]  # noqa: E731 (the welcome note aside)
    tab.run(tab.tab.wait_for(refusals, 30.0, "a notification"))
    (note,) = refusals()
    assert "NaN" in note
    assert_one_line(note)
    before = len(tab.tab.html("Pattern"))
    tab.send("Walk", True)
    tab.run(tab.tab.wait_for(lambda: len(tab.tab.html("Pattern")) > before + 3, 30.0, "the walk to play"))
    assert_alive_and_clean(tab)
    err = capfd.readouterr().err
    assert "Traceback" not in err
    assert [line for line in err.splitlines() if "add_step" in line][0].startswith("meltran_viz: tab "), err[-3000:]


@pytest.mark.parametrize(
    ("sets", "field"),
    [
        ([("pitch error [rad]", "0.017"), ("pitch period [s]", "0")], "pitch_period"),
        ([("noise σ [m]", "1e308")], "sensor_noise"),
        ([("|x̄| of I, III [m]", "5e-324")], "x_turn"),
        ([("s_max [m]", "1e308")], "s_max"),
    ],
)
def test_issue_12s_page_crashes_are_refused_under_the_field(
    tab: Tab, sets: list[tuple[str, str]], field: str, capfd: pytest.CaptureFixture[str]
) -> None:
    """Pitch period 0 with a pitch error, noise 1e308, ...: refused under that field; the session lives on."""
    for label, text in sets:
        tab.send(label, text)
    tab.settle()
    errors = lambda: [html.unescape(e) for e in tab.tab.html("meltran-param-error")]  # noqa: E731
    shown = lambda: [e for e in errors() if f"parameter '{field}'" in e]  # noqa: E731
    (error,) = tab.run(tab.tab.wait_for(shown, 30.0, f"the refusal under {field}"))
    assert_one_line(error)
    assert_alive_and_clean(tab)
    assert "Traceback" not in capfd.readouterr().err


def test_non_numbers_in_time_speed_and_huge_segment_numbers(tab: Tab, capfd: pytest.CaptureFixture[str]) -> None:
    """nan into Time or Speed never reaches the playback; Segment # 1e30 is refused and the connection stays."""
    tab.send("Time [s]", float("nan"))
    tab.send("Speed ×", float("inf"))
    both = lambda: all(any(f" {w}: " in n for n in tab.tab.notifications()) for w in ("Time", "Speed"))  # noqa: E731
    tab.run(tab.tab.wait_for(both, 30.0, "notifications for Time and Speed"))
    tab.send("Segment #", 1e30)
    tab.send("Add step after #", True)  # (the refusal is cleared by the next input: wait for it first)
    refused = lambda: [m for m in tab.tab.html("meltran-message") if "segment number" in m]  # noqa: E731
    tab.run(tab.tab.wait_for(refused, 30.0, "the refusal of segment 1e30"))
    tab.settle()
    assert_alive_and_clean(tab)
    assert "Traceback" not in capfd.readouterr().err
