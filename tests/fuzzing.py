"""Shared pieces of the fuzz tests: the example budget and the shape every refusal must have.

``MELTRAN_FUZZ_EXAMPLES`` sets how many examples each fuzz test draws (a
bounded number by default, so CI stays quick; ``benchmarks/bench_fuzz.py``
runs them with 10,000).
"""

from __future__ import annotations

import os

from hypothesis import HealthCheck, settings

from meltran_viz.errors import MAX_MESSAGE

EXAMPLES = int(os.environ.get("MELTRAN_FUZZ_EXAMPLES", "60"))
FUZZ = settings(
    max_examples=EXAMPLES,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.filter_too_much],
)
PREFIX = "meltran-viz: error: "


def assert_one_line(text: str, limit: int = MAX_MESSAGE + len(PREFIX)) -> None:
    """``text`` is one printable line (no control characters) of at most ``limit`` characters."""
    assert "\n" not in text and "\r" not in text, repr(text)
    assert text.isprintable(), repr(text)
    assert 0 < len(text) <= limit, len(text)
