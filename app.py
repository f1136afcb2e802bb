"""Meltran II playground: edit stair terrain, walk, and watch sensing, maps and patterns I-IV live.

Serves the browser playground of meltran_viz (README "Using the playground") with
viser: each browser tab gets its own terrain, walk and controls. Meltran II senses
the ground 30 cm ahead (Kajita & Tani, §5), builds the landing-area map M, chooses
footholds two steps ahead (§6.3) and walks with LIPM patterns I-IV (§4); the page
plays the simulated walk back at wall-clock speed times the speed factor.

Usage (the same command as ``meltran-viz app``):

    python app.py [--terrain NAME|FILE] [--host 127.0.0.1] [--port 8080]
                  [--allow-origin https://NAME[:PORT] ...] [--max-sessions 16]
                  [--planner MODULE:NAME ...]

If the port is busy, the next free one is taken; the line printed at start says which.
Only the playground's own page may drive it (README, "Security and reliability"):
served beyond loopback (``--host 0.0.0.0``), every request needs the access token
printed in the URL, other pages need ``--allow-origin``, and a page walks only the
built-in planners and those given with ``--planner``.
"""

from __future__ import annotations

import sys

from meltran_viz.cli import app_main

if __name__ == "__main__":
    sys.exit(app_main(sys.argv[1:], prog="app.py"))
