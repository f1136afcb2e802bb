"""The camera a tab is left with: the pose camera.py frames for its canvas, whatever camera it reported first."""

from __future__ import annotations

import contextlib
import shutil
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from viser_client import RawTab, camera, run_async

from meltran_viz.resources import terrains_dir
from meltran_viz.terrain import Terrain
from meltran_viz.viz.camera import camera_pose, framing, initial_pose
from meltran_viz.viz.server import Playground
from meltran_viz.walk import default_model


@pytest.fixture
def playground(tmp_path: Path) -> Iterator[Playground]:
    folder = tmp_path / "terrains"
    shutil.copytree(terrains_dir(), folder)
    pg = Playground(Terrain.load(folder / "flat.json"), host="127.0.0.1", port=0, model=default_model(), folder=folder)
    try:
        yield pg
    finally:
        pg.stop()


def final_camera(messages: list[dict[str, Any]]) -> tuple[np.ndarray, np.ndarray]:
    """(position, look_at) the page ends with: it applies the camera messages in the order they came."""
    position, look_at = np.zeros(3), np.zeros(3)
    for message in messages:
        if message.get("type") == "SetCameraPositionMessage":
            position = np.asarray(message["position"], dtype=float)
        elif message.get("type") == "SetCameraLookAtMessage":
            look_at = np.asarray(message["look_at"], dtype=float)
    return position, look_at


def test_the_tab_is_framed_for_its_canvas_whatever_camera_it_reported(playground: Playground) -> None:
    """A tab whose first camera report is far from the server's start pose (the raw tab reports 640x480 from
    (0, -2, 0.4), as a page does that reports before it applied the start pose) ends with exactly camera.py's
    pose for its canvas. viser's position setter moves look_at along with the camera, so look_at must be set
    after the position: set before, it was left off by the report's offset and the tab looked at empty space."""
    port = playground.port

    async def run() -> tuple[np.ndarray, np.ndarray, tuple[tuple[float, ...], tuple[float, ...]]]:
        async with RawTab(f"ws://127.0.0.1:{port}") as tab:
            session = await tab.wait_for(
                lambda: next((s for s in playground.sessions.values() if s.framed == (640, 480)), None),
                what="the session framed the camera for 640x480",
            )
            expected = camera_pose(session.scene.anchor, framing(640, 480))
            with contextlib.suppress(TimeoutError):  # the assertions below say what the tab was left with
                await tab.wait_for(lambda: np.allclose(np.ravel(final_camera(tab.messages)), np.ravel(expected)),
                                   timeout=20.0, what="the framed pose")  # fmt: skip
            return (*final_camera(tab.messages), expected)

    position, look_at, (want_position, want_look_at) = run_async(run())
    assert np.allclose(position, want_position, atol=1e-9), (position, want_position)
    assert np.allclose(look_at, want_look_at, atol=1e-9), f"the tab looks at {look_at}, not {want_look_at}"


def test_a_tab_sent_back_to_the_initial_view_is_framed_again(playground: Playground) -> None:
    """viser's client puts the camera back at the server's initial pose (framed for 1280x800) when it resets its
    view: its Reset View button, or, on a busy machine, its first re-render after connecting when that comes
    after the session framed the camera (the fresh-clone CI once saw a 1024x640 tab left there). A report of
    that pose from a tab framed for another canvas gets the tab's framing sent again."""
    port = playground.port
    initial = initial_pose(playground.terrain.start)

    async def run() -> tuple[int, tuple[np.ndarray, np.ndarray], tuple[tuple[float, ...], tuple[float, ...]]]:
        async with RawTab(f"ws://127.0.0.1:{port}") as tab:
            session = await tab.wait_for(
                lambda: next((s for s in playground.sessions.values() if s.framed == (640, 480)), None),
                what="the session framed the camera for 640x480",
            )
            expected = camera_pose(session.scene.anchor, framing(640, 480))
            await tab.wait_for(lambda: np.allclose(np.ravel(final_camera(tab.messages)), np.ravel(expected)),
                               what="the framed pose")  # fmt: skip
            framed = len(tab.messages)
            await tab.ws.send(camera(*initial))  # the tab went back to the initial view

            def again() -> bool:
                return bool(np.allclose(np.ravel(final_camera(tab.messages[framed:])), np.ravel(expected)))

            with contextlib.suppress(TimeoutError):  # the assertions below say what the tab was left with
                await tab.wait_for(again, timeout=20.0, what="framed again")
            return framed, final_camera(tab.messages[framed:]), expected

    framed, (position, look_at), (want_position, want_look_at) = run_async(run())
    assert not np.allclose(initial[0], want_position), "the initial pose must differ from the 640x480 framing"
    assert np.allclose(position, want_position, atol=1e-9), (position, want_position)
    assert np.allclose(look_at, want_look_at, atol=1e-9), (look_at, want_look_at)
