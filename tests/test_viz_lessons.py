"""The lessons (viz/lessons.py): each finds its key moments in the log of its own walk."""

from __future__ import annotations

import pytest

from meltran_viz import Terrain, simulate
from meltran_viz.resources import preset_path
from meltran_viz.viz.lessons import LESSONS, Ending, key_moments
from meltran_viz.viz.playback import Playback


def _moments(key: str) -> tuple[list, object]:
    lesson = next(x for x in LESSONS if x.key == key)
    result = simulate(Terrain.load(preset_path(lesson.terrain)), lesson.walk_params())
    return key_moments(lesson, result.log, Ending(result.outcome, result.reason, result.sim_time)), result


def test_there_are_at_least_four_lessons_each_citing_the_paper() -> None:
    """Stepping gait, safe stop, pitch correction off and Fig 10: every moment's text cites the paper."""
    assert {x.key for x in LESSONS} >= {"stepping", "stop", "pitch", "fig10"}
    for lesson in LESSONS:
        moments, _ = _moments(lesson.key)
        assert len(moments) >= 2, lesson.key
        assert [m.t for m in moments] == sorted(m.t for m in moments)
        cited = [m.text for m in moments if any(w in m.text for w in ("§", "eq", "Fig", "Table"))]
        assert len(cited) >= len(moments) - 1, lesson.key


def test_the_stepping_lesson_pauses_at_the_first_stepping_decision() -> None:
    """The first moment is the time of the log's first "stepping" decision, not a fixed time."""
    moments, result = _moments("stepping")
    first = next(d for d in result.log.decisions if d.kind == "stepping")
    assert moments[0].t == first.t and "stepping gait" in moments[0].text
    assert moments[-1].t == pytest.approx(result.sim_time) and result.outcome == "goal"


def test_the_stop_and_pitch_lessons_end_as_they_teach() -> None:
    """The ditch lesson ends stopped before the ditch; without eqs 7-8 the robot misjudges the stairs and falls."""
    moments, result = _moments("stop")
    assert result.outcome == "stopped" and "stop" in moments[-1].text
    moments, result = _moments("pitch")
    assert result.outcome == "fell" and "misjudged" in moments[-1].text


def test_the_stop_lesson_names_the_rule_that_stopped_the_walk() -> None:
    """The ditch walk ends by the marking-time rule (a "rest" decision after stepping gaits that gained no
    ground): the stop moment says so and cites §6.1's safe-walking condition, not a §6.3 "no landing area"."""
    moments, result = _moments("stop")
    stop = next(d for d in result.log.decisions if d.kind in ("stop", "rest"))
    assert stop.reason.startswith("marking time")
    text = next(m.text for m in moments if m.t == stop.t)
    assert "marking-time rule" in text and "max_stepping_cycles" in text
    assert all("§6.3 fails" not in m.text for m in moments)
    assert "§6.1" in moments[0].text and any("no more ground" in m.text for m in moments)


def test_the_stepping_lesson_says_each_thing_once() -> None:
    """The first stepping moment gives the planner's reason once, without a second "no foothold two steps ahead"."""
    moments, _ = _moments("stepping")
    assert moments[0].text.count("two steps ahead") == 1 and "no landable foothold" not in moments[0].text


def test_the_fig10_lesson_names_each_transition_once() -> None:
    """One moment per new transition of the footholds' patterns, including the backward III; IV is explained."""
    moments, result = _moments("fig10")
    pats = [f.pattern for f in result.log.footholds]
    pairs = {(a, b) for a, b in zip(pats, pats[1:], strict=False)}
    assert len(moments) == len(pairs) + 1
    assert any("II → III" in m.text and "Backward" in m.text for m in moments)
    assert "IV" in moments[-1].text


def test_play_to_pauses_at_the_moment() -> None:
    """Playback.play_to plays on to t and pauses exactly there; a time behind the playhead is jumped to."""
    pb = Playback()
    pb.play_to(1.0)
    for _ in range(30):
        pb.tick(0.05, simulated=5.0, done=True, next_exchange=lambda t: None)
    assert (pb.t, pb.playing) == (1.0, False)
    pb.play_to(0.4)
    assert (pb.t, pb.playing) == (0.4, False)


def test_at_each_transition_moment_the_readout_shows_the_new_pattern() -> None:
    """Paused at a Fig 10 lesson moment "Foothold k: A → B", the frame the status readout shows (LogIndex.frame)
    is of foothold k's support phase, with pattern B (not still A, the phase before the landing)."""
    from meltran_viz.viz.timeline import LogIndex

    moments, result = _moments("fig10")
    index = LogIndex(result.log)
    index.sync()
    for m in moments[:-1]:
        k = int(m.text.split(":")[0].removeprefix("Foothold "))
        frame = index.frame(m.t)
        assert frame is not None and frame.phase == k, m.text
        assert frame.pattern == result.log.footholds[k].pattern, m.text
