"""``MeltranModel.configurations`` as it was before issue 9 (commit 11e9b8e, meltran_viz/robot.py), kept verbatim
as the reference the leaner one must reproduce bit for bit (tests/test_swing_search.py)."""

from __future__ import annotations

import numpy as np

from meltran_viz.robot import _TOL, MeltranModel


def configurations(
    self: MeltranModel, hip: np.ndarray, pitch: np.ndarray, left_sole: np.ndarray, right_sole: np.ndarray
) -> tuple[np.ndarray, int]:
    """``configuration`` for N instants at once: (q (N, 9), index of the first unreachable instant or N).

    ``hip``, ``left_sole``, ``right_sole`` are (N, 2) world (x, z) [m], ``pitch`` (N,) [rad];
    the same closed-form IK and limit checks, vectorised with numpy (rows from the
    first unreachable one on are left as computed: call ``configuration`` on it for the error).
    """
    n = len(pitch)
    q = np.zeros((n, self.nq))
    c, s = np.cos(pitch), np.sin(pitch)
    hx, hz = self._hip_in_body
    q[:, 0] = hip[:, 0] - (c * hx + s * hz)
    q[:, 1] = hip[:, 1] - (-s * hx + c * hz)
    q[:, 2] = pitch
    ok = np.ones(n, dtype=bool)
    l1, l2 = self.thigh, self.shank
    r_min, r_max = self.reach
    for leg, sole in ((self.legs["left"], left_sole), (self.legs["right"], right_sole)):
        ox, oz = leg.hip_offset
        dx = sole[:, 0] - (hip[:, 0] + c * ox + s * oz)
        dz = sole[:, 1] + self.ankle_height - (hip[:, 1] - s * ox + c * oz)
        r = np.hypot(dx, dz)
        ok &= (r_min - _TOL <= r) & (r <= r_max + _TOL)
        knee = np.arccos(np.clip((r * r - l1 * l1 - l2 * l2) / (2.0 * l1 * l2), -1.0, 1.0))
        thigh = np.arctan2(-dx, -dz) - np.arctan2(l2 * np.sin(knee), l1 + l2 * np.cos(knee))
        for i, angle in zip(leg.q_index, (thigh - pitch, knee, -(thigh + knee)), strict=True):
            j = leg.q_index.index(i)
            ok &= (leg.lower[j] - _TOL <= angle) & (angle <= leg.upper[j] + _TOL)
            q[:, i] = angle
    bad = np.flatnonzero(~ok)
    return q, int(bad[0]) if len(bad) else n
