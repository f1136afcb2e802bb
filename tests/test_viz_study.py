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


def test_a_cell_whose_walks_all_failed_to_run_says_error_not_zero() -> None:
    """A cell whose every walk ended in an error (here its planner raises) reads "error" on grey, never "0%" (the
    rate of walks that ran and fell); a cell of walks that ran keeps its goal rate."""
    spec = live_spec(("planner", ["paper", "tests.planner_samples:raises"]), ("s_max", [0.16]),
                     {"presets": ["flat"]}, {"max_time": 20.0})  # fmt: skip
    with ThreadPoolExecutor(1) as pool:
        study = LiveStudy(spec, pool, "planner", "s_max")
    text = heatmap_html(study)
    assert 'data-done="2" data-total="2"' in text
    assert re.findall(r">(100%|error|0%)<", text) == ["100%", "error"]
    assert 'style="background:#eeeeee;text-align:center;padding:2px 4px" title="error 1">error<' in text
