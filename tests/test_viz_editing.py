"""Terrain edits and saving as the playground does them (meltran_viz.viz.editing)."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from meltran_viz.errors import TerrainError
from meltran_viz.resources import preset_path
from meltran_viz.terrain import Segment, Terrain
from meltran_viz.viz import editing

STAIRS = Terrain(
    segments=(Segment(1.0, 0.0), Segment(0.16, 0.019), Segment(0.22, 0.038), Segment(1.0, 0.0)),
    goal=1.48,
    name="stairs",
)


def test_set_segment_changes_only_that_segment() -> None:
    """A valid edit replaces the one segment; the others, start and goal stay."""
    edited = editing.set_segment(STAIRS, 1, "0.25", "0.02")
    assert edited.segments[1] == Segment(0.25, 0.02)
    assert edited.segments[:1] == STAIRS.segments[:1] and edited.segments[2:] == STAIRS.segments[2:]
    assert (edited.start, edited.goal, edited.x0) == (STAIRS.start, STAIRS.goal, STAIRS.x0)


@pytest.mark.parametrize("text", ["ditch", "", " none "])
def test_height_words_make_a_ditch(text: str) -> None:
    """'ditch', an empty field or 'none' as the height make the segment a ditch."""
    assert editing.set_segment(STAIRS, 2, "0.05", text).segments[2].height is None


@pytest.mark.parametrize(
    ("length", "height", "field"),
    [("abc", "0", "length"), ("-0.1", "0", "length"), ("0", "0", "length"), ("0.1", "1cm", "height"),
     ("inf", "0", "length"), ("0.1", "nan", "height")],
)  # fmt: skip
def test_bad_segment_text_is_refused_with_its_field(length: str, height: str, field: str) -> None:
    """Unparsable or impossible values raise TerrainError naming the segment and the field."""
    with pytest.raises(TerrainError) as info:
        editing.set_segment(STAIRS, 1, length, height)
    assert info.value.field == field
    assert "segment 2" in str(info.value)


def test_an_edit_that_breaks_the_terrain_is_refused() -> None:
    """Turning the start tread into a ditch leaves no ground under the start: refused."""
    with pytest.raises(TerrainError):
        editing.set_segment(STAIRS, 0, "1.0", "ditch")


def test_insert_and_remove() -> None:
    """A step is a tread one rise above the last tread before it; a ditch has no height; removal undoes."""
    stepped = editing.insert_step(STAIRS, 2)
    assert stepped.segments[3] == Segment(editing.NEW_STEP_LENGTH, 0.038 + editing.NEW_STEP_RISE)
    ditched = editing.insert_ditch(STAIRS, 0)
    assert ditched.segments[1].height is None
    assert editing.remove_segment(ditched, 1).segments == STAIRS.segments
    with pytest.raises(TerrainError):
        editing.remove_segment(STAIRS, 7)


def test_removing_the_end_pulls_the_goal_back() -> None:
    """When the terrain gets shorter than the goal, the goal moves onto its end."""
    short = editing.remove_segment(STAIRS, 3)
    assert short.goal == pytest.approx(short.x_end)


@settings(max_examples=80, deadline=None)
@given(st.text(min_size=0, max_size=80))
def test_save_names_never_leave_the_folder(tmp_path_factory: pytest.TempPathFactory, name: str) -> None:
    """Any accepted name maps to folder/NAME.json; names with separators, dots or spaces are refused."""
    folder = tmp_path_factory.mktemp("terrains")
    try:
        path = editing.save_path(name, folder)
    except TerrainError:
        assert not editing.SAVE_NAME.fullmatch(name.strip())
        return
    assert path.parent == folder and path.suffix == ".json"
    assert not any(c in name.strip() for c in "/\\. ")


@pytest.mark.parametrize("name", ["../evil", "a/b", "..", ".hidden", "x.json", "", "a b", "C:evil", "é"])
def test_bad_save_names_are_refused(tmp_path: Path, name: str) -> None:
    """Path tricks and odd characters are refused before anything is written."""
    with pytest.raises(TerrainError):
        editing.save_terrain(STAIRS, name, tmp_path)
    assert list(tmp_path.iterdir()) == []


def test_save_overwrites_only_when_confirmed(tmp_path: Path) -> None:
    """A new name is written (named so); an existing file is kept unless overwrite is confirmed."""
    path = editing.save_terrain(STAIRS, "my_stairs", tmp_path)
    assert Terrain.load(path).name == "my_stairs"
    other = editing.set_segment(STAIRS, 1, "0.3", "0.01")
    with pytest.raises(FileExistsError):
        editing.save_terrain(other, "my_stairs", tmp_path)
    assert Terrain.load(path).segments == STAIRS.segments
    editing.save_terrain(other, "my_stairs", tmp_path, overwrite=True)
    assert Terrain.load(path).segments == other.segments
    assert editing.preset_names(tmp_path) == ["my_stairs"]


def test_a_refused_edit_is_explained_by_what_it_would_do() -> None:
    """A refusal names the edit in words (not a field the user never touched) and keeps values as shown."""
    from meltran_viz.viz.inputs import EditSegment, RemoveSegment, SetGoal

    start = TerrainError("paper_stairs", "start", "flat ground from -0.04 to 0.32 m")
    text = editing.explain_refusal(STAIRS, RemoveSegment(0), start)
    assert text.startswith("Removing segment 1 (the segments after it move back 1 m)")
    assert "start" in text and "field 'start'" not in text
    goal = TerrainError("edit", "goal", "a position within the terrain")
    text = editing.explain_refusal(STAIRS, EditSegment(0, "0.01", "0"), goal)
    assert text.startswith("Setting segment 1 to length 0.01 m") and "field 'goal'" not in text
    bad = TerrainError("segment 2", "length", "a number of metres > 0, got 'nan'")
    assert editing.explain_refusal(STAIRS, EditSegment(1, "nan", "0.019"), bad).endswith("keeping 0.16")
    assert editing.describe_edit(STAIRS, SetGoal(" 1.2 ")) == "Moving the goal to x = 1.2 m"


def test_an_edited_terrain_says_what_it_was_edited_from() -> None:
    """The description after an edit says "edited from NAME" and what the ground is now, not the old text."""
    described = editing.with_description(STAIRS, "Two steps up.")
    edited = editing.set_segment(described, 1, "0.30", "0.019")
    text = editing.edited_description(edited, "paper_stairs")
    assert text.startswith("edited from paper_stairs: ") and "Two steps up" not in text
    assert "up 1.9 cm to a 0.3 m tread" in text and text.endswith("goal at x = 1.48 m.")
    ditch = editing.insert_ditch(STAIRS, 0)
    assert "a 6 cm ditch" in editing.edited_description(ditch, "x")


def test_an_edit_after_the_end_starts_a_new_walk() -> None:
    """An edit at t = 0 or at the end of a finished walk re-simulates from t = 0; mid-walk only the future."""
    assert editing.edit_restarts(0.0, done=False, t_end=3.0)
    assert editing.edit_restarts(6.75, done=True, t_end=6.75)
    assert editing.edit_restarts(6.745, done=True, t_end=6.75)  # the scrubber rounds to 0.01 s
    assert not editing.edit_restarts(3.0, done=True, t_end=6.75)  # scrubbed back: the future changes
    assert not editing.edit_restarts(3.0, done=False, t_end=3.0)  # still simulating


@pytest.mark.parametrize("text", ["nan", "1e309", "-5", "abc"])
def test_a_refused_goal_says_it_is_not_on_the_ground(text: str) -> None:
    """A goal that is no number or off the ground is refused as not a point on the ground, never as 'not reachable'."""
    from meltran_viz.viz.inputs import SetGoal

    with pytest.raises(TerrainError) as caught:
        editing.set_goal(STAIRS, text)
    message = editing.explain_refusal(STAIRS, SetGoal(text), caught.value)
    said = f"Moving the goal to x = {text} m is refused: the goal would not be a point on the ground"
    assert message.startswith(said)
    assert "reachable" not in message


@settings(max_examples=200)
@given(st.lists(st.tuples(st.sampled_from(["remove", "step", "ditch"]), st.integers(0, 7)), min_size=1, max_size=5))
def test_an_edit_that_cuts_the_ground_short_pulls_the_goal_back_never_refuses_it(ops: list[tuple[str, int]]) -> None:
    """Removing and adding segments of paper_stairs in any order is never refused for the goal: a goal past
    the new end is pulled back onto it. (The pulled-back goal was summed in another order than the terrain's
    own end, 1e-16 m past it: "remove 4, then 1" was refused with "needs a position within the terrain
    [x0=-0.3, x_end=0.08] m, got 0.08".)"""
    terrain = Terrain.load(preset_path("paper_stairs"))
    edit = {"remove": editing.remove_segment, "step": editing.insert_step, "ditch": editing.insert_ditch}
    for op, i in ops:
        try:
            terrain = edit[op](terrain, i % len(terrain.segments))
        except TerrainError as err:
            assert err.field != "goal", err
            continue
        assert terrain.goal <= terrain.x_end


def test_removing_the_last_tread_then_the_first_moves_the_goal_to_the_end() -> None:
    """The case the review met: paper_stairs without its last floor, then without its first, ends at 0.08 m
    and its goal is there."""
    terrain = editing.remove_segment(editing.remove_segment(Terrain.load(preset_path("paper_stairs")), 3), 0)
    assert terrain.goal == terrain.x_end == pytest.approx(0.08)
