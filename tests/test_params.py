"""WalkParams: Table 2 defaults, validation with the parameter's name, parsing of --set text."""

from __future__ import annotations

import math

import pytest

from meltran_viz.errors import ParameterError
from meltran_viz.params import WalkParams, field_names, parse_value


def test_defaults_are_table_2() -> None:
    """Table 2 of §6.2: s_max 16 cm, s_min 10 cm, s_d 12 cm, s_step 2 cm; 1 ms servo, 10 ms sensing."""
    p = WalkParams()
    assert (p.s_max, p.s_min, p.s_d, p.s_step) == (0.16, 0.10, 0.12, 0.02)
    assert (p.dt_control, p.dt_sense) == (0.001, 0.01)
    assert p.t_c == pytest.approx(math.sqrt(0.25 / 9.81))


@pytest.mark.parametrize(
    ("changes", "name"),
    [
        ({"s_min": 0.2}, "s_min"),
        ({"s_d": 0.2}, "s_d"),
        ({"s_step": 0.11}, "s_step"),
        ({"y_c": 0.0}, "y_c"),
        ({"y_c": math.nan}, "y_c"),
        ({"v_bar": 1.0}, "v_bar"),
        ({"x_turn": 0.06}, "x_turn"),
        ({"d": 0.06}, "d"),
        ({"dt_control": 1e-8}, "dt_control"),
        ({"dt_sense": 0.0015}, "dt_sense"),
        ({"dt_sense": 0.05}, "dt_sense"),
        ({"max_time": 1e6}, "max_time"),
        ({"sensor_dropout": 1.0}, "sensor_dropout"),
        ({"mass_error": -0.9}, "mass_error"),
        ({"pitch_error": 0.5}, "pitch_error"),
        ({"k_p": -1.0}, "k_p"),
        ({"max_stepping_cycles": 0}, "max_stepping_cycles"),
    ],
)
def test_impossible_values_are_refused_by_name(changes: dict[str, float], name: str) -> None:
    """Each impossible value raises ParameterError naming the parameter (never a silent default)."""
    with pytest.raises(ParameterError) as err:
        WalkParams().replace(**changes)
    assert err.value.name == name


def test_text_values_parse_by_field_type() -> None:
    """--set text: floats, whole numbers, booleans, and 'model' for d; junk is refused by name."""
    p = WalkParams().with_text("s_max", "0.15").with_text("double_support", "yes").with_text("max_stepping_cycles", "4")
    assert (p.s_max, p.double_support, p.max_stepping_cycles) == (0.15, True, 4)
    assert parse_value("d", "model") is None
    for name, text in (("s_max", "abc"), ("double_support", "maybe"), ("max_stepping_cycles", "2.5"), ("y_c", "inf")):
        with pytest.raises(ParameterError, match=name):
            parse_value(name, text)
    with pytest.raises(ParameterError, match="unknown"):
        parse_value("nonsense", "1")
    assert "s_max" in field_names() and "pitch_correction" in field_names()


def test_every_range_end_shown_is_a_value_the_check_allows() -> None:
    """Each closed end of every parameter's range, typed as messages and the README show it, is allowed
    (pitch_error's 5 deg showed as 0.0872665, above radians(5), and `--set pitch_error=0.0872665` was refused
    with a message naming that same number); an open end is shown exactly."""
    from meltran_viz import params as P

    for name, (lo, hi, lo_open, hi_open, _) in P.RANGES.items():
        for value, upper, is_open in ((lo, False, lo_open), (hi, True, hi_open)):
            typed = float(P.bound_text(value, upper))
            if is_open:
                assert typed == value, name
            else:
                assert P._within(name, typed, lo, hi) and abs(typed - value) <= 1e-5 * max(abs(value), 1e-9), name
    assert P.bound_text(math.radians(5), True) == "0.0872664"
    assert P.span_text(0.0, 0.4, True, False) == "(0, 0.4]"


@pytest.mark.parametrize(
    ("setting", "named"),
    [
        ({"s_max": 0.4}, "s_max"),
        ({"y_c": 0.28}, "y_c"),
        ({"y_c": 0.13}, "y_c"),
        ({"max_step_height": 0.1}, "max_step_height"),
        ({"swing_clearance": 0.1}, "swing_clearance"),
    ],
)
def test_a_pose_the_legs_cannot_reach_is_refused_naming_the_field_that_was_set(setting: dict, named: str) -> None:
    """The legs' reach check names the parameter the user changed (`s_max = 0.4` was refused as
    'max_step_height', `y_c = 0.28` too), and the message gives s_max where the pose depends on it."""
    from meltran_viz.checks import check_params, default_model

    with pytest.raises(ParameterError) as info:
        check_params(WalkParams(**setting), default_model())
    assert info.value.name == named and "the legs cannot carry it out" in str(info.value)
    if named == "s_max":
        assert "s_max = 0.4 m" in str(info.value)
