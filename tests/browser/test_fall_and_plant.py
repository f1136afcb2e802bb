"""In a real browser: a fall is seen falling, and the plant switch re-simulates with the full body and back."""

from __future__ import annotations

import contextlib
import time
from pathlib import Path
from typing import Any

import pytest
import waiting

from meltran_viz.viz.fall import DRAWN_NOTE, FALL_DRAW, tilt_at
from meltran_viz.viz.robot_view import FALL_TILT
from meltran_viz.viz.server import Playground
from tests.browser.test_app import (
    TIMEOUT,
    button,
    session_of,
    updates_after,
    wait_lesson,
    wait_status,
    wait_until,
)

SHOTS = Path(__file__).resolve().parents[2] / "build" / "screenshots"  # not committed (.gitignore: build/)


def _lesson_to_its_end(tab: Any, n: int) -> None:
    """Open Lesson n and press Next through each of its moments, waiting for each (to its last)."""
    tab.get_by_role("tab", name="Lessons").click()
    tab.get_by_role("button", name=f"Lesson {n}:").click()
    total = int(wait_lesson(tab, 1)["of"])
    for k in range(2, total + 1):
        button(tab, "Next").click()
        wait_lesson(tab, k)


def test_a_point_mass_fall_is_drawn_tipping_over_and_said_to_be_drawn(tab: Any, playground: Playground) -> None:
    """The pitch lesson falls: at its end the robot is drawn tipping over in many growing steps to the full
    tilt (not a static pose), and the page says the tipping is drawn, not simulated; the sensor beam is not
    left standing where the upright head was; back at the start it is drawn again."""
    session = session_of(tab, playground)
    _lesson_to_its_end(tab, 3)
    wait_status(tab, "s.outcome === 'fell'")
    wait_until(lambda: session.fall.elapsed >= FALL_DRAW, what="the drawn fall to end")
    tilts = list(session.fall.tilts)  # read once, after the drawing ended
    assert len(tilts) >= 10
    assert all(abs(b) > abs(a) for a, b in zip(tilts, tilts[1:], strict=False))
    assert abs(tilts[-1]) == FALL_TILT
    assert session.scene.label_shown("/world/fell/label") == f"✕ fell here ({DRAWN_NOTE})"  # drawn in WebGL
    assert not session.scene.beam_shown()
    SHOTS.mkdir(parents=True, exist_ok=True)
    tab.screenshot(path=str(SHOTS / "fall_point_mass.png"))
    button(tab, "Reset").click()
    wait_status(tab, "s.t === '0.000'")
    wait_until(lambda: session.scene.beam_shown(), what="the beam drawn again at the start")


def scrub_to(tab: Any, session: Any, t: float) -> float:
    """Type ``t`` [s] into the number box of the "Time [s]" scrubber until the playhead takes it (the page echoes
    the scrubber's value back while the session draws: a value typed just before an echo can be undone by it,
    so it is typed again); the playhead then (paused: it holds)."""
    row = "xpath=//label[normalize-space(.)='Time [s]']/ancestor::div[contains(@class,'mantine-Flex-root')][1]"
    box = tab.locator(f"{row}//input[not(@type='hidden')]")
    want = min(t, session.runner.play_end)  # the scrubber goes no further than the playhead may
    deadline = time.monotonic() + TIMEOUT / 1000
    while (now := session.playback.t) != pytest.approx(want, abs=1e-9):
        assert time.monotonic() < deadline, f"the playhead did not take {t:.2f} s (at {now:.3f} s)"
        box.fill(f"{t:.2f}")
        with contextlib.suppress(AssertionError):  # not taken: type it again
            waiting.wait_until(lambda: session.playback.t == pytest.approx(want, abs=1e-9), 2.0, "taken")
    return now


def test_scrubbing_a_point_mass_fall_shows_the_tipping_of_the_playhead(tab: Any, playground: Playground) -> None:
    """The drawn tipping lies on the timeline, FALL_DRAW past the fall: scrubbing to a quarter of a second past
    the fall shows the robot part-tipped (the tilt of that playhead), scrubbing before the fall shows no fall,
    and scrubbing back to the end shows the full tilt at once (the drawing does not start again)."""
    session = session_of(tab, playground)
    _lesson_to_its_end(tab, 3)
    w = session.runner.walker
    end = session.runner.play_end
    assert w.outcome == "fell" and end == w.t + FALL_DRAW
    wait_until(lambda: session.fall.elapsed == FALL_DRAW and session.playback.t == end, what="the drawing's end")
    t = scrub_to(tab, session, round(w.t + 0.25, 2))  # into the drawing, a quarter of a second past the fall
    updates_after(session, 3)
    elapsed, tilt = session.fall.elapsed, session.fall.tilts[-1]  # paused: it holds
    assert elapsed == pytest.approx(t - w.t) and 0.24 < elapsed < 0.26
    assert 0.0 < abs(tilt) < FALL_TILT and tilt == tilt_at(elapsed, 1.0 if tilt > 0 else -1.0)
    SHOTS.mkdir(parents=True, exist_ok=True)
    tab.screenshot(path=str(SHOTS / "fall_scrubbed_into_the_drawing.png"))
    scrub_to(tab, session, round(w.t - 0.3, 2))  # before the fall
    updates_after(session, 3)
    assert session.scene.label_shown("/world/fell/label") is None  # no fall drawn before it
    assert scrub_to(tab, session, round(end, 2)) == end  # back to the end of the drawing
    updates_after(session, 2)
    elapsed, tilt = session.fall.elapsed, session.fall.tilts[-1]
    assert elapsed == FALL_DRAW and abs(tilt) == FALL_TILT  # at once: not started again from upright


def test_the_plant_switch_re_simulates_with_the_full_body_and_back(tab: Any, playground: Playground) -> None:
    """Choosing multibody on Params starts a new walk with the multibody plant: the status names the full
    body and contact-force arrows are drawn at the soles; choosing point_mass again goes back (no arrows)."""
    session = session_of(tab, playground)
    assert wait_status(tab, "true")["plant"] == "point_mass"
    tab.get_by_role("tab", name="Params").click()
    plant = tab.get_by_role("combobox", name="plant")
    plant.click()
    tab.get_by_role("option", name="multibody").click()
    wait_status(tab, "s.plant === 'multibody' && s.t === '0.000'")
    assert session.runner.walker.params.plant == "multibody"
    assert "Plant: full body" in tab.locator("#meltran-status").inner_text()
    button(tab, "Step").click()
    wait_status(tab, "s.playing === '0' && s.exchange === '1' && s.plant === 'multibody'", timeout=4 * TIMEOUT)
    wait_until(lambda: session.scene.contacts_shown > 0, what="contact arrows in full-body mode")
    SHOTS.mkdir(parents=True, exist_ok=True)
    tab.screenshot(path=str(SHOTS / "plant_multibody.png"))
    plant.click()
    tab.get_by_role("option", name="point_mass").click()
    wait_status(tab, "s.plant === 'point_mass' && s.t === '0.000'")
    assert session.runner.walker.params.plant == "point_mass"
    wait_until(lambda: session.scene.contacts_shown == 0, what="no contact arrows with the point mass")
