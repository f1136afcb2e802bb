"""Planners you bring (docs/formats.md §6): the loader, the built-ins, the time limit and the referee."""

from __future__ import annotations

import dataclasses
import functools
import threading
import time
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from meltran_viz import Terrain, WalkParams, simulate
from meltran_viz.cli import main
from meltran_viz.errors import MeltranError, PlannerError
from meltran_viz.intervals import IntervalSet
from meltran_viz.planner import decide, paper
from meltran_viz.planning import Plan, View, load_planner, referee
from meltran_viz.resources import preset_path
from meltran_viz.testing import assert_safe_walk
from meltran_viz.walk import Walker
from tests import planner_samples

SAMPLES = "tests.planner_samples"


@functools.cache
def terrain(name: str) -> Terrain:
    return Terrain.load(preset_path(name))


def walk(name: str, planner: str, **changes: object) -> object:
    return simulate(terrain(name), WalkParams(planner=planner, **changes))  # type: ignore[arg-type]


def flat_view(x: float, m: IntervalSet, **changes: object) -> View:
    """A view on level ground (every scanned x at height 0)."""
    fields = {
        "x": x, "z": 0.0, "pattern": "II", "landing": m.intervals, "height_at": lambda _x: 0.0,
        "params": WalkParams(), "goal": 10.0, "turning": False, "stepping_in_row": 0, "frontier": 5.0,
    }  # fmt: skip
    fields.update(changes)
    return View(**fields)  # type: ignore[arg-type]


intervals = st.lists(st.tuples(st.floats(0.0, 1.5), st.floats(0.005, 0.4)), min_size=1, max_size=5).map(
    lambda pairs: IntervalSet((a, a + w) for a, w in pairs)
)


@settings(max_examples=80, deadline=None)
@given(m=intervals, x=st.floats(0.0, 1.0), turning=st.booleans(), row=st.integers(0, 3))
def test_paper_is_the_papers_decide(m: IntervalSet, x: float, turning: bool, row: int) -> None:
    """On level ground the built-in ``paper`` returns exactly §6.3's decision: kind, P1, P2, reason, S1, S2."""
    view = flat_view(x, m, turning=turning, stepping_in_row=row, pattern="I" if turning else "II")
    got = paper(view)
    want = decide(x, m, WalkParams(), goal=10.0, turning=turning, stepping_in_row=row, max_stepping=2)
    assert got.kind == ("rest" if want.kind == "fall" else want.kind)
    assert (got.p1, got.p2, got.reason) == (want.p1, want.p2, want.reason)
    assert (got.s1, got.s2) == (want.selection.s1.intervals, want.selection.s2.intervals)


class _Counted(tuple):  # type: ignore[type-arg]
    """M's intervals, counting how many of them a planner reads."""

    reads = 0

    def __getitem__(self, i):  # type: ignore[no-untyped-def]
        _Counted.reads += 1
        return tuple.__getitem__(self, i)

    def __iter__(self):  # type: ignore[no-untyped-def]
        for i in range(len(self)):
            yield self[i]


def test_the_paper_planner_reads_only_m_near_the_foothold() -> None:
    """On a walk's M of 100,000 intervals the paper's plan is the plan on M's intervals near P, and reads a few
    hundred of them at most (its cost does not grow with the walk: O(log n))."""
    pieces = tuple((0.3 * k, 0.3 * k + 0.2) for k in range(100_000))
    x = 0.3 * 50_000 + 0.1
    near = IntervalSet(i for i in pieces if abs(i[0] - x) < 1.0)
    want = paper(flat_view(x, near, goal=1e6))
    _Counted.reads = 0
    got = paper(flat_view(x, near, goal=1e6, landing=pieces, landing_map=IntervalSet._normalised(_Counted(pieces))))
    assert got == want and got.kind == "walk"
    assert _Counted.reads < 300


def test_default_planner_is_paper_with_identical_walks() -> None:
    """WalkParams() walks with 'paper'; naming it gives the very same footholds, reasons and outcome."""
    assert WalkParams().planner == "paper"
    a = simulate(terrain("paper_stairs"))
    b = walk("paper_stairs", "paper")
    assert [(f.x, f.pattern) for f in a.log.footholds] == [(f.x, f.pattern) for f in b.log.footholds]
    assert [d.reason for d in a.log.decisions] == [d.reason for d in b.log.decisions]
    assert (a.outcome, a.reason) == (b.outcome, b.reason)


def test_longest_step_walks_safely_and_visibly_differently_on_paper_stairs() -> None:
    """longest_step reaches the goal safely on the paper's stairs with fewer, longer steps than paper."""
    stairs = terrain("paper_stairs")
    paper_walk, longest = walk("paper_stairs", "paper"), walk("paper_stairs", "longest_step")
    assert_safe_walk(longest, stairs)  # type: ignore[arg-type]
    assert longest.outcome == "goal"  # type: ignore[attr-defined]
    n_paper, n_long = len(paper_walk.log.footholds), len(longest.log.footholds)  # type: ignore[attr-defined]
    assert n_long < n_paper
    assert any("longest safe steps" in d.reason for d in longest.log.decisions)  # type: ignore[attr-defined]


@pytest.mark.parametrize(
    ("name", "words"),
    [
        ("nosuch", "not a built-in"),
        ("no_such_module_xyz:plan", "module 'no_such_module_xyz' not found"),
        (f"{SAMPLES}:missing", "has no 'missing'"),
        (f"{SAMPLES}:NOT_CALLABLE", "is not callable"),
    ],
)
def test_loader_errors_name_the_planner(name: str, words: str) -> None:
    """A planner that cannot be loaded is a PlannerError (a MeltranError) naming it and what was wrong."""
    with pytest.raises(PlannerError) as info:
        load_planner(name)
    assert isinstance(info.value, MeltranError)
    assert f"planner '{name}'" in str(info.value) and words in str(info.value)
    with pytest.raises(PlannerError):
        Walker(terrain("flat"), WalkParams(planner=name))


@pytest.mark.parametrize(
    ("sample", "words"),
    [
        ("raises", "raised RuntimeError: my planner broke on two lines"),
        ("wrong_type", "returned dict, not a"),
        ("bad_kind", "Plan.kind must be one of walk, stepping, stop, goal, rest; got 'jump'"),
    ],
)
def test_a_failing_planner_ends_the_walk_with_a_planner_error(sample: str, words: str) -> None:
    """A planner that raises or returns the wrong type: simulate raises PlannerError (one line, naming it);
    a Walker ends with outcome 'error' and that reason, without raising."""
    name = f"{SAMPLES}:{sample}"
    with pytest.raises(PlannerError) as info:
        walk("flat", name)
    assert words in str(info.value) and name in str(info.value) and "\n" not in str(info.value)
    walker = Walker(terrain("flat"), WalkParams(planner=name))
    walker.run()
    assert walker.done and walker.outcome == "error" and words in walker.reason


def test_a_planner_over_its_time_limit_ends_the_walk() -> None:
    """A planner that does not answer within planner_time_limit ends the walk: PlannerError 'took longer'."""
    planner_samples.RELEASE.clear()
    try:
        with pytest.raises(PlannerError, match="took longer than planner_time_limit = 0.05 s"):
            walk("flat", f"{SAMPLES}:hangs", planner_time_limit=0.05)
    finally:
        planner_samples.RELEASE.set()


def test_a_computing_planner_over_its_cpu_time_limit_ends_the_walk() -> None:
    """A planner that computes past planner_time_limit of CPU time ends the walk: PlannerError 'took longer'."""
    planner_samples.RELEASE.clear()
    try:
        with pytest.raises(PlannerError, match="took longer than planner_time_limit = 0.05 s"):
            walk("flat", f"{SAMPLES}:busy", planner_time_limit=0.05)
    finally:
        planner_samples.RELEASE.set()


def test_a_planner_out_of_time_is_stopped_not_left_computing() -> None:
    """A planner that computes without end (catching every Exception) ends the walk with PlannerError, and its
    thread then stops (``PlannerStopped`` raised in it) instead of keeping a core; the next walk with a planner
    of one's own runs as before."""
    planner_samples.SPUN.clear()
    with pytest.raises(PlannerError, match="took longer than planner_time_limit = 0.05 s"):
        walk("flat", f"{SAMPLES}:spins", planner_time_limit=0.05)
    spinning = list(planner_samples.SPUN)
    assert spinning and all(t is not threading.current_thread() for t in spinning)
    deadline = time.monotonic() + 20.0
    while any(t.is_alive() for t in spinning) and time.monotonic() < deadline:
        for t in spinning:
            t.join(0.1)
    assert not any(t.is_alive() for t in spinning), "the planner's thread is still running"
    assert walk("flat", f"{SAMPLES}:spy").outcome == "goal"


def test_a_planner_kept_waiting_within_its_allowance_is_not_cut_off() -> None:
    """The limit is CPU time: a call that waits 0.25 s of wall time (a busy machine's scheduler, say) while its
    limit is 0.2 s is not cut off (it waits up to WAIT_FACTOR = 10 times the limit: 2 s, room for a loaded
    machine to wake the sleeper late); the walk is the paper's."""
    planner_samples.SLEPT.clear()
    result = walk("flat", f"{SAMPLES}:sleepy", planner_time_limit=0.2)
    assert planner_samples.SLEPT == [0.25]
    assert result.outcome == walk("flat", "paper").outcome == "goal"


def test_the_view_holds_only_what_was_sensed() -> None:
    """Every view: M lies within the scanned frontier, no height is known beyond it, and it is frozen."""
    planner_samples.VIEWS.clear()
    result = walk("paper_stairs", f"{SAMPLES}:spy")
    views = planner_samples.VIEWS
    assert result.outcome == "goal" and len(views) >= 5  # type: ignore[attr-defined]
    for view in views:
        assert all(b <= view.frontier + 1e-9 for _, b in view.landing)
        assert view.height_at(view.frontier + 0.02) is None
        assert view.pattern in ("I", "II", "III", "IV") and view.goal == terrain("paper_stairs").goal
    with pytest.raises(dataclasses.FrozenInstanceError):
        views[0].x = 1.0  # type: ignore[misc]


@pytest.mark.parametrize(
    ("sample", "words"),
    [
        ("too_long", "outside [s_min, s_max]"),
        ("not_a_number", "not a finite number"),
        ("stepping_ahead", "P2 behind P1"),
        ("early_goal", "short of the goal"),
    ],
)
def test_the_referee_refuses_impossible_plans_and_stops_safely(sample: str, words: str) -> None:
    """An impossible plan is not carried out: the walk ends 'stopped' (a safe stop), the reason naming the
    planner and what was wrong; the walk so far is safe."""
    name = f"{SAMPLES}:{sample}"
    result = walk("flat", name)
    assert result.outcome == "stopped", result.reason  # type: ignore[attr-defined]
    assert f"planner '{name}' made an impossible plan" in result.reason and words in result.reason  # type: ignore[attr-defined]
    assert_safe_walk(result, terrain("flat"))  # type: ignore[arg-type]


def test_the_referee_checks_the_exchange_of_eqs_4_to_6() -> None:
    """A step whose exchange (eq 4) cannot exist is refused: from a CoM moving backward, a step ahead."""
    view = flat_view(0.0, IntervalSet.of(0.0, 1.0))
    plan = Plan("walk", 0.12, 0.24, "ahead")
    assert referee(plan, view, (0.0, 0.3)) == ""
    assert "no support exchange" in referee(plan, view, (0.0, -0.3))


def test_physics_decides_a_foot_put_on_no_ground_or_a_rest_while_passing() -> None:
    """A blind planner steps into the ditch and falls (the landing check); resting while the CoM passes over
    the foot is a fall too."""
    blind = walk("ditch_stop", f"{SAMPLES}:blind")
    assert blind.outcome == "fell" and "no ground" in blind.reason  # type: ignore[attr-defined]
    tired = walk("flat", f"{SAMPLES}:rests_while_walking")
    assert tired.outcome == "fell" and "tired" in tired.reason  # type: ignore[attr-defined]


def test_cli_planner_flag_and_one_line_errors(capsys: pytest.CaptureFixture[str]) -> None:
    """--planner and --set planner= choose the planner; a bad one exits 2 with one line naming it."""
    flat = str(preset_path("flat"))
    assert main(["walk", flat, "--planner", "longest_step"]) == 0
    assert '"planner": "longest_step"' in capsys.readouterr().out
    assert main(["walk", flat, "--set", "planner=longest_step"]) == 0
    capsys.readouterr()
    for bad in ("nosuch:plan", f"{SAMPLES}:raises"):
        assert main(["walk", flat, "--planner", bad]) == 2
        captured = capsys.readouterr()
        assert captured.out == ""
        lines = captured.err.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith(f"meltran-viz: error: planner '{bad}'")


@settings(max_examples=80, deadline=None)
@given(m=intervals, x=st.floats(0.0, 1.0), planner=st.sampled_from(["paper", "longest_step"]))
def test_built_in_plans_always_pass_the_referee(m: IntervalSet, x: float, planner: str) -> None:
    """Whatever M looks like, a built-in's plan from a pattern II phase is one the referee accepts."""
    view = flat_view(x, m)
    plan = load_planner(planner)(view)
    assert referee(plan, view, (0.0, WalkParams().v_bar)) == ""


def test_a_failing_planner_leaves_the_browser_runner_live() -> None:
    """The browser's runner: a planner that raises ends its walk ('error', the reason naming it) and
    extending it again neither raises nor hangs."""
    from meltran_viz.viz.runner import WalkRunner
    from meltran_viz.walk import default_model

    runner = WalkRunner(terrain("flat"), WalkParams(planner=f"{SAMPLES}:raises"), default_model())
    runner.extend(10.0, budget=5.0)
    walker = runner.walker
    assert walker.done and walker.outcome == "error" and f"planner '{SAMPLES}:raises'" in walker.reason
    runner.restart(terrain("flat"), WalkParams())
    runner.extend(1.0, budget=5.0)
    assert runner.walker.outcome is None and runner.walker.t > 0


def test_planner_is_a_study_grid_axis(tmp_path: Path) -> None:
    """A study spec's `planner = [...]` is a grid axis: one walk per planner, built-ins and MODULE:NAME."""
    from meltran_viz.study.spec import load_spec

    spec_file = tmp_path / "spec.toml"
    spec_file.write_text(
        'format = "meltran-study/1"\nname = "planners"\nseeds = [0]\n[terrains]\npresets = ["flat"]\n'
        '[params]\nplanner = ["paper", "longest_step", "examples.my_planner:plan"]\n'
    )
    spec = load_spec(spec_file)
    assert "planner" in spec.axes
    assert sorted(dict(job.params)["planner"] for job in spec.jobs) == [
        "examples.my_planner:plan",
        "longest_step",
        "paper",
    ]


def test_numpy_numbers_in_a_plan_are_accepted_and_written_as_json() -> None:
    """P1, P2 as numpy float32 pass the referee; the walk reaches the goal and its JSON has plain floats."""
    import json

    result = walk("flat", f"{SAMPLES}:numpy_numbers")
    assert result.outcome == "goal", result.reason
    doc = json.loads(json.dumps(result.to_json(), allow_nan=False))
    assert all(isinstance(f["x"], float) for f in doc["footholds"])


def test_planner_workers_are_reused_and_a_hung_one_is_left_behind() -> None:
    """call_planner keeps its worker threads for the next calls (no thread per call), and a planner that
    hangs past the time limit keeps its worker: the next call gets another one and answers in time."""
    import threading

    from meltran_viz import planning

    walker = Walker(terrain("flat"))
    view = walker._view(walker._support)
    plan = Plan("rest", None, None, "test")
    ran_in: list[threading.Thread] = []

    def quick(v: View) -> Plan:
        ran_in.append(threading.current_thread())
        return plan

    for _ in range(20):
        assert planning.call_planner(quick, "quick", view, 5.0) is plan
    assert len(set(ran_in)) == 1  # one thread served them all (not a thread per call)
    release = threading.Event()
    with pytest.raises(PlannerError, match="longer"):
        planning.call_planner(lambda v: release.wait(10.0) and plan, "hangs", view, 0.05)
    assert planning.call_planner(quick, "quick", view, 5.0) is plan
    assert ran_in[-1] is not ran_in[0]  # the hung planner still holds the first worker
    release.set()


def test_built_in_planners_run_in_the_callers_thread_under_the_same_limit(monkeypatch: pytest.MonkeyPatch) -> None:
    """The built-in planners run in the calling thread (no worker thread is taken) and are held to the same
    limit: a call that took planner_time_limit of CPU time or more raises PlannerError 'took longer'; a
    planner you bring still runs in a worker thread."""
    from meltran_viz import planning
    from meltran_viz.longest_step import longest_step

    walker = Walker(terrain("flat"))
    view = walker._view(walker._support)

    def no_worker(cls: type) -> None:
        raise AssertionError("a worker thread was taken")

    monkeypatch.setattr(planning._Worker, "take", classmethod(no_worker))
    for planner, name in ((paper, "paper"), (longest_step, "longest_step")):
        assert planning.call_planner(planner, name, view, 5.0) == planner(view)
        with pytest.raises(PlannerError, match="took longer than planner_time_limit = 1e-09 s"):
            planning.call_planner(planner, name, view, 1e-9)  # any call takes more than a nanosecond of CPU
    with pytest.raises(AssertionError, match="worker thread was taken"):
        planning.call_planner(lambda v: paper(v), "mine", view, 5.0)
