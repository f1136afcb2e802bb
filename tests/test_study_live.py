"""The live study of the browser's Study tab: walks in a process pool, a grid of cells filled as they finish."""

from __future__ import annotations

import multiprocessing
import time
from concurrent.futures import ProcessPoolExecutor

import pytest

from meltran_viz.study import StudyError
from meltran_viz.study.live import LiveStudy, live_spec


def _wait_done(study: LiveStudy, seconds: float = 180.0) -> None:
    deadline = time.monotonic() + seconds
    while not study.done and time.monotonic() < deadline:
        time.sleep(0.05)
    assert study.done, "the live study did not finish in time"


@pytest.fixture(scope="module")
def pool():
    with ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("spawn")) as executor:
        yield executor


def test_two_parameters_fill_every_cell(pool) -> None:
    """Two parameter lists on one terrain: one cell per pair, each with its walk's outcome and the walk to open."""
    spec = live_spec(("s_max", [0.14, 0.16]), ("pitch_correction", [True, False]), {"presets": ["ditch_cross"]})
    study = LiveStudy(spec, pool, "s_max", "pitch_correction")
    _wait_done(study)
    xs, ys, cells = study.grid()
    assert xs == [0.14, 0.16] and ys == [True, False]
    assert all(c.walks == c.total == 1 and c.open_job is not None for c in cells.values())
    opened = study.job(cells[(0.16, True)].open_job)
    assert dict(opened.params) == {"s_max": 0.16, "pitch_correction": True}
    assert sum(sum(c.counts.values()) for c in cells.values()) == 4 == len(study.rows())


def test_one_parameter_against_random_terrains(pool) -> None:
    """One parameter against random staircases: a column per value, a row per terrain."""
    terrain = {"random": {"seeds": {"from": 0, "count": 2}, "length": 3.0}}
    study = LiveStudy(live_spec(("v_bar", [0.2, 0.3]), None, terrain), pool, "v_bar", "terrain_seed")
    _wait_done(study)
    xs, ys, cells = study.grid()
    assert xs == [0.2, 0.3] and ys == [0, 1] and len(cells) == 4
    assert all(c.goal_rate is not None for c in cells.values())


def test_a_broken_pool_gives_error_rows_not_a_dead_tab() -> None:
    """Submitting to a pool that is shut down: every walk is an error row; nothing raises."""
    executor = ProcessPoolExecutor(1)
    executor.shutdown()
    spec = live_spec(("s_max", [0.14, 0.16]), None, {"presets": ["flat"]})
    study = LiveStudy(spec, executor, "s_max", "terrain")
    assert study.done
    assert [r["outcome"] for r in study.rows()] == ["error", "error"]


def test_live_studies_are_small() -> None:
    """A grid of more walks than the tab runs is refused with one line."""
    with pytest.raises(StudyError, match="at most"):
        live_spec(
            ("s_max", {"from": 0.13, "to": 0.2, "count": 30}),
            ("v_bar", {"from": 0.2, "to": 0.3, "count": 30}),
            {"presets": ["flat"]},
        )
