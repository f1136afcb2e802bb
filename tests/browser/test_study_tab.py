"""The Study tab in a real Chromium: a live study fills its heatmap; a cell's button opens that walk."""

from __future__ import annotations

from typing import Any

from tests.browser.pages import text_field


def test_a_live_study_fills_its_heatmap_and_opens_a_cell(tab: Any) -> None:
    """Run study: the heatmap counts up to every walk; the cells' buttons are in the Study tab only (not under
    every tab); a cell's button loads that walk as a new walk at t = 0."""
    tab.get_by_role("tab", name="Study").click()
    text_field(tab, "values →").fill("0.14, 0.16")
    text_field(tab, "values ↓").fill("0, 0.002")
    tab.get_by_role("button", name="Run study").click()
    tab.wait_for_function(
        "() => { const e = document.querySelector('#meltran-study');"
        " return e && e.dataset.total === '4' && e.dataset.done === '4'; }"
    )
    heatmap = tab.locator("#meltran-study").inner_text()
    assert "goal rate per cell (4 of 4 walks done)" in heatmap
    tab.wait_for_selector(".meltran-study-message >> text=done: 4 walks")
    folder = tab.get_by_text("Open a cell's walk", exact=True)
    folder.wait_for(state="visible")
    tab.get_by_role("tab", name="Explain").click()
    folder.wait_for(state="hidden")  # the Study tab's folder is not shown under the other tabs
    tab.get_by_role("tab", name="Study").click()
    folder.wait_for(state="visible")
    tab.get_by_role("button", name="0.16", exact=True).first.click()
    message = tab.wait_for_selector(".meltran-study-message >> text=opened the study's walk")
    assert "s_max = 0.16" in message.inner_text()
    tab.wait_for_function(
        "() => { const s = document.querySelector('#meltran-status'); return s && s.dataset.t === '0.000'; }"
    )
