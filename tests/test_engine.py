"""The event-driven engine against the tick-by-tick reference, and the pieces it is made of.

``Walker(..., reference=True)`` is the 1 kHz loop it replaced: the plant one
servo tick at a time (``PointMassPlant(tick_by_tick=True)``), one stretch per
sensing sample, the map log compared in full at every change. CI runs the
presets (with variants) and 20 random terrains; ``MELTRAN_ENGINE_CASES=200``
runs 200.
"""

from __future__ import annotations

import copy
import dataclasses
import math
import os
from typing import Any

import numpy as np
import pytest

from meltran_viz import Terrain, WalkParams
from meltran_viz.errors import ParameterError
from meltran_viz.intervals import IntervalSet
from meltran_viz.lipm import Orbit
from meltran_viz.log import Frame, FrameLog, MapSnapshot, Shared
from meltran_viz.plant import PitchDeflection, PointMassPlant, make_plant
from meltran_viz.resources import preset_path
from meltran_viz.walk import Walker, default_model

TOLERANCE = 1e-9  # [m], [s], [rad]: the two engines must agree this closely
PRESETS = ("flat", "paper_stairs", "ditch_stop", "ditch_cross", "stepping")
VARIANTS = (
    {},
    {"double_support": True},
    {"mass_error": 0.1, "y_c_error": -0.05, "pitch_error": 0.017, "sensor_noise": 0.0002},
    {"push_time": 2.0, "push_impulse": 3.0},  # saturates the ankle torque, then the CoM is lost
    {"d": 0.01},  # a foot lands across an edge
)
RANDOM = int(os.environ.get("MELTRAN_ENGINE_CASES", "20"))


def _random_case(seed: int) -> tuple[Terrain, dict[str, object]]:
    changes: dict[str, object] = {}
    if seed % 3 == 0:
        changes["sensor_noise"] = 0.0002
    if seed % 4 == 1:
        changes.update(pitch_error=0.017, mass_error=0.1, y_c_error=-0.05)
    if seed % 5 == 2:
        changes["double_support"] = True
    if seed % 7 == 3:
        changes.update(push_time=1.5, push_impulse=0.5 + 0.3 * (seed % 4))
    step = {"step": (0.0005, 0.07)} if seed % 2 else {}
    return Terrain.random(seed, **step), changes  # type: ignore[arg-type]


def _frame_values(f: Frame, tau: bool) -> tuple[object, ...]:
    names = [x.name for x in dataclasses.fields(f) if x.compare and (tau or x.name != "tau")]
    return tuple(getattr(f, n) for n in names)


def _assert_close(a: object, b: object, where: str) -> None:
    if isinstance(a, float) and isinstance(b, float):
        assert abs(a - b) <= TOLERANCE * max(1.0, abs(a)), f"{where}: {a!r} != {b!r}"
    elif isinstance(a, tuple | list) and isinstance(b, tuple | list):
        assert len(a) == len(b), f"{where}: {len(a)} != {len(b)} items"
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _assert_close(x, y, f"{where}[{i}]")
    else:
        assert a == b, f"{where}: {a!r} != {b!r}"


def _everything(w: Walker, tau: bool) -> dict[str, object]:
    log = w.log
    return {
        "outcome": (w.outcome, w.reason, w.stepping_uses),
        "t": w.t,
        "max_tracking_error": w.max_tracking_error,
        "footholds": [dataclasses.astuple(f) for f in log.footholds],
        "phases": [dataclasses.astuple(p) for p in log.phases],
        "decisions": [dataclasses.astuple(d) for d in log.decisions],
        "maps": [m.astuple() for m in log.maps],
        "profile": [dataclasses.astuple(s) for s in log.profile],
        "exchanges": list(log.exchanges),
        "frames": [_frame_values(f, tau) for f in log.frames],
        "traces": [float(np.sum(tr.x_rel)) for tr in log.traces if len(tr)],
        "map": (w.map.landing_area_map().intervals, w.map.inhibited().intervals),
    }


def _assert_same_walk(terrain: Terrain, params: WalkParams, seed: int, tau: bool = False) -> None:
    fast = Walker(terrain, params, seed=seed)
    fast.run()
    slow = Walker(terrain, params, seed=seed, reference=True)
    slow.run()
    got, want = _everything(fast, tau), _everything(slow, tau)
    assert len(fast.log.traces) < len(slow.log.traces)  # the fast one really took longer stretches
    for key in want:
        if key != "traces":
            _assert_close(got[key], want[key], key)
    assert sum(len(t) for t in fast.log.traces) == sum(len(t) for t in slow.log.traces)


@pytest.mark.parametrize("name", PRESETS)
def test_presets_walk_exactly_as_the_tick_by_tick_loop(name: str) -> None:
    """Every preset, with double support, model errors and noise, a big push, a small d: the event-driven
    engine gives the tick-by-tick loop's footholds, outcome, reasons, map log and frames (torques too) to 1e-9."""
    terrain = Terrain.load(preset_path(name))
    for i, changes in enumerate(VARIANTS):
        _assert_same_walk(terrain, WalkParams().replace(**changes), seed=i, tau=not changes)


@pytest.mark.parametrize("seed", range(RANDOM))
def test_random_terrains_walk_exactly_as_the_tick_by_tick_loop(seed: int) -> None:
    """Random staircases (tall and tiny steps, ditches, noise, pitch, model errors, pushes): the same walk."""
    terrain, changes = _random_case(seed)
    _assert_same_walk(terrain, WalkParams().replace(**changes), seed=seed)  # type: ignore[arg-type]


def test_a_walk_does_not_depend_on_where_it_was_paused() -> None:
    """Advancing in uneven pieces, to exchanges, or with checkpoint copies gives a walk equal bit for bit."""
    terrain, params = Terrain.load(preset_path("paper_stairs")), WalkParams(sensor_noise=0.0002, pitch_error=0.01)
    whole = Walker(terrain, params, seed=3)
    whole.run()
    pieces = Walker(terrain, params, seed=3)
    rng = np.random.default_rng(0)
    while not pieces.done:
        if rng.random() < 0.2:
            pieces.advance_to_exchange()
        else:
            pieces.advance(pieces.t + float(rng.uniform(0.0005, 0.3)))
        pieces = copy.deepcopy(pieces) if rng.random() < 0.3 else pieces
    assert pieces.log.frames == whole.log.frames
    assert [m.astuple() for m in pieces.log.maps] == [m.astuple() for m in whole.log.maps]
    assert (pieces.outcome, pieces.reason, pieces.t) == (whole.outcome, whole.reason, whole.t)


def _plant(changes: dict[str, float], tick_by_tick: bool) -> PointMassPlant:
    from meltran_viz.controller import ConstraintLine
    from meltran_viz.plant import Motion

    params = WalkParams().replace(**changes)
    orbit = Orbit(0.0, params.v_bar, 0.2, params.t_c)  # passes over the foot at t = 0.2 s
    motion = Motion(
        "right", (0.0, 0.0), orbit, None, ConstraintLine((-1.0, 0.25), (1.0, 0.25)), None, 0.0, None, (0.0, 0.0)
    )
    plant = PointMassPlant(params, default_model(), motion, PitchDeflection(0.0, 1.0, 0.0), tick_by_tick=tick_by_tick)
    plant.x_rel, plant.v = orbit.state(0.0)
    return plant


@pytest.mark.parametrize("impulse", [0.0, 0.4, 3.0])
def test_point_mass_plant_batched_equals_ticks_through_saturation_and_falls(impulse: float) -> None:
    """The powers of the transition matrix give the servo loop's states tick for tick, also while the ankle
    torque saturates at m g d after a push, and find a lost CoM at the same tick."""
    plants = [_plant({"mass_error": 0.1}, tick_by_tick=t) for t in (False, True)]
    traces = []
    for plant in plants:
        first = plant.advance(0.1, plant.motion, np.empty(0))
        plant.push(impulse)
        second = plant.advance(0.5, plant.motion, np.array([0.2, 0.3]))
        traces.append((first, second))
    (f1, s1), (f2, s2) = traces
    for a, b in ((f1.trace, f2.trace), (s1.trace, s2.trace)):
        assert len(a) == len(b)
        for name in ("x_rel", "vx", "u1", "x_ref", "v_ref"):
            assert np.allclose(getattr(a, name), getattr(b, name), rtol=0, atol=TOLERANCE), name
    u_max = plants[0].pid.u_max
    saturated = np.isclose(np.abs(s1.trace.u1), u_max).sum()
    assert (saturated > 0) == (impulse > 0.3)
    assert (s1.fall is None) == (impulse < 1.0) and (s2.fall is None) == (impulse < 1.0)
    assert [s.t for s in s1.samples] == [s.t for s in s2.samples]


def test_unknown_or_missing_plant_is_refused() -> None:
    """params.plant must name a plant; one that is not registered is a clear ParameterError."""
    with pytest.raises(ParameterError, match="plant"):
        WalkParams(plant="rigid")
    from meltran_viz import plant as plant_module

    saved = plant_module.PLANTS.pop("multibody", None)
    try:
        with pytest.raises(ParameterError, match="not available"):
            Walker(Terrain.load(preset_path("flat")), WalkParams(plant="multibody"))
    finally:
        if saved is not None:
            plant_module.PLANTS["multibody"] = saved
    assert make_plant.__name__ == "make_plant"


def test_frame_log_reads_like_a_list_and_computes_torques_only_when_read() -> None:
    """Frames come back by index, slice and iteration; tau is computed on first read, equal to RNEA in batch."""
    w = Walker(Terrain.load(preset_path("flat")))
    w.advance(1.0)
    frames = w.log.frames
    assert isinstance(frames, FrameLog)
    assert len(frames) == 101 and frames[-1].t == pytest.approx(1.0) and frames[0].t == 0.0
    assert frames[10:13] == list(frames)[10:13] and [f.t for f in frames[::50]] == [0.0, 0.5, 1.0]
    assert frames._torques == {}  # nothing computed yet
    tau = w.log.torques()
    assert tau.shape == (101, 6) and np.isfinite(tau).all()
    assert frames[40].tau == pytest.approx(tuple(tau[40]), abs=1e-12)
    with pytest.raises(IndexError):
        frames[101]


def test_map_snapshots_share_what_did_not_change() -> None:
    """The log keeps M when it changed, each snapshot sharing the unchanged intervals with the one before."""
    w = Walker(Terrain.random(5, length=8.0, tread=(0.26, 0.40), ditch_width=(0.02, 0.06)), WalkParams(max_time=40.0))
    w.run()
    maps = w.log.maps
    bases = {id(m.parts[0].base) for m in maps}
    assert len(maps) > 100 and len(bases) < len(maps) / 10  # a full copy now and then
    assert max(len(part.tail) for m in maps for part in m.parts) <= 16  # else a few intervals of its own
    last = maps[-1]
    assert last.landing == w.map.landing_area_map().intervals or last.t < w.t
    shared = Shared.of(((0.0, 1.0), (2.0, 3.0)))
    nxt = shared.then(1, ((2.0, 3.5),))
    assert nxt.value() == ((0.0, 1.0), (2.0, 3.5)) and nxt.base is shared.base
    assert MapSnapshot(1.0, ((0.0, 1.0),)) == MapSnapshot(1.0, ((0.0, 1.0),))
    assert math.isfinite(last.t)


def test_a_checkpoint_copy_shares_the_log_and_goes_its_own_way() -> None:
    """A deep copy of a walker (the browser's checkpoint) shares the records written so far (O(1) in the
    log) and then diverges without touching the original."""
    w = Walker(Terrain.load(preset_path("paper_stairs")))
    w.advance(2.0)
    twin = copy.deepcopy(w)
    assert twin.log.frames.blocks[0] is w.log.frames.blocks[0]
    assert twin.log.profile[0] is w.log.profile[0] and twin.log.profile is twin.map.profile
    assert twin.log.maps[-1] is w.log.maps[-1] and twin.model is w.model
    n_frames, n_profile, n_maps = len(w.log.frames), len(w.log.profile), len(w.log.maps)
    twin.run()
    assert (len(w.log.frames), len(w.log.profile), len(w.log.maps)) == (n_frames, n_profile, n_maps)
    assert len(twin.log.frames) > n_frames and w.t == pytest.approx(2.0) and not w.done
    w.run()
    assert w.log.frames == twin.log.frames and w.outcome == twin.outcome


def test_commands_that_do_not_walk_do_not_import_the_engine() -> None:
    """``import meltran_viz`` and the CLI's parser load neither numpy nor Pinocchio (fast --help)."""
    import subprocess
    import sys

    code = "import sys, meltran_viz, meltran_viz.cli; print(sorted({'numpy', 'pinocchio', 'viser'} & set(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60, check=True)
    assert out.stdout.strip() == "[]"


def test_map_reads_near_the_robot_equal_the_whole_map() -> None:
    """What the recorder and the swing read of the maps near the robot (M's and the scanned ground's tails, the
    sensed points in a window, the inhibited areas wrapped as they are) equals the same taken from the whole."""
    w = Walker(Terrain.load(preset_path("paper_stairs")), WalkParams(sensor_noise=0.0005), seed=3)
    for until in (1.0, 2.5, 4.0, 9.0):
        w.advance(until)
        m = w.map
        landing, scanned = m.landing_area_map().intervals, m.scanned().intervals
        assert scanned == m._scanned.to_set().intervals == tuple(IntervalSet(scanned))
        assert m.inhibited() == m._bands(-math.inf, math.inf)
        for lo in (-math.inf, -1.0, 0.3, 0.71, 1.2, 5.0):
            k = next((i for i, (_, b) in enumerate(landing) if b >= lo), len(landing))
            assert m.landing_tail(lo) == (len(landing), k, landing[k:])
            j = next((i for i, (_, b) in enumerate(scanned) if b >= lo), len(scanned))
            assert m.scanned_tail(lo) == (j, scanned[j:])
            hi = lo + 0.4
            inside = sorted(((s.x, s.z) for s in m.profile if lo <= s.x <= hi), key=lambda p: p[0])  # stable
            xs, zs = m.profile_between(lo, hi)
            assert list(zip(xs, zs, strict=True)) == inside


def test_tread_bounds_in_a_range_are_those_of_the_whole_terrain() -> None:
    """``Terrain.tread_bounds(lo, hi)`` (the landing check's O(log n) look-up) lists exactly the segments of
    ``tread_bounds()`` that reach into (lo, hi), in order, for ranges inside, across and outside the terrain
    and on its boundaries."""
    rng = np.random.default_rng(2)
    for seed in range(5):
        terrain = Terrain.random(seed, ditch_width=(0.02, 0.06))
        whole = terrain.tread_bounds()
        ends = [a for a, _, _ in whole] + [whole[-1][1]]
        for _ in range(200):
            lo = float(rng.choice(ends)) if rng.random() < 0.3 else float(rng.uniform(ends[0] - 1.0, ends[-1] + 1.0))
            hi = lo + float(rng.choice([0.0, 0.07, 0.5, 3.0]))
            assert terrain.tread_bounds(lo, hi) == [(a, b, h) for a, b, h in whole if a < hi and b > lo]


def test_point_mass_plant_starts_its_powers_once_per_reference(monkeypatch: pytest.MonkeyPatch) -> None:
    """The plant starts the powers of its transition matrix (an anchor) once per eq (3) reference (each support
    phase, the rest, and every _CHUNK ticks), not at every event: the plan at mid-stance keeps the anchor, and
    the walk is the tick-by-tick loop's (the tests above)."""
    from meltran_viz import point_mass

    made: list[int] = []
    real = point_mass._Anchor.__init__

    def counted(self: point_mass._Anchor, k: int, *args: object) -> None:
        made.append(k)
        real(self, k, *args)  # type: ignore[arg-type]

    monkeypatch.setattr(point_mass._Anchor, "__init__", counted)
    w = Walker(Terrain.load(preset_path("paper_stairs")))
    w.run()
    phases, ticks = len(w.log.exchanges), round(w.t / w.params.dt_control)
    assert len(w.log.traces) > 1.8 * phases  # two stretches a step at least (plan, exchange)
    assert phases <= len(made) <= phases + ticks // point_mass._CHUNK + 2


def test_the_sample_after_an_event_is_logged_with_the_next_stretch(monkeypatch: pytest.MonkeyPatch) -> None:
    """The sample of an event's tick is sensed and logged in one batch with the next stretch's samples (one
    recorder call per stretch), and a walk paused right after such an event has that sample in its log."""
    from meltran_viz.recorder import Recorder

    calls: list[int] = []
    real = Recorder.record
    monkeypatch.setattr(Recorder, "record", lambda self, *a: calls.append(len(a[2])) or real(self, *a))
    terrain = Terrain.random(7, length=3.0, tread=(0.26, 0.40), ditch_width=(0.02, 0.04))
    w = Walker(terrain)
    w.run()
    events = sorted({*w.log.exchanges[1:], *(d.t for d in w.log.decisions[1:])})
    on_sample = [t for t in events if abs(t / 0.01 - round(t / 0.01)) < 1e-6]
    assert on_sample  # events on a sensing instant happen
    assert len(calls) <= len(w.log.traces) + 2  # the start, the end: else one call per stretch
    paused = Walker(terrain)
    paused.advance(on_sample[0])
    n = len(paused.log.frames)
    assert paused.log.frames[-1].t == pytest.approx(on_sample[0]) == paused.t
    assert paused.log.frames[-1] == w.log.frames[n - 1]  # logged after the event, as in the whole walk


@pytest.mark.parametrize("hold", [False, True])
def test_an_anchor_applies_the_whole_transition_table_bit_for_bit(hold: bool) -> None:
    """The anchor's ticks (the table's rows on all of z, the integral at one tick, the times k dt) are bit for
    bit the whole table ``closed_loop`` applied to z, in its fixed order."""
    from meltran_viz import point_mass

    plant = _plant({"mass_error": 0.1, "y_c_error": -0.05}, tick_by_tick=False)
    full = point_mass.closed_loop(
        plant.pid.k_p, plant.pid.k_d, plant.pid.k_i, plant.dt, plant.body.mass, plant.body.y_c, plant.t_c, hold
    )[1]
    rng = np.random.default_rng(3)
    for _ in range(20):
        z = (rng.normal(size=5) * [0.05, 0.3, 0.01, 0.05, 0.3]).tolist()
        want = full[0] * z[0]
        for i in range(1, 5):
            want += full[i] * z[i]
        a = point_mass._Anchor(7, z, hold, plant.motion, plant._table(hold), plant.pid.u_max, plant.dt)
        assert np.array_equal(a.block[:5], want[:5])
        assert all(a.integral_after(j) == want[5, j] for j in (0, 1, 200, point_mass._CHUNK - 1))
        assert np.array_equal(a.block[point_mass._T], np.arange(8, 8 + point_mass._CHUNK) * plant.dt)
    late = (1 << 17) - 100  # an anchor past the end of the first clock reads the longer one
    a = point_mass._Anchor(late, z, hold, plant.motion, plant._table(hold), plant.pid.u_max, plant.dt)
    assert np.array_equal(a.block[point_mass._T], np.arange(late + 1, late + 1 + point_mass._CHUNK) * plant.dt)


def test_a_stretch_read_from_the_anchor_at_once_is_the_chunk_loops_stretch() -> None:
    """The usual stretch (``_from_anchor``: one anchor, no saturation, no lost CoM) gives bit for bit the
    trace, the tracking error and the state after it that the general chunk loop (``_run_batched``) gives,
    for stretches that start an anchor, continue one and follow a new motion of the same reference."""
    import dataclasses as dc

    rng = np.random.default_rng(5)
    for _ in range(20):
        plants = [_plant({"mass_error": 0.1}, tick_by_tick=False) for _ in range(2)]
        kick = float(rng.uniform(-0.01, 0.01))  # [m/s] (the ankle torque does not saturate)
        for plant in plants:
            plant.v += kick
        quick, general = plants
        for until in np.cumsum(rng.integers(1, 75, size=4)) * quick.dt:  # one anchor, no saturation
            motion = dc.replace(quick.motion, t_mid=float(until))  # a new motion object, the same reference
            a = quick._from_anchor(motion, round(until / quick.dt) - quick.k)
            general.motion = motion
            cols, done = general._run_batched(motion, round(until / general.dt) - general.k)
            assert a is not None and done == len(a.trace)
            _same_stretch(a, cols, done, quick, general)


def test_a_stretch_across_an_anchors_end_read_at_once_is_the_chunk_loops_stretch() -> None:
    """A stretch that runs past its anchor's _CHUNK ticks (``_across``: the rest of the block, then the first
    ticks of the anchor at its end) gives bit for bit the chunk loop's trace, tracking error, state and next
    anchor, also when it starts on a short anchor or right at the end of one."""
    from meltran_viz import point_mass

    chunk = point_mass._CHUNK
    for lengths in ((400, 300, 100), (chunk - 100, 500, 10), (30, 900, 60), (chunk - 1, 2, 480)):  # within 2 anchors
        quick, general = [_plant({"mass_error": 0.1}, tick_by_tick=False) for _ in range(2)]
        crossed = 0
        for ticks in lengths:
            first = quick._anchor.k if quick._anchor is not None and quick.k - quick._anchor.k < chunk else quick.k
            a = quick._from_anchor(quick.motion, ticks)
            cols, done = general._run_batched(general.motion, ticks)
            assert a is not None and done == len(a.trace) == ticks
            crossed += quick.k - first > chunk
            _same_stretch(a, cols, done, quick, general)
            assert quick._anchor is not None and general._anchor is not None
            assert (quick._anchor.k, quick._anchor.z) == (general._anchor.k, general._anchor.z)
        assert crossed
    quick, general = [_plant({"mass_error": 0.1}, tick_by_tick=False) for _ in range(2)]  # the CoM is lost at 1127
    for plant in (quick, general):
        plant.advance(700 * plant.dt, plant.motion, np.empty(0))
    before = (quick.k, quick._anchor, quick.x_rel)
    assert quick._from_anchor(quick.motion, 420) is None  # the next anchor loses the CoM (later): nothing done
    assert (quick.k, quick._anchor, quick.x_rel) == before
    cols, done = general._run_batched(general.motion, 420)
    assert np.array_equal(quick.advance(1120 * quick.dt, quick.motion, np.empty(0)).trace.x_rel, cols[0, :done])


def test_a_short_anchor_and_its_growth_are_the_whole_anchors_ticks(monkeypatch: pytest.MonkeyPatch) -> None:
    """An anchor made for a short first stretch computes only _SHORT ticks, the whole anchor's first ones bit
    for bit; a later stretch past them grows it into the whole anchor (the same tick and state): the plant's
    trace and state are those of a plant whose anchors are all whole."""
    from meltran_viz import point_mass

    def stretches(short: int) -> tuple[list[np.ndarray], list[float], list[int]]:
        monkeypatch.setattr(point_mass, "_SHORT", short)
        plant = _plant({"mass_error": 0.1}, tick_by_tick=False)
        traces, sizes = [], []
        for ticks in (20, 30, 150, 40):  # short, within it, past it (growth), on
            stretch = plant.advance((plant.k + ticks) * plant.dt, plant.motion, np.empty(0))
            assert plant._anchor is not None
            traces.append(np.stack([stretch.trace.x_rel, stretch.trace.vx, stretch.trace.u1, stretch.trace.t]))
            sizes.append(plant._anchor.size)
        return traces, [plant.x_rel, plant.v, plant.pid.integral, plant.u1], sizes

    whole, state, sizes = stretches(0)
    assert sizes == [point_mass._CHUNK] * 4
    short, short_state, short_sizes = stretches(128)
    assert short_sizes == [128, 128, point_mass._CHUNK, point_mass._CHUNK]  # grown at the third stretch
    assert all(np.array_equal(a, b) for a, b in zip(whole, short, strict=True)) and short_state == state
    plant = _plant({}, tick_by_tick=False)
    z, table = [0.01, 0.3, 0.0, 0.0, 0.3], plant._table(False)
    full = point_mass._Anchor(3, z, False, plant.motion, table, plant.pid.u_max, plant.dt)
    part = point_mass._Anchor(3, z, False, plant.motion, table, plant.pid.u_max, plant.dt, 128)
    assert np.array_equal(part.block, full.block[:, :128]) and np.array_equal(part.grown().block, full.block)


def _same_stretch(a: Any, cols: np.ndarray, done: int, quick: Any, general: Any) -> None:
    """The anchor's stretch ``a`` is the chunk loop's columns ``cols[:, :done]`` bit for bit, tracking error
    included, and the two plants' states after it are equal."""
    from meltran_viz import point_mass

    for i, name in enumerate(("x_rel", "vx", "u1", "x_ref", "v_ref")):
        assert np.array_equal(getattr(a.trace, name), cols[i, :done]), name
    assert np.array_equal(a.trace.t, cols[point_mass._T, :done])
    assert a.tracking == float(cols[point_mass._ERR, :done].max())
    state = ("k", "x_rel", "v", "u1", "x_ref", "v_ref")
    assert [getattr(quick, s) for s in state] == [getattr(general, s) for s in state]
    assert quick.pid.integral == general.pid.integral
