"""The random-terrain seed as the page sends it (issue 11, defect 5): 2.5 must not silently become 2."""

from __future__ import annotations

import math

import pytest
import viser
from viser import _messages
from viser_client import run_async

from meltran_viz.viz.gui_terrain import TerrainPanel
from meltran_viz.viz.inputs import RandomTerrain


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
