"""records.maker: the event loop's records built without the frozen __init__ are the records __init__ builds."""

from __future__ import annotations

import copy
import dataclasses

import numpy as np
import pytest

from meltran_viz.controller import ConstraintLine
from meltran_viz.lipm import Orbit, Pattern
from meltran_viz.log import Decision, Foothold, Phase
from meltran_viz.planning import Plan
from meltran_viz.plant import Motion, Stretch, Trace
from meltran_viz.recorder import Rows
from meltran_viz.records import maker
from meltran_viz.support import Support

LINE = ConstraintLine((0.0, 0.25), (0.1, 0.26))
ORBIT = Orbit(0.0, 0.3, 1.0, 0.16)
A = np.arange(3.0)
MOTION = Motion("left", (0.1, 0.0), ORBIT, None, LINE, LINE, 1.0, None, (0.0, 0.0), None, None, (0.1, 0.0), 0.1)
CASES = [
    (Motion, dict(vars(MOTION))),
    (
        Trace,
        {
            "motion": MOTION,
            "t": A,
            "x_rel": A,
            "vx": A,
            "u1": A,
            "q": None,
            "v": None,
            "tau": None,
            "forces": None,
            "x_ref": A,
            "v_ref": A,
        },
    ),
    (Stretch, {"samples": (), "end": None, "trace": None, "fall": None, "tracking": 0.01}),
    (Rows, {"t": A, "hip": A, "pitch": A, "vx": A, "x_ref": A, "v_ref": A, "u1": A, "q": None}),
    (Foothold, {"index": 1, "x": 0.1, "z": 0.0, "t": 0.5, "pattern": "II", "foot": "left"}),
    (
        Decision,
        {
            "t": 0.5,
            "phase": 1,
            "kind": "walk",
            "reason": "r",
            "p1": 0.2,
            "p2": 0.3,
            "next_pattern": "II",
            "s1": ((0.1, 0.2),),
            "s2": (),
        },
    ),
    (
        Phase,
        {
            "index": 1,
            "foot": "left",
            "x": 0.1,
            "z": 0.0,
            "pattern": "II",
            "x_bar": 0.0,
            "v_bar": 0.3,
            "t_start": 0.1,
            "t_mid": 0.3,
            "t_end": 0.5,
            "x_f": 0.05,
            "v_f": 0.4,
            "line_in": (LINE.a, LINE.b),
            "line_out": None,
            "r": (0.1, 0.3),
        },
    ),
    (
        Support,
        {
            "index": 1,
            "foot": "left",
            "x": 0.1,
            "z": 0.0,
            "z_true": 0.0,
            "pattern": Pattern.II,
            "orbit": ORBIT,
            "t_start": 0.0,
            "line_in": LINE,
            "r": (0.1, 0.3),
            "committed": None,
            "final": False,
            "line_out": None,
            "next": None,
            "planned": False,
            "rest_until": None,
            "swing": None,
            "t_plan": 0.0,
        },
    ),
]


@pytest.mark.parametrize(("cls", "fields"), CASES, ids=[c.__name__ for c, _ in CASES])
def test_maker_builds_the_record_init_builds(cls: type, fields: dict[str, object]) -> None:
    """maker(cls)(**fields) holds the same fields as cls(**fields), compares equal to it, copies alike and
    stays as frozen as the class is."""
    made, slow = maker(cls)(**fields), cls(**fields)
    assert type(made) is cls and vars(made).keys() == vars(slow).keys()
    assert all(getattr(made, k) is getattr(slow, k) for k in fields)
    if cls not in (Trace, Rows):  # (arrays do not compare to one bool)
        assert made == slow and copy.deepcopy(made) == slow
    if dataclasses.fields(cls) and cls.__dataclass_params__.frozen:
        with pytest.raises(dataclasses.FrozenInstanceError):
            made.t_mid = 0.0  # type: ignore[attr-defined]


def test_maker_refuses_missing_or_misspelt_fields_and_post_init() -> None:
    """A field left out or misspelt is a TypeError naming it (never a silent class default); a class that
    checks itself in __post_init__ (or is no dataclass) is built by its own __init__."""
    fields = dict(CASES[4][1])
    del fields["foot"]
    with pytest.raises(TypeError, match="foot"):
        maker(Foothold)(**fields)
    with pytest.raises(TypeError, match="feet"):
        maker(Foothold)(**fields, feet="left")
    with pytest.raises(TypeError, match="build it with"):
        maker(Plan)
    with pytest.raises(TypeError, match="build it with"):
        maker(dict)


@pytest.mark.parametrize(("cls", "fields"), CASES, ids=[c.__name__ for c, _ in CASES])
def test_positional_maker_takes_the_fields_in_their_order(cls: type, fields: dict[str, object]) -> None:
    """maker(cls, positional=True)(*values) is cls(*values): the fields in the class's order, each the very
    object given; the keyword builder stays keyword-only (a builder per kind)."""
    values = [fields[f.name] for f in dataclasses.fields(cls) if f.init]
    made, slow = maker(cls, positional=True)(*values), cls(*values)
    assert type(made) is cls and all(getattr(made, k) is getattr(slow, k) for k in fields)
    if cls not in (Trace, Rows):
        assert made == slow and hash(made) == hash(slow) if cls.__dataclass_params__.frozen else made == slow
    with pytest.raises(TypeError):
        maker(cls)(*values)


def test_a_line_built_by_the_maker_has_the_slope_and_hash_of_one_built_by_init() -> None:
    """A ConstraintLine built by the positional maker (the latter half's line at each plan), its copy and its
    pickled twin give the slope, equality and hash of ``ConstraintLine(a, b)``."""
    import pickle

    made = maker(ConstraintLine, positional=True)((0.1, 0.25), (0.3, 0.31))
    slow = ConstraintLine((0.1, 0.25), (0.3, 0.31))
    assert made.slope == slow.slope == (0.31 - 0.25) / (0.3 - 0.1)
    for line in (copy.deepcopy(made), pickle.loads(pickle.dumps(made))):
        assert line == slow and hash(line) == hash(slow) and line.slope == slow.slope
    assert ConstraintLine((0.2, 0.1), (0.2, 0.4)).slope == 0.0  # a vertical pair: no slope (as before)
