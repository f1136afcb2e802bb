"""Unsaved terrain edits are never lost to another terrain: a preset, a random terrain, a lesson or a study's
walk that replaces them keeps them as the preset list's "(unsaved edits of NAME)", which brings them back."""

from __future__ import annotations

import pytest
from test_viz_callbacks import playground  # noqa: F401 (the fixture: paper_stairs, presets in a temporary folder)
from viser_client import RawTab, run_async

from meltran_viz.viz.server import Playground

KEPT = "(unsaved edits of paper_stairs)"


def test_edits_replaced_by_a_preset_a_random_terrain_or_a_lesson_come_back(playground: Playground) -> None:  # noqa: F811
    async def run() -> None:
        async with RawTab(f"ws://127.0.0.1:{playground.port}") as tab:
            await tab.wait_for(lambda: "2: length [m]" in tab.gui and "Preset" in tab.gui, what="the controls")
            session = await tab.wait_for(lambda: next(iter(playground.sessions.values()), None), what="the session")
            panel = session.terrain_panel
            await tab.set("2: length [m]", "0.3")
            await tab.wait_for(lambda: session.runner.terrain.segments[1].length == pytest.approx(0.3), what="edit")
            edited = session.runner.terrain
            for replace in (("Preset", "flat"), ("Random terrain", True), ("Lesson 1", None)):
                label, value = replace
                if label == "Lesson 1":
                    label = next(k for k in tab.gui if k.startswith("Lesson 1:"))
                    value = True
                await tab.set(label, value)
                await tab.wait_for(lambda: "your unsaved edits stay" in panel.gui_message.content, what=label)
                assert KEPT in panel.gui_preset.options and session.runner.terrain != edited
                assert session._kept is not None and session._kept[0] == edited  # the edited ground, as it was
                await tab.set("Preset", KEPT)
                await tab.wait_for(  # the message is the session's last step: the rest was done before it
                    lambda: "your edits of paper_stairs are back" in panel.gui_message.content, what="the edits back"
                )
                assert session.runner.terrain == edited
                assert panel.gui_preset.value == "(edited from paper_stairs)" and KEPT not in panel.gui_preset.options
            await tab.set("Preset", "flat")
            await tab.wait_for(lambda: "flat: a new walk" in panel.gui_message.content, what="the edits kept again")
            await tab.set("Preset", "ditch_stop")
            await tab.wait_for(lambda: "ditch_stop: a new walk" in panel.gui_message.content, what="ditch_stop")
            assert KEPT in panel.gui_preset.options and session._kept is not None and session._kept[0] == edited

    run_async(run())
