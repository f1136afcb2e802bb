"""Fixtures of the browser tests: Debian's Chromium driven by Playwright, and the playground in-process.

Without Chromium or Playwright the tests skip, saying how to install them;
under CI=true a missing Chromium is a failure.
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Iterator
from pathlib import Path

import pytest

from meltran_viz.resources import preset_path
from meltran_viz.viz.server import Playground, load_start_terrain
from meltran_viz.walk import default_model
from tests.browser.pages import open_tab

CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
]  # fmt: skip
INSTALL = "install Chromium with `apt-get install -y chromium` and Playwright with `pip install playwright`"


def _missing() -> str | None:
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return "playwright is not installed"
    if not CHROMIUM.exists() and shutil.which("chromium") is None:
        return f"no Chromium at {CHROMIUM}"
    return None


@pytest.fixture(scope="session")
def chromium_path() -> str:
    """The Chromium binary; skip (or fail under CI=true) when it or Playwright is missing."""
    missing = _missing()
    if missing:
        message = f"browser tests need Chromium and Playwright: {missing}; {INSTALL}"
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail(message)
        pytest.skip(message)
    return str(CHROMIUM if CHROMIUM.exists() else shutil.which("chromium"))


@pytest.fixture(scope="session")
def chromium(chromium_path: str) -> Iterator[object]:
    """One headless Chromium for the whole session."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        instance = p.chromium.launch(executable_path=chromium_path, args=CHROMIUM_ARGS, timeout=60_000)
        yield instance
        instance.close()


@pytest.fixture(scope="module")
def terrains(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A copy of the preset folder: the tests save terrains here, never into terrains/."""
    folder = tmp_path_factory.mktemp("terrains")
    for preset in preset_path("paper_stairs").parent.glob("*.json"):
        shutil.copy(preset, folder / preset.name)
    return folder


@pytest.fixture(scope="module")
def playground(chromium_path: str, terrains: Path) -> Iterator[Playground]:
    """The playground on a free loopback port (port 0: the OS picks one), on the paper's stairs."""
    model = default_model()
    terrain = load_start_terrain(terrains / "paper_stairs.json", model)
    server = Playground(terrain, host="127.0.0.1", port=0, model=model, folder=terrains)
    try:
        yield server
    finally:
        server.stop()


@pytest.fixture
def tab(chromium: object, playground: Playground) -> Iterator[object]:
    """A fresh 1280x800 browser tab on the playground (the paper's stairs), its status readout there."""
    context, page = open_tab(chromium, playground.port)
    yield page
    context.close()
