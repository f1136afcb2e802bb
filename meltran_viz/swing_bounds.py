"""Conclusive bounds for the swing path search of §4(c): what the 60 samples of a candidate half swing would
decide, proved without evaluating them where the bounds can say.

A quintic piece's values over a time interval lie in the convex hull of its Bernstein coefficients there (six
floats); the planned hip's x along its LIPM orbit (eq 3) is monotone but for one turning point, and its height
is on the constraint lines (or blended between them). Over the half swing (or its halves) this bounds the
sole, the hip and their difference in boxes (``swing_search``): if the boxes keep the leg within its reach, the
sole above what each sensed point under the box asks, and the joint-limit bounds say True on them, every
sample would pass too (the samples lie in the boxes: each bound is widened by far more than the rounding of the
samples' own arithmetic). Then the search's answer is True without the samples; otherwise the samples decide.
``value_at`` gives one sample exactly as the samples are computed (the search's probe for a failing sample).
Times in [s], positions in [m].
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from .quintic import Quintic

Box = tuple[float, float, float, float]  # (x_lo, x_hi, z_lo, z_hi) [m]

EPS = 1e-9  # [m] every bound is widened by this (the samples' rounding is ~1e-15 m) ...
REL = 1e-12  # [-] ... and by this times the magnitude of the terms summed
_EPS, _REL = EPS, REL
_LIMIT = 1e300  # a magnitude past which (or NaN) a bound says nothing


def poly_hull(c: tuple[float, ...], u: float, v: float, size: float) -> tuple[float, float]:
    """(lo, hi) [m] bounding sum c_k tau^k for tau in [u, v] [s] (u <= v) as ``quintic._horner`` computes it:
    the hull of its Bernstein coefficients on [u, v] (the polynomial shifted to u, scaled by v - u), widened
    by _EPS plus 2 _REL ``size`` (``piece_size``: sum |c_k| T^k for T >= |u|, |v| bounds the rounding of
    both Horner's steps and this arithmetic, whose terms sum to at most as much)."""
    c0, c1, c2, c3, c4, c5 = c
    e = _EPS + 2.0 * _REL * size
    if v <= 0.0:  # one point, tau = 0 (Horner gives c0 there; a NaN or inf coefficient makes size say None)
        return c0 - e, c0 + e
    if u != 0.0:  # the Taylor shift p(u + s): repeated synthetic division by (tau - u)
        c4 += u * c5
        c3 += u * c4
        c2 += u * c3
        c1 += u * c2
        c0 += u * c1
        c4 += u * c5
        c3 += u * c4
        c2 += u * c3
        c1 += u * c2
        c4 += u * c5
        c3 += u * c4
        c2 += u * c3
        c4 += u * c5
        c3 += u * c4
        c4 += u * c5
    h = v - u
    h2 = h * h
    a1, a2, a3, a4, a5 = c1 * h, c2 * h2, c3 * h2 * h, c4 * h2 * h2, c5 * h2 * h2 * h
    b = (
        c0,
        c0 + 0.2 * a1,
        c0 + 0.4 * a1 + 0.1 * a2,
        c0 + 0.6 * a1 + 0.3 * a2 + 0.1 * a3,
        c0 + 0.8 * a1 + 0.6 * a2 + 0.4 * a3 + 0.2 * a4,
        c0 + a1 + a2 + a3 + a4 + a5,
    )
    return min(b) - e, max(b) + e


def piece_size(q: Quintic) -> float:
    """sum |c_k| T^k of a piece for T its duration (plus a rounding slack): its clamped tau never exceeds T.
    NaN or inf if a coefficient or the duration is not finite (computed once per piece)."""
    size = q.size
    if size < 0.0:  # not computed yet (a NaN size is kept too: NaN < 0 is False)
        big = (q.t1 - q.t0) * (1.0 + 1e-15) + 1e-300
        c0, c1, c2, c3, c4, c5 = q.c
        size = abs(c0) + big * (abs(c1) + big * (abs(c2) + big * (abs(c3) + big * (abs(c4) + big * abs(c5)))))
        if not q.t1 >= q.t0:  # a piece that ends before it starts: clamping into it is another thing
            size = math.nan
        object.__setattr__(q, "size", size)  # the frozen piece's cache
    return size


def profile_hull(pieces: Sequence[Quintic], a: float, b: float) -> tuple[float, float] | None:
    """(lo, hi) [m] bounding ``Profile.position_sorted`` at any sorted times in [a, b] [s]: piece i takes the
    times from its start to the next piece's (the first piece all before, the last all after), clamped into
    its own [t0, t1]; each piece's part bounded by ``poly_hull`` (its tau = t - t0 widened by its rounding).
    None if a number is not finite."""
    if not -_LIMIT < a <= b < _LIMIT:  # NaN too
        return None
    lo, hi = math.inf, -math.inf
    start = -math.inf
    n = len(pieces)
    for i in range(n):
        q = pieces[i]
        end = pieces[i + 1].t0 if i + 1 < n else math.inf
        if end < q.t0:  # starts out of order: the samples' pieces are not the runs assumed here
            return None
        left = a if a > start else start
        right = b if b < end else end
        start = end
        if left > right:
            continue
        t0, t1 = q.t0, q.t1
        u = (t1 if left > t1 else left if left > t0 else t0) - t0
        v = (t1 if right > t1 else right if right > t0 else t0) - t0
        size = piece_size(q)
        if not size < _LIMIT:  # NaN too
            return None
        slack = 4e-16 * (u + v)  # tau = t - t0 rounds to within an ulp of tau (u, v >= 0)
        p_lo, p_hi = poly_hull(q.c, u - slack, v + slack, size)
        if p_lo < lo:
            lo = p_lo
        if p_hi > hi:
            hi = p_hi
    return lo, hi


def lipm_range(x0: float, c: float, s: float, tau: tuple[float, float]) -> tuple[float, float] | None:
    """(lo, hi) [m] of x0 + c cosh(tau) + s sinh(tau) (eq 3's orbit) for tau in [tau_lo, tau_hi] [-]: the ends
    and the turning point tanh(tau) = -s / c if it lies between, widened by _EPS plus _REL times the terms'
    size (the rounding of tau and of cosh and sinh in numpy). None if a number is not finite or too large."""
    ta, tb = tau
    if not (abs(ta) < 300.0 and abs(tb) < 300.0):  # NaN too (max() would lose it); cosh overflows past ~710
        return None
    big = max(abs(ta), abs(tb))
    xa = x0 + c * math.cosh(ta) + s * math.sinh(ta)
    xb = x0 + c * math.cosh(tb) + s * math.sinh(tb)
    lo, hi = min(xa, xb), max(xa, xb)
    if c != 0.0 and abs(s) < abs(c):
        turn = math.atanh(-s / c)
        if ta < turn < tb:
            xt = x0 + c * math.cosh(turn) + s * math.sinh(turn)
            lo, hi = min(lo, xt), max(hi, xt)
    e = _EPS + _REL * (abs(x0) + (abs(c) + abs(s)) * math.cosh(big) * (1.0 + big))
    if not abs(lo) + abs(hi) < _LIMIT:
        return None
    return lo - e, hi + e


def line_range(a: tuple[float, float], slope: float, x: tuple[float, float]) -> tuple[float, float] | None:
    """(lo, hi) [m] of a constraint line's height a_z + slope (x - a_x) for x in [x_lo, x_hi] [m], widened
    (the line's rounding and x's bound's). None if a number is not finite."""
    za, zb = (x[0] - a[0]) * slope + a[1], (x[1] - a[0]) * slope + a[1]
    e = _EPS + _REL * (abs(a[1]) + abs(slope) * (abs(x[0]) + abs(x[1]) + abs(a[0])))
    if not (abs(za) < _LIMIT and abs(zb) < _LIMIT and e < _LIMIT):  # NaN too
        return None
    return min(za, zb) - e, max(za, zb) + e


def value_at(pieces: Sequence[Quintic], t: float) -> float | None:
    """``Profile.position_sorted`` at one of its sorted times t [s], bit for bit: the last piece starting at or
    before t (else the first), clamped into it, by the same Horner steps (``_horner``'s, nested: + and *
    commute exactly). None if the starts are out of order."""
    q = pieces[0]
    if len(pieces) > 1:
        last = q
        for p in pieces[1:]:
            if p.t0 < last.t0:
                return None
            if p.t0 <= t:
                q = p
            last = p
    t0, t1 = q.t0, q.t1
    m = t0 if t0 > t else t  # min(max(t, t0), t1) - t0, as Python's max and min choose
    tau = (t1 if t1 < m else m) - t0
    c0, c1, c2, c3, c4, c5 = q.c
    value: float = c0 + tau * (c1 + tau * (c2 + tau * (c3 + tau * (c4 + tau * c5))))
    return value if -_LIMIT < value < _LIMIT else None  # NaN too
