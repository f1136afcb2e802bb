"""The recorder: turns the body's states at the 10 ms sensing instants into sensing and the log.

For each stretch between two events the event loop hands over the sampled
states; the recorder, in one batch, places both soles (the swing path of §4(c),
the support foothold), solves the legs' IK (vectorised), takes one sensor
reading per instant into the maps (eqs 7-12, §5; ``GroundMap.add_readings``
takes the plain runs of them at once) and appends the frames as one column
block (``log.FrameBlock``). The landing-area map is logged only when it changed
visibly (``map_log.MapLog``), each snapshot sharing what did not change with the one
before it (a run's snapshots are deltas of the frontier, ``log.Frontier``).
Joint torques are not computed here: ``FrameLog.tau`` computes them when
someone reads them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import UnreachableError
from .ground_map import GroundMap
from .log import FrameBlock, WalkLog
from .map_equations import absolute_point, detection_point
from .map_log import MapLog
from .plant import Motion
from .robot import MeltranModel
from .sensor import UltrasonicSensor


@dataclass(frozen=True)
class Rows:
    """The body at n sensing instants of one support phase (arrays of n rows)."""

    t: np.ndarray  # (n,) [s]
    hip: np.ndarray  # (n, 2) [m] world hip (= CoM of §4)
    pitch: np.ndarray  # (n,) [rad] real body pitch
    vx: np.ndarray  # (n,) [m/s]
    x_ref: np.ndarray  # (n,) [m] eq (3) reference, relative to the support foothold
    v_ref: np.ndarray  # (n,) [m/s]
    u1: np.ndarray  # (n,) [N m]
    q: np.ndarray | None = None  # (n, nq) the simulated configuration (multibody plant): logged as it is

    def __len__(self) -> int:
        return len(self.t)

    def upto(self, n: int) -> Rows:
        """The first n rows."""
        q = None if self.q is None else self.q[:n]
        return Rows(
            self.t[:n], self.hip[:n], self.pitch[:n], self.vx[:n], self.x_ref[:n], self.v_ref[:n], self.u1[:n], q
        )


@dataclass(frozen=True)
class RowPhase:
    """What the log needs about the support phase the rows belong to."""

    index: int
    pattern: str
    foot: str  # support foot
    believed: tuple[float, float]  # [m] the support foothold (x, z) as the robot believes it (eqs 9-10)


def _both_feet(motion: Motion, t: np.ndarray) -> np.ndarray:
    """``Motion.both_feet`` at times t (n,) [s]."""
    both = np.zeros(len(t), dtype=bool)
    if motion.double_support_in is not None:
        both |= t < motion.double_support_in
    if motion.double_support is not None:
        both |= t >= motion.double_support[0]
    return both


def _filled(n: int, point: tuple[float, float]) -> np.ndarray:
    """(n, 2) [m]: ``point`` on every row (a new array)."""
    out = np.empty((n, 2))
    out[:] = point
    return out


class Recorder:
    """Sensing and logging of the sampled states (see the module docstring)."""

    def __init__(
        self,
        log: WalkLog,
        model: MeltranModel,
        sensor: UltrasonicSensor,
        ground: GroundMap,
        pitch_correction: bool,
        *,
        exact: bool = False,
    ) -> None:
        self.log, self.model, self.sensor, self.ground = log, model, sensor, ground
        self.pitch_correction = pitch_correction
        self.maps = MapLog(log, ground, exact)
        self._q_prev: np.ndarray | None = None  # the last frame's configuration (stand-in when IK fails)

    def record(self, motion: Motion, phase: RowPhase, rows: Rows, ending: bool) -> tuple[int, str]:
        """Sense and log ``rows``; returns (rows done, why the legs could not reach, or '').

        When the legs cannot reach at row i (and the walk is not ``ending``
        anyway), rows up to i are done and the walk must end there.
        """
        n = len(rows)
        if n == 0:
            return 0, ""
        support = motion.support_true or motion.support
        times = rows.t.tolist()
        # the swing sole: SwingPath.sample is SwingPath.at for many times, bit for bit
        feet = _filled(n, motion.swing_rest) if motion.swing is None else motion.swing.sample(rows.t)
        swing_left = phase.foot == "right"
        sup = _filled(n, support)
        left, right = (feet, sup) if swing_left else (sup, feet)  # (n, 2) each, fresh: the frames keep them
        if rows.q is not None:  # the multibody plant simulated the legs: log them, soles where they are
            q, bad = rows.q, n
            soles = [self.model.frame_positions(row) for row in q]
            left = np.array([f["left_sole"] for f in soles])
            right = np.array([f["right_sole"] for f in soles])
        else:
            q, bad = self.model.configurations(rows.hip, rows.pitch, left, right)  # one numpy path: bit-stable
        problem = ""
        if bad < n:
            try:
                self.model.configuration(
                    tuple(rows.hip[bad]), float(rows.pitch[bad]), tuple(left[bad]), tuple(right[bad])
                )
            except UnreachableError as err:
                problem = "" if ending else f"leg cannot reach: {err}"
            fallback = self._q_prev if bad == 0 else q[bad - 1]
            q[bad] = fallback if fallback is not None else self.model.standing(support[0], support[1])
            if problem:
                n = bad + 1
                rows, left, right, q, times = rows.upto(n), left[:n], right[:n], q[:n], times[:n]
            elif bad + 1 < n:  # only at the walk's last frame is a failure tolerated
                raise AssertionError("unreachable configuration before the end of the walk")
        origin, hit = self._sense(phase, rows, times)
        self._q_prev = q[n - 1]
        x_support = motion.support[0]
        cols = {
            "t": rows.t,
            "com": rows.hip,
            "com_vx": rows.vx,
            "x_ref": x_support + rows.x_ref,
            "vx_ref": rows.v_ref,
            "u1": rows.u1,
            "pitch": rows.pitch,
            "left": left,
            "right": right,
            "double": _both_feet(motion, rows.t),
            "q": q,
            "origin": origin,
            "hit": hit,
        }
        self.log.frames.add(FrameBlock(phase.index, phase.pattern, phase.foot, cols))
        return n, problem

    def _sense(self, phase: RowPhase, rows: Rows, times: list[float]) -> tuple[np.ndarray, np.ndarray]:
        """One sensor reading per row into the maps (eqs 7-12); (sensor origins, beam hits or NaN) [m].

        The poses, the ray casts and eqs (7)-(10) for all rows at once (``UltrasonicSensor.read_many``), then
        the readings into the maps in time order.
        """
        model, ground, maps = self.model, self.ground, self.maps
        s_x, s_y = model.sensor_offset
        fx, fz = phase.believed
        origins, downs = model.sensor_poses(rows.hip, rows.pitch)
        y = self.sensor.read_many(origins, downs)
        theta = rows.pitch if self.pitch_correction else np.zeros(len(y))
        x_h, y_h = rows.hip[:, 0] - fx, rows.hip[:, 1] - fz
        x_p, z_p = absolute_point(phase.believed, detection_point(x_h, y_h, y, theta, s_x, s_y))  # eqs (7)-(10)
        hits = origins + y[:, None] * downs
        if not maps.exact:
            ground.add_readings(times, x_p.tolist(), z_p.tolist(), maps)
            return origins, hits
        ground.add_readings_one_by_one(times, x_p.tolist(), z_p.tolist(), maps)  # the reference
        return origins, hits
