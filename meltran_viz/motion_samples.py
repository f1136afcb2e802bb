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
    counts: np.ndarray  # (T,) samples kept of each trace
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


def _path_table(motions: list[Motion]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(pieces (8, M): t0, t1, c0 .. c5 of each quintic piece, first piece (2, T), piece count (2, T)) of the
    swing sole's x [0] and z [1] paths (a constant piece at the rest position where a stretch has no swing)."""
    rows: list[tuple[float, ...]] = []
    first: tuple[list[int], list[int]] = ([], [])
    count: tuple[list[int], list[int]] = ([], [])
    for m in motions:
        path = m.swing
        for c in range(2):
            first[c].append(len(rows))
            if path is None:
                rows.append((0.0, 0.0, m.swing_rest[c], 0.0, 0.0, 0.0, 0.0, 0.0))
                count[c].append(1)
                continue
            pieces = (path.x if c == 0 else path.z).pieces
            rows.extend([(q.t0, q.t1, *q.c) for q in pieces])
            count[c].append(len(pieces))
    return np.array(rows).T.copy(), np.array(first), np.array(count)


def _swing_soles(t: np.ndarray, counts: np.ndarray, motions: list[Motion]) -> tuple[np.ndarray, np.ndarray]:
    """(x, z) [m] of the swing sole on its stretch's path at each sample (``Profile.state``'s position: the
    piece that started last, its time clamped into the piece, the ends held); ``counts``: samples per stretch."""
    table, first, count = _path_table(motions)
    last = table.shape[1] - 1
    out = []
    for c in range(2):
        piece = np.repeat(first[c], counts)
        if count[c].max() > 1:
            base, cnt = piece.copy(), np.repeat(count[c], counts)
            for j in range(1, int(count[c].max())):
                piece += (j < cnt) & (t >= table[0].take(np.minimum(base + j, last)))
        t0, t1 = table[0].take(piece), table[1].take(piece)
        tau = np.minimum(np.maximum(t, t0), t1)
        tau -= t0
        p = table[7].take(piece)
        for k in range(6, 1, -1):
            p *= tau
            p += table[k].take(piece)
        out.append(p)
    return out[0], out[1]


def sample_motion(traces: list[Trace], dt: float, every: int) -> MotionSamples:
    """The planned motion at every ``every``-th servo tick (``dt`` [s]) of the traces, all samples at once.

    A trace holds one entry per servo tick from its first, so its kept ticks are a regular slice of it."""
    offsets, counts, motions = [], [], []
    for tr in traces:
        n = len(tr.t)
        o = (-round(float(tr.t[0]) / dt)) % every if n else 0
        offsets.append(o)
        counts.append((n - o + every - 1) // every if n > o else 0)
        motions.append(tr.motion)
    t = np.concatenate([tr.t[o::every] for tr, o in zip(traces, offsets, strict=True)])
    x_rel = np.concatenate([tr.x_rel[o::every] for tr, o in zip(traces, offsets, strict=True)])
    rows = np.repeat(np.array([_motion_row(m) for m in motions]).reshape(-1, _COLUMNS).T, counts, axis=1)  # (14, N)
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
    swing_x, swing_z = _swing_soles(t, np.array(counts), motions)
    left = side == 0.0
    soles = np.empty((2, 2, len(t)))
    soles[0, 0], soles[0, 1] = np.where(left, sx, swing_x), np.where(left, sz, swing_z)
    soles[1, 0], soles[1, 1] = np.where(left, swing_x, sx), np.where(left, swing_z, sz)
    support = side.astype(np.int8)
    double = ((t >= ds0) & (t < ds1)) | (t < ds_in)
    switch = np.flatnonzero(support[1:] != support[:-1])  # an instantaneous exchange: both soles touch then
    double[switch] = True
    double[np.minimum(switch + 1, len(t) - 1)] = True
    return MotionSamples(t, hip, soles, support, double, np.array(counts), np.array(offsets))
