"""A planner of one's own cannot change what the referee checks against, and its reasons stay one line
(docs/formats.md §6; README "What the referee checks")."""

from __future__ import annotations

import dataclasses
import sys
import textwrap
from pathlib import Path

import pytest

from meltran_viz import Terrain, WalkParams, simulate
from meltran_viz.errors import MAX_MESSAGE
from meltran_viz.resources import preset_path

PLANNERS = """
import dataclasses
from meltran_viz.planner import paper
from meltran_viz.planning import Plan

def widens_s_max(view):
    object.__setattr__(view.params, "s_max", 0.5)
    return Plan("walk", view.x + 0.3, view.x + 0.6, "giant steps, s_max widened")

def moves_itself(view):
    p1 = view.x + 0.3
    object.__setattr__(view, "x", p1 - 0.12)
    return Plan("walk", p1, p1 + 0.12, "a giant step, the view moved up to it")

def junk_areas(view):
    return dataclasses.replace(paper(view), s1="junk", s2=((float("nan"), 1e308), ("a", "b")))


class Flipping(Plan):
    def __getattribute__(self, key):
        reads = object.__getattribute__(self, "__dict__").get("reads")
        if key == "kind" and reads is not None:  # the paper's kind when first read, then "rest", "stepping", ...
            reads.append(key)
            return object.__getattribute__(self, "kind") if len(reads) == 1 else ("rest", "stepping")[len(reads) % 2]
        return object.__getattribute__(self, key)


def flips(view):
    plan = paper(view)
    flipping = Flipping(plan.kind, plan.p1, plan.p2, plan.reason)
    object.__setattr__(flipping, "reads", [])
    return flipping


def huge_int(view):
    return Plan("walk", 10**400, 10**400, "a 401-digit P1")


class NoFloat(float):
    def __float__(self):
        raise RuntimeError("no float for you")


def no_float(view):
    return Plan("walk", NoFloat(view.x + 0.12), view.x + 0.24, "a number whose float() raises")


def long_reason(view):
    return dataclasses.replace(paper(view), reason="why " * 50000 + "\\n\\x1b[31mred")
"""


@pytest.fixture
def planners(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> str:
    (tmp_path / "hostile_planner.py").write_text(textwrap.dedent(PLANNERS), encoding="utf-8")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, "hostile_planner", raising=False)
    return "hostile_planner"


def _walk(name: str, preset: str = "flat") -> tuple[Terrain, object]:
    terrain = Terrain.load(preset_path(preset))
    return terrain, simulate(terrain, WalkParams(planner=name, max_time=5.0))


@pytest.mark.parametrize("sample", ["widens_s_max", "moves_itself"])
def test_a_planner_that_edits_its_view_is_still_refused_against_the_walks_own(planners: str, sample: str) -> None:
    """Writing into the frozen view (its x, its params' s_max) does not let a 0.30 m step past the referee:
    the walk stops safely, its reason names the step, and the result reports the s_max the walk used."""
    _, result = _walk(f"{planners}:{sample}")
    assert result.outcome == "stopped", result.reason  # type: ignore[attr-defined]
    assert "outside [s_min, s_max] = [0.1, 0.16]" in result.reason  # type: ignore[attr-defined]
    assert result.params.s_max == 0.16 and result.to_json()["params"]["s_max"] == 0.16  # type: ignore[attr-defined]


def test_a_planners_reason_is_kept_one_printable_line(planners: str) -> None:
    """A reason of 200,000 characters with a newline and an escape code is stored as one printable line of at
    most MAX_MESSAGE characters in every decision (it made each decision of the result 200 kB)."""
    _, result = _walk(f"{planners}:long_reason")
    reasons = [d["reason"] for d in result.to_json()["decisions"]]  # type: ignore[attr-defined]
    assert reasons and all(r.isprintable() and len(r) <= MAX_MESSAGE for r in reasons)
    assert all(r.startswith("why why") for r in reasons)


def test_a_built_in_planners_plan_is_passed_through_unchanged() -> None:
    """The paper's own reasons are short printable lines: kept exactly (the same object)."""
    from meltran_viz.planning import Plan, _checked

    plan = Plan("walk", 0.12, 0.24, "footholds two steps ahead: P1 = 0.120 m, P2 = 0.240 m")
    assert _checked(plan, "paper") is plan
    assert dataclasses.asdict(_checked(plan, "paper")) == dataclasses.asdict(plan)


@pytest.mark.parametrize(
    ("given", "hint"),
    [
        ("hostile_planner.py:long_reason", "try 'hostile_planner:long_reason' (run from this folder)"),
        ("./hostile_planner.py:long_reason", "try 'hostile_planner:long_reason' (run from this folder)"),
        ("examples/my_planner.py:plan", "try 'examples.my_planner:plan' (run from this folder)"),
        ("/somewhere/mine.py:plan", "try 'mine:plan' run from the folder /somewhere"),
    ],
)
def test_a_planner_named_by_its_file_is_told_the_module_name(
    planners: str, given: str, hint: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """`--planner mine.py:plan` (a file's path, a new user's first try) exits 2 with one line giving the
    MODULE:NAME to write instead (it said "No module named 'mine.py'; 'mine' is not a package")."""
    from meltran_viz.cli import main

    assert main(["walk", "flat", "--planner", given, "--out", "-"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("meltran-viz: error: ") and "\n" not in err and hint in err, err


def test_a_planner_module_that_exits_while_importing_is_a_planner_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """A module calling sys.exit(0) at import: exit 2 with one line naming the planner (the SystemExit went
    through the CLI, which ended with status 0, no result and no message)."""
    from meltran_viz.cli import main

    (tmp_path / "exits_on_import.py").write_text("import sys\nsys.exit(0)\n", encoding="utf-8")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, "exits_on_import", raising=False)
    assert main(["walk", "flat", "--planner", "exits_on_import:plan", "--out", "-"]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert "planner 'exits_on_import:plan': importing 'exits_on_import' raised SystemExit: 0" in captured.err


def test_a_planner_module_that_loops_at_import_is_a_planner_error_not_a_hang(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """A module that never finishes importing: after ``IMPORT_TIMEOUT`` the CLI exits 2 with one line naming the
    planner (it hung for ever). Here the loop ends when the test is done, so that it keeps no core."""
    from meltran_viz import planner_loading
    from meltran_viz.cli import main

    stop = tmp_path / "stop"
    module = "import os\nimport time\nwhile not os.path.exists(STOP):\n    time.sleep(0.01)\n"
    (tmp_path / "loops_on_import.py").write_text(f"STOP = {str(stop)!r}\n" + module, encoding="utf-8")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, "loops_on_import", raising=False)
    monkeypatch.setattr(planner_loading, "IMPORT_TIMEOUT", 0.5)
    try:
        assert main(["walk", "flat", "--planner", "loops_on_import:plan", "--out", "-"]) == 2
    finally:
        stop.write_text("")
    captured = capsys.readouterr()
    assert captured.out == ""
    line = "planner 'loops_on_import:plan': importing 'loops_on_import' did not finish within 0.5 s"
    assert line in captured.err and captured.err.count("\n") == 1


def test_a_plan_whose_kind_changes_as_it_is_read_is_carried_out_as_first_read(planners: str) -> None:
    """A Plan subclass whose `kind` is the paper's when first read, then 'rest', 'stepping', ...: it is copied
    into a plain Plan read once, so the referee and the walker carry out the one plan the referee judged (the
    paper's walk), not another kind read later."""
    _, result = _walk(f"{planners}:flips", "paper_stairs")
    _, paper = _walk("paper", "paper_stairs")
    assert [f.x for f in result.log.footholds] == [f.x for f in paper.log.footholds]  # type: ignore[attr-defined]
    assert result.outcome == paper.outcome  # type: ignore[attr-defined]


def test_junk_landing_areas_in_a_plan_are_dropped(planners: str) -> None:
    """s1 = "junk" and s2 = [(nan, 1e308)] (only drawn) become empty in the walk's decisions; the walk is the
    paper's."""
    _, result = _walk(f"{planners}:junk_areas")
    decisions = result.log.decisions  # type: ignore[attr-defined]
    assert decisions and all(d.s1 == () and d.s2 == () for d in decisions)
    _, paper = _walk("paper")
    assert result.outcome == paper.outcome  # type: ignore[attr-defined]


BLIND = """
from meltran_viz.planning import Plan

def nan_at_the_ditch(view):
    if view.x > 0.45:
        return Plan("walk", float("nan"), float("nan"), "nan at the ditch")
    return Plan("walk", view.x + 0.12, view.x + 0.24, "blind s_d steps")

def fakes_m_at_the_ditch(view):
    if view.x > 0.45:
        view.m._intervals = ((-10.0, 100.0),)
        return Plan("walk", float("nan"), float("nan"), "M faked, then nan")
    return Plan("walk", view.x + 0.12, view.x + 0.24, "blind s_d steps")

def text_at_the_ditch(view):
    if view.x > 0.45:
        return Plan("walk", "0.6", "0.7", "text at the ditch")
    return Plan("walk", view.x + 0.12, view.x + 0.24, "blind s_d steps")
"""


@pytest.mark.parametrize("sample", ["nan_at_the_ditch", "text_at_the_ditch", "fakes_m_at_the_ditch"])
def test_a_refused_plan_with_no_safe_stop_left_is_written_with_null_footholds(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], sample: str
) -> None:
    """Blind steps to the edge of ditch_stop, then P1 = NaN (or text) where no safe stop is left: the walk
    falls and the CLI writes the result (exit 0), the fatal decision's p1/p2 null. The NaN made the document
    fail to serialise after the walk: exit 2, 'Out of range float values are not JSON compliant', no result.
    A planner that overwrote its view's M first does not give the referee's safe stop a foothold there
    (the referee's M is its own: it shared the set and stepped into the ditch)."""
    import json

    from meltran_viz.cli import main

    (tmp_path / "blind_planner.py").write_text(textwrap.dedent(BLIND), encoding="utf-8")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, "blind_planner", raising=False)
    out = tmp_path / "r.json"
    assert main(["walk", "ditch_stop", "--planner", f"blind_planner:{sample}", "--out", str(out)]) == 0
    doc = json.loads(out.read_text(encoding="utf-8"))
    assert doc["outcome"] == "fell" and "no safe stop was left" in doc["reason"]
    assert doc["decisions"][-1]["kind"] == "fall" and doc["decisions"][-1]["p1"] is None
    assert "fell" in capsys.readouterr().err


@pytest.mark.parametrize(("sample", "shown"), [("huge_int", "P1 = 1000000000000000..."), ("no_float", "P1 = ")])
def test_a_p1_that_cannot_become_a_float_is_refused_not_a_crash(planners: str, sample: str, shown: str) -> None:
    """P1 = 10**400 (OverflowError in float()) or a float subclass whose float() raises: the referee refuses
    it as not a finite number and the walk stops safely (the CLI said 'int too large to convert to float',
    or 'internal error: RuntimeError')."""
    _, result = _walk(f"{planners}:{sample}")
    assert result.outcome == "stopped"  # type: ignore[attr-defined]
    assert shown in result.reason and "is not a finite number [m]" in result.reason  # type: ignore[attr-defined]
    assert len(result.reason) < 400  # type: ignore[attr-defined]
