"""The suite's own settings (tests/conftest.py) keep it deterministic on a loaded machine."""

from __future__ import annotations

import time

from hypothesis import given, settings
from hypothesis import strategies as st

STALL = 0.3  # [s] longer than hypothesis' default deadline (0.2 s, 0.25 s with its grace)


def test_a_descheduled_hypothesis_example_does_not_fail_the_test() -> None:
    """An example stalled past hypothesis' default deadline (as a process descheduled on a busy machine is)
    does not fail the test: the suite's profiles time no example (with the default deadline this raised
    FlakyFailure "Unreliable test timings")."""
    calls: list[int] = []

    @settings(max_examples=5, database=None)
    @given(st.integers())
    def stalled(n: int) -> None:
        calls.append(n)
        if len(calls) == 2:
            time.sleep(STALL)  # the stall, not a wait for anything

    stalled()
    assert len(calls) >= 2
