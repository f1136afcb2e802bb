"""The planned motion of a walk, rebuilt from the plant's traces at every sample at once (for the verdict).

Each servo-rate ``Trace`` carries the ``Motion`` of its stretch: the support
foothold, the constraint lines of §4(a) (with the mid-stance blend), the swing
sole's quintic path of §4(c) and the double-support intervals. Here those are
gathered once per stretch into small tables, and every sample's hip, soles and
support state are evaluated from the tables as numpy array operations over all
samples together (no Python work per sample, none per piece of a path beyond
reading it). The result is what ``Motion.hips`` and ``SwingPath.sample`` give
sample by sample. World (x, z) [m], times [s].
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .plant import Motion, Trace
from .swing import Profile

_COLUMNS = 14  # per-stretch columns of ``_motion_row``
_PIECE = 8  # per-piece columns: t0, t1, c0 .. c5


@dataclass(frozen=True)
class MotionSamples:
    """The planned whole-robot motion at N samples (every ``every`` servo ticks of the traces)."""

    t: np.ndarray  # (N,) [s]
    hip: np.ndarray  # (2, N) [m] world (x, z) of the hip (= the CoM of §4)
    soles: np.ndarray  # (2, 2, N) [m] world (x [:, 0], z [:, 1]) of the left [0] and right [1] sole centres
    support: np.ndarray  # (N,) int8: 0 left, 1 right
    double: np.ndarray  # (N,) bool: both soles on the ground
    owner: np.ndarray  # (N,) index of the trace each sample comes from
    offsets: np.ndarray  # (T,) per trace, its first kept tick: it keeps tr.t[offset::every]


def _motion_row(m: Motion) -> tuple[float, ...]:
    """The stretch's constants: support (x, z), side, lines in/out (a_x, a_z, slope), t_mid, blend, double
    support [t0, t1), double support until."""
    line_in, line_out = m.line_in, m.line_out if m.line_out is not None else m.line_in
    ds = m.double_support if m.double_support is not None else (np.inf, -np.inf)
    return (
        m.support[0],
        m.support[1],
        0.0 if m.support_foot == "left" else 1.0,
        line_in.a[0],
        line_in.a[1],
        line_in.slope,
        line_out.a[0],
        line_out.a[1],
        line_out.slope,
        m.t_mid if m.line_out is not None else np.inf,
        m.blend,
        ds[0],
        ds[1],
        m.double_support_in if m.double_support_in is not None else -np.inf,
    )


def _pieces(profile: Profile | None, rest: float) -> list[tuple[float, ...]]:
    """(t0, t1, c0 .. c5) of each quintic piece of a path coordinate (a constant ``rest`` without a path)."""
    if profile is None:
        return [(0.0, 0.0, rest, 0.0, 0.0, 0.0, 0.0, 0.0)]
    return [(q.t0, q.t1, *q.c) for q in profile.pieces]


def _path_table(motions: list[Motion]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(pieces (M, 8), first piece (T, 2), piece count (T, 2)) of the swing sole's x [:, 0] and z [:, 1] paths."""
    rows: list[tuple[float, ...]] = []
    first = np.empty((len(motions), 2), dtype=np.int64)
    count = np.empty((len(motions), 2), dtype=np.int64)
    for k, m in enumerate(motions):
        path = m.swing
        for c, (profile, rest) in enumerate(
            ((None, m.swing_rest[0]), (None, m.swing_rest[1])) if path is None else ((path.x, 0.0), (path.z, 0.0))
        ):
            pieces = _pieces(profile, rest)
            first[k, c], count[k, c] = len(rows), len(pieces)
            rows.extend(pieces)
    return np.array(rows), first, count


def _swing_soles(t: np.ndarray, owner: np.ndarray, motions: list[Motion]) -> np.ndarray:
    """(2, N) [m] the swing sole's (x, z) on its stretch's path at each sample (``Profile.state``'s position:
    the piece that started last, its time clamped into the piece, the ends held)."""
    table, first, count = _path_table(motions)
    base, cnt = first[owner].T, count[owner].T  # (2, N)
    piece = base.copy()
    for j in range(1, int(count.max())):
        nxt = np.minimum(base + j, len(table) - 1)
        piece += (j < cnt) & (t >= table[nxt, 0])
    rows = table.T[:, piece]  # (8, 2, N)
    tau = np.minimum(np.maximum(t, rows[0]), rows[1]) - rows[0]
    p = rows[7]
    for c in range(6, 1, -1):
        p = rows[c] + tau * p
    return p


def sample_motion(traces: list[Trace], dt: float, every: int) -> MotionSamples:
    """The planned motion at every ``every``-th servo tick (``dt`` [s]) of the traces, all samples at once.

    A trace holds one entry per servo tick from its first, so its kept ticks are a regular slice of it."""
    offsets = [(-round(float(tr.t[0]) / dt)) % every if len(tr.t) else 0 for tr in traces]
    t = np.concatenate([tr.t[o::every] for tr, o in zip(traces, offsets, strict=True)])
    x_rel = np.concatenate([tr.x_rel[o::every] for tr, o in zip(traces, offsets, strict=True)])
    counts = [len(range(o, len(tr.t), every)) for tr, o in zip(traces, offsets, strict=True)]
    owner = np.repeat(np.arange(len(traces)), counts)
    motions = [tr.motion for tr in traces]
    rows = np.array([_motion_row(m) for m in motions]).reshape(-1, _COLUMNS).T[:, owner]  # (14, N)
    sx, sz, side, ia, iz, islope, oa, oz, oslope, t_mid, blend, ds0, ds1, ds_in = rows
    x = sx + x_rel
    z_in = iz + islope * (x - ia)
    z_out = oz + oslope * (x - oa)
    if np.all(blend > 0.0):
        s = np.clip((t - t_mid) / blend, 0.0, 1.0)
        weight = s * s * s * (10.0 + s * (-15.0 + 6.0 * s))
    else:
        s = np.clip((t - t_mid) / np.where(blend > 0.0, blend, 1.0), 0.0, 1.0)
        weight = np.where(blend > 0.0, s * s * s * (10.0 + s * (-15.0 + 6.0 * s)), t >= t_mid)
    hip = np.stack([x, z_in + weight * (z_out - z_in)])
    swing = _swing_soles(t, owner, motions)
    left = side == 0.0
    planted = np.stack([sx, sz])
    soles = np.stack([np.where(left, planted, swing), np.where(left, swing, planted)])
    support = side.astype(np.int8)
    double = ((t >= ds0) & (t < ds1)) | (t < ds_in)
    switch = np.flatnonzero(support[1:] != support[:-1])  # an instantaneous exchange: both soles touch then
    double[switch] = True
    double[np.minimum(switch + 1, len(t) - 1)] = True
    return MotionSamples(t, hip, soles, support, double, owner, np.array(offsets))
