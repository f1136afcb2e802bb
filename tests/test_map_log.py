"""The map's batch path and the map log (§5.2): what runs of readings leave, and how cheaply."""

from __future__ import annotations

import copy
from collections.abc import Callable
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from meltran_viz import Terrain, WalkParams, map_batch
from meltran_viz.ground_map import GroundMap
from meltran_viz.log import MapSnapshot, MapSnapshots, WalkLog
from meltran_viz.map_log import MapLog
from meltran_viz.map_snapshots import _RunSnapshots
from meltran_viz.noise_gauge import NoiseGauge
from meltran_viz.resources import preset_path
from meltran_viz.walk import Walker

S_X = 0.30  # [m] where the known start tread ends
D = 0.04  # [m] eq (12) half width
THRESHOLD = 0.004  # [m] on |dy| of eq (11)
PERIOD = 0.01  # [s]


def _fed(rows: list[tuple[float, float, float]], batched: bool, size: int = 20) -> tuple[GroundMap, WalkLog]:
    """A map and its log after the readings ``rows`` (t [s], x [m], z [m]; NaN: no echo), in batches of ``size``."""
    gmap = GroundMap(D, THRESHOLD, (-D, S_X, 0.0), max_gap=0.022, margin=0.005)
    log = WalkLog()
    maps = MapLog(log, gmap)
    for k in range(0, len(rows), size):
        ts, xs, zs = ([r[i] for r in rows[k : k + size]] for i in range(3))
        (gmap.add_readings if batched else gmap.add_readings_one_by_one)(ts, xs, zs, maps)
    return gmap, log


def _flat(n: int, step: float = 0.003) -> list[tuple[float, float, float]]:
    return [(k * PERIOD, S_X + step * k, 0.0) for k in range(1, n)]


def test_a_runs_snapshots_are_one_record_until_read_and_read_as_snapshots() -> None:
    """The snapshots a run of readings logs (``MapLog.run``) go into the log as one record for the run
    (``MapSnapshots.extend_run``), not an object per snapshot; read (by index, slice or iteration, in the
    original or in a copy) each becomes a ``MapSnapshot`` equal to the one-by-one log's, the same object on
    every read after, and a copy of the log shares the record."""
    rows = _flat(400)  # (a snapshot a reading: more than a chunk of them)
    _, log = _fed(rows, batched=True)
    _, ref = _fed(rows, batched=False)
    maps = log.maps
    assert isinstance(maps, MapSnapshots) and len(maps) == len(ref.maps) > 300
    records = [s for chunk in maps._chunks for s in chunk if s.__class__ is _RunSnapshots]
    assert len(records) > 300 and len({id(r) for r in records}) <= 25  # a record per run, not per snapshot
    twin = copy.deepcopy(log)
    assert twin.maps._chunks[0] is maps._chunks[0]  # the full chunk (and its records) shared
    assert [m.astuple() for m in twin.maps] == [m.astuple() for m in ref.maps]
    assert maps[50] == ref.maps[50] and maps[50] is maps[50] and maps[40:60] == ref.maps[40:60]
    assert list(maps) == list(ref.maps) and all(isinstance(m, MapSnapshot) for m in maps)
    assert log.map_at(1.0) == ref.map_at(1.0)
    with pytest.raises(IndexError):
        maps[len(maps)]


def test_the_reading_that_ends_a_run_goes_alone_without_a_second_look() -> None:
    """A run that ends at a reading whose own tests would end a run started there (a reading without echo, a
    hole, a jump no step explains) hands that reading to the one-by-one path at once (``RunPlan.next_alone``):
    ``run_end`` is not asked again there, nor where its first test fails (a reading without echo, the chain
    held open or too short for eq 11: ``add_readings`` tells so first), and the map and its log are those of
    the readings one by one."""
    rows = _flat(40)
    rows[15] = (rows[15][0], float("nan"), float("nan"))  # no echo
    rows[30] = (rows[30][0], rows[30][1] + 0.05, 0.0)  # far off the chain: a hole
    starts: list[int] = []
    run_end = map_batch.run_end

    def counted(gm: GroundMap, i: int, *rest: list[float]) -> map_batch.RunPlan:
        starts.append(i)
        return run_end(gm, i, *rest)

    map_batch.run_end = counted  # type: ignore[assignment]
    try:
        gmap, log = _fed(rows, batched=True, size=40)
    finally:
        map_batch.run_end = run_end  # type: ignore[assignment]
    ref_map, ref_log = _fed(rows, batched=False, size=40)
    # readings 0, 1 (a chain too short for eq 11) alone unasked, the run from 2 to the lost reading 15, which goes
    # alone unasked; 16 (the chain held open) alone unasked; the run from 17 to the hole at 30, alone unasked; the
    # chain restarted there, 31-33 alone unasked (too short for eq 11); then the run from 34
    assert starts == [2, 17, 34]
    assert [m.astuple() for m in log.maps] == [m.astuple() for m in ref_log.maps]
    assert list(gmap.profile) == list(ref_map.profile) and gmap.landing_area_map() == ref_map.landing_area_map()


def test_a_run_stopped_by_a_band_hands_its_next_reading_over_without_another_look() -> None:
    """Where a run stops short of the ground where M's end would reach a band or M gets a new interval
    (``frontier_limit``), the reading there goes alone at once (``RunPlan.next_alone``), M's end moving with
    the run or not: over the paper's stairs no ``run_end`` is asked right where the run before it stopped
    only to find no run there, and the walk logs what the reference engine logs (tests/test_engine.py)."""
    looks: list[tuple[int, int, int]] = []  # (i, the plan's end, the end of the run before, or -1)
    run_end = map_batch.run_end
    last = [-1]

    def counted(gm: GroundMap, i: int, *rest: list[float]) -> map_batch.RunPlan:
        plan = run_end(gm, i, *rest)
        looks.append((i, plan.end, last[0]))
        last[0] = plan.end if plan.end > i else -1
        return plan

    add_readings = GroundMap.add_readings

    def fresh(gm: GroundMap, *args: Any) -> None:
        last[0] = -1  # (a new stretch: its indices start again)
        add_readings(gm, *args)

    map_batch.run_end, GroundMap.add_readings = counted, fresh  # type: ignore[assignment, method-assign]
    try:
        walker = Walker(Terrain.load(preset_path("paper_stairs")), WalkParams(), seed=0)
        walker.run()
    finally:
        map_batch.run_end, GroundMap.add_readings = run_end, add_readings  # type: ignore[assignment, method-assign]
    assert walker.outcome == "goal" and len(looks) > 30
    assert not [look for look in looks if look[0] == look[2] and look[1] == look[0]]


def test_readings_without_an_echo_in_a_row_only_count_at_once() -> None:
    """Readings without an echo in a row (a ditch) are counted at once (``GroundMap.add_no_echoes``): none goes
    through the one-by-one path or ``run_end``, the map log hears of them once (they change nothing it looks
    at), and the map, its counts and its log are those of the readings one by one."""
    rows = _flat(60)
    for k in range(20, 31):
        rows[k] = (rows[k][0], float("nan"), float("nan"))
    alone: list[float] = []
    heard: list[float | None] = []
    add_alone, reading = GroundMap._add_alone, MapLog.reading

    def spied_alone(gm: GroundMap, t: float, x: float, z: float, observer: Any) -> None:
        alone.append(x)
        add_alone(gm, t, x, z, observer)

    def spied_reading(maps: MapLog, t: float, x: float | None) -> None:
        heard.append(x)
        reading(maps, t, x)

    GroundMap._add_alone, MapLog.reading = spied_alone, spied_reading  # type: ignore[method-assign]
    try:
        gmap, log = _fed(rows, batched=True, size=60)
    finally:
        GroundMap._add_alone, MapLog.reading = add_alone, reading  # type: ignore[method-assign]
    ref_map, ref_log = _fed(rows, batched=False, size=60)
    assert not [x for x in alone if x != x] and heard.count(None) == 1
    assert (gmap.no_echoes, gmap._holes.readings, gmap._holes.run) == (11, 59, 0)
    assert (gmap.no_echoes, gmap._holes.readings, gmap._holes.lost) == (
        ref_map.no_echoes,
        ref_map._holes.readings,
        ref_map._holes.lost,
    )
    assert [m.astuple() for m in log.maps] == [m.astuple() for m in ref_log.maps]
    assert list(gmap.profile) == list(ref_map.profile) and gmap.landing_area_map() == ref_map.landing_area_map()


def test_the_first_snapshot_has_a_height_for_each_landing_interval_after_a_lost_first_reading() -> None:
    """When the walk's first reading gives no echo, the first snapshot (logged before any echo) still holds
    the whole of M with a height per interval, as the exact log does; the runs after it, which share its
    heights, then log what the readings one by one log."""
    rows = _flat(60)
    rows.insert(0, (0.0, float("nan"), float("nan")))
    for batched in (True, False):
        _, log = _fed(rows, batched=batched, size=1)
        first = log.maps[0]
        assert len(first.heights) == len(first.landing) == 1 and first.heights[0] == 0.0
    exact_log = WalkLog()
    gmap = GroundMap(D, THRESHOLD, (-D, S_X, 0.0), max_gap=0.022, margin=0.005)
    gmap.add_readings_one_by_one(*([r[i] for r in rows] for i in range(3)), MapLog(exact_log, gmap, exact=True))
    _, log = _fed(rows, batched=True, size=1)
    _, ref = _fed(rows, batched=False, size=1)
    assert [m.astuple() for m in log.maps] == [m.astuple() for m in ref.maps]
    assert log.maps[0].astuple() == exact_log.maps[0].astuple()


@settings(max_examples=200, deadline=None)
@given(
    kept=st.lists(st.floats(-0.01, 0.01), max_size=300),
    fresh=st.lists(st.floats(-0.01, 0.01), min_size=1, max_size=70),
    zeros=st.integers(0, 300),
)
def test_a_surely_quiet_re_estimate_is_quiet(kept: list[float], fresh: list[float], zeros: int) -> None:
    """``map_batch._surely_quiet_after`` (run_end's test of the bounds at the noise's re-estimate, without
    copying the gauge) says True only where the copy ``peek`` would make is quiet at the gauge's floor."""
    floor = 0.5 * THRESHOLD
    gauge = NoiseGauge(floor)
    gauge.add_many([0.0] * zeros + kept)
    if map_batch._surely_quiet_after(gauge, fresh, floor):
        assert gauge.peek(fresh).quiet(floor)
    assert not map_batch._surely_quiet_after(gauge, fresh, 2 * floor)  # another floor: not told here


def test_a_run_across_re_estimates_neither_copies_the_gauge_nor_recomputes_its_bounds() -> None:
    """On plain ground with nothing proposed, runs across the noise's re-estimates make no copy of the gauge
    (``NoiseGauge.peek``: nobody reads the re-estimate's sigma, the count over its cut tells the bounds stay),
    and a run that follows the last with no reading in between takes the bounds and M's limit it left
    (``GroundMap._run_tail``) instead of computing them again; the map and log are those one by one."""
    rows = [(k * PERIOD, S_X + 0.003 * k, 0.0003 * ((k * 7) % 3)) for k in range(1, 400)]
    calls = {"peek": 0, "bounds": 0, "limit": 0}
    saved = NoiseGauge.peek, map_batch.quiet_bounds, map_batch.frontier_limit

    def count(name: str, f: Callable[..., Any]) -> Callable[..., Any]:
        def counted(*args: Any) -> Any:
            calls[name] += 1
            return f(*args)

        return counted

    NoiseGauge.peek = count("peek", saved[0])  # type: ignore[method-assign]
    map_batch.quiet_bounds = count("bounds", saved[1])
    map_batch.frontier_limit = count("limit", saved[2])
    try:
        gmap, log = _fed(rows, batched=True, size=20)
    finally:
        NoiseGauge.peek, map_batch.quiet_bounds, map_batch.frontier_limit = saved  # type: ignore[method-assign]
    ref_map, ref_log = _fed(rows, batched=False, size=20)
    assert calls["peek"] == 0 and calls["bounds"] <= 3 and calls["limit"] <= 3, calls
    assert [m.astuple() for m in log.maps] == [m.astuple() for m in ref_log.maps]
    assert list(gmap.profile) == list(ref_map.profile) and gmap.noise.sigma == ref_map.noise.sigma > 0
