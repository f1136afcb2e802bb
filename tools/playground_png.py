"""Regenerate docs/playground.png (the README's image): the playground mid-walk on the paper's stairs.

python tools/playground_png.py                 # docs/playground.png at t = 4.0 s, 1280x800
python tools/playground_png.py --t 2.5 --out /tmp/shot.png

It starts the playground on a free loopback port, opens it in Debian's Chromium (headless, through
Playwright; never `playwright install`), waits until the whole walk is simulated, types the time
into the Time box, closes viser's notifications (headless Chromium renders WebGL in software and
viser says so in a toast at the top left) and saves the page.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from meltran_viz.resources import preset_path  # noqa: E402
from meltran_viz.viz.server import Playground, load_start_terrain  # noqa: E402
from meltran_viz.walk import default_model  # noqa: E402

CHROMIUM = "/usr/bin/chromium"
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking"]
TIMEOUT = 120_000  # [ms] for anything the page must show
STATUS = "#meltran-status"
TOAST = ".mantine-Notification-root"


def _wait_simulated(page: Any, playground: Playground) -> None:
    """Until the tab's walk is simulated to its end (its session's own flag), within TIMEOUT."""
    client = int(page.locator(STATUS).get_attribute("data-session"))
    deadline = time.monotonic() + TIMEOUT / 1000
    while not ((s := playground.sessions.get(client)) is not None and s.runner.walker.done):
        if time.monotonic() > deadline:
            raise SystemExit("playground_png: the walk was not simulated in time")
        time.sleep(0.1)


def shoot(out: Path, t: float, width: int, height: int) -> None:
    from playwright.sync_api import sync_playwright

    model = default_model()
    folder = preset_path("paper_stairs").parent
    playground = Playground(load_start_terrain(folder / "paper_stairs.json", model), host="127.0.0.1", port=0,
                            model=model, folder=folder)  # fmt: skip
    try:
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS, timeout=TIMEOUT)
            page = browser.new_context(viewport={"width": width, "height": height}).new_page()
            page.set_default_timeout(TIMEOUT)
            page.goto(f"http://127.0.0.1:{playground.port}/")
            page.wait_for_selector(STATUS, state="attached")
            _wait_simulated(page, playground)
            box = page.locator("xpath=//label[normalize-space(.)='Time [s]']/ancestor::div"
                               "[contains(@class,'mantine-Flex-root')][1]//input[@type='text']")  # fmt: skip
            box.fill(f"{t:g}")
            box.press("Tab")
            page.wait_for_function(f"() => document.querySelector('{STATUS}').dataset.t === '{t:.3f}'")
            for close in page.locator(f"{TOAST} button").all():
                close.click()
            page.wait_for_function(f"() => document.querySelectorAll('{TOAST}').length === 0")
            page.evaluate("() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))")
            page.screenshot(path=str(out))
            browser.close()
    finally:
        playground.stop()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--t", type=float, default=4.0, help="playhead [s] (default 4.0: on the stairs)")
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "playground.png")
    parser.add_argument("--size", default="1280x800", help="viewport WIDTHxHEIGHT [px]")
    args = parser.parse_args()
    width, height = (int(v) for v in args.size.split("x"))
    shoot(args.out, args.t, width, height)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
