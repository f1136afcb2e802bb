"""``python -m meltran_viz walk ...``."""

import sys

from .cli import main

sys.exit(main())
