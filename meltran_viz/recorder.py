"""The recorder: turns the body's states at the 10 ms sensing instants into sensing and the log.

For each stretch between two events the event loop hands over the sampled
states; the recorder, in one batch, places both soles (the swing path of §4(c),
the support foothold), decides whether the legs reach them (``LegBounds.surely_reach``'s
bounds on swing sole rows near the path's, the exact IK only where they cannot say), takes
one sensor reading per instant into the maps (eqs 7-12, §5; an upright body's readings and
eqs (7)-(10) in their short forms; ``GroundMap.add_readings`` takes the plain runs of them at
once) and appends the frames as one column block (``log.FrameBlock``). The landing-area map
is logged only when it changed visibly (``map_log.MapLog``), each snapshot sharing what did
not change with the one before it (a run's snapshots are deltas of the frontier,
``log.Frontier``). What the walk does not read is computed when someone reads it: the joint
angles q, the swing sole's rows and the derived columns (``frame_log.Columns``), the joint
torques (``FrameLog.tau``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import native
from .errors import UnreachableError
from .frame_log import Columns, Recipe
from .ground_map import GroundMap
from .leg_bounds import _ANGLE_MARGIN, _LENGTH_MARGIN
from .leg_ik import _TOL, _extremes
from .log import FrameBlock, WalkLog
from .map_equations import absolute_point, detection_point, level_points
from .map_log import MapLog
from .plant import Motion
from .quintic import Quintic
from .robot import MeltranModel
from .sensor import UltrasonicSensor
from .swing import SwingPath

_K = native.load("recorder")  # _c/recorder.c: a stretch of rows in one call (``Recorder._record_native``)
_LEGS, _POSE = 6, 12  # the places of the reach bounds' numbers and a pitched body's poses in its arguments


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


def _swing_rows(path: SwingPath, t: np.ndarray, times: list[float]) -> np.ndarray:
    """``path.sample(t)``: the swing sole (n, 2) [m] at the times t (n,) [s] (also as the list ``times``), bit
    for bit. When one quintic piece of x and one of z each take every time, as ``Profile.position`` gives
    them out (a time goes to the last piece starting at or before it), and no time lies outside it (nothing
    to clamp), both are one Horner scheme on (n, 2) rows: the steps of ``quintic._horner`` in its order,
    each column with its own piece's coefficients (elementwise the same operations, so the same numbers);
    otherwise ``path.sample``."""
    first, last = min(times), max(times)
    px, pz = _taking_all(path.x.pieces, first, last), _taking_all(path.z.pieces, first, last)
    if px is None or pz is None:
        return path.sample(t)
    c = np.array((px.c + (px.t0,), pz.c + (pz.t0,))).T  # c[k]: (2,) the two pieces' coefficient k; c[6]: t0
    tau = t[:, None] - c[6]  # (n, 2)
    p = tau * c[5]
    for k in (4, 3, 2, 1):
        p += c[k]
        p *= tau
    p += c[0]
    return p


_POWERS = np.arange(6.0)  # [-] the exponents of a quintic's terms
_NEAR = 1e-9  # [m] how far ``_swing_near``'s rows may lie from ``_swing_rows``' (its bound on the error, with room)
_TERMS_MAX = 1e5  # [m] the largest sum of a quintic's terms' sizes ``_swing_near`` takes: its error stays < _NEAR


def _swing_near(path: SwingPath, t: np.ndarray, times: list[float]) -> np.ndarray | None:
    """The swing sole (n, 2) [m] at the times t (n,) [s] within _NEAR [m] of ``_swing_rows`` (for the reach
    bounds, which take them with that slack: ``LegBounds.surely_reach_over``), in four numpy calls instead of
    Horner's eleven: the powers of tau = t - t0 times the two pieces' coefficients (one matrix product);
    None unless one piece of x and one of z, of one start t0, take every time (as ``_swing_rows`` asks).

    The error: Horner's scheme is within 10 u S of the exact polynomial at the computed tau, the product
    within 40 u S (each power within 16 ulp, numpy's vector code included; the products and their sum in
    any order), with u = 2^-53 and S = sum |c_k| max|tau|^k; so within 50 u S < 5.6e-10 m of each other for
    S <= _TERMS_MAX, which the sum of both pieces' |c_k| bounds when every |tau| <= 1 s."""
    first, last = min(times), max(times)
    px, pz = _taking_all(path.x.pieces, first, last), _taking_all(path.z.pieces, first, last)
    if px is None or pz is None or px.t0 != pz.t0:
        return None
    t0 = px.t0
    span = max(abs(first - t0), abs(last - t0))  # [s] max |tau| (rounding is monotone)
    if not (span <= 1.0 and sum(map(abs, px.c)) + sum(map(abs, pz.c)) <= _TERMS_MAX):  # (S <= the sum; NaN: no)
        size = 0.0
        for a, b in zip(reversed(px.c), reversed(pz.c), strict=True):
            size = size * span + max(abs(a), abs(b))  # S itself (rounding: far inside the bound's room)
        if not size <= _TERMS_MAX:
            return None
    return np.power.outer(t - t0, _POWERS) @ np.array((px.c, pz.c)).T  # type: ignore[no-any-return]


def _swing_rows_at(path: SwingPath, t: np.ndarray) -> np.ndarray:
    """``_swing_rows`` at the times t (n,) [s] alone (the log's swing sole, made when read)."""
    return _swing_rows(path, t, t.tolist())


def _taking_all(pieces: tuple[Quintic, ...], first: float, last: float) -> Quintic | None:
    """The piece of a profile that takes every time in [first, last] [s] and holds them all (t0 <= first,
    last <= t1), or None."""
    k = len(pieces) - 1
    while k > 0 and pieces[k].t0 > first:
        k -= 1  # the last piece starting at or before ``first``
    piece = pieces[k]
    if k + 1 < len(pieces) and pieces[k + 1].t0 <= last:
        return None  # a later piece takes the last times
    return piece if piece.t0 <= first and last <= piece.t1 else None


def _kernel_legs(model: MeltranModel) -> tuple[float, ...] | None:
    """The numbers the kernel's reach bounds take (recorder.c's ``box_surely``, a twin of
    ``LegBounds._offsets_within``): thigh, shank, ankle height, reach (min, max) [m], _TOL, the (lower, upper)
    limits of hip, knee and ankle with the slack [rad], _ANGLE_MARGIN, _LENGTH_MARGIN; None where the bounds
    say nothing (``LegBounds._bounded``: then the kernel is not used)."""
    alike = model._limits_alike
    if not model._bounded or alike is None:
        return None
    (h_lo, h_hi), (k_lo, k_hi), (a_lo, a_hi) = alike
    reach = model.reach
    return (model.thigh, model.shank, model.ankle_height, reach[0], reach[1], _TOL, h_lo, h_hi, k_lo, k_hi, a_lo, a_hi,
            _ANGLE_MARGIN, _LENGTH_MARGIN)  # fmt: skip


def _rows_of(n: int, sole: np.ndarray | tuple[float, float]) -> np.ndarray:
    """(n, 2) [m]: the sole's rows, or one point (x, z) on every row (a new array)."""
    if isinstance(sole, np.ndarray):
        return sole
    out = np.empty((n, 2))
    out[:] = sole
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
        self._down = model.upright_beams(1)[0].tolist() == [0.0, -1.0]  # an upright body's beam straight down?
        legs = _kernel_legs(model) if _K is not None and self._down else None
        self._legs = legs  # the kernel's reach numbers (None: no kernel, or not for this model)
        self._head = (*model.upright_head, *model.sensor_offset)  # (head x, z from the hip, S_x, S_y) [m]
        self._pose = (*model._sensor_in_hip, *model._beam_in_hip)  # (head x, z, beam x, z) in the hip frame

    def record(self, motion: Motion, phase: RowPhase, rows: Rows, ending: bool) -> tuple[int, str]:
        """Sense and log ``rows``; returns (rows done, why the legs could not reach, or '').

        When the legs cannot reach at row i (and the walk is not ``ending``
        anyway), rows up to i are done and the walk must end there. Whether they reach is decided by
        ``LegBounds.surely_reach``'s bounds first (on swing sole rows near the path's, ``_swing_near``);
        only where they cannot say, by the exact IK of every row (``LegIK.configurations``). The joint
        angles q and the swing sole's rows are computed when the log's reader asks for them
        (``frame_log.Columns``), unless the exact IK ran here. The compiled kernel records the rows first
        where it is built (``_record_native``: the same numbers); the Python code below is the reference, and
        records what the kernel leaves to it.
        """
        n = len(rows.t)
        if n == 0:
            return 0, ""
        if self._legs is not None and rows.q is None and self._record_native(motion, phase, rows):
            return n, ""
        model = self.model
        support = motion.support_true or motion.support
        times = rows.t.tolist()
        swinging = 0 if phase.foot == "right" else 1  # the swing sole's index in (left, right)
        path = motion.swing
        near = None if path is None or rows.q is not None else _swing_near(path, rows.t, times)
        # the swing sole: SwingPath.sample is SwingPath.at for many times, bit for bit (and so is _swing_rows)
        swing = motion.swing_rest if path is None else _swing_rows(path, rows.t, times) if near is None else near
        soles: list[np.ndarray | tuple[float, float]] = [support, support]
        soles[swinging] = swing  # (left, right): (n, 2) rows, or one point (a sole that stands)
        pitch = rows.pitch
        upright = np.count_nonzero(pitch) == 0  # (NaN counts)
        q: np.ndarray | None = None
        box = None  # the hips' (x_min, x_max, z_min, z_max) [m], if the reach bounds found it
        if rows.q is not None:  # the multibody plant simulated the legs: log them, soles where they are
            q, bad = rows.q, n
            at = [model.frame_positions(row) for row in q]
            soles = [np.array([f["left_sole"] for f in at]), np.array([f["right_sole"] for f in at])]
        else:
            tilt = (0.0, 0.0) if upright else _extremes(pitch)
            sure, box = model.surely_reach_over(rows.hip, tilt, soles[0], soles[1], 0.0 if near is None else _NEAR)
            if sure:
                bad = n  # q when read
            else:
                if path is not None and near is not None:
                    near, soles[swinging] = None, _swing_rows(path, rows.t, times)  # the exact rows
                arrays = [_rows_of(n, sole) for sole in soles]
                soles = list(arrays)
                q, bad = model.configurations(rows.hip, pitch, *arrays)
        problem = ""
        if bad < n:
            assert q is not None
            left, right = (_rows_of(n, sole) for sole in soles)  # (the arrays configurations took)
            try:
                model.configuration(tuple(rows.hip[bad]), float(pitch[bad]), tuple(left[bad]), tuple(right[bad]))
            except UnreachableError as err:
                problem = "" if ending else f"leg cannot reach: {err}"
            fallback = self._last_q() if bad == 0 else q[bad - 1]
            q[bad] = fallback if fallback is not None else model.standing(support[0], support[1])
            if problem:
                n = bad + 1
                rows, soles, q, times = rows.upto(n), [left[:n], right[:n]], q[:n], times[:n]
            elif bad + 1 < n:  # only at the walk's last frame is a failure tolerated
                raise AssertionError("unreachable configuration before the end of the walk")
        sensed = self._sense(phase, rows, times, upright, box)
        lazy = None if near is None else (("left", "right")[swinging], ("call", _swing_rows_at, path, rows.t))
        self._log(motion, phase, rows, soles, q, sensed, lazy)  # (the swing sole's column made when read)
        return n, problem

    def _record_native(self, motion: Motion, phase: RowPhase, rows: Rows) -> bool:
        """``record`` of rows the legs surely reach, in one kernel call (recorder.c's ``stretch``): the same
        frames, readings and map, bit for bit; False (nothing done) where the kernel leaves the rows to the
        Python code that follows (a NaN, rows its reach bounds cannot decide...).

        The kernel computes the swing sole's exact rows (``SwingPath.sample``, logged as they are: no slack
        for the bounds, no rows near them), decides the reach with a twin of ``LegBounds``' box check (on
        the hips' and offsets' boxes ``surely_reach_over`` makes; without its kept boxes, which only save
        time), reads the sensor as ``UltrasonicSensor.read_down`` (an upright body) or ``read_many`` and takes
        eqs (7)-(10) as ``level_points`` or ``detection_point``. A pitched body's sensor poses come first
        (recorder.c's ``poses``, ``MeltranModel.sensor_poses``' numbers) and the lengths of its beams from
        ``math.hypot``, as ``UltrasonicSensor.echo_ranges`` takes them (Python's own algorithm: C's ``hypot``
        differs in the last bit). A noisy sensor's exact ranges go through ``UltrasonicSensor.faults`` (its
        draws in ``read_many``'s order) before eqs (7)-(10) (recorder.c's ``points``)."""
        kernel = _K
        if kernel is None:
            return False
        sensor = self.sensor
        treads, beam, noisy = sensor.kernel_view()
        n = len(rows.t)
        path = motion.swing
        support = motion.support_true or motion.support
        swinging = 0 if phase.foot == "right" else 1
        y = np.empty(n)
        sensing = beam + self._head
        if path is None:
            swing: np.ndarray | tuple[float, float] = motion.swing_rest
            profiles: object = swing
            rows_out = None
        else:
            swing = rows_out = np.empty((n, 2))
            profiles = (path.x.pieces, path.z.pieces)
        model = self.model
        args = [rows.t, rows.hip, rows.pitch, profiles, support, swinging, self._legs, treads, sensing, phase.believed,
                rows_out, y, None, noisy]  # fmt: skip
        out = kernel.stretch(*args)
        origins: np.ndarray | Recipe = ("add", model.upright_heads, rows.hip)  # hip + head, when read
        downs, pose = model.upright_beams(n), None
        if out == "tilted":  # a pitched body
            origins, downs = np.empty((n, 2)), np.empty((n, 2))
            kernel.poses(rows.hip, rows.pitch, self._pose, origins, downs)
            norms = list(map(math.hypot, downs[:, 0].tolist(), downs[:, 1].tolist()))
            pose = args[_POSE] = (origins, downs, norms, self.pitch_correction)
            out = kernel.stretch(*args)
        soles: list[np.ndarray | tuple[float, float]] = [support, support]
        soles[swinging] = swing
        q = None
        if out == "reach":  # the bounds cannot say: the exact IK on the exact rows, as record's Python code
            q, bad = model.configurations(rows.hip, rows.pitch, *(_rows_of(n, sole) for sole in soles))
            if bad < n:
                return False  # (the Python code ends the rows there, with the exact message)
            args[_LEGS] = None  # (proved)
            out = kernel.stretch(*args)
        if not isinstance(out, tuple):
            return False
        times, xs, zs = out
        if noisy:  # the exact ranges through the noise and dropouts, drawn as read_many draws them
            y = sensor.faults(y)
            turned = pose is not None and self.pitch_correction
            xs, zs = kernel.points(rows.hip, rows.pitch, y, phase.believed, self._head[2:], turned)
        if not self.maps.exact:
            self.ground.add_readings(times, xs, zs, self.maps)
        else:
            self.ground.add_readings_one_by_one(times, xs, zs, self.maps)  # the reference
        self._log(motion, phase, rows, soles, q, (origins, y, downs), None)
        return True

    def _log(
        self,
        motion: Motion,
        phase: RowPhase,
        rows: Rows,
        soles: list[np.ndarray | tuple[float, float]],
        q: np.ndarray | None,
        sensed: tuple[np.ndarray | Recipe, np.ndarray, np.ndarray],
        lazy: tuple[str, Recipe] | None,
    ) -> None:
        """Append the rows' frames as one column block: the columns the walk has, and recipes for those it
        does not read (``Columns.make``): a standing sole, x_ref, double support, the beam's hits, the sensor
        origins if ``sensed`` has their recipe, and the ``lazy`` (name, recipe) of the swing sole if given
        (then ``soles`` holds rows near it there)."""
        origin, reading, downs = sensed
        cols = {
            "t": rows.t,
            "com": rows.hip,
            "com_vx": rows.vx,
            "vx_ref": rows.v_ref,
            "u1": rows.u1,
            "pitch": rows.pitch,
        }
        ds = motion.double_support
        recipes: dict[str, Recipe] = {
            "x_ref": ("add", motion.support[0], rows.x_ref),
            "double": ("double", motion.double_support_in, None if ds is None else ds[0]),
            "hit": ("hit", reading, downs),
        }
        if isinstance(origin, np.ndarray):
            cols["origin"] = origin
        else:
            recipes["origin"] = origin
        left, right = soles
        if isinstance(left, np.ndarray):
            cols["left"] = left
        else:
            recipes["left"] = ("fill", left)
        if isinstance(right, np.ndarray):
            cols["right"] = right
        else:
            recipes["right"] = ("fill", right)
        if lazy is not None:
            del cols[lazy[0]]
            recipes[lazy[0]] = lazy[1]
        if q is not None:
            cols["q"] = q
        self.log.frames.add(FrameBlock(phase.index, phase.pattern, phase.foot, Columns(cols, self.model, recipes)))

    def _last_q(self) -> np.ndarray | None:
        """The configuration of the last frame logged (None before the first)."""
        blocks = self.log.frames.blocks
        return blocks[-1].cols["q"][-1] if len(blocks) else None

    def _sense(
        self,
        phase: RowPhase,
        rows: Rows,
        times: list[float],
        upright: bool,
        box: tuple[float, float, float, float] | None = None,
    ) -> tuple[np.ndarray | Recipe, np.ndarray, np.ndarray]:
        """One sensor reading per row into the maps (eqs 7-12); (sensor origins (n, 2) [m] or the recipe
        that makes them when read, the readings (n,) [m], NaN: no echo, the beam directions (n, 2)).

        The poses, the ray casts and eqs (7)-(10) for all rows at once (``UltrasonicSensor.read_many``), then
        the readings into the maps in time order. An ``upright`` body (every pitch 0) has one beam direction
        for all rows, straight down, and its heads at the hips plus one offset: with the hips' ``box`` (if
        known) moved by it (rounding is monotone) the sensor reads them from the hips (``read_down``), and the
        origins are made when read. Eqs (7)-(8) take theta as 0 for it and whenever the pitch is not
        corrected for (``map_equations.level_points``: the numbers of a row of zeros, fewer operations).
        """
        model, ground, maps = self.model, self.ground, self.maps
        s_x, s_y = model.sensor_offset
        fx, fz = phase.believed
        hip = rows.hip
        y = None
        if upright and box is not None and self._down:
            hx, hz = model.upright_head
            y = self.sensor.read_down(hip, (hx, hz), (box[0] + hx, box[1] + hx, box[2] + hz, box[3] + hz))
        if y is not None:
            origins: np.ndarray | Recipe = ("add", model.upright_heads, hip)  # hip + head, when read
            downs = model.upright_beams(len(hip))
        else:
            origins, downs = model.sensor_poses(hip, rows.pitch, upright)
            y = self.sensor.read_many(origins, downs)
        if self.pitch_correction and not upright:
            x_h, y_h = hip[:, 0] - fx, hip[:, 1] - fz
            x_p, z_p = absolute_point(phase.believed, detection_point(x_h, y_h, y, rows.pitch, s_x, s_y))  # (7)-(10)
            xs, zs = x_p.tolist(), z_p.tolist()
        else:  # theta 0: eqs (7)-(10) of a level body
            xs, zs = level_points(phase.believed, hip, y, s_x, s_y)
        if not maps.exact:
            ground.add_readings(times, xs, zs, maps)
        else:
            ground.add_readings_one_by_one(times, xs, zs, maps)  # the reference
        return origins, y, downs
