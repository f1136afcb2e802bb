"""The full-body verdict in a real browser: the status line and the ZMP plot."""

from __future__ import annotations

import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from meltran_viz.viz.server import Playground
from tests.browser.pages import TIMEOUT, open_tab

VERDICT = "#meltran-dynamics"


@pytest.fixture
def tab(chromium: Any, playground: Playground) -> Iterator[Any]:
    """A fresh browser tab on the playground (paper's stairs), its status readout shown."""
    context, page = open_tab(chromium, playground.port, 1280, 900)  # taller: the ZMP plot below the others
    yield page
    context.close()


def test_status_readout_gives_the_verdict(tab: Any) -> None:
    """Once the walk is simulated the readout says `Dynamics: feasible` (paper_stairs passes the verdict)."""
    line = tab.wait_for_selector(f'{VERDICT}[data-feasible="1"]', timeout=TIMEOUT)
    assert line.inner_text().strip() == "Dynamics: feasible"


def test_plots_tab_shows_the_zmp_within_the_sole(tab: Any, playground: Playground, tmp_path: Path) -> None:
    """The Plots tab has the ZMP chart with the support polygon, filled from the verdict as the walk plays."""
    tab.wait_for_selector(f'{VERDICT}[data-feasible="1"]', timeout=TIMEOUT)
    tab.get_by_text("Plots", exact=True).first.click()
    title = tab.get_by_text("Full-body ZMP from the support sole", exact=False).first
    title.wait_for(state="visible", timeout=TIMEOUT)
    tab.get_by_role("button", name="Walk").click()
    client = int(tab.locator("#meltran-status").get_attribute("data-session", timeout=TIMEOUT))
    deadline = time.monotonic() + TIMEOUT / 1000
    while True:  # wait until the chart holds the ZMP of a stretch of walk (condition with a deadline)
        session = playground.sessions.get(client)
        data = session.dynamics_plots.zmp.data if session is not None else ()
        if len(data) == 4 and len(data[0]) > 50:
            break
        assert time.monotonic() < deadline, "the ZMP chart was never filled"
        time.sleep(0.05)
    t, zmp, front, back = data
    assert ((back - 1e-9 <= zmp) & (zmp <= front + 1e-9)).all()  # the walk is feasible: the ZMP stays inside
    assert front.min() == pytest.approx(0.04) and back.max() == pytest.approx(-0.04)  # the sole's +-d
    title.scroll_into_view_if_needed()
    tab.screenshot(path=str(tmp_path / "zmp_plot.png"))
    assert (tmp_path / "zmp_plot.png").stat().st_size > 10_000
