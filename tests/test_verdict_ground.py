"""The verdict of an edited walk (dynamics.judge, WalkLog.grounds): each sample against the ground of its time.

The playground lets a user edit the true ground mid-walk (``Walker.set_terrain``). A swing that cleared the
ground it had must not be flagged through a block added later behind it, and a swing through a block that
was there must not be missed because the block was removed afterwards. Each walk here is the flat preset,
edited at times read from the unedited walk's log (so the tests follow the engine's timing).
"""

from __future__ import annotations

import copy
import dataclasses
import functools

import numpy as np

from meltran_viz import Terrain
from meltran_viz.chunked import Chunked
from meltran_viz.dynamics import Verdict, ground_top_at, judge
from meltran_viz.log import WalkLog
from meltran_viz.resources import preset_path
from meltran_viz.terrain import Segment
from meltran_viz.walk import Walker

BLOCK = 0.04  # [m] height of the block added by an edit: far above the swing's lowest path (1-3 cm)
PHASE = 5  # [-] the swing of the phase ending at this foothold is the one the edits aim at


@functools.cache
def flat() -> Terrain:
    return Terrain.load(preset_path("flat"))


@functools.cache
def reference() -> Walker:
    """The flat walk, never edited, to its end."""
    w = Walker(flat())
    w.run()
    return w


def with_block(lo: float, hi: float) -> Terrain:
    """The flat preset with a block BLOCK high over [lo, hi] [m]."""
    t = flat()
    x0, x_end = t.x0, t.x_end
    segments = (Segment(lo - x0, 0.0), Segment(hi - lo, BLOCK), Segment(x_end - hi, 0.0))
    return t.with_segments(segments)


def swing() -> tuple[float, float, float, float, np.ndarray, np.ndarray]:
    """(x lift-off, x support, x landing [m], touchdown time [s], frame times, swing sole x) of phase PHASE."""
    w = reference()
    feet = w.log.footholds
    lift, support, land = feet[PHASE - 2], feet[PHASE - 1], feet[PHASE]
    column = w.log.frames.column
    t = column("t")
    soles = column(f"{land.foot}").reshape(-1, 2)[:, 0]
    during = (t > support.t) & (t < land.t)
    return lift.x, support.x, land.x, land.t, t[during], soles[during]


def walk_with_edits(*edits: tuple[float, Terrain]) -> Walker:
    """The flat walk with the ground changed at the given times [s], to its end."""
    w = Walker(flat())
    for t, ground in edits:
        w.advance(t)
        w.set_terrain(ground)
    w.run()
    return w


def verdicts(w: Walker) -> tuple[Verdict, Verdict]:
    """(the verdict of the walk, the verdict against its final ground alone, as before the ground history)."""
    r = w.result()
    alone = dataclasses.replace(r.log, grounds=Chunked())
    return judge(r.log, r.params, w.model, w.terrain), judge(alone, r.params, w.model, w.terrain)


def test_a_block_added_behind_a_swing_that_passed_it_is_no_violation() -> None:
    """A block added mid-walk between two footholds the robot has left behind lies under earlier swings only:
    the verdict judges those swings over the ground they had (no block) and finds the walk feasible, while
    judging them over the final ground (the old way) flags a clearance violation before the edit."""
    x_lift, x_support, _, t_land, times, _ = swing()
    w_ref = reference()
    before = w_ref.log.footholds[PHASE - 3].x
    mid = 0.5 * (before + x_lift)  # between two footholds behind the current swing's lift-off
    t_edit = float(times[len(times) // 2])
    w = walk_with_edits((t_edit, with_block(mid - 0.005, mid + 0.005)))
    assert w.outcome == "goal"
    verdict, final_only = verdicts(w)
    assert verdict.first_violation is None, verdict.summary()
    assert final_only.first_violation is not None and final_only.first_violation.kind == "clearance"
    assert final_only.first_violation.t < t_edit
    assert x_support - 0.04 > mid + 0.005  # no later swing starts behind the block


def test_a_block_the_swing_still_passes_through_after_the_edit_is_a_violation() -> None:
    """A block added just ahead of the swing sole (unsensed: the sensor looks 30 cm ahead) is in the swing's
    way after the edit: the verdict flags clearance at a time after the edit, as judging the final ground did."""
    _, x_support, x_land, t_land, times, soles = swing()
    lo, hi = x_support + 0.05, x_support + 0.065  # past the support sole's toe, before the landing sole's heel
    assert hi < x_land - 0.04
    t_edit = float(times[np.argmax(soles + 0.04 > lo - 0.03)])  # the swing sole's toe 3 cm before the block
    w = walk_with_edits((t_edit, with_block(lo, hi)))
    verdict, final_only = verdicts(w)
    assert verdict.first_violation is not None and verdict.first_violation.kind == "clearance"
    assert t_edit <= verdict.first_violation.t < t_land
    assert final_only.first_violation == verdict.first_violation


def test_a_swing_through_a_block_removed_later_is_not_missed() -> None:
    """A block added ahead of the swing and removed once the swing has landed past it: the swing went through
    ground that was there, so the verdict flags clearance between the two edits, while judging the final
    (flat) ground alone finds nothing."""
    _, x_support, x_land, t_land, times, soles = swing()
    lo, hi = x_support + 0.05, x_support + 0.065
    t_edit = float(times[np.argmax(soles + 0.04 > lo - 0.03)])
    w = walk_with_edits((t_edit, with_block(lo, hi)), (t_land, flat()))
    assert [t for t, _ in w.log.grounds] == [0.0, w.log.grounds[1][0], w.log.grounds[2][0]]
    verdict, final_only = verdicts(w)
    assert verdict.first_violation is not None and verdict.first_violation.kind == "clearance"
    assert t_edit <= verdict.first_violation.t < t_land
    assert final_only.first_violation is None, final_only.summary()


def test_a_walk_never_edited_judges_as_before() -> None:
    """A walk never edited keeps no ground history, and its verdict equals that of the same walk 'edited' to
    the same ground mid-walk (the history's path gives the single-ground answer when the ground is one)."""
    w_ref = reference()
    assert len(w_ref.log.grounds) == 0
    _, _, _, _, times, _ = swing()
    same = walk_with_edits((float(times[0]), flat()))
    assert len(same.log.grounds) == 2
    assert judge(same.log, same.params, same.model, same.terrain).to_json() == w_ref.result().dynamics.to_json()


def test_ground_top_reads_the_ground_in_force_at_each_sample() -> None:
    """ground_top_at: a sample before the first change reads the start ground, one at or after a change the
    ground from then on (two changes at one time: the later)."""
    block = with_block(0.5, 0.6)
    grounds = [(0.0, flat()), (1.0, block), (2.0, flat()), (2.0, block)]
    t = np.array([0.5, 0.999, 1.0, 1.5, 2.0, 3.0])
    top = ground_top_at(grounds, t, np.full(len(t), 0.55), 0.04)
    assert top.tolist() == [0.0, 0.0, BLOCK, BLOCK, BLOCK, BLOCK]


def test_a_copy_of_the_log_keeps_its_own_ground_history() -> None:
    """A checkpoint copy of a walker (the browser's) shares the ground history so far; an edit on the copy is
    not one of the original's."""
    w = Walker(flat())
    w.advance(0.5)
    w.set_terrain(with_block(1.5, 1.6))
    twin = copy.deepcopy(w)
    twin.set_terrain(flat())
    assert len(w.log.grounds) == 2 and len(twin.log.grounds) == 3
    assert isinstance(twin.log, WalkLog) and twin.log.grounds[1][1] is w.log.grounds[1][1]
