"""The map's batch path (§5): runs of plain readings taken in at once, equal to one by one.

``GroundMap.add_readings`` lands here. Most readings are plain: an echo right
after an echo, extending the scan frontier, with nothing for eq (11) or a jump
to propose and no proposal to judge. A run of them changes the map in a way
known in advance (the profile grows, the scanned frontier and M's end follow
it), so it goes at once; every other reading goes through
``GroundMap.add_echo`` / ``add_no_echo`` as before. The one-by-one path is the
reference (``GroundMap.add_readings_one_by_one``; tests/test_ground_map.py).
"""

from __future__ import annotations

import math
from bisect import bisect_left, bisect_right
from collections.abc import Sequence
from typing import TYPE_CHECKING, NamedTuple, Protocol

from . import native
from .map_cover import PAD
from .map_equations import inhibited_band, jump_bracket
from .map_points import KEEP
from .noise_gauge import NOISE_EVERY, NOISE_SAMPLES, PROPOSE_LEVEL, WIDE_HALF, LazySigma, NoiseGauge

if TYPE_CHECKING:
    from .ground_map import GroundMap

# A run's |dy| stays within PROPOSE_LEVEL of eq (11)'s threshold (``quiet_bounds``) but where it ``repeats`` a
# proposal, so its samples flag no step there (``take_run``) only while that level is below 1.
assert PROPOSE_LEVEL < 1.0, "map_batch.take_run flags no step in a quiet run: it needs PROPOSE_LEVEL < 1"

_K = native.load("maps")  # run_end's loop over plain readings in C (meltran_viz/_c/maps.c), or None


class Run(NamedTuple):
    """Readings the map took in at once (``GroundMap.add_readings``): echoes on the growing scan frontier only."""

    t: list[float]  # [s]
    x: list[float]  # [m] each echo's x
    scan_end: list[float]  # [m] the end of the last scanned interval after each reading
    land_gap: float | None  # [m] M's last interval ends this far behind each ``scan_end`` (None: M did not change)


class RunPlan(NamedTuple):
    """What ``run_end`` found of the readings i..end-1 that may go at once, for ``take_run``."""

    end: int  # [-] the index after the run's last reading (= i: no run)
    ends: list[float]  # [m] the end of the scanned frontier after each reading
    dy: list[float]  # [m] eq (11) at each reading
    moves: bool  # whether M's last interval follows the frontier (``frontier_limit``)
    diffs: list[float]  # [m] the height differences of consecutive echoes over the run
    probe: tuple[NoiseGauge, int] | None  # the noise gauge after the run's first m diffs, and m (re-estimated)
    flagged: bool  # whether eq (11) may exceed its threshold in the run (``repeats``): the samples' step flags
    bounds: tuple[float, float] | None  # [m] ``quiet_bounds`` over the run (they hold after it: ``take_run``)
    limit: float | None  # [m] ``frontier_limit`` where M's end moves (it holds after the run), else None
    next_alone: bool  # whether reading ``end`` goes alone: it surely starts no run (the judge decides there,
    # ``StepJudge.waits``; or the test that ended the run fails again from there, ``run_end``), or M changes there


_tuple_new = tuple.__new__  # a named tuple made without its __new__'s frame (the same tuple; runs make ~1,900 a walk)


def _no_run(i: int) -> RunPlan:
    """No run from reading i."""
    return _tuple_new(RunPlan, (i, [], [], False, [], None, False, None, None, False))


class ReadingObserver(Protocol):
    """What follows the map's readings (the recorder's map log)."""

    def reading(self, t: float, x: float | None) -> None:
        """After one reading taken alone at time t [s] (x [m]; None: no echo; after readings without an echo
        in a row, once, at the first: they change none of the maps, ``GroundMap.add_no_echoes``)."""

    def can_run(self, lo: float, moves: bool) -> bool:
        """Whether a run whose readings reach down to x = lo [m] may go at once (``moves``: M's end moves)."""

    def run(self, run: Run) -> None:
        """After a run of readings taken at once."""


def add_readings(
    gm: GroundMap,
    ts: Sequence[float],
    xs: Sequence[float],
    zs: Sequence[float],
    observer: ReadingObserver | None = None,
) -> None:
    """Readings at times ts [s]: echoes at (xs, zs) [m], NaN for no echo; exactly ``add_echo`` /
    ``add_no_echo`` one by one.

    Runs of plain readings go at once: echoes right after echoes (within ``HoleRule.sure``) that
    extend the last scanned interval, with nothing for eq (11) or a jump to propose (``quiet_bounds``)
    but a step already proposed (``repeats``), no proposal the judge would decide on them
    (``StepJudge.watched``, ``StepJudge.patience``, ``StepJudge.waits``), no band
    where M's end would move, and the noise re-estimated on the way (``NoiseGauge.peek``) leaving those
    bounds as they were. The rest go one by one, but the readings without an echo in a row, which only
    count (``GroundMap.add_no_echoes``). ``observer`` hears of each (``reading``; once of those without
    an echo in a row) or of each run (``run``, if its ``can_run`` agrees). Lists given may be kept (the
    profile's columns, the log's run records): the caller must not change them after.
    """
    tl = ts if ts.__class__ is list else list(ts)  # (their slices: new lists)
    xl = xs if xs.__class__ is list else list(xs)
    zl = zs if zs.__class__ is list else list(zs)
    n = len(tl)
    i = 0
    holes, cz = gm._holes, gm._chain_z
    while i < n:
        x = xl[i]
        if x != x:  # no echo: the readings without one in a row at once
            j = i + 1
            while j < n and xl[j] != xl[j]:
                j += 1
            gm.add_no_echoes(j - i)
            if observer is not None:
                observer.reading(tl[i], None)  # (no echo changes nothing it looks at: once for them all)
            i = j
            continue
        if holes.run or len(cz) < 3:  # (``run_end``'s first test, before its call)
            gm._add_alone(tl[i], x, zl[i], observer)
            i += 1
            continue
        plan = run_end(gm, i, xl, zl)
        j = plan.end
        if j > i:
            whole = i == 0 and j == n  # (most stretches: the lists themselves, no copies)
            run_x = xl if whole else xl[i:j]
            both = _K.min_max(run_x) if _K is not None and observer is not None else None  # (in C: maps.c)
            if observer is None or observer.can_run(min(run_x) if both is None else both[0], plan.moves):
                run = take_run(gm, tl if whole else tl[i:j], run_x, zl if whole else zl[i:j], plan)
                if observer is not None:
                    observer.run(run)
                i = j
                if not plan.next_alone or xl[i] != xl[i]:
                    continue  # else reading j goes alone: run_end from it would find no run
        gm._add_alone(tl[i], xl[i], zl[i], observer)
        i += 1


def quiet_bounds(gm: GroundMap, noise: NoiseGauge | None = None) -> tuple[float, float] | None:
    """(largest |dy| of eq 11, largest jump between consecutive echoes) [m] for which ``_proposals``
    proposes nothing, whatever else the chain holds, under the noise ``noise`` measures (the map's
    gauge by default); None if no such bounds are simple (noise beyond eq 11's floor lets the wide
    window propose)."""
    floor = PROPOSE_LEVEL * gm.step_threshold
    if not (noise or gm.noise).quiet(floor):
        return None
    return floor, 2.0 * gm.step_threshold


def run_end(gm: GroundMap, i: int, xs: Sequence[float], zs: Sequence[float]) -> RunPlan:
    """The run of readings i..j-1 that may go at once from the map's state now (``RunPlan``; end = i: none).

    A reading near a proposal (``StepJudge.watched``) joins the run while ``StepJudge.patience`` says the
    judge surely waits, then while ``StepJudge.waits`` finds that it would, on the points and noise and
    dropout estimates the map would have after it (``_Judged``)."""
    x, cz = xs[i], gm._chain_z
    if gm._holes.run or len(cz) < 3 or x != x:
        return _no_run(i)
    frontier, px = gm._scanned.last(), gm._chain_x[-1]
    tail, limit = gm._run_tail, None
    bounds: tuple[float, float] | None
    if tail is not None and tail[0] == gm._holes.readings:  # no reading since the last run: what held after it
        bounds, limit = tail[1], tail[2]
    else:
        bounds = quiet_bounds(gm)
    if frontier is None or not frontier[0] <= px <= frontier[1] or bounds is None:
        return _no_run(i)
    s, e = frontier
    z3, z2, z1 = cz[-3:]
    z = zs[i]  # the first reading's own tests first: they end most runs that do not start
    sure = gm._holes.sure
    if not (abs(x - px) <= sure and x >= s):
        return _no_run(i)
    quiet = abs(z - z1) <= bounds[1] and abs((z + z1 - z2 - z3) / 4.0) <= bounds[0]  # eq (11): step_indicator_of
    if not quiet and not repeats(gm, (gm._chain_x[-3], gm._chain_x[-2], px, x), (z3, z2, z1, z)):
        return _no_run(i)
    watched = gm._steps.watched()
    patience = gm._steps.patience(gm.judged_points()[0]) if watched else 0  # samples near proposals the run may take
    judged = _Judged(gm, i, xs, zs, patience) if watched else None
    moves = limit is not None
    if limit is None:
        limit, moves = frontier_limit(gm, s, e)
        if limit is None:
            return _no_run(i)
    top_dy, top_jump = bounds
    r = gm._r
    low_gap, low_dy, low_jump = -sure, -top_dy, -top_jump
    ends: list[float] = []
    dys: list[float] = []
    diffs: list[float] = []
    probe: tuple[NoiseGauge, int] | None = None  # (the gauge after the run's first m diffs, m): re-estimated
    at = i + NOISE_EVERY - 1 - gm.noise._new  # the reading whose difference makes the gauge re-estimate (``room``)
    flagged = next_alone = False
    add_end, add_dy, add_diff = ends.append, dys.append, diffs.append
    n = len(xs)
    watch = i if judged is not None else at  # from this reading on, each looks at the noise or the judge
    kernel = _K if judged is None and xs.__class__ is list and zs.__class__ is list else None
    j = i
    while j < n:
        if kernel is not None:  # the plain readings, in C: as the body below takes them (no judge watching)
            noise = probe[0] if probe else gm.noise
            j, e, px, z1, z2, z3, at = kernel.plain_run(
                xs, zs, j, n, px, s, e, limit, r, sure, top_dy, top_jump, z1, z2, z3, ends, dys, diffs,
                at, probe[1] if probe else 0, noise._new, noise._over, len(noise._diffs), noise._cut,
                noise.floor == top_dy, NOISE_EVERY, NOISE_SAMPLES,
            )  # fmt: skip
            watch = at
            if j == n:
                break
        x = xs[j]
        if not (low_gap <= x - px <= sure and x >= s):  # a hole (or no echo: NaN), or behind the frontier interval
            next_alone = True  # the run leaves px and s as they are: run_end from j fails this test again
            break
        z = zs[j]
        diff = z - z1
        dy = (z + z1 - z2 - z3) / 4.0  # eq (11), as ``step_indicator_of``
        if not (low_dy <= dy <= top_dy and low_jump <= diff <= top_jump):
            x3, x2 = [*gm._chain_x[-3:], *xs[i:j]][-3:-1]  # the two chain echoes before px
            if not repeats(gm, (x3, x2, px, x), (z3, z2, z1, z)):
                next_alone = True  # the run changes neither the chain's last heights nor the proposals: again
                break
            flagged = True
        if x > e:
            if x - r >= limit:  # M's end would reach a band (or M a new interval): one by one
                next_alone = True  # it changes M: one by one (where M has nothing there, a run from it would
                # mostly stop there at once too; alone, the reading is taken in exactly either way)
                break
            e = x
        if j >= watch:  # the noise re-estimated here (j == at), or a proposal the judge may decide
            noise, peeked = probe[0] if probe else gm.noise, False
            if j == at:
                fresh = [*diffs[probe[1] :], diff] if probe else [*diffs, diff]
                if judged is not None or not _surely_quiet_after(noise, fresh, top_dy):  # (else no sigma is read)
                    noise, peeked = noise.peek(fresh), True
                    if quiet_bounds(gm, noise) != bounds:
                        break
            if judged is not None and not judged.ok(j, x, noise, watched):
                next_alone = True  # the judge decides at reading j: it goes alone next (``add_readings``)
                break
            if j == at:
                at += NOISE_EVERY
                if peeked:
                    probe = (noise, j - i + 1)
                if judged is None:
                    watch = at
        add_end(e)
        add_dy(dy)
        add_diff(diff)
        z3, z2, z1, px = z2, z1, z, x
        j += 1
    return _tuple_new(
        RunPlan, (j, ends, dys, moves, diffs, probe, flagged, bounds, limit if moves else None, next_alone)
    )


def _surely_quiet_after(noise: NoiseGauge, diffs: list[float], floor: float) -> bool:
    """True if ``noise.peek(diffs)`` (a re-estimate among them) is surely quiet at ``floor`` [m] (its own:
    ``NoiseGauge.quiet``), told without the copy: fewer of all its differences over the cut than it takes to
    put the re-estimate's median over it (they bound those of its window); False: ask ``peek``. ``add_many``
    of the same differences later, in one go or in parts, leaves the gauge as the peeked one (``take_run``)."""
    total = noise._new + len(diffs)
    if noise.floor != floor or total < NOISE_EVERY:
        return False
    cut = noise._cut
    over = noise._over + sum(map(cut.__lt__, map(abs, diffs)))
    n = min(len(noise._diffs) + len(diffs) - total % NOISE_EVERY, NOISE_SAMPLES)  # the re-estimate's window
    return over <= n - 1 - n // 2


def repeats(gm: GroundMap, x4: tuple[float, float, float, float], z4: tuple[float, float, float, float]) -> bool:
    """True if the step that eq (11) or the jump proposes at the newest of the four chain echoes (x4, z4) [m]
    (oldest first), with the noise quiet (``quiet_bounds``), is already proposed or inside a confirmed
    band: ``add_echo`` then changes nothing but the sample's step flag (``GroundMap._proposals``). Eq (11)
    fires on three or four echoes in a row at a step; only the first proposes it."""
    bracket = _K.jump_bracket(x4, z4) if _K is not None else None  # (in C: maps.c; None: the Python's to say)
    lo, hi = jump_bracket(x4, z4) if bracket is None else bracket
    return (lo, hi) in gm._steps.pending or gm._inhibited.covers(*inhibited_band(lo, hi, gm._r))


class _Judged:
    """The points the step judge would read after each reading of a run (``run_end``), built when first
    needed: the map's sorted points from the judge's reach behind the proposals on (all it reads,
    ``GroundMap.judged_points``), with the run's readings inserted as ``SortedPoints.insert`` would."""

    __slots__ = ("gm", "xs", "zs", "start", "done", "vx", "vz", "patience")

    def __init__(self, gm: GroundMap, i: int, xs: Sequence[float], zs: Sequence[float], patience: int) -> None:
        self.gm, self.xs, self.zs, self.start, self.done = gm, xs, zs, i, i  # readings i..done-1 are in vx, vz
        self.vx: list[float] | None = None
        self.vz: list[float] = []
        self.patience = patience  # [-] readings near the proposals the judge surely waits after

    def ok(self, j: int, x: float, noise: NoiseGauge, watched: list[tuple[float, float]]) -> bool:
        """True if reading j, at x [m], may join the run: away from every proposal (``watched``), or near one
        while the judge surely waits (``patience``) or would (``waits``, the noise then as ``noise`` measures)."""
        for a, b in watched:
            if a <= x <= b:
                break
        else:
            return True
        if self.patience:
            self.patience -= 1
            return True
        return self.waits(j, noise.later())

    def waits(self, j: int, sigma: float | LazySigma) -> bool:
        """True if the judge decides nothing after readings i..j (j the newest), the noise then ``sigma`` [m]
        (``NoiseGauge.later``: its median taken only if the judge reads it)."""
        gm = self.gm
        if self.vx is None:
            cut = min(gm._steps.pending)[0] - gm._steps.reach(0.0) - PAD
            px, pz = gm._points.read(cut)
            k = bisect_left(px, cut)
            self.vx, self.vz = px[k:], pz[k:]
        vx, vz = self.vx, self.vz
        for t in range(self.done, j + 1):
            x = self.xs[t]
            k = bisect_right(vx, x)
            vx.insert(k, x)
            vz.insert(k, self.zs[t])
        self.done = j + 1
        holes = gm._holes  # the dropout rate after the reading (``HoleRule.rate``; sure echoes: none lost)
        return gm._steps.waits(self.xs[j], vx, vz, sigma, holes.lost / (holes.readings + j + 1 - self.start))


def frontier_limit(gm: GroundMap, s: float, e: float) -> tuple[float | None, bool]:
    """(how far [m] M's end may follow the frontier, scanned up to e from s, before a band changes how;
    whether it moves).

    Moves: M's last interval ends at e - d - margin (it grows with the frontier until the next band
    starts). Else M has nothing there (it stays so until the ground past the bands over the frontier);
    the limit None if neither holds.
    """
    r, m = gm._r, gm._m
    c0 = e - r
    bands = gm.inhibited().intervals  # every band, cached: those wholly behind the frontier change nothing here
    if m and m[-1][1] == c0 and m[-1][0] <= c0:
        k = bisect_left(bands, (c0,))  # the first band starting at or after c0
        return (bands[k][0] if k < len(bands) else math.inf), True
    if m and m[-1][1] > c0:
        return None, False
    x = max(s + r, c0)
    for p, q in bands[max(bisect_left(bands, (x,)) - 1, 0) :]:  # from the last band starting before x
        if q <= x:
            continue
        if p < x:
            x = q
        else:
            break
    return (x if x > c0 else None), False


def take_run(gm: GroundMap, ts: list[float], xl: list[float], zl: list[float], plan: RunPlan) -> Run:
    """Take in readings ``run_end`` found plain (``plan``), at once (as ``add_echo`` one by one): the chain, the hole
    rule's count, the noise gauge, the profile's columns and the sorted points; the scanned ground grows to
    the run's frontier, and M's last interval with it where ``frontier_limit`` found it follows the frontier
    (M changes nowhere else: the local refresh ``add_echo`` does would give the same)."""
    n, r = len(ts), gm._r
    cx, cz = gm._chain_x, gm._chain_z  # (xl, zl: the run's lists, kept by the run's record and the profile)
    ends, dy, moves = plan.ends, plan.dy, plan.moves
    both = _K.min_max(xl) if _K is not None and xl.__class__ is list else None  # (min(xl) in C: maps.c)
    a, b = min(cx[-1], min(xl) if both is None else both[0]), max(cx[-1], ends[-1])
    gm._steps.dropout = gm._holes.sure_echoes(n)  # the dropout rate after them, as ``add_echo`` leaves it
    grew = gm._scanned.add(a, b)
    cx.extend(xl)
    cz.extend(zl)
    if len(cx) > 2 * WIDE_HALF:
        del cx[: len(cx) - 2 * WIDE_HALF], cz[: len(cz) - 2 * WIDE_HALF]
    done = 0
    if plan.probe is not None:  # the gauge ``run_end`` already took through the re-estimates: the rest
        gm.noise, done = plan.probe
    gm.noise.add_many(plan.diffs[done:])  # the judge's sigma is the next add_echo's to set: none reads it before
    # |dy| <= PROPOSE_LEVEL * threshold flags no step; a run with a step already proposed in it may (``repeats``)
    steps = [abs(d) > gm.step_threshold for d in dy] if plan.flagged else [False] * n
    gm.profile.extend_columns(ts, xl, zl, dy, steps)
    points = gm._points
    if points.insert_many(xl, zl) and points.may_freeze(ends[-1] - KEEP):  # (``_frozen_below`` is no farther)
        points.freeze(gm._frozen_below(ends[-1]))
    if grew and moves:  # M's last interval follows the frontier (``frontier_limit``): what _refresh gives
        m = gm._m
        m[-1] = (m[-1][0], b - r)
        gm.landing_changes += 1
    # else M has nothing there and the run's ground stays inside bands (``frontier_limit``): M is as it was
    # What holds for the next run while no reading comes in between (``run_end``): the noise was re-estimated
    # only where run_end checked that the bounds stay (no re-estimate after the last); where M's end follows the
    # frontier, it stops short of the same band (the first starting past it: the run's ends stopped short of it).
    gm._run_tail = (gm._holes.readings, plan.bounds, plan.limit) if plan.bounds is not None else None
    return _tuple_new(Run, (ts, xl, ends, r if moves and grew else None))
