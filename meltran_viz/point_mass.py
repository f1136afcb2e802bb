"""The point-mass plant of §4: eq (1) under the eq (2) ankle PID, advanced a whole stretch at once.

Between two events the closed loop is linear and time invariant, so a stretch is a product of
precomputed powers of its transition matrix (``closed_loop``), with single exact ticks only while the
ankle torque saturates. ``plant.py`` holds the interface (``Plant``) and the factory (``make_plant``).
"""

from __future__ import annotations

import bisect
import copy
import functools
import math
from typing import TYPE_CHECKING

import numpy as np

from . import native
from .controller import AnklePID
from .controller import Plant as PendulumBody
from .params import GRAVITY, WalkParams
from .plant import FALL_TRACKING, BodySample, Fall, Motion, PitchDeflection, Stretch, Trace, first_tick
from .records import maker

if TYPE_CHECKING:
    from .robot import MeltranModel

_K = native.load("loop")  # the compiled anchor (meltran_viz/_c/loop.c), or None: the numpy code below
_new_trace = maker(Trace)  # Trace(...) without the frozen __init__ (records.py)
_new_stretch = maker(Stretch)  # Stretch(...) without the frozen __init__ (records.py)
_trace_of = maker(Trace, positional=True)  # (motion, t, x_rel, vx, u1, q, v, tau, forces, x_ref, v_ref): a stretch's
_stretch_of = maker(Stretch, positional=True)  # (samples, end, trace, fall, tracking)


def _apply(table: np.ndarray, z: list[float], out: np.ndarray, scratch: np.ndarray | None = None) -> None:
    """``out = sum_i table[i] z[i]`` for a table (k, r, m) as plain products and sums in a fixed order
    (``scratch``, shaped as ``out``, holds each product: no temporary array).

    Bit for bit the same whatever m and the memory alignment (BLAS and SIMD
    reductions are not): a walk must not depend on where a caller paused it.
    """
    np.multiply(table[0], z[0], out=out)
    product = np.empty_like(out) if scratch is None else scratch
    for i in range(1, len(z)):
        np.multiply(table[i], z[i], out=product)
        out += product


def _dot(column: list[float], z: list[float]) -> float:
    """``sum_i column[i] z[i]`` for the 5 entries of a state, in ``_apply``'s order and arithmetic (left to
    right), for one number."""
    c0, c1, c2, c3, c4 = column
    z0, z1, z2, z3, z4 = z
    return c0 * z0 + c1 * z1 + c2 * z2 + c3 * z3 + c4 * z4


_CHUNK = 512  # [-] servo ticks advanced by one product of precomputed transition-matrix powers
_SHORT = 128  # [-] the ticks an anchor computes at first when its first stretch is at most half as long (a
# stretch that short is rarely followed by another from the same anchor: the rest when one is, ``grown``)
_top, _bottom = np.maximum.reduce, np.minimum.reduce  # an array's largest and smallest (ndarray.max less a frame)


@functools.lru_cache(maxsize=8)
def _clock(dt: float, size: int = 1 << 17) -> np.ndarray:
    """[s] k dt for the ticks k < size, as the servo loop computes them (read only): an anchor copies its
    ticks' times from here; past its end ``_clock(dt, 2 size)``."""
    times = np.arange(size) * dt
    times.flags.writeable = False
    return times


_ROWS = 7  # [-] the rows of a stretch's ticks: x, v, u1, x_ref, v_ref, |x_ref - x|, t (``_Anchor.block``)
_ERR, _T = 5, 6  # [-] the rows of |x_ref - x| [m] and of the time after the tick [s]


@functools.lru_cache(maxsize=16)
def closed_loop(
    k_p: float, k_d: float, k_i: float, dt: float, mass: float, y_c: float, t_c: float, hold: bool
) -> tuple[np.ndarray, np.ndarray]:
    """Eq (1) under the unsaturated eq (2) PID as one linear map per servo tick, and its powers.

    The state z = (x, v, I, x_ref, v_ref) [m, m/s, m s, m, m/s]: the CoM relative
    to the support foothold, the PID's integral, and the eq (3) reference at the
    tick's start. One tick: e = x_ref - x, I += e dt, u = kP e + kD (v_ref - v)
    + kI I, then eq (1) exactly over dt with u held (the pendulum of true mass
    and height), and the reference moves along its orbit (cosh/sinh of dt/T_c),
    or stays put when ``hold``. Returns (g, T): u = g . z for the tick that
    starts at z, and the rows of T (5, 6, _CHUNK) give, from the state z at an
    anchor tick, what the loop logs of the j-th tick after it (j < _CHUNK):
    ``sum_i T[i, :, j] z[i]`` = (x, v after it, u of it, x_ref, v_ref at its
    start, I after it), i.e. rows of Phi^(j+1), g Phi^j and Phi^j.
    """
    w = math.sqrt(GRAVITY / y_c)
    c, s = math.cosh(w * dt), math.sinh(w * dt)
    g = np.array([-k_p - k_i * dt, -k_d, k_i, k_p + k_i * dt, k_d])  # u = g . z
    integral = np.array([-dt, 0.0, 1.0, dt, 0.0])  # I' = integral . z
    eq = -g / (mass * GRAVITY)  # x_eq = -u / (m g)
    phi = np.zeros((5, 5))
    phi[0] = (1.0 - c) * eq
    phi[0, 0] += c
    phi[0, 1] += s / w
    phi[1] = -w * s * eq
    phi[1, 0] += w * s
    phi[1, 1] += c
    phi[2] = integral
    if hold:
        phi[3, 3] = phi[4, 4] = 1.0
    else:
        ch, sh = math.cosh(dt / t_c), math.sinh(dt / t_c)
        phi[3, 3:] = (ch, t_c * sh)
        phi[4, 3:] = (sh / t_c, ch)
    powers = np.empty((_CHUNK + 1, 5, 5))  # Phi^0 .. Phi^_CHUNK
    powers[0] = np.eye(5)
    for j in range(1, _CHUNK + 1):
        powers[j] = phi @ powers[j - 1]
    after, before = powers[1:], powers[:-1]
    rows = np.stack([after[:, 0], after[:, 1], g @ before, before[:, 3], before[:, 4], after[:, 2]], axis=1)
    return g, np.ascontiguousarray(rows.transpose(2, 1, 0))


def servo_tick(k_p: float, k_d: float, k_i: float, dt: float, mass: float, y_c: float, t_c: float) -> np.ndarray:
    """(3, 3): ``closed_loop``'s one-tick map Phi on (x, v, I) [m, m/s, m s] with the reference at rest, read
    from its table (checks.check_servo_loop: the unsaturated loop converges iff its spectral radius is < 1)."""
    with np.errstate(over="ignore", invalid="ignore"):  # an unstable loop's powers overflow: only Phi^1 is read
        table = closed_loop(k_p, k_d, k_i, dt, mass, y_c, t_c, True)[1]
    return np.ascontiguousarray(table[:3][:, [0, 1, 5], 0].T)  # rows x, v, I after the tick, from z's x, v, I


class PointMassPlant:
    """The paper's §4 model: eq (1) with the true mass and pendulum height under the eq (2) PID.

    The controller uses the nominal model (its mass for the torque limit
    |u1| <= m g d); the body has the mass and height errors of ``params``. Between
    two events the closed loop is linear and time invariant, so ``advance``
    moves a whole chunk of servo ticks with one product of precomputed powers of
    its transition matrix (``closed_loop``), falling back to single ticks only
    while the torque saturates. ``tick_by_tick=True`` runs the servo loop one
    tick at a time instead (the reference the regression tests compare with).
    """

    name = "point_mass"

    def __init__(
        self,
        params: WalkParams,
        model: MeltranModel,
        motion: Motion,
        pitch: PitchDeflection,
        *,
        tick_by_tick: bool = False,
    ) -> None:
        p = params
        self.dt = p.dt_control  # [s]
        self.t_c = p.t_c  # [s] of the reference (nominal y_c)
        self._pid = AnklePID(p.k_p, p.k_d, p.k_i, p.dt_control, mass=model.mass, d=model.d)
        self.body = PendulumBody(model.mass * (1.0 + p.mass_error), p.y_c * (1.0 + p.y_c_error), p.dt_control)
        self.pitch = pitch
        self.tick_by_tick = tick_by_tick
        self.k = 0  # [-] servo ticks so far (t = k dt)
        self._x_rel, self._v = motion.orbit.x_bar, 0.0  # [m], [m/s] at rest at the start
        self._x_ref, self._v_ref, self._u1 = self._x_rel, 0.0, 0.0  # of the last tick
        self.motion = motion
        self._anchor: _Anchor | None = None  # where the powers of the transition matrix start from
        self._at: tuple[_Anchor, int] | None = None  # the state is that after this tick of this anchor (``_settle``)
        self._tables: dict[bool, _Table] = {}  # hold -> closed_loop's table

    def _settle(self) -> None:
        """The state (x, v, u1, x_ref, v_ref and the PID's integral) read from the anchor tick a stretch ended on:
        a stretch only notes where it ended, for the next reader (most stretches are followed by another from
        the same anchor, or by an exchange that starts the integral again)."""
        at = self._at
        if at is not None:
            a, j = at
            self._x_rel, self._v, self._u1, self._x_ref, self._v_ref = a.block[:5, j].tolist()
            self._pid.integral = _dot(a.integral[j], a.z)  # [m s] after the tick (``integral_after``)
            self._at = None

    @property
    def pid(self) -> AnklePID:
        """The eq (2) PID (its integral after the last tick)."""
        self._settle()
        return self._pid

    @property
    def x_rel(self) -> float:
        """[m] the CoM relative to the support foothold, after the last tick."""
        self._settle()
        return self._x_rel

    @x_rel.setter
    def x_rel(self, value: float) -> None:
        self._settle()
        self._x_rel = value

    @property
    def v(self) -> float:
        """[m/s] the CoM's speed after the last tick."""
        self._settle()
        return self._v

    @v.setter
    def v(self, value: float) -> None:
        self._settle()
        self._v = value

    @property
    def u1(self) -> float:
        """[N m] the eq (2) torque of the last tick."""
        self._settle()
        return self._u1

    @property
    def x_ref(self) -> float:
        """[m] the eq (3) reference the last tick tracked."""
        self._settle()
        return self._x_ref

    @property
    def v_ref(self) -> float:
        """[m/s] the reference's speed the last tick tracked."""
        self._settle()
        return self._v_ref

    # -- the protocol
    def state(self) -> BodySample:
        """The state now (hip on the current motion's constraint line, pitch of the deflection)."""
        t = self.k * self.dt
        return BodySample(
            t, self.x_rel, self.v, self.motion.hip(t, self.x_rel), self.pitch.at(t), self.x_ref, self.v_ref, self.u1
        )

    def advance(self, until: float, motion: Motion, sample_times: np.ndarray) -> Stretch:
        """Follow ``motion`` to ``until`` [s] (a whole servo tick), or to the tick the CoM is lost."""
        self.motion = motion
        n = max(0, round(until / self.dt) - self.k)
        if not len(sample_times) and motion.hold_from is None and not self.tick_by_tick:
            quick = self._from_anchor(motion, n)
            if quick is not None:
                return quick
        if self.tick_by_tick:
            cols = np.empty((_ROWS, n))  # as _Anchor.block: x, v, u1, x_ref, v_ref, |x_ref - x|, t
            done = self._run_ticks(motion, cols, n)
        else:
            cols, done = self._run_batched(motion, n)
        k0 = self.k - done
        cols = cols[:, :done]
        t = cols[_T]
        x_rel, vx, u1, x_ref, v_ref = cols[0], cols[1], cols[2], cols[3], cols[4]
        trace = _new_trace(motion=motion, t=t, x_rel=x_rel, vx=vx, u1=u1, x_ref=x_ref, v_ref=v_ref, q=None, v=None,
                           tau=None, forces=None)  # fmt: skip
        fall = None
        if done < n:
            err = float(cols[_ERR, -1])
            x = motion.support[0] + self.x_rel
            fall = Fall(t[-1], "tracking", f"the centre of mass left its reference by {err * 100:.1f} cm", x)
        samples: tuple[BodySample, ...] = ()
        if len(sample_times):
            ticks = np.rint(np.asarray(sample_times) / self.dt).astype(int)
            samples = tuple(self._sample(trace, int(k) - k0 - 1) for k in ticks if k0 < k <= self.k)
        tracking = float(_top(cols[_ERR])) if done else None
        return _new_stretch(samples=samples, end=None, trace=trace, fall=fall, tracking=tracking)

    def push(self, impulse: float) -> None:
        """A horizontal impulse [N s] on the (true) mass, now."""
        self.v += impulse / self.body.mass
        self._anchor = None

    def exchange(self, motion: Motion) -> None:
        """Re-base x (and the last tick's reference) on the new support foothold of ``motion``; the PID's integral
        starts again (eq 2). An exchange on a sensing instant logs that sample after it: its x_ref must not jump."""
        shift = motion.support[0] - self.motion.support[0]
        self._settle()
        self._x_rel -= shift
        self._x_ref -= shift
        self._pid.reset()
        self.motion = motion
        self._anchor = None

    def _from_anchor(self, motion: Motion, n: int) -> Stretch | None:
        """The usual stretch at once: n > 0 ticks of one anchor's block (made here if the reference changed), no
        saturation and no lost CoM in it, the reference not holding (None: ``_run_batched`` does it).

        The same ticks, state and trace as ``_run_batched`` gives them (one ``_chunk`` of n ticks), with the
        checks and records of a stretch made once."""
        a, k = self._anchor, self.k
        if a is None or k - a.k >= _CHUNK or a.hold or (a.motion is not motion and not a.follows(motion)):
            if n <= 0:
                return None
            self._settle()
            a = self._anchor = self._new_anchor(k, self._x_rel, self._v, self._pid.integral, False, motion, n)
        o = k - a.k
        end = o + n
        if n <= 0 or end > 2 * _CHUNK:
            return None
        if end > a.size and a.size < _CHUNK:
            a = self._anchor = a.grown()
        if a.over or a.lost:
            return None
        a.motion = motion  # it follows this reference: the next stretch of the phase sees so at once
        if end > _CHUNK:
            return self._across(a, motion, o, n)
        self._at = (a, end - 1)  # the state after the last tick: read from there when asked (``_settle``)
        self.k = k + n
        if _K is not None:  # the same copy and largest error (loop.c's ``window`` mirrors the numpy lines)
            cols = np.empty((_ROWS, n))
            return self._stretch(motion, cols, _K.window(a.block, o, end, cols))
        return self._stretch(motion, a.block[:, o:end].copy())

    def _across(self, a: _Anchor, motion: Motion, o: int, n: int) -> Stretch | None:
        """A stretch from tick o of anchor ``a`` on past its _CHUNK ticks: its last ticks, then the first of the
        anchor at its end, made as ``_run_batched`` makes it (from the state after a's last tick and the
        reference then); None (and nothing changed) where that anchor saturates or loses the CoM."""
        m = o + n - _CHUNK  # [-] the ticks from the next anchor
        x, v = a.block[:2, _CHUNK - 1].tolist()
        b = self._new_anchor(a.k + _CHUNK, x, v, _dot(a.integral[_CHUNK - 1], a.z), False, motion, m)
        if b.over or b.lost:
            return None
        self._anchor = b
        cols = np.concatenate((a.block[:, o:], b.block[:, :m]), axis=1)
        self._at = (b, m - 1)
        self.k += n
        return self._stretch(motion, cols)

    def _new_anchor(self, k: int, x: float, v: float, integral: float, hold: bool, motion: Motion, n: int) -> _Anchor:
        """An anchor at tick k from the state there (x [m], v [m/s], the PID's integral [m s]) and ``motion``'s
        reference then, its block sized for the n ticks asked of it now (grown when more are)."""
        x_ref, v_ref = motion.reference(k * self.dt)
        size = _SHORT if 2 * n <= _SHORT else _CHUNK
        z = [x, v, integral, x_ref, v_ref]
        return _Anchor(k, z, hold, motion, self._table(hold), self._pid.u_max, self.dt, size)

    def _stretch(self, motion: Motion, cols: np.ndarray, top: float | None = None) -> Stretch:
        """The stretch of the ticks ``cols`` (``_Anchor.block``'s rows, a copy of its own) from one anchor or two;
        ``top``: their largest |x_ref - x| [m] if known."""
        trace = _trace_of(motion, cols[_T], cols[0], cols[1], cols[2], None, None, None, None, cols[3], cols[4])
        return _stretch_of((), None, trace, None, float(_top(cols[_ERR])) if top is None else top)

    # -- the servo loop
    def _sample(self, trace: Trace, i: int) -> BodySample:
        t = float(trace.t[i])
        x = float(trace.x_rel[i])
        assert trace.x_ref is not None and trace.v_ref is not None
        hip, pitch = trace.motion.hip(t, x), self.pitch.at(t)
        return BodySample(
            t, x, float(trace.vx[i]), hip, pitch, float(trace.x_ref[i]), float(trace.v_ref[i]), float(trace.u1[i])
        )

    def _tick(self, motion: Motion) -> float:
        """One servo cycle exactly as eq (2) then eq (1); returns |x_ref - x| after it."""
        x_ref, v_ref = motion.reference(self.k * self.dt)
        u1 = self._pid.torque(x_ref, v_ref, self._x_rel, self._v)  # eq (2)
        self._x_rel, self._v = self.body.step(self._x_rel, self._v, u1)  # eq (1)
        self.k += 1
        self._x_ref, self._v_ref, self._u1 = x_ref, v_ref, u1
        return abs(x_ref - self._x_rel)

    def _keep(self, cols: np.ndarray, j: int, err: float) -> None:
        cols[:, j] = (self._x_rel, self._v, self._u1, self._x_ref, self._v_ref, err, self.k * self.dt)

    def _run_ticks(self, motion: Motion, cols: np.ndarray, n: int) -> int:
        self._settle()
        for j in range(n):
            err = self._tick(motion)
            self._keep(cols, j, err)
            if err > FALL_TRACKING:
                return j + 1
        return n

    def _run_batched(self, motion: Motion, n: int) -> tuple[np.ndarray, int]:
        """Advance n ticks in chunks of matrix powers; single ticks where the torque saturates. Returns the
        ticks' columns (``_Anchor.block``'s rows) and how many were done (fewer: the CoM was lost)."""
        self._settle()
        j = 0
        cols: np.ndarray | None = None
        while j < n:
            t = self.k * self.dt
            hold = motion.hold_from is not None and t >= motion.hold_from
            m = min(n - j, _CHUNK)
            if not hold and motion.hold_from is not None:  # the reference switches to holding at a tick start
                m = min(m, first_tick(motion.hold_from, self.dt, self.k) - self.k)
            a, o, got = self._chunk(motion, hold, m)
            done = abs(got)
            if j == 0 and (done == n or got < 0):  # the whole stretch from one anchor: one copy of its ticks
                return a.block[:, o : o + done].copy(), done
            if cols is None:
                cols = np.empty((_ROWS, n))
            cols[:, j : j + done] = a.block[:, o : o + done]
            if got < 0:  # the CoM was lost at tick j + done - 1
                return cols, j + done
            if got == 0:  # the torque saturates at once: one exact tick
                self._anchor = None
                err = self._tick(motion)
                self._keep(cols, j, err)
                j += 1
                if err > FALL_TRACKING:
                    return cols, j
            j += done
        return (cols if cols is not None else np.empty((_ROWS, 0))), n

    def _chunk(self, motion: Motion, hold: bool, m: int) -> tuple[_Anchor, int, int]:
        """Up to m ticks by powers of the transition matrix: (the anchor, the offset of the first tick in it,
        ticks done; -done if the CoM was lost).

        The powers apply to the state at an anchor tick (where the reference, its
        mode or the state last changed, or every _CHUNK ticks since), so the result
        does not depend on where callers stopped in between.
        """
        a = self._anchor
        if a is None or self.k - a.k >= _CHUNK or a.hold != hold or not a.follows(motion):
            state = self._x_rel, self._v, self._pid.integral  # (settled: ``_run_batched``)
            a = self._anchor = self._new_anchor(self.k, *state, hold, motion, m)
        o = self.k - a.k
        end = min(o + m, _CHUNK)
        if end > a.size:
            a = self._anchor = a.grown()
        lost = False
        if a.over or a.lost:  # rare: the torque saturates or the CoM is lost somewhere in this block
            saturated = _first_from(a.over, o)
            if saturated < end:
                end = saturated
                if end == o:
                    return a, o, 0
            lost = _first_from(a.lost, o) < end
            if lost:
                end = _first_from(a.lost, o) + 1
        m = end - o
        self._x_rel, self._v, self._u1, self._x_ref, self._v_ref = a.block[:5, end - 1].tolist()
        self._pid.integral = _dot(a.integral[end - 1], a.z)  # [m s] after the last tick (``integral_after``)
        self.k += m
        return a, o, -m if lost else m

    def _table(self, hold: bool) -> _Table:
        """The transition table of ``closed_loop`` for this plant, in the parts an anchor uses (kept per plant)."""
        table = self._tables.get(hold)
        if table is None:
            pid, body = self._pid, self.body
            full = closed_loop(pid.k_p, pid.k_d, pid.k_i, self.dt, body.mass, body.y_c, self.t_c, hold)[1]
            table = self._tables[hold] = _Table(full)
        return table


class _Table:
    """``closed_loop``'s table (5, 6, _CHUNK) in two parts: the rows of a stretch's ticks (x, v, u, x_ref,
    v_ref) from all of z, summed in ``_apply``'s order (the reference's entries from x, v, I are zeros: they add
    only zeros, so its rows are the reference's own sums), and the integral's row, read at one tick at a time."""

    __slots__ = ("rows", "short", "integral", "scratch")

    integral: list[list[float]]

    def __init__(self, full: np.ndarray) -> None:
        if full[:3, 3:5].any():  # closed_loop's reference does not feel the body
            raise AssertionError("the reference rows of the transition table depend on the body")
        self.rows = np.ascontiguousarray(full[:, :5])  # (5, 5, _CHUNK)
        self.short = np.ascontiguousarray(full[:, :5, :_SHORT])  # (5, 5, _SHORT): its first _SHORT ticks
        self.integral = full[:, 5].T.tolist()  # (_CHUNK, 5) as plain floats: one row read at a time
        self.scratch = np.empty(5 * _CHUNK)  # ``_apply``'s products (the anchors of one plant, one at a time)

    def __deepcopy__(self, memo: dict[int, object]) -> _Table:
        """A checkpoint shares the table (~100 KB, never changed), with a scratch of its own."""
        twin = copy.copy(self)
        twin.scratch = np.empty(5 * _CHUNK)
        return twin


def _first_from(ticks: list[int], o: int) -> int:
    """The first of the sorted ``ticks`` at or after o (_CHUNK if none)."""
    if not ticks:
        return _CHUNK
    i = bisect.bisect_left(ticks, o)
    return ticks[i] if i < len(ticks) else _CHUNK


class _Anchor:
    """A state z at tick k and what the unsaturated loop does in the ``size`` ticks after it (_CHUNK, or _SHORT
    at first), computed once (``closed_loop``'s table): every stretch that follows the same reference reads
    its ticks from here. Each tick's numbers are the table's column of it applied to z, whatever the size."""

    __slots__ = ("k", "hold", "motion", "block", "over", "lost", "z", "integral", "size", "_made")

    over: list[int]  # the ticks whose torque saturates (rare)
    lost: list[int]  # the ticks whose |x_ref - x| > FALL_TRACKING (the CoM is lost)

    def __init__(
        self,
        k: int,
        z: list[float],
        hold: bool,
        motion: Motion,
        table: _Table,
        u_max: float,
        dt: float,
        size: int = _CHUNK,
    ) -> None:
        self.k, self.hold, self.motion, self.z, self.integral = k, hold, motion, z, table.integral
        self.size, self._made = size, (table, u_max, dt)
        # (_ROWS, size): x, v, u, x_ref, v_ref of each tick after k (closed_loop's rows), |x_ref - x|, t
        self.block = block = np.empty((_ROWS, size))
        if _K is not None:  # the same block and ticks (loop.c's ``anchor`` mirrors the lines below)
            self.over, self.lost = _K.anchor(table.rows, z, block, size, k + 1, dt, u_max, FALL_TRACKING)
            return
        rows = table.rows if size == _CHUNK else table.short
        _apply(rows, z, block[:5], table.scratch[: 5 * size].reshape(5, size))  # (contiguous, as ``rows``)
        err = np.abs(np.subtract(block[3], block[0], out=block[_ERR]), out=block[_ERR])  # [m]
        clock = _clock(dt)
        while len(clock) < k + 1 + _CHUNK:
            clock = _clock(dt, 2 * len(clock))
        block[_T] = clock[k + 1 : k + 1 + size]  # [s] as the servo loop's k dt
        u = block[2]
        top_u, _, _, top_err = _top(block[2:6], axis=1).tolist()  # the largest u1, x_ref, v_ref, |x_ref - x|
        self.over = []
        if top_u > u_max or _bottom(u) < -u_max:
            self.over = np.flatnonzero(np.abs(u) > u_max).tolist()
        self.lost = np.flatnonzero(err > FALL_TRACKING).tolist() if top_err > FALL_TRACKING else []

    def grown(self) -> _Anchor:
        """This anchor (the same tick, state and reference) with all _CHUNK ticks: the same numbers for its
        first ``size``."""
        table, u_max, dt = self._made
        return _Anchor(self.k, self.z, self.hold, self.motion, table, u_max, dt)

    def integral_after(self, j: int) -> float:
        """[m s] the PID's integral after the j-th tick from the anchor."""
        return _dot(self.integral[j], self.z)

    def follows(self, motion: Motion) -> bool:
        """Whether ``motion`` has the reference this anchor was made for (eq 3's orbit, the rest, the foothold)."""
        m = self.motion
        return m is motion or (
            (m.orbit is motion.orbit or m.orbit == motion.orbit)
            and m.hold_from == motion.hold_from
            and m.support == motion.support
        )

    def __deepcopy__(self, memo: dict[int, object]) -> _Anchor:
        return self  # never changed once made (its motion only for one it follows): a checkpoint shares it
