"""Fuzzed study specs (meltran-study/1): each is a spec or a one-line StudyError naming a field, at once;
never another exception, a hang or a listing of a huge grid (docs/study.md)."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from fuzzing import FUZZ, assert_one_line
from hypothesis import event, given
from hypothesis import strategies as st

from meltran_viz.errors import MAX_MESSAGE
from meltran_viz.params import field_names
from meltran_viz.study import StudyError, load_spec

SCALAR = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(-(2**63), 2**63 - 1),
    st.booleans(),
    st.text(max_size=8),
    st.sampled_from([0.14, 0.16, 0.12, 0.02, 0.0, 1.0, -1.0, 10_000, 1_000_000, "paper", "longest_step", "x:y"]),
)
RANGE = st.fixed_dictionaries(
    {"from": SCALAR, "to": SCALAR, "count": st.one_of(st.integers(-2, 20_000), SCALAR)}
) | st.dictionaries(st.sampled_from(["from", "to", "count", "step"]), SCALAR, max_size=4)
NEAR = st.sampled_from([0.0, 0.001, 0.02, 0.05, 0.1, 0.12, 0.14, 0.16, 0.25, 0.3, 2.0, 1, 100])
VALUE = st.one_of(NEAR, SCALAR, st.lists(st.one_of(NEAR, SCALAR), max_size=4), RANGE)
PARAMS = st.dictionaries(st.one_of(st.sampled_from(field_names()), st.text(max_size=6)), VALUE, max_size=4)
SEEDS = st.one_of(st.lists(SCALAR, max_size=4), RANGE, SCALAR)
TERRAINS = st.dictionaries(
    st.sampled_from(["files", "presets", "documents", "random", "ditch", "stairs", "other"]),
    st.one_of(
        st.lists(st.sampled_from(["flat", "paper_stairs", "nope", "../x", ""]), max_size=3),
        st.fixed_dictionaries({"width": VALUE}),
        st.fixed_dictionaries({"height": VALUE, "tread": VALUE}, optional={"count": SCALAR}),
        st.dictionaries(st.sampled_from(["seeds", "length", "tread", "step", "ditch_probability"]), VALUE, max_size=3),
        VALUE,
    ),
    max_size=3,
)
SPEC = st.fixed_dictionaries(
    {
        "format": st.sampled_from(["meltran-study/1"] * 8 + ["meltran-study/2", 1]),
        "name": st.sampled_from(["s"] * 8 + ["a b", ""]),
        "terrains": st.one_of(st.just({"presets": ["flat"]}), TERRAINS),
    },
    optional={"seeds": SEEDS, "params": PARAMS},
)


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf") if math.isinf(value) else repr(value)
    if isinstance(value, int | str):
        return json.dumps(value)  # TOML basic strings and integers read like JSON's
    if isinstance(value, list):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    return "{" + ", ".join(f"{json.dumps(k)} = {_toml_value(v)}" for k, v in value.items()) + "}"


def _toml(doc: dict[str, Any]) -> str:
    head = [f"{json.dumps(k)} = {_toml_value(v)}" for k, v in doc.items() if not isinstance(v, dict)]
    tables = [f"[{json.dumps(k)}]\n" + "\n".join(f"{json.dumps(a)} = {_toml_value(b)}" for a, b in v.items())
              for k, v in doc.items() if isinstance(v, dict)]  # fmt: skip
    return "\n".join(head) + "\n" + "\n".join(tables) + "\n"


@FUZZ
@given(doc=SPEC)
def test_fuzzed_specs_are_loaded_or_refused_in_one_line(tmp_path_factory: Any, doc: dict[str, Any]) -> None:
    """Any spec (wrong types, NaN, huge counts and grids, unknown keys, bad generators): a StudySpec of at most
    MAX_WALKS walks, or a one-line StudyError naming the spec (no other exception)."""
    path: Path = tmp_path_factory.mktemp("spec") / "spec.toml"
    path.write_text(_toml(doc), encoding="utf-8")
    try:
        spec = load_spec(path)
    except StudyError as err:
        event(f"refused: {err.field.split('.')[0]}")
        assert_one_line(str(err), MAX_MESSAGE + 200)
        assert str(path) in str(err)
    else:
        event("loaded")
        assert 1 <= len(spec.jobs) <= 1_000_000
