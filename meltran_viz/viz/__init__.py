"""Browser layer (viser): draws a Walker and its log; computes no physics.

``Playground`` serves the page (``app.py``), one ``Session`` per browser tab.
"""

from .server import Playground, load_start_terrain
from .session import Session

__all__ = ["Playground", "Session", "load_start_terrain"]
