"""The full-body verdict in a real browser: the status line and the ZMP plot."""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from meltran_viz.chunked import Chunked
from meltran_viz.dynamics import judge
from meltran_viz.viz.server import Playground
from tests.browser.pages import TIMEOUT, open_tab, text_field
from tests.browser.test_app import button, session_of, updates_after, wait_status, wait_until

VERDICT = "#meltran-dynamics"
SHOTS = Path(__file__).resolve().parents[2] / "build" / "screenshots"  # not committed (.gitignore: build/)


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


def test_an_edit_behind_the_robot_leaves_the_verdict_feasible(tab: Any, playground: Playground) -> None:
    """Raising the first tread by 1 cm once the robot has left it (exchange 12 on paper_stairs) changes only the
    ground behind it: the page's verdict still says feasible, since each sample is judged on the ground of its
    time (judged on the edited ground alone, the soles that stood on that tread would be 1 cm inside it)."""
    session = session_of(tab, playground)
    tab.wait_for_selector(f'{VERDICT}[data-feasible="1"]', timeout=TIMEOUT)
    for k in range(1, 13):  # Step pauses at each exchange whatever the machine's speed: the 12th is at 4.84 s
        button(tab, "Step").click()
        s = wait_status(tab, f"s.playing === '0' && s.exchange === '{k}'")
    feet = session.runner.walker.log.footholds
    assert min(feet[11].x, feet[12].x) - 0.04 > 0.685  # both soles past the first tread (it ends at 0.685 m)
    assert float(s["t"]) == pytest.approx(feet[12].t, abs=0.01)
    tab.get_by_role("tab", name="Terrain").click()
    text_field(tab, "1: height [m]").fill("0.01")
    w = wait_until(  # the edited walk, simulated to its end (the page shows a verdict only then)
        lambda: (
            session.runner.walker
            if len(session.runner.walker.log.grounds) == 2 and session.runner.walker.done
            else None
        ),
        what="the edited walk simulated to its end",
    )
    wait_until(
        lambda: (session._verdict[0] or ())[:2] == (session.runner.generation, id(w)), what="its verdict computed"
    )
    updates_after(session, 3)  # the status readout with that verdict has been sent
    line = tab.wait_for_selector(f'{VERDICT}[data-feasible="1"]', timeout=TIMEOUT)
    assert w.outcome == "goal" and session._verdict[1] is not None and session._verdict[1].feasible
    assert line.inner_text().strip() == "Dynamics: feasible"
    r = w.result()
    alone = judge(dataclasses.replace(r.log, grounds=Chunked()), r.params, w.model, w.terrain)
    assert alone.first_violation is not None and alone.first_violation.kind == "clearance"
    SHOTS.mkdir(parents=True, exist_ok=True)
    tab.screenshot(path=str(SHOTS / "verdict_after_edit.png"))
