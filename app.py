"""Meltran II playground: edit stair terrain, walk, and watch sensing, maps and patterns I-IV live.

Serves the browser playground of meltran_viz (CONTRACTS.md §4) with viser: each
browser tab gets its own terrain, walk and controls. Meltran II senses the ground
30 cm ahead (Kajita & Tani, §5), builds the landing-area map M, chooses footholds
two steps ahead (§6.3) and walks with LIPM patterns I-IV (§4); the page plays the
simulated walk back at wall-clock speed times the speed factor.

Usage:

    python app.py [--terrain terrains/NAME.json] [--host 127.0.0.1] [--port 8080]

If the port is busy, the next free one is taken; the line printed at start says which.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import tyro

from meltran_viz.errors import MeltranError
from meltran_viz.resources import preset_path
from meltran_viz.viz.server import Playground, load_start_terrain
from meltran_viz.walk import default_model

DEFAULT_TERRAIN = preset_path("paper_stairs")


def main(terrain: Path = DEFAULT_TERRAIN, host: str = "127.0.0.1", port: int = 8080) -> None:
    """Serve the playground.

    Args:
        terrain: Terrain file (format meltran-terrain/1) every new tab starts on.
        host: Address to listen on; loopback only unless you say otherwise.
        port: Port to serve on; if it is busy, the next free one is taken.
    """
    model = default_model()
    try:
        start = load_start_terrain(terrain, model)
    except MeltranError as err:
        print(f"app.py: error: {err}", file=sys.stderr)
        raise SystemExit(2) from None
    playground = Playground(start, host=host, port=port, model=model)
    taken = playground.port
    note = f" (port {port} was busy)" if port and taken != port else ""
    print(f"meltran_viz playground on http://{host}:{taken}{note}; Ctrl-C to stop", flush=True)
    try:
        while True:
            time.sleep(1.0)
    except KeyboardInterrupt:
        pass
    finally:
        playground.stop()


if __name__ == "__main__":
    tyro.cli(main)
