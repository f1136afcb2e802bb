"""In a real browser: a fall is seen falling, and the plant switch re-simulates with the full body and back."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from meltran_viz.viz.fall import DRAWN_NOTE, FALL_DRAW
from meltran_viz.viz.robot_view import FALL_TILT
from meltran_viz.viz.server import Playground
from tests.browser.test_app import (
    TIMEOUT,
    button,
    session_of,
    wait_lesson,
    wait_status,
    wait_until,
)

SHOTS = Path(__file__).resolve().parents[2] / "build" / "screenshots"  # not committed (.gitignore: build/)


def test_a_point_mass_fall_is_drawn_tipping_over_and_said_to_be_drawn(tab: Any, playground: Playground) -> None:
    """The pitch lesson falls: at its end the robot is drawn tipping over in many growing steps to the full
    tilt (not a static pose), and the page says the tipping is drawn, not simulated."""
    session = session_of(tab, playground)
    tab.get_by_role("tab", name="Lessons").click()
    tab.get_by_role("button", name="Lesson 3:").click()
    total = int(wait_lesson(tab, 1)["of"])
    for k in range(2, total + 1):
        button(tab, "Next").click()
        wait_lesson(tab, k)
    wait_status(tab, "s.outcome === 'fell'")
    wait_until(lambda: session.fall.elapsed >= FALL_DRAW, what="the drawn fall to end")
    tilts = list(session.fall.tilts)  # read once, after the drawing ended
    assert len(tilts) >= 10
    assert all(abs(b) > abs(a) for a, b in zip(tilts, tilts[1:], strict=False))
    assert abs(tilts[-1]) == FALL_TILT
    assert session.scene.label_shown("/world/fell/label") == f"✕ fell here ({DRAWN_NOTE})"  # drawn in WebGL
    SHOTS.mkdir(parents=True, exist_ok=True)
    tab.screenshot(path=str(SHOTS / "fall_point_mass.png"))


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
