"""The walk's log as the recorder writes it: joint angles computed when read, the legs' reach decided by
bounds first, and logs that survive pickling (another process: Dask, multiprocessing)."""

from __future__ import annotations

import dataclasses
import itertools
import pickle

import ik_reference
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from meltran_viz import Terrain, WalkParams, recorder, simulate
from meltran_viz.frame_log import Columns
from meltran_viz.map_equations import absolute_point, detection_point
from meltran_viz.quintic import Profile, Quintic
from meltran_viz.recorder import _NEAR, Rows, _swing_near, _swing_rows
from meltran_viz.resources import preset_path
from meltran_viz.sensor import UltrasonicSensor
from meltran_viz.swing import SwingPath
from meltran_viz.walk import Walker, default_model


def _stairs() -> Terrain:
    return Terrain.load(preset_path("paper_stairs"))


def test_a_pickled_walk_result_gives_the_same_frames_q_and_torques() -> None:
    """A WalkResult pickled and unpickled (its log, frames, model and all) reads the same frames, joint
    angles and RNEA torques, and its JSON is the same; the unpickled model has its own working Pinocchio
    workspace."""
    result = simulate(_stairs(), WalkParams(pitch_error=0.017))
    twin = pickle.loads(pickle.dumps(result))
    frames, frames_twin = result.log.frames, twin.log.frames
    assert len(frames_twin) == len(frames) > 100
    assert list(frames_twin) == list(frames)
    assert np.array_equal(frames_twin.column("q"), frames.column("q"))
    assert np.array_equal(twin.log.torques(), result.log.torques())
    assert twin.to_json() == result.to_json()
    model = frames_twin.model
    assert model is not None and model is not frames.model
    q = frames.column("q")[50]
    assert model.frame_positions(q) == default_model().frame_positions(q)


def test_a_pickled_multibody_walk_gives_the_same_result() -> None:
    """A multibody walk's result (its log's traces carry the simulated q, v, torques and contact forces)
    pickled and unpickled gives the same JSON and the same logged configurations."""
    result = simulate(_stairs(), WalkParams(plant="multibody"))
    twin = pickle.loads(pickle.dumps(result))
    assert twin.to_json() == result.to_json()
    assert np.array_equal(twin.log.frames.column("q"), result.log.frames.column("q"))


def test_an_unread_log_pickles_without_its_joint_angles_and_computes_them_after() -> None:
    """Pickling a log nobody read leaves q to be computed after unpickling: the unpickled log's q equal the
    original's, bit for bit, and the Frame objects built before pickling are not pickled along."""
    walker = Walker(_stairs(), WalkParams(), seed=0)
    walker.run()
    frames = walker.log.frames
    _ = frames[3]  # builds the first block's Frame objects
    lazy = [b for b in frames.blocks if not dict.__contains__(b.cols, "q")]
    assert lazy
    twin = pickle.loads(pickle.dumps(walker.log))
    assert all(b._frames is None for b in twin.frames.blocks)
    assert np.array_equal(twin.frames.column("q"), frames.column("q"))


def test_joint_angles_are_computed_when_read_as_the_reference_ik_gives_them() -> None:
    """Most blocks of a walk's log hold no q until it is read (the legs surely reached every row); read,
    q is the pre-optimisation IK's (tests/ik_reference.py) of the block's hip, pitch and soles, bit for bit,
    and the reference finds every row reachable; the whole log's q column, computed for all blocks at once,
    is the same."""
    walker = Walker(_stairs(), WalkParams(), seed=0)
    walker.run()
    blocks = list(walker.log.frames.blocks)
    lazy = [b for b in blocks if not dict.__contains__(b.cols, "q")]
    assert len(lazy) >= 0.9 * len(blocks)
    twin = Walker(_stairs(), WalkParams(), seed=0)
    twin.run()
    together = twin.log.frames.column("q")  # every block's q in one call
    for block in lazy:
        c = block.cols
        q_ref, bad = ik_reference.configurations(walker.model, c["com"], c["pitch"], c["left"], c["right"])
        assert bad == block.n
        assert np.array_equal(c["q"], q_ref)
        assert dict.__contains__(c, "q")  # computed once
    assert np.array_equal(together, walker.log.frames.column("q"))


@settings(max_examples=300, deadline=None)
@given(
    seed=st.integers(0, 100_000),
    n=st.integers(1, 40),
    spread=st.sampled_from([0.005, 0.03, 0.1]),
    height=st.floats(0.10, 0.33),
    tilted=st.booleans(),
    standing=st.booleans(),
)
def test_surely_reach_is_true_only_where_every_instant_reaches(
    seed: int, n: int, spread: float, height: float, tilted: bool, standing: bool
) -> None:
    """LegBounds.surely_reach says True only if the exact IK (the pre-optimisation reference) reaches every
    instant within the joint limits: hips and soles drawn around the limits of reach (hip heights from
    crouched past the knee's limit to stretched out of reach), with and without a body pitch, the standing
    sole given as rows or as one point; the examples share one model, so its kept boxes answer too."""
    model = default_model()
    rng = np.random.default_rng(seed)
    hip = np.column_stack([0.4 + np.cumsum(rng.uniform(0, 0.003, n)), height + rng.normal(0.0, spread / 5, n)])
    pitch = rng.uniform(-0.2, 0.2) + rng.normal(0.0, 0.01, n) if tilted else np.zeros(n)
    left = np.column_stack([rng.normal(0.4, spread, n), rng.normal(0.0, spread / 4, n)])
    point = rng.normal((0.4, 0.0), (spread, spread / 4))
    right = np.tile(point, (n, 1))
    span = (float(pitch.min()), float(pitch.max()))
    if model.surely_reach(hip, span, left, (point[0], point[1]) if standing else right):
        assert ik_reference.configurations(model, hip, pitch, left, right)[1] == n


def test_surely_reach_decides_the_walks_stretches() -> None:
    """The bounds are conclusive where the walk is: a standing pose with the swing sole a step ahead passes,
    hips out of reach or crouched past the knee's limit do not (and the exact IK agrees)."""
    model = default_model()
    n = 20
    hip = np.column_stack([np.linspace(0.0, 0.06, n), np.full(n, 0.25)])
    support = np.tile((0.0, 0.0), (n, 1))
    swing = np.column_stack([np.linspace(-0.1, 0.1, n), 0.02 * np.sin(np.linspace(0, np.pi, n))])
    assert model.surely_reach(hip, (0.0, 0.0), swing, support)
    assert model.surely_reach(hip, (0.0, 0.0), swing, (0.0, 0.0))
    for z in (0.32, 0.11):
        high = hip.copy()
        high[7, 1] = z
        assert not model.surely_reach(high, (0.0, 0.0), swing, support)
        assert not model.surely_reach(high, (0.0, 0.0), (0.0, 0.0), (0.0, 0.0))
        assert ik_reference.configurations(model, high, np.zeros(n), swing, support)[1] == 7


def _rows(walker: Walker, n: int, raise_at: int) -> Rows:
    """n sensing rows after the walker's time, the body above its support foothold, row ``raise_at``'s hip
    lifted out of the legs' reach."""
    t = walker.t + 0.01 * np.arange(1, n + 1)
    hip = np.column_stack([np.full(n, walker._motion.support[0]), np.full(n, 0.25 + walker._motion.support[1])])
    hip[raise_at, 1] += 0.2
    zero = np.zeros(n)
    return Rows(t=t, hip=hip, pitch=zero, vx=zero, x_ref=zero, v_ref=zero, u1=zero)


def test_a_leg_out_of_reach_ends_the_rows_at_its_first_row_with_the_exact_message() -> None:
    """When the legs cannot reach at a row, the recorder logs the rows up to it, the reason is the exact IK's
    message for that row, and that row's q stands in as the last reachable one (the row before, or the last
    frame of the previous block when it is the first row)."""
    for raise_at in (0, 6):
        walker = Walker(_stairs(), WalkParams(), seed=0)
        walker.advance(1.2)
        frames = walker.log.frames
        before = frames.column("q")[-1]
        rows = _rows(walker, 12, raise_at)
        done, problem = walker.recorder.record(walker._motion, walker._row_phase(), rows, False)
        block = frames.blocks[-1]
        c = block.cols
        assert done == block.n == raise_at + 1
        try:
            walker.model.configuration(tuple(rows.hip[raise_at]), 0.0, tuple(c["left"][raise_at]),
                                       tuple(c["right"][raise_at]))  # fmt: skip
        except Exception as err:  # noqa: BLE001 (the message is what is compared)
            assert problem == f"leg cannot reach: {err}"
        else:
            raise AssertionError("the raised row is reachable")
        stand_in = before if raise_at == 0 else c["q"][raise_at - 1]
        assert np.array_equal(c["q"][raise_at], stand_in)
        q_ref, _ = ik_reference.configurations(walker.model, c["com"], c["pitch"], c["left"], c["right"])
        assert np.array_equal(c["q"][:raise_at], q_ref[:raise_at])


def _profile(rng: np.random.Generator, cuts: list[float]) -> Profile:
    """Consecutive random quintic pieces between the times ``cuts`` [s] (a repeated cut: a zero-length piece)."""
    state = (float(rng.normal()), float(rng.normal()), 0.0)
    pieces = []
    for t0, t1 in itertools.pairwise(cuts):
        end = (float(rng.normal()), float(rng.normal()), float(rng.normal()))
        pieces.append(Quintic.between(t0, t1, state, end))
        state = end
    return Profile(tuple(pieces))


@settings(max_examples=200, deadline=None)
@given(seed=st.integers(0, 100_000), n=st.integers(1, 40), start=st.floats(-0.3, 0.8), step=st.floats(0.0, 0.02))
def test_swing_rows_are_swing_path_sample_bit_for_bit(seed: int, n: int, start: float, step: float) -> None:
    """The recorder's swing sole rows (one (2, n) Horner scheme when one piece of x and one of z take every
    time) are SwingPath.sample's, bit for bit: windows inside one piece, across piece boundaries, over a
    zero-length piece, before and after the path (clamped), and repeated times."""
    rng = np.random.default_rng(seed)
    x = _profile(rng, [0.0, 0.3, 0.3, 0.5])
    z = _profile(rng, [0.0, 0.15, 0.5]) if seed % 2 else _profile(rng, [0.0, 0.5])
    path = SwingPath((0.0, 0.0), (0.1, 0.0), 0.0, 0.5, 0.02, x, z)
    t = start + step * np.arange(n)
    assert np.array_equal(_swing_rows(path, t, t.tolist()), path.sample(t))


def test_derived_columns_are_made_when_read_as_defined() -> None:
    """Columns the walk does not read (standing soles, x_ref, double support, beam hits) are made when first
    read, as defined: one point on every row, x0 plus the relative reference, both feet down before t_in or
    from t_out on, origin plus range times beam (NaN rows: no echo); unknown names still raise KeyError."""
    t = np.array([0.0, 0.1, 0.2, 0.3])
    origin = np.array([[0.3, 0.2], [0.31, 0.2], [0.32, 0.2], [0.33, 0.2]])
    y = np.array([0.2, np.nan, 0.19, 0.2])
    down = np.array([[0.0, -1.0]] * 4)
    rel = np.array([0.01, 0.02, 0.03, 0.04])
    recipes = {
        "left": ("fill", (0.5, 0.01)),
        "x_ref": ("add", 0.5, rel),
        "double": ("double", 0.15, 0.25),
        "hit": ("hit", y, down),
    }
    cols = Columns({"t": t, "origin": origin}, None, recipes)
    assert not any(dict.__contains__(cols, name) for name in recipes)
    assert np.array_equal(cols["left"], np.tile((0.5, 0.01), (4, 1)))
    assert np.array_equal(cols["x_ref"], 0.5 + rel)
    assert cols["double"].tolist() == [True, True, False, True]
    assert np.array_equal(cols["hit"], origin + y[:, None] * down, equal_nan=True)
    assert all(dict.__contains__(cols, name) for name in recipes)
    assert np.array_equal(Columns({"t": t}, None, {"double": ("double", None, None)})["double"], np.zeros(4, bool))
    with pytest.raises(KeyError):
        cols["q"]  # no model to compute it


@settings(max_examples=200, deadline=None)
@given(seed=st.integers(0, 100_000), n=st.integers(1, 40), start=st.floats(-0.3, 0.8), step=st.floats(0.0, 0.02))
def test_swing_near_is_within_its_slack_of_the_swing_rows(seed: int, n: int, start: float, step: float) -> None:
    """The reach bounds' swing rows (one matrix product of tau's powers) lie within _NEAR of the log's
    (Horner, _swing_rows) wherever one piece of x and one of z take every time, and are None elsewhere
    (windows across piece boundaries, before or after the path: the exact rows are made there)."""
    rng = np.random.default_rng(seed)
    x = _profile(rng, [0.0, 0.3, 0.3, 0.5])
    z = _profile(rng, [0.0, 0.15, 0.5]) if seed % 2 else _profile(rng, [0.0, 0.5])
    path = SwingPath((0.0, 0.0), (0.1, 0.0), 0.0, 0.5, 0.02, x, z)
    t = start + step * np.arange(n)
    times = t.tolist()
    near = _swing_near(path, t, times)
    if min(times) >= 0.0 and max(times) < 0.15:  # inside the first piece of x and of z (both from t0 = 0)
        assert near is not None
    if near is not None:
        assert np.abs(near - _swing_rows(path, t, times)).max() <= _NEAR


@settings(max_examples=150, deadline=None)
@given(
    seed=st.integers(0, 100_000),
    n=st.integers(1, 30),
    height=st.floats(0.10, 0.33),
    standing=st.booleans(),
)
def test_surely_reach_with_slack_holds_for_rows_within_it(seed: int, n: int, height: float, standing: bool) -> None:
    """surely_reach_over with a slack says True only if the exact IK reaches every instant on the true
    rows, when the rows it was given lie within that slack of them (here moved by up to the slack, a
    slack far larger than _NEAR so that the bounds' edge is met): hips around the limits of reach."""
    model = default_model()
    rng = np.random.default_rng(seed)
    slack = 0.01  # [m]
    hip = np.column_stack([0.4 + np.cumsum(rng.uniform(0, 0.003, n)), height + rng.normal(0.0, 0.005, n)])
    true = np.column_stack([rng.normal(0.4, 0.05, n), rng.normal(0.0, 0.01, n)])
    given_rows = true + rng.uniform(-slack, slack, (n, 2))
    point = (0.4, 0.0)
    right: np.ndarray | tuple[float, float] = point if standing else np.tile(point, (n, 1))
    sure, box = model.surely_reach_over(hip, (0.0, 0.0), given_rows, right, slack)
    assert box is not None and box[0] == hip[:, 0].min() and box[3] == hip[:, 1].max()
    if sure:
        assert ik_reference.configurations(model, hip, np.zeros(n), true, np.tile(point, (n, 1)))[1] == n


def _walk_bits(terrain: Terrain, params: WalkParams) -> list[str]:
    """repr of everything a walk logs (frames, all columns, made when read; the sensed profile; the map log;
    footholds): repr tells -0.0 from 0.0 and shows NaN, so equal lists are equal bits."""
    walker = Walker(terrain, params, seed=3)
    walker.run()
    log = walker.log
    fields = ("t", "com", "com_vx", "x_ref", "vx_ref", "u1", "pitch", "left", "right", "double_support", "q")
    frames = [repr(tuple(getattr(f, n) for n in fields) + (f.sensor_origin, f.sensor_hit)) for f in log.frames]
    rest = [repr(dataclasses.astuple(s)) for s in log.profile] + [repr(m.astuple()) for m in log.maps]
    return frames + rest + [repr(dataclasses.astuple(f)) for f in log.footholds] + [walker.outcome, walker.reason]


@pytest.mark.parametrize("changes", [{}, {"sensor_noise": 0.0002, "double_support": True}])
def test_the_recorders_short_forms_change_no_bit_of_the_walk(monkeypatch: pytest.MonkeyPatch, changes: dict) -> None:
    """The recorder's short forms (swing sole rows near the path's for the reach bounds and the log's made
    when read, an upright body's readings from the hips, eqs (7)-(10) of a level body) leave every logged
    number of a walk as the general forms give it, bit for bit: the same walk with them turned off."""
    monkeypatch.setattr(recorder, "_K", None)  # the Python code's short forms (the kernel's: test_recorder_native.py)
    terrain, params = Terrain.load(preset_path("paper_stairs")), WalkParams().replace(**changes)
    fast = _walk_bits(terrain, params)
    monkeypatch.setattr(recorder, "_swing_near", lambda *_: None)
    monkeypatch.setattr(UltrasonicSensor, "read_down", lambda *_: None)
    general = lambda f, hip, y, s_x, s_y: tuple(  # noqa: E731
        a.tolist()
        for a in absolute_point(f, detection_point(hip[:, 0] - f[0], hip[:, 1] - f[1], y, np.zeros(()), s_x, s_y))
    )
    monkeypatch.setattr(recorder, "level_points", general)
    assert _walk_bits(terrain, params) == fast
