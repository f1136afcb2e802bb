"""The ultrasonic range sensor of Meltran II (§5.1).

The sensor head sits on a pipe ahead of the body and fires a focused beam
(2 mm across) along the body's down axis. It reports one distance every 10 ms:
the range to the nearest surface that sends an echo back, with a resolution of
0.3 mm. A reflecting surface may be inclined by at most about 9 degrees from
the beam's normal, so on HC terrain (§2) only the horizontal treads echo, and
only while the body is tilted less than that; vertical faces never do, nor does
the void of a ditch or the space past the terrain's end.

Here the beam is a strip of width ``beam_diameter`` centred on the ray. A tread
echoes when its extent overlaps the strip's footprint on the tread's plane; the
reading is the distance along the ray to the nearest such plane. Because every
solid of an HC terrain lies under a tread, a part of the beam blocked by a riser
has always met a nearer tread first, so nothing is occluded that this misses.
"""

from __future__ import annotations

import copy
import math
from bisect import bisect_left, bisect_right
from dataclasses import dataclass
from typing import Any

import numpy as np

from .errors import ParameterError
from .robot import SensorPose
from .terrain import Terrain

_SLACK = 1e-9  # [m] widens the bounds on the beams' footprints past any rounding in them


@dataclass(frozen=True)
class SensorParams:
    """Nominal performance of the sensor (Keyence UD-1130, §5.1), plus optional faults."""

    beam_diameter: float = 0.002  # [m] width of the focused beam
    resolution: float = 0.0003  # [m] quantisation step of the range
    range_min: float = 0.02  # [m] nearest range the sensor reports
    range_max: float = 0.50  # [m] farthest range the sensor reports
    max_incidence: float = math.radians(9.0)  # [rad] largest tilt of a surface from the beam's normal
    noise: float = 0.0  # [m] standard deviation of Gaussian range noise
    dropout: float = 0.0  # [-] probability that a reading gives no echo
    period: float = 0.01  # [s] time between readings

    def __post_init__(self) -> None:
        for name in ("beam_diameter", "resolution", "range_max", "period"):
            if not getattr(self, name) > 0:
                raise ParameterError(f"sensor.{name}", f"must be > 0, got {getattr(self, name)}")
        if not 0 <= self.range_min < self.range_max:
            raise ParameterError(
                "sensor.range_min", f"must be in [0, range_max={self.range_max}), got {self.range_min}"
            )
        if not 0 <= self.max_incidence < math.pi / 2:
            raise ParameterError("sensor.max_incidence", f"must be in [0, pi/2) rad, got {self.max_incidence}")
        if not self.noise >= 0:
            raise ParameterError("sensor.noise", f"must be >= 0 m, got {self.noise}")
        if not 0 <= self.dropout <= 1:
            raise ParameterError("sensor.dropout", f"must be in [0, 1], got {self.dropout}")


def hip_pitch_pose(hip: tuple[float, float], pitch: float, s_x: float, s_y: float) -> SensorPose:
    """The sensor pose for a hip at world (x, z) [m], body pitch [rad] and sensor offset (S_x, S_y) [m].

    Pitch turns the body about y; positive tilts its up axis forward (the paper's
    clockwise +). The head is at hip + R(pitch) (S_x, -S_y) and the beam along
    R(pitch) (0, -1), with R(p) (a, b) = (a cos p + b sin p, -a sin p + b cos p).
    To first order the head is at (S_x - S_y p, -S_y - S_x p) from the hip and
    the beam leans back by p: the geometry that eqs (7)-(8) undo.
    """
    c, s = math.cos(pitch), math.sin(pitch)
    origin = (hip[0] + s_x * c - s_y * s, hip[1] - s_x * s - s_y * c)
    return SensorPose(origin=origin, down=(-s, -c))


def beam_point(pose: SensorPose, distance: float) -> tuple[float, float]:
    """World (x, z) [m] of the point ``distance`` [m] along the beam: where an echo came from."""
    return (pose.origin[0] + distance * pose.down[0], pose.origin[1] + distance * pose.down[1])


class _Treads:
    """The echoing treads of a terrain, sorted by x, for bisection."""

    __slots__ = ("starts", "ends", "heights", "z_low", "z_high", "arrays", "lists")

    def __init__(self, terrain: Terrain) -> None:
        treads = [(a, b, h) for a, b, h in terrain.tread_bounds() if h is not None]
        self.starts = [float(a) for a, _, _ in treads]  # [m]
        self.ends = [float(b) for _, b, _ in treads]  # [m]
        self.heights = [float(h) for _, _, h in treads]  # [m]
        self.z_low = min(self.heights, default=0.0)  # [m]
        self.z_high = max(self.heights, default=0.0)  # [m]
        self.arrays = (np.array(self.starts), np.array(self.ends), np.array(self.heights))  # for ``ranges``
        self.lists = (self.starts, self.ends, self.heights, self.z_low)  # for the recorder's kernel


class UltrasonicSensor:
    """Reads the distance from the sensor head to the ground of a ``Terrain`` (§5.1).

    ``terrain`` may be replaced at any time (the browser edits the ground during
    a walk); noise and dropouts come from a numpy Generator seeded with ``seed``.
    """

    def __init__(self, terrain: Terrain, params: SensorParams | None = None, seed: int = 0) -> None:
        self.params = params if params is not None else SensorParams()
        self._rng = np.random.default_rng(seed)
        self._cos_max = math.cos(self.params.max_incidence)
        self.terrain = terrain

    def __deepcopy__(self, memo: dict[int, Any]) -> UltrasonicSensor:
        """A copy (the browser's checkpoints) drawing the same noise from then on; the terrain, its treads and
        the parameters are shared (never changed: a new terrain replaces them)."""
        twin = copy.copy(self)
        memo[id(self)] = twin
        twin._rng = copy.deepcopy(self._rng, memo)
        return twin

    @property
    def terrain(self) -> Terrain:
        """The ground the beam meets (the truth; only the sensor and the plant read it)."""
        return self._terrain

    @terrain.setter
    def terrain(self, terrain: Terrain) -> None:
        self._terrain = terrain
        self._treads = _Treads(terrain)

    def echo_range(self, pose: SensorPose) -> float | None:
        """The exact distance [m] along the beam to the nearest echoing tread, or None.

        No noise, quantisation, range window or dropout: the geometry alone.
        """
        ox, oz = pose.origin
        dx, dz = pose.down
        norm = math.hypot(dx, dz)
        cos_tilt = -dz / norm  # cosine of the angle between the beam and the vertical
        if cos_tilt < self._cos_max:
            return None  # treads are tilted past max_incidence from the beam's normal: no echo
        treads = self._treads
        z_top = min(treads.z_high, oz)
        if not treads.starts or treads.z_low >= oz:
            return None
        drift = dx / norm / cos_tilt  # [m/m] horizontal shift of the beam per metre of drop
        half = 0.5 * self.params.beam_diameter / cos_tilt  # [m] half width of the footprint
        x_a = ox + (oz - z_top) * drift
        x_b = ox + (oz - treads.z_low) * drift
        lo, hi = min(x_a, x_b) - half, max(x_a, x_b) + half
        starts, ends, heights = treads.starts, treads.ends, treads.heights
        best: float | None = None
        i = bisect_right(ends, lo)
        while i < len(starts) and starts[i] < hi:
            z = heights[i]
            if z < oz:
                centre = ox + (oz - z) * drift
                if starts[i] < centre + half and ends[i] > centre - half:
                    t = (oz - z) / cos_tilt
                    if best is None or t < best:
                        best = t
            i += 1
        return best

    def echo_ranges(self, origins: np.ndarray, downs: np.ndarray) -> np.ndarray:
        """``echo_range`` for N poses at once (origins, beam directions (N, 2)): ranges [m], NaN for no echo.

        The same arithmetic in the same order, element by element, so the numbers are bit for bit those of
        ``echo_range``. The treads tried are those any live beam's footprint may reach (found once for all
        beams, from bounds on the footprints: a superset of each beam's own, which changes nothing, as a
        tread no footprint reaches meets no beam); each is tried on every beam at once. A beam pointing one
        way for all poses (``downs`` a broadcast of one row: its rows' stride 0, as ``sensor_poses`` gives an
        upright body) is worked out once (``_along``).
        """
        n = len(origins)
        treads = self._treads
        if n == 0 or not treads.starts:
            return np.full(n, np.nan)
        if downs.strides[0] == 0 and downs.ndim == 2:
            return self._along(origins, *downs[0].tolist())
        ox, oz, dx, dz = origins[:, 0], origins[:, 1], downs[:, 0], downs[:, 1]
        norm = np.array(list(map(math.hypot, dx.tolist(), dz.tolist())))
        cos_tilt = -dz / norm
        live = (cos_tilt >= self._cos_max) & (treads.z_low < oz)
        drift = dx / norm / cos_tilt
        half = 0.5 * self.params.beam_diameter / cos_tilt
        flags = live.tolist()  # (plain Python: numpy's own all/any/min cost more on a stretch's few rows)
        everyone = False not in flags
        if not everyone and True not in flags:
            return np.full(n, np.nan)
        # every footprint lies within |drift| (oz - z_low) + half of ox: the drops to the treads span at most that
        reach = np.abs(drift) * (oz - treads.z_low) + half
        near, far = ox - reach, ox + reach
        if not everyone:
            near, far = near[live], far[live]
        lo, hi = min(near.tolist()) - _SLACK, max(far.tolist()) + _SLACK
        first, last = bisect_right(treads.ends, lo), bisect_left(treads.starts, hi)
        best = None
        for i in range(first, last):
            z = treads.heights[i]
            drop = oz - z  # > 0 exactly when the tread lies below the head
            centre = ox + drop * drift
            meets = (drop > 0.0) & (treads.starts[i] < centre + half) & (treads.ends[i] > centre - half)
            t = np.where(meets, drop / cos_tilt, np.nan)
            best = t if best is None else np.fmin(best, t)  # the nearest echoing tread (fmin passes NaN over)
        if best is None:
            return np.full(n, np.nan)
        if not everyone:
            best[~live] = np.nan
        return best

    def _along(self, origins: np.ndarray, dx: float, dz: float) -> np.ndarray:
        """``echo_ranges`` for N heads (origins (N, 2)) whose beams all point along (dx, dz): bit for bit, the
        beam's tilt, drift and footprint once, as floats. A beam straight down (no drift: an upright body) has
        each footprint centred on its head for every tread, and a tread under every footprint and below every
        head echoes for all of them: its drops alone, no masks (found from the heads' extremes: rounding is
        monotone, so the extremes of ox +- half are those of ox, +- half)."""
        n = len(origins)
        norm = math.hypot(dx, dz)
        cos_tilt = -dz / norm
        if not cos_tilt >= self._cos_max:  # (NaN too)
            return np.full(n, np.nan)
        drift = dx / norm / cos_tilt
        ox, oz = origins[:, 0], origins[:, 1]
        xs, zs = origins.T.tolist()
        if drift != 0.0 or not math.isfinite(sum(xs) + sum(zs)):  # (a NaN or inf head)
            return self.echo_ranges(origins, np.array([[dx, dz]]).repeat(n, axis=0))
        treads = self._treads
        half = 0.5 * self.params.beam_diameter / cos_tilt
        z_min, x_min, x_max = min(zs), min(xs), max(xs)
        everyone = treads.z_low < z_min
        if everyone:
            lo, hi = x_min - half - _SLACK, x_max + half + _SLACK
        else:  # the live heads' footprints (a head at or below the lowest tread meets none)
            live = oz > treads.z_low
            if not live.any():
                return np.full(n, np.nan)
            live_x = ox[live]
            lo, hi = float(live_x.min()) - half - _SLACK, float(live_x.max()) + half + _SLACK
        first, last = bisect_right(treads.ends, lo), bisect_left(treads.starts, hi)
        best, footprints = None, None
        for i in range(first, last):
            z, start, end = treads.heights[i], treads.starts[i], treads.ends[i]
            drop = oz - z  # > 0 exactly when the tread lies below the head
            if z < z_min and start < x_min + half and end > x_max - half:
                t = drop if cos_tilt == 1.0 else drop / cos_tilt  # the tread echoes for every head (x / 1 is x)
            else:
                if footprints is None:
                    footprints = (ox - half, ox + half)  # each footprint (its centre is its head: no drift)
                near, far = footprints
                t = np.where((drop > 0.0) & (start < far) & (end > near), drop / cos_tilt, np.nan)
            best = t if best is None else np.fmin(best, t)
        if best is None:
            return np.full(n, np.nan)
        if not everyone:
            best[oz <= treads.z_low] = np.nan
        return best

    def read_many(
        self, origins: np.ndarray, downs: np.ndarray, box: tuple[float, float, float, float] | None = None
    ) -> np.ndarray:
        """``read`` for N poses in order (origins, beam directions (N, 2)): readings [m], NaN for no echo.

        Equal to N calls of ``read``: the geometry for all at once, then noise and dropouts drawn from the
        same generator in the same order (only for the echoes, as ``read`` draws them). ``box``: the heads'
        (x_min, x_max, z_min, z_max) [m] if the caller knows them; then beams all straight down (an upright
        body's, ``downs`` one row broadcast) are read by ``read_down``.
        """
        p = self.params
        if p.noise > 0 or p.dropout > 0:
            return self.faults(self.echo_ranges(origins, downs))
        if box is not None and downs.strides[0] == 0 and downs.ndim == 2 and downs[0].tolist() == [0.0, -1.0]:
            down = self.read_down(origins, None, box)  # ([0.0, -1.0]: either zero)
            if down is not None:
                return down
        y = self.echo_ranges(origins, downs)
        y /= p.resolution  # (in place: echo_ranges' array is fresh)
        np.rint(y, out=y)  # as round(): to the nearest, ties to even
        y *= p.resolution
        if not len(y):
            return y
        low, high = y.item(y.argmin()), y.item(y.argmax())  # (the first NaN if there is one: then compare each)
        if p.range_min <= low and high <= p.range_max:
            return y  # every reading inside the range window
        return np.where((p.range_min <= y) & (y <= p.range_max), y, np.nan)

    def read_down(
        self, hip: np.ndarray, head: tuple[float, float] | None, box: tuple[float, float, float, float]
    ) -> np.ndarray | None:
        """``read_many`` for N beams all pointing straight down from heads at hip + head (hip (N, 2), head (x,
        z) [m]; None: the rows are the heads) inside box = (x_min, x_max, z_min, z_max) [m], bit for bit;
        None (ask ``read_many``) with noise or dropouts, for a NaN or infinite head or one at or below the
        lowest tread. ``_along``'s arithmetic with a tilt of 0: each footprint is its head +- half the beam,
        a range is a drop. The treads under every footprint and below every head echo for all: the highest
        of them is the nearest for every head (rounding is monotone), one subtraction; any other tread a
        footprint may reach is tried on every head. Without those the readings are monotone in the heads'
        heights, so the range window is checked on the lowest and highest head, as floats (Python's round is
        numpy's rint: to the nearest, ties to even). The heads' x are needed only for those other treads."""
        treads, p = self._treads, self.params
        if p.noise > 0 or p.dropout > 0:
            return None
        x_min, x_max, z_min, z_max = box
        if not math.isfinite(z_min + z_max + x_min + x_max) or not treads.z_low < z_min:
            return None
        half = 0.5 * p.beam_diameter  # (/ cos_tilt = 1 changes nothing)
        first = bisect_right(treads.ends, x_min - half - _SLACK)
        last = bisect_left(treads.starts, x_max + half + _SLACK)
        top, others = None, []
        for i in range(first, last):
            z = treads.heights[i]
            if z < z_min and treads.starts[i] < x_min + half and treads.ends[i] > x_max - half:
                top = z if top is None or z > top else top
            else:
                others.append(i)
        oz = hip[:, 1] if head is None else hip[:, 1] + head[1]
        best = None if top is None else oz - top
        if others:
            ox = hip[:, 0] if head is None else hip[:, 0] + head[0]
            near, far = ox - half, ox + half
            for i in others:
                drop = oz - treads.heights[i]
                t = np.where((drop > 0.0) & (treads.starts[i] < far) & (treads.ends[i] > near), drop, np.nan)
                best = t if best is None else np.fmin(best, t)
        if best is None:
            return np.full(len(hip), np.nan)
        res = p.resolution
        best /= res
        np.rint(best, out=best)
        best *= res
        if others or top is None:
            low, high = best.item(best.argmin()), best.item(best.argmax())
        else:
            low, high = round((z_min - top) / res) * res, round((z_max - top) / res) * res
        if p.range_min <= low and high <= p.range_max:
            return best
        return np.where((p.range_min <= best) & (best <= p.range_max), best, np.nan)

    def kernel_view(self) -> tuple[tuple[list[float], list[float], list[float], float], tuple[float, ...], bool]:
        """What the recorder's kernel (``_c/recorder.c``'s ``stretch``) takes to read as ``read_down`` and
        ``read_many`` do: the treads (starts, ends, heights [m], z_low [m]), (half the beam's width, _SLACK,
        resolution, range_min, range_max [m], the cosine of max_incidence), and whether the readings have noise
        or dropouts (then the kernel gives the exact ranges and ``faults`` draws them, as ``read_many``)."""
        p = self.params
        beam = (0.5 * p.beam_diameter, _SLACK, p.resolution, p.range_min, p.range_max, self._cos_max)
        return self._treads.lists, beam, p.noise > 0 or p.dropout > 0

    def faults(self, ranges: np.ndarray) -> np.ndarray:
        """The readings [m] (NaN: none) of exact ranges (N,) [m] (NaN: no echo), in order, through the noise,
        quantisation, range window and dropouts (``_fault``: the generator's draws of N ``read`` calls)."""
        return np.array([self._fault(float(v)) for v in ranges.tolist()])

    def _fault(self, y: float) -> float:
        """One exact range (NaN: none) through noise, quantisation, the range window and dropout, as ``read``."""
        if y != y:
            return math.nan
        p = self.params
        if p.noise > 0:
            y += float(self._rng.normal(0.0, p.noise))
        y = round(y / p.resolution) * p.resolution
        if not p.range_min <= y <= p.range_max:
            return math.nan
        if p.dropout > 0 and self._rng.random() < p.dropout:
            return math.nan
        return y

    def read(self, pose: SensorPose) -> float | None:
        """One reading y_sens [m] for the head at ``pose``, or None when no echo comes back.

        The exact range gets Gaussian noise, is quantised to ``resolution``, must
        lie in [range_min, range_max], and is then lost with probability ``dropout``.
        """
        p = self.params
        y = self.echo_range(pose)
        if y is None:
            return None
        if p.noise > 0:
            y += float(self._rng.normal(0.0, p.noise))
        y = round(y / p.resolution) * p.resolution
        if not p.range_min <= y <= p.range_max:
            return None
        if p.dropout > 0 and self._rng.random() < p.dropout:
            return None
        return y
