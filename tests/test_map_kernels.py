"""The map path's compiled kernels (meltran_viz/_c/maps.c) against the Python code they mirror, bit for bit.

Each kernel is run next to its Python twin (the module's ``_K`` set to None) on the same inputs: random readings
through the whole batch path (map, profile, log), ``run_end`` at every reading of random maps, the sorted
points' inserts and the map log's snapshot picks on random lists; and bad arguments raise, never crash."""

from __future__ import annotations

import contextlib
import math
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from test_ground_map import S_X, THRESHOLD, D, fed, readings

from meltran_viz import chunked, ground_map, map_batch, map_log, map_points, native, noise_gauge
from meltran_viz.ground_map import GroundMap
from meltran_viz.map_log import SNAPSHOT_RESOLUTION, snapshots_due
from meltran_viz.map_points import SortedPoints

K = native.load("maps")
pytestmark = pytest.mark.skipif(K is None, reason="the maps kernel is not built here (or MELTRAN_NATIVE=0)")
MODULES = (chunked, ground_map, map_batch, map_log, map_points, noise_gauge)  # every module that calls the maps kernel


def _without_kernels(monkeypatch: pytest.MonkeyPatch) -> None:
    for module in MODULES:
        monkeypatch.setattr(module, "_K", None)


def _batches(rows: list[tuple[float, float, float]], cuts: list[int]) -> list[list[tuple[float, float, float]]]:
    out, i = [], 0
    for size in cuts * 40:
        if i >= len(rows):
            break
        out.append(rows[i : i + size])
        i += size
    out.append(rows[i:])
    return out


@settings(max_examples=60, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    noise=st.sampled_from([0.0, 0.0, 0.0002, 0.001, 0.002]),
    dropout=st.sampled_from([0.0, 0.0, 0.05, 0.2]),
    back=st.sampled_from([0.0, 0.3]),
    cuts=st.lists(st.integers(1, 60), min_size=1, max_size=40),
)
def test_the_batch_path_on_kernels_is_the_batch_path_in_python(
    seed: int, noise: float, dropout: float, back: float, cuts: list[int]
) -> None:
    """Random readings in random batches (steps, ditches, noise up to 2 mm, dropouts up to 20 %, re-scans): the
    map, its profile, M and the map log are the same with the kernels as on the Python code alone."""
    batches = _batches(readings(seed, noise, dropout, back, 700), cuts)
    with_kernels = fed(batches, batched=True)
    with pytest.MonkeyPatch.context() as mp:
        _without_kernels(mp)
        assert fed(batches, batched=True) == with_kernels


def _slots(value: Any) -> Any:
    """A gauge (or its lazy sigma) as the values of its slots, for ``==``."""
    slots = getattr(type(value), "__slots__", None)
    return value if slots is None else (type(value).__name__, *(_slots(getattr(value, s)) for s in slots))


def _plan_fields(plan: map_batch.RunPlan) -> tuple[Any, ...]:
    gauge = None if plan.probe is None else (_slots(plan.probe[0]), plan.probe[1])
    return (*plan[:5], gauge, *plan[6:])


@settings(max_examples=40, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    noise=st.sampled_from([0.0, 0.0002, 0.001, 0.002]),
    dropout=st.sampled_from([0.0, 0.05, 0.2]),
    back=st.sampled_from([0.0, 0.3]),
)
def test_run_end_with_its_kernel_finds_what_run_end_in_python_finds(
    seed: int, noise: float, dropout: float, back: float
) -> None:
    """``run_end`` (its loop over plain readings in C) at every reading of random walks over a map, asked for
    the 30 readings from there: the same plan (end, frontier ends, eq 11's values, differences, the noise
    gauge it peeked, flags, bounds, limit) as with the loop in Python, and the map left as it was."""
    rows = readings(seed, noise, dropout, back, 400)
    gmap = GroundMap(D, THRESHOLD, (-D, S_X, 0.0), max_gap=0.022, margin=0.005)
    xs, zs = [r[1] for r in rows], [r[2] for r in rows]
    for i, (t, x, z) in enumerate(rows):
        window_x, window_z = xs[i : i + 30], zs[i : i + 30]
        fast = map_batch.run_end(gmap, 0, window_x, window_z)
        with pytest.MonkeyPatch.context() as mp:
            mp.setattr(map_batch, "_K", None)
            slow = map_batch.run_end(gmap, 0, window_x, window_z)
        assert _plan_fields(fast) == _plan_fields(slow)
        assert [id(e) for e in fast.ends] == [id(e) for e in slow.ends]  # the readings' own x objects kept
        gmap._add_alone(t, x, z, None)


_X = st.one_of(
    st.floats(-2.0, 2.0),
    st.sampled_from([0.0, -0.0, 0.5, 1.0, math.inf, -math.inf, math.nan]),
    st.integers(-2, 2),
)


@settings(max_examples=400, deadline=None)
@given(
    tail=st.lists(st.one_of(st.floats(-2.0, 2.0), st.sampled_from([0.0, -0.0, 0.5, 1.0])), max_size=30),
    new=st.lists(_X, min_size=1, max_size=25),
    bound=st.sampled_from([-math.inf, -1.0, 0.0, 0.5]),
    sorted_new=st.booleans(),
    unsorted_tail=st.booleans(),
)
def test_insert_many_with_its_kernel_is_insert_many_in_python(
    tail: list[float], new: list[Any], bound: float, sorted_new: bool, unsorted_tail: bool
) -> None:
    """``SortedPoints.insert_many`` on tails with equal x, signed zeros and points behind the frozen bound,
    new points in or out of order with ints, infinities and NaN among them: the same points in the same order
    (the same objects) and the same answer as in Python; the kernel declines (the Python code takes over)
    where it cannot mirror the sort."""
    if sorted_new and not any(isinstance(v, float) and v != v for v in new):
        new = sorted(new)
    tail = [t for t in tail if t >= bound]
    if not unsorted_tail:  # (the live tail's invariant; out of order, the kernel leaves it to the Python sort)
        tail.sort()
    heights = [float(k) for k in range(len(new))]
    tail_z = [float(-k) for k in range(len(tail))]

    def made() -> SortedPoints:
        points = SortedPoints()
        points._x = list(tail)
        points._z = list(tail_z)
        points.bound = bound
        if bound != -math.inf:  # a frozen chunk at the bound, for ``_thaw``
            points._chunks_x, points._chunks_z = [(bound,)], [(9.0,)]
        return points

    fast, slow = made(), made()
    got = fast.insert_many(new, heights)
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(map_points, "_K", None)
        expected = slow.insert_many(new, heights)
    assert got == expected
    assert [id(v) for v in fast._x] == [id(v) for v in slow._x]
    assert [id(v) for v in fast._z] == [id(v) for v in slow._z]
    assert (fast.bound, fast._chunks_x, fast._chunks_z) == (slow.bound, slow._chunks_x, slow._chunks_z)


@settings(max_examples=300, deadline=None)
@given(
    ends=st.lists(st.one_of(st.floats(0.0, 1.0), st.sampled_from([0.25, 0.251, 0.2525, math.nan])), max_size=40),
    gap=st.sampled_from([0.045, 0.0, -0.001]),
    prev=st.sampled_from([0.2, 0.205, math.nan, -math.inf]),
    logged=st.sampled_from([0.2, 0.21, 0.0]),
)
def test_snapshot_picks_in_c_are_the_python_loops(ends: list[float], gap: float, prev: float, logged: float) -> None:
    """``MapLog.run``'s picks (``snapshots_due``) in C and in Python: the same readings, ends and last pick, NaN
    ends included (a NaN end always moved, and is never over the resolution)."""
    got = K.snapshots_due(ends, gap, prev, logged, SNAPSHOT_RESOLUTION)
    expected = snapshots_due(ends, gap, prev, logged, SNAPSHOT_RESOLUTION)
    assert repr(got) == repr(expected)


def test_the_kernels_refuse_bad_arguments() -> None:
    """Wrong counts, types or lengths raise a Python exception (no crash, nothing changed)."""
    with pytest.raises(TypeError, match="27 arguments"):
        K.plain_run([], [])
    args: list[Any] = [[0.1], [0.0], 0, 1, 0.0, 0.0, 0.0, 1.0, 0.045, 0.01, 0.002, 0.008, 0.0, 0.0, 0.0, [], [], []]
    args += [99, 0, 0, 0, 0, 0.0005, True, 32, 256]  # the noise gauge's re-estimate far off
    for k, bad in ((0, (0.1,)), (1, "z"), (15, None), (2, 0.5), (4, "px")):
        wrong = list(args)
        wrong[k] = bad
        with pytest.raises(TypeError):
            K.plain_run(*wrong)
    with pytest.raises(ValueError):
        K.plain_run(*args[:2], -1, *args[3:])
    ends: list[float] = []
    state = (0.095, *args[5:15])  # px 5 mm behind the first reading
    assert K.plain_run([0.1, 0.105], [0.0], 0, 5, *state, ends, [], [], *args[18:])[0] == 1  # zs short: stops
    assert ends == [0.1]
    with pytest.raises(TypeError, match="5 arguments"):
        K.snapshots_due([0.1], 0.0)
    with pytest.raises(TypeError):
        K.snapshots_due((0.1,), 0.0, 0.0, 0.0, 0.002)
    with pytest.raises(TypeError):
        K.snapshots_due(["a"], 0.0, 0.0, 0.0, 0.002)
    with pytest.raises(TypeError, match="5 arguments"):
        K.merge_points([], [])
    with pytest.raises(TypeError):
        K.merge_points([], [], (0.1,), [0.0], 0.0)
    xs: list[float] = [0.0]
    assert K.merge_points(xs, [0.0], [0.1, 0.2], [0.0], -math.inf) is False  # unequal lengths: Python's to say
    assert xs == [0.0]


_DIFF = st.one_of(
    st.floats(-0.01, 0.01),
    st.sampled_from([0.0, -0.0, 0.0011, -0.0011, 0.004, math.nan, math.inf]),
)


@settings(max_examples=300, deadline=None)
@given(
    history=st.lists(_DIFF, max_size=400),
    diffs=st.lists(st.one_of(_DIFF, st.integers(-1, 1)), max_size=80),
    floor=st.sampled_from([None, 0.002, 0.0005]),
)
def test_the_noise_gauges_batches_in_c_are_those_in_python(
    history: list[float], diffs: list[Any], floor: float | None
) -> None:
    """``NoiseGauge.add_many`` and ``peek`` (``noise_take`` in C) after any history of differences (re-estimates
    every 32, the window of 256 dropped from, the count over the quiet cut): the same gauge as ``_take`` in
    Python leaves (every slot: the differences kept, the counts, sigma and its lazy form), the peeked one's
    original unchanged; ints among the differences left to Python."""
    from meltran_viz.noise_gauge import NoiseGauge

    def made() -> NoiseGauge:
        gauge = NoiseGauge(floor)
        for d in history:
            gauge.add(d)
        return gauge

    fast, slow = made(), made()
    peeked = fast.peek(diffs)
    fast.add_many(diffs)
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(noise_gauge, "_K", None)
        expected_peek = slow.peek(diffs)
        assert repr(_slots(made())) == repr(_slots(slow))  # (peek changes nothing)
        slow.add_many(diffs)
    assert repr(_slots(peeked)) == repr(_slots(expected_peek))
    assert repr(_slots(fast)) == repr(_slots(slow))
    assert repr((fast.quiet(0.002), fast.sigma)) == repr((slow.quiet(0.002), slow.sigma))


def test_noise_take_refuses_bad_arguments() -> None:
    with pytest.raises(TypeError, match="9 arguments"):
        K.noise_take([], [])
    with pytest.raises(TypeError):
        K.noise_take((), [], 0.1, 0, 0, 0, 32, 256, True)
    with pytest.raises(ValueError):
        K.noise_take([], [0.1], 0.1, 0, 0, 0, 0, 256, True)
    with pytest.raises(ValueError):
        K.noise_take([], [0.1], 0.1, -1, 0, 0, 32, 256, True)
    kept: list[Any] = ["a", 0.1]
    assert K.noise_take(kept, [0.1], 0.1, 0, 0, 0, 32, 1, True) is None  # "a" dropped: left to Python, unchanged
    assert kept == ["a", 0.1]
    assert K.noise_take(kept, [0.1], 0.1, 0, 0, 0, 32, 256, True) == (["a", 0.1, 0.1], 1, False, 0, 0)  # kept
    assert K.noise_take([0.5] * 3, [0.2, -0.3], 0.25, 31, 1, 1, 32, 2, False) == ([0.5, 0.2, 0.3], 1, True, 0, 1)


_Y = st.one_of(st.floats(-0.05, 0.05), st.sampled_from([0.0, -0.0, 0.01, 0.02, math.nan, math.inf, -math.inf]))


@settings(max_examples=500, deadline=None)
@given(
    x=st.lists(st.one_of(_Y, st.integers(0, 2)), min_size=0, max_size=7),
    y=st.lists(_Y, min_size=0, max_size=7),
    as_tuples=st.booleans(),
)
def test_the_jump_bracket_in_c_is_eq_11s_in_python(x: list[Any], y: list[float], as_tuples: bool) -> None:
    """``maps.c``'s ``jump_bracket`` against ``map_equations.jump_bracket`` (eq 11's window, eq 12's samples):
    equal jumps (the first), NaN and infinite heights, signed zeros, the same x objects; where it declines
    (fewer than four samples, ints) the callers ask the Python function."""
    from meltran_viz.map_equations import jump_bracket

    xs, ys = (tuple(x), tuple(y)) if as_tuples else (x, y)
    got = K.jump_bracket(xs, ys)
    if got is None:
        assert len(x) < 4 or len(y) < 4 or not all(isinstance(v, float) for v in [*x[-4:], *y[-4:]])
        return
    expected = jump_bracket(xs, ys)
    assert got[0] is expected[0] and got[1] is expected[1]
    with pytest.raises(TypeError):
        K.jump_bracket(iter(x), y)


@settings(max_examples=400, deadline=None)
@given(values=st.lists(st.one_of(_Y, st.integers(-1, 1)), max_size=30))
def test_min_max_in_c_is_min_and_max(values: list[Any]) -> None:
    """``maps.c``'s ``min_max`` against the builtins: the same objects (signed zeros, NaN first or later,
    infinities); None (the builtins then) for an empty list or one with ints."""
    got = K.min_max(values)
    if got is None:
        assert not values or not all(isinstance(v, float) for v in values)
        return
    assert got[0] is min(values) and got[1] is max(values)
    with pytest.raises(TypeError):
        K.min_max(tuple(values))


@settings(max_examples=300, deadline=None)
@given(before=st.lists(st.integers(0, 700), max_size=4), n=st.integers(0, 700))
def test_a_runs_record_in_c_fills_the_chunks_as_put_does(before: list[int], n: int) -> None:
    """``Chunked._put_repeated`` (``put_repeated`` in C) after any appends and runs: the same chunks, the same
    objects, the same length as ``_put([item] * n)``; bad arguments raise."""
    from meltran_viz.chunked import Chunked

    item = object()

    def made() -> Chunked[object]:
        store: Chunked[object] = Chunked()
        for k, size in enumerate(before):
            store.extend([k] * size) if k % 2 else store._put_repeated(k, size)
        return store

    fast, slow = made(), made()
    fast._put_repeated(item, n)
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(chunked, "_K", None)
        slow._put_repeated(item, n)
    assert [[id(v) for v in c] for c in fast._chunks] == [[id(v) for v in c] for c in slow._chunks]
    assert len(fast) == len(slow) == sum(before) + n
    with pytest.raises(TypeError):
        K.put_repeated([(1,)], item, 1, 256)  # a chunk that is not a list
    with pytest.raises(ValueError):
        K.put_repeated([], item, -1, 256)


@settings(max_examples=500, deadline=None)
@given(
    gaps=st.lists(st.sampled_from([0.0, 0.001, 0.003, 0.004, 0.01]), min_size=0, max_size=90),
    heights=st.lists(st.one_of(st.floats(-0.01, 0.03), st.sampled_from([0.0, -0.0, 0.012, math.nan])), max_size=90),
    lo=st.floats(0.0, 0.3),
    width=st.sampled_from([0.0, 0.003, 0.01]),
    x=st.floats(0.0, 0.5),
    known=st.sampled_from([None, (0.05, 0.0), (0.2, 0.01)]),
    cover=st.sampled_from([None, (), ((-0.1, 0.12), (0.14, 0.6)), ((0.0, 0.35),)]),
    dropout=st.sampled_from([0.0, 0.2, 0.3, 0.6, math.nan]),
    threshold=st.sampled_from([0.004, 0.002]),
)
def test_the_early_verdict_in_c_is_the_judges_in_python(
    gaps: list[float],
    heights: list[float],
    lo: float,
    width: float,
    x: float,
    known: tuple[float, float] | None,
    cover: tuple[tuple[float, float], ...] | None,
    dropout: float,
    threshold: float,
) -> None:
    """``StepJudge._verdict`` with its start in C (``early_verdict``) and in Python, on random sorted heights
    (equal x, NaN heights, signed zeros), proposals, the known tread's end within reach or not, holes in the
    scanned ground on either side or none, dropouts widening the window: the same verdict (or error)."""
    from itertools import accumulate

    from meltran_viz import step_judge
    from meltran_viz.map_cover import Cover
    from meltran_viz.step_judge import StepJudge

    xs = [0.02 + v for v in accumulate(gaps)] if gaps else []
    zs = (heights * (len(xs) // max(len(heights), 1) + 1))[: len(xs)] if heights else [0.0] * len(xs)
    judge = StepJudge(threshold, 0.005, known)
    judge.dropout = dropout
    if cover is not None:
        judge.scanned = Cover()
        for a, b in cover:
            judge.scanned.add(a, b)

    def verdict() -> str:
        try:
            return repr(judge._verdict(lo, lo + width, x, xs, zs))
        except ValueError as error:  # (NaN heights: the full verdict's ties may be none, in either)
            return f"raises {error}"

    got = verdict()
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(step_judge, "_K", None)
        assert got == verdict()


def test_early_verdict_refuses_bad_arguments() -> None:
    args: list[Any] = [[0.1], [0.0], 0.0, 0.01, 0.0, 0.07, 0.14, 0.0, None, None, 0.006, 12, 6]
    with pytest.raises(TypeError, match="13 arguments"):
        K.early_verdict(*args[:5])
    for k, bad in ((0, (0.1,)), (1, None), (2, "lo"), (7, "d"), (9, (0.0,)), (9, [0.0, 1.0]), (11, 1.5)):
        wrong = list(args)
        wrong[k] = bad
        with pytest.raises(TypeError):
            K.early_verdict(*wrong)
    assert K.early_verdict([0.1, "a"], [0.0, 0.0], *args[2:]) is True  # not floats: the Python code's


@settings(max_examples=500, deadline=None)
@given(
    gaps=st.lists(st.sampled_from([0.0, 0.001, 0.003, 0.004]), min_size=1, max_size=70),
    heights=st.lists(st.one_of(st.floats(-0.01, 0.03), st.sampled_from([0.0, -0.0, 0.012, math.nan])), min_size=1),
    back=st.integers(9, 16),
    first=st.integers(0, 40),
    count=st.integers(1, 30),
    centre=st.floats(0.0, 0.3),
)
def test_the_best_split_in_c_is_the_judges_in_python(
    gaps: list[float], heights: list[float], back: int, first: int, count: int, centre: float
) -> None:
    """``step_judge._best_split`` with its loop in C (``best_split``) and in Python: the same split and the same
    differences of means, equal ones (repeated heights: the nearest to the centre, the first), NaN heights,
    signed zeros, index ranges reaching past the lists (the Python code then: the same answer or error)."""
    from itertools import accumulate

    from meltran_viz import step_judge
    from meltran_viz.step_judge import _best_split

    xs = [0.02 + v for v in accumulate(gaps)]
    zs = (heights * (len(xs) // len(heights) + 1))[: len(xs)]
    splits, i0 = range(first, first + count), first - back  # (12 heights behind the first split: i0 = first - 12)

    def split() -> str:
        try:
            return repr(_best_split(xs, zs, i0, splits, centre))
        except (ValueError, IndexError) as error:
            return f"raises {type(error).__name__}"

    got = split()
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(step_judge, "_K", None)
        assert got == split()
    with pytest.raises(TypeError, match="7 arguments"):
        K.best_split(xs, zs)


_ANY = st.one_of(
    st.none(),
    st.integers(-3, 3),
    st.sampled_from([2**70, -(2**70)]),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=2),
    st.lists(st.one_of(st.floats(-1.0, 1.0), st.integers(-2, 2), st.none()), max_size=6),
    st.tuples(st.floats(-1.0, 1.0), st.floats(-1.0, 1.0)),
)
_ARITY = {
    "plain_run": 27, "merge_points": 5, "noise_take": 9, "early_verdict": 13, "best_split": 7,
    "jump_bracket": 2, "snapshots_due": 5, "put_repeated": 4, "min_max": 1, "refresh": 9,
}  # fmt: skip


@settings(max_examples=600, deadline=None)
@given(name=st.sampled_from(sorted(_ARITY)), args=st.lists(_ANY, min_size=27, max_size=27))
def test_the_kernels_survive_any_arguments(name: str, args: list[Any]) -> None:
    """Any mix of wrong types, lengths, huge or negative integers, NaN: a result or a Python exception, never a
    crash (a crash would end the test process)."""
    function = getattr(K, name)
    with contextlib.suppress(TypeError, ValueError, IndexError, OverflowError):
        function(*args[: _ARITY[name]])


_FLOATS = st.lists(st.one_of(st.floats(-1.0, 1.0), st.sampled_from([math.nan, 0.0])), max_size=12)
_INDEX = st.integers(-40, 40)


@settings(max_examples=600, deadline=None)
@given(xs=_FLOATS, zs=_FLOATS, more=_FLOATS, index=st.lists(_INDEX, min_size=8, max_size=8))
def test_the_kernels_survive_any_indices(xs: list[float], zs: list[float], more: list[float], index: list[int]) -> None:
    """Lists of floats (NaN among them) of any lengths with any indices and counts, negative ones included: a
    result or a Python exception, never a read past a list."""
    j, stop, at, m, new, over, size, k = index
    calls = [
        lambda: K.plain_run(xs, zs, j, stop, 0.0, -1.0, 0.0, 1.0, 0.04, 0.5, 0.5, 0.5, 0.0, 0.0, 0.0, [], [],
                            list(more), at, m, new, over, size, 0.001, True, 32 if k <= 0 else k, 256),
        lambda: K.merge_points(list(xs), list(zs), list(more), list(more), -math.inf),
        lambda: K.noise_take(list(xs), list(more), 0.001, new, over, m, k, size, k % 2 == 0),
        lambda: K.early_verdict(sorted(x for x in xs if x == x), zs, 0.1, 0.2, 0.15, 0.07, 0.14, 0.2, None,
                                (0.0, 1.0), 0.006, k, j),
        lambda: K.best_split(sorted(x for x in xs if x == x), zs, j, stop, at, k, 0.1),
        lambda: K.put_repeated([list(xs)], None, new, k),
    ]  # fmt: skip
    for call in calls:
        with contextlib.suppress(TypeError, ValueError, IndexError):
            call()


def _disjoint(cuts: list[float]) -> list[tuple[float, float]]:
    """Sorted, disjoint intervals from the sorted points ``cuts``, taken in pairs (touching ones kept apart)."""
    points = sorted(set(cuts))
    return [(points[k], points[k + 1]) for k in range(0, len(points) - 1, 2)]


_EDGE = st.one_of(st.floats(0.0, 1.0), st.sampled_from([0.0, 0.1, 0.2, 0.25, 0.5, -0.0]))


@settings(max_examples=500, deadline=None)
@given(
    scanned=st.lists(_EDGE, max_size=12),
    inhibited=st.lists(_EDGE, max_size=8),
    pending=st.lists(st.tuples(_EDGE, _EDGE), max_size=3),
    m=st.lists(_EDGE, max_size=14),
    lo=_EDGE,
    width=st.sampled_from([0.0, 0.01, 0.05, 0.3, 1.0]),
)
def test_m_refreshed_in_c_is_m_refreshed_in_python(
    scanned: list[float],
    inhibited: list[float],
    pending: list[tuple[float, float]],
    m: list[float],
    lo: float,
    width: float,
) -> None:
    """``GroundMap._refresh`` (``refresh`` in C) on random scanned ground, bands confirmed and proposed, and
    any M before (pieces cut at the window's ends, touching ones, a window over nothing): the same M, the same
    count of its changes, as in Python."""
    from meltran_viz.map_cover import Cover

    def made() -> GroundMap:
        gmap = GroundMap(D, THRESHOLD, (-D, S_X, 0.0), max_gap=0.022, margin=0.005)
        gmap._scanned, gmap._inhibited = Cover(), Cover()
        for a, b in _disjoint(scanned):
            gmap._scanned.add(a, b)
        for a, b in _disjoint(inhibited):
            gmap._inhibited.add(a, b)
        gmap._steps.pending = [(min(p), max(p)) for p in pending]
        gmap._m = _disjoint(m)
        return gmap

    fast, slow = made(), made()
    fast._refresh(lo, lo + width)
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(ground_map, "_K", None)
        slow._refresh(lo, lo + width)
    assert repr(fast._m) == repr(slow._m)
    assert fast.landing_changes == slow.landing_changes
    assert K.refresh([(0.0, math.nan)], [0.0], [1.0], 0.0, 1.0, 0.01, [], [], []) is None  # NaN: Python's
    assert K.refresh([], [0.0], [1.0], 0.0, 1.0, 0.01, [], [], [(0.5, "a")]) is None  # not a float: Python's
    with pytest.raises(TypeError):
        K.refresh((), [], [], 0.0, 1.0, 0.01, [], [], [])
