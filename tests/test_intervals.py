"""IntervalSet: unit cases and property tests against a brute-force reference on a fine grid."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from meltran_viz.errors import ParameterError
from meltran_viz.intervals import IntervalSet
from meltran_viz.map_cover import Cover

# Endpoints on multiples of 1/8 and the probe grid on multiples of 1/16 are exact binary fractions,
# so the reference and the class agree exactly, ends included.
EIGHTHS = st.integers(min_value=0, max_value=32).map(lambda k: k / 8)
SHIFTS = st.integers(min_value=-8, max_value=8).map(lambda k: k / 8)
RAW = st.lists(st.tuples(EIGHTHS, EIGHTHS), max_size=8)
GRID = [k / 16 for k in range(-40, 100)]
PROPERTY = settings(max_examples=80, deadline=None)


def member(raw: list[tuple[float, float]], x: float) -> bool:
    return any(a <= x <= b for a, b in raw)


def in_interior(raw: list[tuple[float, float]], x: float) -> bool:
    """x in the interior of the union of the raw intervals (touching pieces join)."""
    eps = 1 / 64
    return member(raw, x - eps) and member(raw, x) and member(raw, x + eps)


def assert_normal(s: IntervalSet) -> None:
    for a, b in s:
        assert a <= b
    for (_, b), (c, _) in zip(s.intervals, s.intervals[1:], strict=False):
        assert b < c


def test_normalises_sorts_merges_and_drops_empty() -> None:
    """Intervals are sorted, overlapping and touching ones merge, a > b is dropped, points stay."""
    s = IntervalSet([(3, 4), (1, 2), (2, 2.5), (5, 4), (6, 6), (0.5, 1.2)])
    assert s.intervals == ((0.5, 2.5), (3.0, 4.0), (6.0, 6.0))
    assert len(s) == 3 and bool(s) and not IntervalSet()
    assert IntervalSet.of(2, 1) == IntervalSet()
    assert IntervalSet.of(1, 1).intervals == ((1.0, 1.0),)


def test_dunder_methods_and_conversions() -> None:
    """Iteration, equality, hashing, repr, to_list and total_length agree with the intervals."""
    s = IntervalSet([(0, 1), (2, 3.5)])
    assert list(s) == [(0.0, 1.0), (2.0, 3.5)]
    assert s == IntervalSet([(2, 3.5), (0, 1)]) and s != IntervalSet([(0, 1)])
    assert hash(s) == hash(IntervalSet([(0, 1), (2, 3.5)]))
    assert repr(s) == "IntervalSet({[0, 1], [2, 3.5]})"
    assert s.to_list() == [[0.0, 1.0], [2.0, 3.5]]
    assert s.total_length() == pytest.approx(2.5)
    assert (s == [(0, 1)]) is False


def test_set_operations_examples() -> None:
    """Union, intersection (touching ends give a point) and difference on small cases."""
    a, b = IntervalSet([(0, 2), (4, 6)]), IntervalSet([(1, 4)])
    assert (a | b).intervals == ((0.0, 6.0),)
    assert (a & b).intervals == ((1.0, 2.0), (4.0, 4.0))
    assert (a - b).intervals == ((0.0, 1.0), (4.0, 6.0))
    assert (b - a).intervals == ((2.0, 4.0),)


def test_difference_removes_interiors_only() -> None:
    """Removing [a, b] from [c, e] keeps the closed pieces [c, a] and [b, e]; a point removes nothing."""
    whole = IntervalSet.of(0, 1)
    assert (whole - IntervalSet.of(0.25, 0.5)).intervals == ((0.0, 0.25), (0.5, 1.0))
    assert (whole - IntervalSet.of(0.5, 0.5)) == whole
    assert (whole - IntervalSet.of(0, 0.5)).intervals == ((0.0, 0.0), (0.5, 1.0))
    assert (whole - IntervalSet.of(-1, 2)) == IntervalSet()
    assert (whole - IntervalSet([(0.1, 0.2), (0.3, 0.4)])).intervals == ((0, 0.1), (0.2, 0.3), (0.4, 1))


def test_minkowski_reachable_and_erode() -> None:
    """Minkowski sums shift and widen (also negative); reachable goes forward or backward; erode shrinks."""
    s = IntervalSet([(0.0, 0.125), (0.375, 0.5)])
    assert s.minkowski(0.125, 0.25) == IntervalSet([(0.125, 0.375), (0.5, 0.75)])
    assert s.minkowski(-0.5, -0.5) == IntervalSet([(-0.5, -0.375), (-0.125, 0.0)])
    assert s.minkowski(0, 0.25).intervals == ((0.0, 0.75),)
    assert s.reachable(0.10, 0.16) == s.minkowski(0.10, 0.16)
    assert s.reachable(0.10, 0.16, backward=True) == s.minkowski(-0.16, -0.10)
    assert s.erode(0.03125) == IntervalSet([(0.03125, 0.09375), (0.40625, 0.46875)])
    assert s.erode(0.0625) == IntervalSet([(0.0625, 0.0625), (0.4375, 0.4375)])
    assert s.erode(0.07) == IntervalSet()
    assert s.erode(-0.125) == IntervalSet([(-0.125, 0.625)])


def test_closest_and_contains() -> None:
    """closest returns the target inside the set, else the nearer end (lower on a tie); None if empty."""
    s = IntervalSet([(0, 1), (3, 4)])
    assert s.closest(0.5) == 0.5
    assert s.closest(1.5) == 1.0
    assert s.closest(2.5) == 3.0
    assert s.closest(2.0) == 1.0
    assert s.closest(-7) == 0.0 and s.closest(9) == 4.0
    assert IntervalSet().closest(1.0) is None
    assert s.contains(1.0) and s.contains(3.0) and 0.5 in s
    assert not s.contains(2.0) and not IntervalSet().contains(0.0)


def test_bad_arguments_raise_parameter_error() -> None:
    """NaN endpoints and reversed step ranges are refused with ParameterError."""
    with pytest.raises(ParameterError):
        IntervalSet([(float("nan"), 1.0)])
    with pytest.raises(ParameterError):
        IntervalSet.of(0.0, float("nan"))
    with pytest.raises(ParameterError):
        IntervalSet.of(0, 1).minkowski(0.2, 0.1)
    with pytest.raises(ParameterError):
        IntervalSet.of(0, 1).reachable(0.16, 0.10)


@PROPERTY
@given(RAW)
def test_normalisation_keeps_the_points(raw: list[tuple[float, float]]) -> None:
    """The normalised set is sorted, disjoint, non-touching and holds exactly the raw points."""
    s = IntervalSet(raw)
    assert_normal(s)
    assert all(s.contains(x) == member(raw, x) for x in GRID)


@PROPERTY
@given(RAW, RAW)
def test_union_intersection_difference_match_reference(
    raw_a: list[tuple[float, float]], raw_b: list[tuple[float, float]]
) -> None:
    """|, & and - agree with pointwise or / and / and-not-interior on every grid point."""
    a, b = IntervalSet(raw_a), IntervalSet(raw_b)
    union, inter, diff = a | b, a & b, a - b
    for s in (union, inter, diff):
        assert_normal(s)
    for x in GRID:
        in_a, in_b = member(raw_a, x), member(raw_b, x)
        assert union.contains(x) == (in_a or in_b)
        assert inter.contains(x) == (in_a and in_b)
        assert diff.contains(x) == (in_a and not in_interior(raw_b, x)), x


@PROPERTY
@given(RAW, SHIFTS, SHIFTS)
def test_minkowski_matches_reference(raw: list[tuple[float, float]], s1: float, s2: float) -> None:
    """x is in A + [lo, hi] exactly when some point of A lies in [x - hi, x - lo]."""
    lo, hi = min(s1, s2), max(s1, s2)
    m = IntervalSet(raw).minkowski(lo, hi)
    assert_normal(m)
    for x in GRID:
        assert m.contains(x) == any(a <= b and a <= x - lo and x - hi <= b for a, b in raw), x
    assert IntervalSet(raw).reachable(lo, hi, backward=True) == IntervalSet(raw).minkowski(-hi, -lo)


@PROPERTY
@given(RAW, st.integers(min_value=-40, max_value=100).map(lambda k: k / 16))
def test_closest_matches_reference(raw: list[tuple[float, float]], target: float) -> None:
    """closest lies in the set and no point of the set (ends or grid) is nearer to the target."""
    s = IntervalSet(raw)
    p = s.closest(target)
    if not raw or all(a > b for a, b in raw):
        assert p is None
        return
    assert p is not None and s.contains(p)
    candidates = [x for x in GRID if member(raw, x)] + [v for a, b in raw if a <= b for v in (a, b)]
    assert abs(p - target) <= min(abs(x - target) for x in candidates)


@PROPERTY
@given(RAW, st.integers(min_value=0, max_value=8).map(lambda k: k / 16))
def test_erode_matches_reference(raw: list[tuple[float, float]], r: float) -> None:
    """Eroding by r keeps exactly the points whose r-neighbourhood lies in one interval of the set."""
    s = IntervalSet(raw)
    e = s.erode(r)
    assert_normal(e)
    for x in GRID:
        assert e.contains(x) == any(a + r <= x <= b - r for a, b in s), x


LONG = st.lists(st.tuples(EIGHTHS, EIGHTHS), min_size=30, max_size=80)


@PROPERTY
@given(LONG, st.lists(st.tuples(EIGHTHS, EIGHTHS), min_size=1, max_size=2), st.booleans())
def test_intersection_of_a_long_set_with_a_short_one_matches_reference(
    raw_long: list[tuple[float, float]], raw_short: list[tuple[float, float]], flip: bool
) -> None:
    """& of a set many times longer than the other (cut to the other's span first) agrees with pointwise and,
    either way round, and with the plain interval-by-interval merge."""
    a, b = IntervalSet(raw_long), IntervalSet(raw_short)
    if len(a) <= 8 * len(b):  # make the long set long enough to be cut
        a = IntervalSet((x / 16 + 0.01 * k, x / 16 + 0.01 * k + 0.002) for k, x in enumerate(range(0, 800, 8)))
    inter = b & a if flip else a & b
    assert_normal(inter)
    for x in GRID:
        assert inter.contains(x) == (a.contains(x) and b.contains(x)), x
    plain = IntervalSet(p for p in ((max(c, e), min(d, f)) for c, d in a for e, f in b) if p[0] <= p[1])
    assert inter == plain


@PROPERTY
@given(RAW, EIGHTHS, EIGHTHS)
def test_window_keeps_whole_the_intervals_meeting_it(raw: list[tuple[float, float]], lo: float, hi: float) -> None:
    """``window(lo, hi)`` holds exactly the intervals that meet [lo, hi], unchanged, and the same product
    with any set inside [lo, hi]."""
    s = IntervalSet(raw)
    w = s.window(lo, hi)
    assert w.intervals == tuple(i for i in s if i[1] >= lo and i[0] <= hi)
    if lo <= hi:
        assert s & IntervalSet.of(lo, hi) == w & IntervalSet.of(lo, hi)


@settings(max_examples=200, deadline=None)
@given(
    adds=st.lists(st.tuples(st.integers(0, 60), st.integers(0, 8)), min_size=0, max_size=25),
    lo=st.integers(-5, 70),
    width=st.integers(0, 30),
)
def test_a_cover_finds_the_intervals_meeting_a_window_and_splits_where_asked(
    adds: list[tuple[int, int]], lo: int, width: int
) -> None:
    """``Cover.overlapping`` (two bisections and one slice) gives the intervals that meet [lo, hi] in order,
    ``Cover.split`` those ending before x and the rest, as a plain filter over all of them does."""
    cover = Cover()
    for a, w in adds:
        cover.add(0.01 * a, 0.01 * (a + w))
    every = list(cover.to_set())
    x0, x1 = 0.01 * lo, 0.01 * (lo + width)
    assert cover.overlapping(x0, x1) == [(a, b) for a, b in every if b >= x0 and a <= x1]
    head, tail = cover.split(x0)
    assert (list(head), tail) == ([(a, b) for a, b in every if b < x0], [(a, b) for a, b in every if b >= x0])
