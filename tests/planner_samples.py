"""Planners that misbehave on purpose, loaded by name (``tests.planner_samples:NAME``) in the planner tests."""

from __future__ import annotations

import threading
import time

from meltran_viz.planner import paper
from meltran_viz.planning import Plan, View

RELEASE = threading.Event()  # ``hangs`` waits on it; the test sets it when done
VIEWS: list[View] = []  # every view ``spy`` was given
NOT_CALLABLE = 42


def raises(view: View) -> Plan:
    raise RuntimeError("my planner broke\non two lines")


def wrong_type(view: View) -> dict:
    return {"kind": "walk"}


def hangs(view: View) -> Plan:
    RELEASE.wait(30.0)
    return paper(view)


SLEPT: list[float] = []  # ``sleepy`` sleeps on its first call only


def sleepy(view: View) -> Plan:
    """Waits 0.25 s (no CPU) on its first call, as a planner starved of a core on a busy machine would."""
    if not SLEPT:
        SLEPT.append(0.25)
        time.sleep(0.25)
    return paper(view)


def busy(view: View) -> Plan:
    """Computes (burns CPU) until released or 5 s of its CPU time have gone."""
    start = time.thread_time()
    while not RELEASE.is_set() and time.thread_time() - start < 5.0:
        pass
    return paper(view)


SPUN: list[threading.Thread] = []  # the threads ``spins`` ran in


def spins(view: View) -> Plan:
    """Computes without end, as a planner with a bug would, shrugging off every ``Exception``; it gives up by
    itself after 60 s of its CPU time (so that a test that fails does not leave a core spinning)."""
    SPUN.append(threading.current_thread())
    start = time.thread_time()
    while time.thread_time() - start < 60.0:
        try:
            sum(range(100))
        except Exception:  # noqa: BLE001, S112 - on purpose: a planner that catches everything it can
            continue
    return paper(view)


def spy(view: View) -> Plan:
    VIEWS.append(view)
    return paper(view)


def too_long(view: View) -> Plan:
    return Plan("walk", view.x + view.params.s_max + 0.05, view.x + 2 * view.params.s_max, "giant steps")


def not_a_number(view: View) -> Plan:
    return Plan("walk", float("nan"), view.x + 0.24, "nan")


def stepping_ahead(view: View) -> Plan:
    return Plan("stepping", view.x + 0.12, view.x + 0.24, "stepping, but P2 ahead")


def early_goal(view: View) -> Plan:
    return Plan("goal", view.x + 0.12, None, "goal already")


def blind(view: View) -> Plan:
    """Always s_d ahead, whatever M says: steps into ditches."""
    return Plan("walk", view.x + view.params.s_d, view.x + 2 * view.params.s_d, "blind")


def rests_while_walking(view: View) -> Plan:
    if view.turning or view.index < 2:
        return paper(view)
    return Plan("rest", reason="tired")


def bad_kind(view: View) -> Plan:
    return Plan("jump", view.x + 0.12, None, "jump")


def numpy_numbers(view: View) -> Plan:
    """The paper's plan with P1 and P2 as numpy float32."""
    import numpy as np

    plan = paper(view)
    to32 = lambda v: None if v is None else np.float32(v)  # noqa: E731
    return Plan(plan.kind, to32(plan.p1), to32(plan.p2), plan.reason)  # type: ignore[arg-type]


def huge(view: View) -> Plan:
    return Plan("walk", 1e300, 2e300, "huge")
