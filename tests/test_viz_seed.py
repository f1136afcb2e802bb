"""The random-terrain seed as the page sends it (issue 11, defect 5): 2.5 must not silently become 2; a refusal
quotes what was typed."""

from __future__ import annotations

import html
import math
import shutil
from pathlib import Path

import pytest
import viser
from viser import _messages
from viser_client import RawTab, run_async

from meltran_viz.resources import terrains_dir
from meltran_viz.terrain import Terrain
from meltran_viz.viz.gui_terrain import TerrainPanel
from meltran_viz.viz.inputs import RandomTerrain
from meltran_viz.viz.server import Playground
from meltran_viz.walk import default_model


@pytest.fixture
def panel():
    server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    try:
        yield TerrainPanel(server.gui, ["flat"], "flat", lambda item: None)
    finally:
        server.stop()


def _typed(panel: TerrainPanel, value: object) -> RandomTerrain:
    """Deliver a value typed in the page to the seed field (viser's own update path), then press Random."""
    message = _messages.GuiUpdateMessage(panel.gui_seed._impl.uuid, {"value": value})
    run_async(panel._gui._handle_gui_updates(viser.infra.ClientId(0), message))  # type: ignore[attr-defined]
    return panel.random_request()


@pytest.mark.parametrize(("typed", "seed"), [("2.5", 2.5), ("7", 7.0), (" 12 ", 12.0), ("-1", -1.0)])
def test_the_seed_arrives_as_typed(panel: TerrainPanel, typed: str, seed: float) -> None:
    """What is typed reaches the session unchanged (it refuses anything but a whole number >= 0)."""
    assert _typed(panel, typed).seed == seed


def test_a_seed_that_is_no_number_is_nan(panel: TerrainPanel) -> None:
    """Text that is no number becomes NaN, which the session refuses with a message."""
    assert math.isnan(_typed(panel, "two").seed)


def test_a_refused_seed_is_quoted_as_typed(tmp_path: Path) -> None:
    """Seed "abc" then Random terrain: the refusal quotes "abc" (it said "got nan", which nobody typed), and
    the terrain stays."""
    folder = tmp_path / "terrains"
    shutil.copytree(terrains_dir(), folder)
    terrain = Terrain.load(folder / "paper_stairs.json")
    playground = Playground(terrain, host="127.0.0.1", port=0, model=default_model(), folder=folder)

    async def run() -> tuple[list[str], Terrain]:
        async with RawTab(f"ws://127.0.0.1:{playground.port}") as tab:
            await tab.wait_for(lambda: "Seed" in tab.gui and "Random terrain" in tab.gui, what="the controls")
            session = await tab.wait_for(lambda: next(iter(playground.sessions.values()), None), what="the session")
            await tab.set("Seed", "abc")
            await tab.set("Random terrain", True)
            shown = await tab.wait_for(lambda: tab.html("seed: a whole number"), what="the refusal")
            return shown, session.runner.terrain

    try:
        shown, after = run_async(run())
    finally:
        playground.stop()
    text = html.unescape(shown[-1])
    assert "got 'abc'; the terrain stays" in text and "nan" not in text
    assert after == terrain
