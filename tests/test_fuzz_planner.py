"""Fuzzed planners of one's own: whatever a planner returns (any kind, P1/P2 of any type or size, odd reasons
and areas), the walk ends with an outcome or a one-line PlannerError, and its result is a JSON document
(docs/formats.md §2, §6): never a crash, a NaN in the output or a multi-line reason."""

from __future__ import annotations

import json
import math
from typing import Any

from fuzzing import FUZZ, assert_one_line
from hypothesis import event, given
from hypothesis import strategies as st

from meltran_viz import Terrain, WalkParams, simulate
from meltran_viz.errors import MAX_MESSAGE, PlannerError
from meltran_viz.planner import paper
from meltran_viz.planning import KINDS, Plan
from meltran_viz.resources import preset_path

SCRIPT: list[Any] = []  # what ``scripted`` returns, one item per call, then the paper's plans

NUMBER = st.one_of(
    st.none(),
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(-(10**400), 10**400),
    st.sampled_from([0.12, 0.24, 0.1, 0.16, -0.12, 1e308, True, "0.1", 1j]),
    st.floats(0.05, 0.5),
)
REASON = st.one_of(st.text(max_size=30), st.sampled_from(["a\nb", "\x1b[31m", "x" * 5000, "\u2028"]))
AREAS = st.one_of(
    st.just(()), st.text(max_size=5), st.lists(st.tuples(NUMBER, NUMBER), max_size=3).map(tuple), st.integers()
)
PLAN = st.builds(
    lambda kind, p1, p2, reason, s1, s2, offset: ("plan", kind, p1, p2, reason, s1, s2, offset),
    st.sampled_from(KINDS),
    NUMBER,
    NUMBER,
    REASON,
    AREAS,
    AREAS,
    st.booleans(),
)
ANSWER = st.one_of(PLAN, st.sampled_from([("paper",), ("junk", 42), ("junk", None), ("raise",)]))


def scripted(view: Any) -> Any:
    """Return the next scripted answer (P1/P2 relative to the view's x when ``offset``), then the paper's."""
    if not SCRIPT:
        return paper(view)
    answer = SCRIPT.pop(0)
    if answer[0] == "paper":
        return paper(view)
    if answer[0] == "junk":
        return answer[1]
    if answer[0] == "raise":
        raise RuntimeError("scripted failure")
    _, kind, p1, p2, reason, s1, s2, offset = answer
    if offset:
        p1 = view.x + p1 if isinstance(p1, float) else p1
        p2 = view.x + p2 if isinstance(p2, float) else p2
    return Plan(kind, p1, p2, reason, s1, s2)


def _finite_or_none(value: Any) -> bool:
    return value is None or (isinstance(value, float) and math.isfinite(value))


@FUZZ
@given(answers=st.lists(ANSWER, max_size=6), preset=st.sampled_from(["flat", "paper_stairs", "ditch_stop"]))
def test_fuzzed_plans_end_in_an_outcome_and_a_json_document(answers: list, preset: str) -> None:
    """Scripted answers (any kind, NaN/huge/text/complex P1 and P2, multi-line or 5,000-character reasons, junk
    areas, non-Plans, exceptions): PlannerError in one line, or an outcome whose document serialises without
    NaN, whose reasons are one printable line, and whose decisions' p1/p2 are finite numbers or null."""
    SCRIPT[:] = answers
    terrain = Terrain.load(preset_path(preset))
    try:
        result = simulate(terrain, WalkParams(planner="test_fuzz_planner:scripted", max_time=4.0))
    except PlannerError as err:
        assert_one_line(str(err), MAX_MESSAGE)
        event("PlannerError")
        return
    finally:
        assert not answers or len(SCRIPT) < len(answers)  # the walk asked this module's planner
    event(result.outcome)
    doc = json.loads(json.dumps(result.to_json(), allow_nan=False))
    assert doc["outcome"] in ("goal", "stopped", "fell", "timeout")
    for reason in [doc["reason"], *(d["reason"] for d in doc["decisions"])]:
        assert "\n" not in reason and reason.isprintable(), reason
    assert all(_finite_or_none(d["p1"]) and _finite_or_none(d["p2"]) for d in doc["decisions"])
