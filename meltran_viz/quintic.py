"""Quintic pieces of the swing sole's path (§4(c)): position, speed and acceleration continuous, fixed by
the states at both ends of each piece, and a ``Profile`` of consecutive pieces; positions at many sample
times are evaluated exactly as ``Quintic.state`` does (the same Horner steps in the same order: IEEE arithmetic
rounds alike in numpy and in Python floats). Times in [s], positions in [m].
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass, field
from typing import Any

import numpy as np

State = tuple[float, float, float]  # position [m], speed [m/s], acceleration [m/s^2]


def minimum_jerk(s: float) -> float:
    """The quintic 10 s^3 - 15 s^4 + 6 s^5 on [0, 1], clamped: zero speed and acceleration at both ends."""
    s = min(1.0, max(0.0, s))
    return s * s * s * (10.0 + s * (-15.0 + 6.0 * s))


@dataclass(frozen=True, slots=True)
class Quintic:
    """p(t) = sum c_k (t - t0)^k on [t0, t1], fixed by position, speed and acceleration at both ends.

    Slots, no ``__dict__``: each kept swing path (the log keeps them all) is fewer objects for the garbage
    collector; ``size`` is ``swing_bounds.piece_size``'s cache (-1: not computed yet; not compared)."""

    t0: float  # [s]
    t1: float  # [s]
    c: tuple[float, float, float, float, float, float]
    size: float = field(default=-1.0, init=False, repr=False, compare=False)  # [m] swing_bounds' cache

    @staticmethod
    def between(t0: float, t1: float, a: State, b: State) -> Quintic:
        """The quintic from state ``a`` at t0 to state ``b`` at t1 (a constant if t1 <= t0)."""
        h = t1 - t0
        if h <= 0.0:
            return Quintic(t0, t0, (b[0], 0.0, 0.0, 0.0, 0.0, 0.0))
        p0, v0, a0 = a
        p1, v1, a1 = b
        dp = p1 - p0  # float literals: int * float converts the int exactly, at the mixed operation's cost
        c3 = (20.0 * dp - (8.0 * v1 + 12.0 * v0) * h - (3.0 * a0 - a1) * h * h) / (2.0 * h**3.0)
        c4 = (-30.0 * dp + (14.0 * v1 + 16.0 * v0) * h + (3.0 * a0 - 2.0 * a1) * h * h) / (2.0 * h**4.0)
        c5 = (12.0 * dp - 6.0 * (v1 + v0) * h + (a1 - a0) * h * h) / (2.0 * h**5.0)
        return Quintic(t0, t1, (p0, v0, a0 / 2.0, c3, c4, c5))

    def value(self, t: float) -> State:
        """(p, v, a) at one time t [s] (clamped into [t0, t1]), in plain floats."""
        tau = min(max(t, self.t0), self.t1) - self.t0
        c0, c1, c2, c3, c4, c5 = self.c
        p = c0 + tau * (c1 + tau * (c2 + tau * (c3 + tau * (c4 + tau * c5))))
        v = c1 + tau * (2 * c2 + tau * (3 * c3 + tau * (4 * c4 + tau * 5 * c5)))
        return p, v, 2 * c2 + tau * (6 * c3 + tau * (12 * c4 + tau * 20 * c5))

    def state(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(p, v, a) at times t (clamped into [t0, t1])."""
        tau = np.clip(t, self.t0, self.t1) - self.t0
        c = self.c
        p = c[0] + tau * (c[1] + tau * (c[2] + tau * (c[3] + tau * (c[4] + tau * c[5]))))
        v = c[1] + tau * (2 * c[2] + tau * (3 * c[3] + tau * (4 * c[4] + tau * 5 * c[5])))
        a = 2 * c[2] + tau * (6 * c[3] + tau * (12 * c[4] + tau * 20 * c[5]))
        return p, v, a

    def position(self, t: np.ndarray) -> np.ndarray:
        """p at times t (clamped into [t0, t1]): the p of ``state``, bit for bit, without v and a.

        The same Horner steps in the same order, in place (+ and * commute exactly in IEEE arithmetic);
        np.minimum/np.maximum clamp as np.clip does, at a fraction of its call overhead."""
        tau = np.minimum(np.maximum(t, self.t0), self.t1)
        tau -= self.t0
        return _horner(tau, self.c)


@dataclass(frozen=True)
class Profile:
    """Consecutive quintic pieces; before the first and after the last the value holds."""

    pieces: tuple[Quintic, ...]

    def value(self, t: float) -> State:
        """(p, v, a) at one time t [s]."""
        first, last = self.pieces[0], self.pieces[-1]
        if t < first.t0 or t > last.t1:
            return (first if t < first.t0 else last).value(t)[0], 0.0, 0.0
        piece = first
        for q in self.pieces:
            if q.t0 <= t:
                piece = q
        return piece.value(t)

    def state(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(p, v, a) at times t (N,)."""
        t = np.asarray(t, dtype=float)
        starts = np.array([q.t0 for q in self.pieces])
        k = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, len(self.pieces) - 1)
        p, v, a = np.empty_like(t), np.empty_like(t), np.empty_like(t)
        for i, piece in enumerate(self.pieces):
            sel = k == i
            if np.any(sel):
                p[sel], v[sel], a[sel] = piece.state(t[sel])
        hold = (t < self.pieces[0].t0) | (t > self.pieces[-1].t1)
        return p, np.where(hold, 0.0, v), np.where(hold, 0.0, a)

    def position(self, t: np.ndarray) -> np.ndarray:
        """p at times t (N,): the p of ``state``, bit for bit. Sorted times (the swing's samples) take each
        piece's run of them as a slice, not a mask per piece."""
        t = np.asarray(t, dtype=float)
        if len(self.pieces) == 1:
            return self.pieces[0].position(t)
        if t.ndim != 1 or bool((t[1:] < t[:-1]).any()):
            return self.state(t)[0]
        return self.position_sorted(t, t.tolist())

    def position_sorted(self, t: np.ndarray, times: list[float]) -> np.ndarray:
        """``position`` at sorted times t (N,), given also as a list: piece i takes the times from the first
        one >= its start (a later piece of equal start wins, as in ``state``). A piece that takes at most
        ``_FEW`` times is evaluated in Python floats (the same operations in the same order: IEEE arithmetic
        rounds alike in numpy and Python), one that takes them all clamps only if a time lies outside it."""
        pieces = self.pieces
        n = len(times)
        if len(pieces) == 1:
            return np.asarray(_piece_position(pieces[0], t, times, 0, n), dtype=float)
        cuts = [*(bisect.bisect_left(times, q.t0) for q in pieces[1:]), n]
        out, lo = np.empty(n), 0
        for piece, hi in zip(pieces, cuts, strict=True):
            if hi > lo:
                out[lo:hi] = _piece_position(piece, t, times, lo, hi)
                lo = hi
        return out


_FEW = 3  # [-] a piece taking at most this many sample times is evaluated in Python floats


def _piece_position(q: Quintic, t: np.ndarray, times: list[float], lo: int, hi: int) -> np.ndarray | list[float]:
    """``q.position(t[lo:hi])`` bit for bit, t sorted: a clamp that changes no time is left out (max(t, t0) is t
    when t >= t0), a few times are computed in Python floats."""
    t0, t1 = q.t0, q.t1
    if hi - lo <= _FEW:
        return [_horner(min(max(v, t0), t1) - t0, q.c) for v in times[lo:hi]]
    tau = t[lo:hi]
    if times[lo] < t0:
        tau = np.maximum(tau, t0)
    if times[hi - 1] > t1:
        tau = np.minimum(tau, t1)
    return _horner(tau - t0, q.c)


def _horner(tau: Any, c: tuple[float, ...]) -> Any:
    """The p of ``Quintic.state`` at tau = t - t0 [s] (an array or a float), the same Horner steps in the same
    order (+ and * commute exactly in IEEE arithmetic), in place on ``p``: a fresh array, never ``tau``."""
    c0, c1, c2, c3, c4, c5 = c
    p = tau * c5
    for ck in (c4, c3, c2, c1):
        p += ck
        p *= tau
    p += c0
    return p
