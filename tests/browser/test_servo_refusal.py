"""In a real browser: ankle gains whose servo loop diverges (checks.check_servo_loop) are refused on the Params
tab with the check's message, and the tab keeps walking (review item 1: K_d = 6000 left it stuck at t = 0)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from meltran_viz.viz.server import Playground
from tests.browser.pages import TIMEOUT, text_field
from tests.browser.test_app import button, session_of, wait_status

SHOTS = Path(__file__).resolve().parents[2] / "build" / "screenshots"  # not committed (.gitignore: build/)


def test_an_unstable_k_d_is_refused_under_its_field_and_the_walk_goes_on(tab: Any, playground: Playground) -> None:
    """K_d = 6000 shows "spectral radius ... keeping 53" under the field, the walk in force keeps k_d = 53, and
    Walk still plays it (the status time and footholds advance)."""
    session = session_of(tab, playground)
    tab.get_by_role("tab", name="Params").click()
    tab.get_by_text("Ankle PID (eq 2)", exact=True).first.click()
    field = text_field(tab, "K_d [N m s/m]")
    field.fill("6000")
    error = tab.locator(".meltran-param-error >> text=spectral radius")
    error.wait_for(state="visible", timeout=TIMEOUT)
    message = error.inner_text()
    assert "parameter 'k_d'" in message and "keeping 53" in message, message
    assert session.runner.params.k_d == 53.0
    error.scroll_into_view_if_needed()
    SHOTS.mkdir(parents=True, exist_ok=True)
    tab.screenshot(path=str(SHOTS / "k_d_refused.png"))
    button(tab, "Walk").click()
    wait_status(tab, "Number(s.footholds) >= 3 && Number(s.t) > 0.5")
