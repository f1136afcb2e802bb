"""Messages a new user reads (the review's polish list): the walk summary, a refused plan's reason, walk --help,
and the study's --workers."""

from __future__ import annotations

import dataclasses
import re
import time
from pathlib import Path

import pytest

from meltran_viz import Terrain, WalkParams, simulate
from meltran_viz.cli import main
from meltran_viz.planner import paper
from meltran_viz.planning import Plan, View
from meltran_viz.resources import preset_path
from meltran_viz.study import StudyError, load_spec, run_study

FLAT = Terrain.load(preset_path("flat"))
STUDIES = Path(__file__).resolve().parents[1] / "studies"


def test_a_huge_plan_is_named_in_a_short_reason() -> None:
    """A plan with P1 = 1e300 is refused with a reason of a line's length that shows the step as 1e+300."""
    result = simulate(FLAT, WalkParams(planner="tests.planner_samples:huge"))
    assert result.outcome == "stopped" and "P1 step 1e+300 m is outside" in result.reason
    assert len(result.reason) < 250, result.reason


def test_the_summary_counts_in_the_singular_and_the_plural() -> None:
    """One foothold and one stepping gait are "1 foothold", "1 stepping gait"; others take the plural."""
    result = simulate(FLAT, WalkParams(planner="tests.planner_samples:huge"))
    assert len(result.log.footholds) == 1 and result.stepping_gait_uses == 0
    assert ", 1 foothold, 0 stepping gaits (" in result.summary()
    once = dataclasses.replace(result, stepping_gait_uses=1)
    assert ", 1 foothold, 1 stepping gait (" in once.summary()
    assert " footholds, " in simulate(FLAT).summary()


def test_walk_help_has_no_sentence_stop_before_its_range(capsys: pytest.CaptureFixture[str]) -> None:
    """No parameter line of walk --help reads "...).; allowed": a heading's full stop is dropped there."""
    with pytest.raises(SystemExit):
        main(["walk", "--help"])
    text = capsys.readouterr().out
    assert ".; allowed" not in text and "planner = paper: " in text


def test_study_workers_0_is_refused_not_all_cores(tmp_path: Path) -> None:
    """--workers 0 is outside [1, 256]: refused as the message says, not taken as the number of cores."""
    spec = load_spec(STUDIES / "ditch_vs_smax.toml")
    with pytest.raises(StudyError, match=r"\[1, 256\], got 0"):
        run_study(spec, tmp_path / "out", workers=0, progress=False, figures=False)
    assert not (tmp_path / "out").exists()


def first_violation_kind(seed: int) -> str:
    """'feasible' or the kind of the first violation of the default walk on Terrain.random(seed)."""
    verdict = simulate(Terrain.random(seed), seed=seed).dynamics
    assert verdict is not None
    return "feasible" if verdict.first_violation is None else verdict.first_violation.kind


def test_the_readme_random_terrain_verdicts_are_measured() -> None:
    """The README's count of feasible walks on Terrain.random(0..29) (default parameters) and of each kind of
    first violation is what benchmarks/verdicts_random.py measures now (rerun it when the swing or planner change)."""
    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text(encoding="utf-8")
    said = re.search(
        r"(\d+) of seeds 0-29 are feasible, (\d+)\s+are not, by their first violation the ZMP (\d+)", readme
    )
    assert said is not None, "the README's random-terrain sentence"
    kinds = [first_violation_kind(seed) for seed in range(30)]
    assert [int(g) for g in said.groups()] == [
        kinds.count("feasible"),
        30 - kinds.count("feasible"),
        kinds.count("zmp"),
    ]


def test_the_compare_table_says_its_cpu_time_leaves_out_a_custom_planners_thread() -> None:
    """Compare's CPU figure is the walk's thread: a planner of one's own (run in a thread of its own) is said not
    to be counted, whether it walked or failed; a built-in's CPU time (all in the walk's thread) is shown plain."""
    from meltran_viz.viz.gui_planners import compare_html, walk_entry

    params = WalkParams(max_time=1.0)
    built_in = walk_entry("A", "paper", FLAT, params, 0)
    mine = walk_entry("B", "examples.my_planner:plan", FLAT, params, 0)
    failed = walk_entry("B", "tests.planner_samples:raises", FLAT, params, 0)
    assert (built_in.outcome, mine.outcome, failed.outcome) == ("timeout", "timeout", "error")
    page = compare_html((built_in, mine))
    assert f"(CPU {built_in.cpu_time:.2f} s)" in page
    assert f"(CPU {mine.cpu_time:.2f} s, not counting the planner's own thread)" in page
    assert "not counting the planner's own thread" in compare_html((built_in, failed))


def test_an_unreachable_scheduler_is_named_as_the_option_it_came_from(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`study --scheduler ADDRESS` that cannot be used: exit 2, one line naming the address and the option
    `--scheduler` as the field (not the address as a field)."""
    spec = STUDIES / "ditch_vs_smax.toml"
    args = ["study", str(spec), "--out", str(tmp_path / "out"), "--scheduler", "nosuchproto://x", "--no-progress"]
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("meltran-viz: error: nosuchproto://x: field '--scheduler': a reachable Dask scheduler")
    assert len(err.splitlines()) == 1


def test_a_race_of_walks_that_all_errored_shows_no_stepping_rate() -> None:
    """A planner whose every walk errored ran no walk: its stepping gaits per walk is '-' (None), like its mean
    time and footholds, never 0.00; the mean counts only the walks that ran."""
    from meltran_viz.testing import race

    table = race(["tests.planner_samples:raises", "paper"], n=2, params=WalkParams(max_time=5.0))
    failed, ran = table.row("tests.planner_samples:raises"), table.row("paper")
    assert failed.error == 2 and failed.mean_stepping is None
    assert "| tests.planner_samples:raises | 0 | 0 | 0 | 0 | 2 | 0 | - | - | - | - |" in table.to_markdown()
    assert ran.mean_stepping is not None and ran.error == 0


def waits_too_long(view: View) -> Plan:
    """A planner that waits 0.3 s (no CPU) on every call, then plans as the paper does."""
    time.sleep(0.3)
    return paper(view)


def test_a_planner_out_of_time_is_said_to_be_stopped() -> None:
    """A walk ended by a planner over its time limit says, in the readout and in Compare, that the planner was
    stopped (and when one cannot be); a planner that raised gets no such note."""
    from meltran_viz.viz.gui import Status, status_html
    from meltran_viz.viz.gui_planners import compare_html, walk_entry

    params = WalkParams(planner_time_limit=0.02, max_time=2.0)
    slow = walk_entry("A", "tests.test_messages:waits_too_long", FLAT, params, 0)
    raised = walk_entry("B", "tests.planner_samples:raises", FLAT, params, 0)
    assert slow.outcome == raised.outcome == "error" and "planner_time_limit" in slow.reason
    note = "The planner was stopped"
    page = compare_html((slow, raised))
    assert page.count(note) == 1
    shown = Status("I", 1, 0, 0.0, 0.0, False, 1.0, None, "error", slow.reason, None, 0.0)
    assert note in status_html(shown)
    assert note not in status_html(dataclasses.replace(shown, reason=raised.reason))
