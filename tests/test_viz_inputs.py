"""The debouncing of typed edits (inputs.Debouncer): one edit per field once it has been still."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from meltran_viz.viz.inputs import DEBOUNCE, Debouncer, EditSegment, Press, SetGoal, SetParam, field_key


def test_typing_a_number_applies_only_the_last_text() -> None:
    """Typing "0.305" key by key, 0.1 s apart, gives one edit "0.305", DEBOUNCE after the last key."""
    d = Debouncer()
    texts = ["0", "0.", "0.3", "0.30", "0.305"]
    for k, text in enumerate(texts):
        item = EditSegment(1, text, "0.02")
        d.hold(field_key(item), item, 0.1 * k)  # type: ignore[arg-type]
        assert d.due(0.1 * k + 0.05) == []
    last = 0.1 * (len(texts) - 1)
    assert d.due(last + DEBOUNCE - 0.01) == []
    assert d.due(last + DEBOUNCE) == [EditSegment(1, "0.305", "0.02")]
    assert d.due(last + 10.0) == [] and len(d) == 0


def test_fields_are_debounced_separately_and_flush_keeps_their_order() -> None:
    """Edits of different fields do not coalesce; flush returns every held edit, oldest first."""
    d = Debouncer()
    edits = [SetParam("s_max", "0.2"), SetGoal("1.2"), EditSegment(0, "1", "0"), SetParam("s_min", "0.1")]
    for k, item in enumerate(edits):
        d.hold(field_key(item), item, float(k))  # type: ignore[arg-type]
    assert d.due(1.0 + DEBOUNCE) == edits[:2]
    assert d.flush() == edits[2:] and len(d) == 0


def test_only_typed_edits_are_debounced() -> None:
    """Buttons and checkboxes have no field key: they are applied at once."""
    assert field_key(Press("walk")) is None
    assert field_key(SetParam("double_support", "True", typed=False)) is None
    assert field_key(SetParam("s_max", "0.2")) == ("param", "s_max")


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.sampled_from(["a", "b", "c"]), st.floats(0.0, 0.3)), min_size=1, max_size=20))
def test_each_field_gives_its_last_edit_exactly_once(keys: list[tuple[str, float]]) -> None:
    """Whatever the timing, every field edited comes out once, with its last text, after the last key."""
    d = Debouncer()
    t = 0.0
    last: dict[str, SetParam] = {}
    out: list[object] = []
    for name, gap in keys:
        t += gap
        out += d.due(t)
        item = SetParam(name, f"{t:.3f}")
        d.hold(("param", name), item, t)
        last[name] = item
    out += d.due(t + DEBOUNCE)
    assert len(d) == 0
    for name, item in last.items():
        assert out.count(item) == 1
        assert [o for o in out if isinstance(o, SetParam) and o.name == name][-1] == item
