"""The Study tab's pieces without a browser: value lists and the heatmap table."""

from __future__ import annotations

import re
from concurrent.futures import ThreadPoolExecutor

import pytest

from meltran_viz.errors import ParameterError
from meltran_viz.study.live import LiveStudy, live_spec
from meltran_viz.viz.gui_study import heatmap_html, parse_values


def test_values_are_parsed_like_the_parameter() -> None:
    """Comma-separated values take the parameter's type; repeats collapse; nonsense is refused naming it."""
    assert parse_values("s_max", "0.14, 0.16,0.14") == [0.14, 0.16]
    assert parse_values("pitch_correction", "true, false") == [True, False]
    with pytest.raises(ParameterError, match="s_max"):
        parse_values("s_max", "0.14, fast")
    with pytest.raises(ParameterError, match="one or more"):
        parse_values("s_max", " , ")


def test_heatmap_counts_and_colours_the_cells() -> None:
    """Each cell shows its goal rate once its walk is done; data-done/total count the walks."""
    spec = live_spec(("s_max", [0.14, 0.16]), ("step_threshold", [0.002, 0.003]), {"presets": ["flat"]},
                     {"max_time": 20.0})  # fmt: skip
    with ThreadPoolExecutor(1) as pool:
        study = LiveStudy(spec, pool, "s_max", "step_threshold")
    text = heatmap_html(study)
    assert 'data-done="4" data-total="4"' in text
    assert len(re.findall(r">100%<", text)) == 4  # flat ground: every walk reaches the goal
    assert "hsl(120" in text
