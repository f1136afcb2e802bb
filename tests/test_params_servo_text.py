"""The servo-loop refusal's text (checks.check_servo_loop) as a user reads it."""

from __future__ import annotations

import re

import pytest

from meltran_viz.checks import check_servo_loop, default_model
from meltran_viz.errors import ParameterError
from meltran_viz.params import WalkParams


@pytest.mark.parametrize("k_p", [130.0, 100.0])
def test_a_factor_just_above_one_is_not_printed_as_one(k_p: float) -> None:
    """k_p just too small for the default k_d, k_i: the refusal's growth factor per tick is shown above 1
    (e.g. 1.00007), never rounded to "1" next to "spectral radius >= 1"."""
    with pytest.raises(ParameterError) as caught:
        check_servo_loop(WalkParams(k_p=k_p), default_model())
    factor = re.search(r"multiplies the error by up to (\S+) \(spectral radius >= 1\)", str(caught.value))
    assert factor is not None, str(caught.value)
    assert float(factor.group(1)) > 1.0 and factor.group(1) != "1"
