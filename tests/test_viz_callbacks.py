"""A tab's inputs reach its session in the order sent, with the values sent, however late viser's thread pool runs.

viser sets a control's value from the tab's message on its event loop, then runs a plain callback later in
its thread pool (32 threads, in no set order). On a busy machine two keys typed in a row, or a value typed
and then a button, could reach the session out of order; the playground's callbacks therefore run on the
event loop, in the step that set the value (safety.guarded).
"""

from __future__ import annotations

import shutil
from collections.abc import Iterator
from pathlib import Path

import pytest
from viser_client import RawTab, callbacks_held, run_async

from meltran_viz.resources import terrains_dir
from meltran_viz.terrain import Terrain
from meltran_viz.viz.server import Playground
from meltran_viz.walk import default_model

HELD = 60.0  # [s] how long the pool is held at most (the inputs need far less when they do not wait for it)


@pytest.fixture
def playground(tmp_path: Path) -> Iterator[Playground]:
    folder = tmp_path / "terrains"
    shutil.copytree(terrains_dir(), folder)
    pg = Playground(
        Terrain.load(folder / "paper_stairs.json"), host="127.0.0.1", port=0, model=default_model(), folder=folder
    )
    try:
        yield pg
    finally:
        pg.stop()


def test_typed_keys_and_a_button_reach_the_session_in_order_while_the_pool_is_busy(playground: Playground) -> None:
    """With every thread of viser's callback pool busy, a segment length typed as "0.25" then "0.3" and then
    Walk are applied as sent: the ground's second tread is 0.3 m (the last text, flushed by the button) and
    the walk plays. (Run in the pool, nothing arrived until the pool was free, and then in any order.)"""
    port = playground.port

    async def run() -> tuple[float, bool]:
        async with RawTab(f"ws://127.0.0.1:{port}") as tab:
            await tab.wait_for(lambda: "2: length [m]" in tab.gui and "Walk" in tab.gui, what="the controls")
            session = await tab.wait_for(lambda: next(iter(playground.sessions.values()), None), what="the session")
            with callbacks_held(playground.server, HELD):
                for text in ("0.25", "0.3"):
                    await tab.set("2: length [m]", text)
                await tab.set("Walk", True)

                def applied() -> tuple[float, bool] | None:
                    length, playing = session.runner.terrain.segments[1].length, session.playback.playing
                    return (length, playing) if length != 0.16 and playing else None

                return await tab.wait_for(applied, HELD / 2, "the edit and Walk applied")

    length, playing = run_async(run())
    assert length == pytest.approx(0.3) and playing
