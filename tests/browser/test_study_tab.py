"""The Study tab in a real Chromium: a live study fills its heatmap; a cell's button opens that walk."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import pytest

from meltran_viz.viz.server import Playground

TIMEOUT = 120_000  # [ms] generous: a busy machine; passing runs are quick


def text_field(tab: Any, label: str) -> Any:
    """The input of a viser text field, found by its label."""
    row = f"xpath=//label[normalize-space(.)='{label}']/ancestor::div[contains(@class,'mantine-Flex-root')][1]"
    return tab.locator(f"{row}//input")


@pytest.fixture
def tab(chromium: Any, playground: Playground) -> Iterator[Any]:
    context = chromium.new_context(viewport={"width": 1280, "height": 800})
    context.set_default_timeout(TIMEOUT)
    page = context.new_page()
    page.goto(f"http://127.0.0.1:{playground.port}/")
    page.wait_for_selector("#meltran-status")
    yield page
    context.close()


def test_a_live_study_fills_its_heatmap_and_opens_a_cell(tab: Any) -> None:
    """Run study: the heatmap counts up to every walk; a cell's button loads that walk as a new walk at t = 0."""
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
    tab.get_by_role("button", name="0.16", exact=True).first.click()
    message = tab.wait_for_selector(".meltran-study-message >> text=opened the study's walk")
    assert "s_max = 0.16" in message.inner_text()
    tab.wait_for_function(
        "() => { const s = document.querySelector('#meltran-status'); return s && s.dataset.t === '0.000'; }"
    )
