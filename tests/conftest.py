"""Shared test settings: hypothesis never times an example (no wall-clock deadline: on a loaded machine one
descheduled example fails a test with "Unreliable test timings"); under CI it draws the same examples every
run (reproducible failures)."""

from __future__ import annotations

import os

from hypothesis import settings

settings.register_profile("meltran", deadline=None)
settings.register_profile("ci", derandomize=True, print_blob=True, deadline=None)
settings.load_profile("ci" if os.environ.get("CI", "").lower() == "true" else "meltran")
