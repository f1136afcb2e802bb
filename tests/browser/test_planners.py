"""The planner choice and the planner comparison in a real browser (Chromium via Playwright)."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

from meltran_viz.viz.server import Playground
from tests import planner_samples
from tests.browser.pages import STATUS, TIMEOUT, text_field
from tests.browser.test_app import session_of

COMPARE = "#meltran-compare"


def test_compare_two_planners_side_by_side(tab: Any, tmp_path: Path) -> None:
    """Compare walks paper and longest_step on the same stairs: both outcomes and foothold counts are shown,
    side by side, and they differ (longest_step takes fewer footholds); the table fits the panel at 1280x800
    (no column cut off: the times are shown); the tab stays live."""
    tab.get_by_role("tab", name="Compare").click(no_wait_after=True)
    tab.get_by_role("button", name="Compare planners", exact=True).click(no_wait_after=True)
    tab.wait_for_selector(f"{COMPARE}[data-state='done']", timeout=TIMEOUT)
    data = tab.eval_on_selector(COMPARE, "e => Object.assign({}, e.dataset)")
    assert (data["plannerA"], data["plannerB"]) == ("paper", "longest_step")
    assert data["outcomeA"] == "goal" and data["outcomeB"] == "goal"
    assert int(data["footholdsB"]) < int(data["footholdsA"])
    text = tab.locator(COMPARE).inner_text()
    assert "paper" in text and "longest_step" in text and "reached the goal" in text
    assert "wall" in text and "CPU" in text
    assert tab.eval_on_selector(COMPARE, "e => e.scrollWidth <= e.clientWidth + 1")  # nothing overflows it
    tab.screenshot(path=str(tmp_path / "compare.png"))
    tab.get_by_role("button", name="Walk", exact=True).click(no_wait_after=True)
    tab.wait_for_function(f"() => Number(document.querySelector('{STATUS}').dataset.footholds) >= 2", timeout=TIMEOUT)


def test_a_broken_planner_in_the_comparison_is_its_row(tab: Any) -> None:
    """A planner that raises is shown as that planner's 'error' row, naming it; the other still walks."""
    _compare_failing(tab, "tests.planner_samples:raises")
    data = tab.eval_on_selector(COMPARE, "e => Object.assign({}, e.dataset)")
    assert data["outcomeA"] == "goal"
    assert "planner 'tests.planner_samples:raises': raised RuntimeError" in tab.locator(COMPARE).inner_text()


def test_choosing_a_planner_restarts_the_walk_with_it(tab: Any, playground: Playground) -> None:
    """Picking longest_step in the Params tab puts its name in the field and restarts the walk with it;
    an unknown MODULE:NAME is refused under the field and the planner in force stays."""
    tab.get_by_role("tab", name="Params").click(no_wait_after=True)
    text_field(tab, "planner").first.click(no_wait_after=True)  # the dropdown of built-ins
    tab.get_by_role("option", name="longest_step", exact=True).click(no_wait_after=True)
    field = text_field(tab, "name or MODULE:NAME")
    tab.wait_for_function("e => e.value === 'longest_step'", arg=field.element_handle(), timeout=TIMEOUT)
    session = session_of(tab, playground)  # this tab's (an earlier test's tab may not be gone yet)
    field.fill("no_such_module_xyz:plan")
    tab.wait_for_selector(".meltran-param-error", timeout=TIMEOUT)
    message = tab.locator(".meltran-param-error").first.inner_text()
    assert "planner 'no_such_module_xyz:plan'" in message and "keeping longest_step" in message
    assert session.runner.params.planner == "longest_step"


def test_a_planner_out_of_time_in_the_comparison_is_stopped(tab: Any) -> None:
    """A planner that computes without end is B's 'error' row, saying it ran out of time and was stopped; its
    thread then ends (it keeps no core for this server's other tabs) and the tab stays live."""
    planner_samples.SPUN.clear()
    _compare_failing(tab, "tests.planner_samples:spins")
    text = tab.locator(COMPARE).inner_text()
    assert "took longer than planner_time_limit" in text and "The planner was stopped" in text
    deadline = time.monotonic() + 30.0  # [s] (``spins`` gives up by itself only after 60 s of its CPU time)
    while any(t.is_alive() for t in planner_samples.SPUN) and time.monotonic() < deadline:
        planner_samples.SPUN[0].join(0.1)
    assert planner_samples.SPUN and not any(t.is_alive() for t in planner_samples.SPUN)
    tab.get_by_role("button", name="Walk", exact=True).click(no_wait_after=True)
    tab.wait_for_function(f"() => Number(document.querySelector('{STATUS}').dataset.footholds) >= 2", timeout=TIMEOUT)


def _compare_failing(tab: Any, planner_b: str) -> None:
    """In the Compare tab, ``planner_b`` as planner B, compared with A; returns once B's row says 'error'."""
    tab.get_by_role("tab", name="Compare").click(no_wait_after=True)
    field = text_field(tab, "planner B")
    field.fill(planner_b)
    field.press("Enter")
    tab.wait_for_function("([e, v]) => e.value === v", arg=[field.element_handle(), planner_b])
    tab.get_by_role("button", name="Compare planners", exact=True).click(no_wait_after=True)
    tab.wait_for_selector(f"{COMPARE}[data-outcome-b='error']", timeout=TIMEOUT)
