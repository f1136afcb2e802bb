"""The 3D side view of one session: terrain, robot, sensing, maps, footholds and the plan.

World frame of docs/formats.md: x forward, z up, y lateral. The walk is drawn in
the x-z plane; the overlays (profile, landing-area map M, footholds, plan) lie
in a plane just in front of the terrain (``Y_FRONT``) so a side camera sees
them. Everything comes from the walk log as of the playhead: the sensed
profile (eqs 9-10), detected steps (eq 11), inhibited areas (eq 12) and M
(§5.2) like the paper's Fig 6; footholds numbered in landing order and
coloured by pattern like Fig 11; the current constraint lines Q1Q2, Q2Q3 and
R (Fig 2); the planned P1, P2 and the landing areas S1, S2 (§6.3, Fig 9).
"""

from __future__ import annotations

import numpy as np
import viser

from ..log import Decision, Frame, MapSnapshot, Phase
from ..robot import MeltranModel
from ..terrain import Terrain
from .dynamics_view import POLYGON_RGB, ZMP_RGB
from .labels import GOAL_POST_HEIGHT, GOAL_POST_Y, foothold_labels, goal_label_z, point_labels
from .palette import (
    BEAM_RGB,
    FALL_RGB,
    GHOST_RGB,
    GOAL_RGB,
    INHIBITED_RGB,
    LINE_RGB,
    MAP_RGB,
    NO_ECHO_RGB,
    PATTERN_HEX,
    PATTERN_RGB,
    PROFILE_RGB,
    S_RGB,
    STEP_RGB,
    TRAIL_RGB,
)  # fmt: skip

__all__ = ["PATTERN_HEX", "PATTERN_RGB", "SceneView"]
from .robot_view import RobotView
from .timeline import LogIndex

Y_FRONT = -0.14  # [m] plane of the overlays, in front of the terrain
TERRAIN_WIDTH = 0.24  # [m] lateral extent of the treads
FOLLOW_DEADBAND = 0.002  # [m] the view follows the robot once it moved this far
TRAIL_SECONDS = 4.0  # [s] length of the centre-of-mass trail
TRAIL_POINTS = 200  # at most this many points in the trail
FOOT_LENGTH = 0.08  # [m] drawn length of a foothold marker
MAP_DEPTH = 0.010  # [m] M and the inhibited areas are drawn this far below the sensed tread
FOOTHOLD_DEPTH = 0.024  # [m] foothold markers are drawn this far below their tread
GROUND_DEPTH = 0.12  # [m] the ground is drawn this deep under its lowest tread (room for the foothold numbers)
LINE_Y = Y_FRONT - 0.012  # [m] constraint lines a little nearer the camera (at -y) than the trail
FELL_LABEL_DROP = 0.085  # [m] the "fell" label sits this far below the sole
PLAN_FADE = 0.55  # [-] a plan older than the support phase shown is blended this much towards white
FORCE_SCALE = 0.002  # [m/N] contact-force arrows


def _segments(points: list[tuple[tuple[float, float], tuple[float, float]]], y: float) -> np.ndarray:
    """(x, z) segment end pairs -> viser line segments (N, 2, 3) in the plane y."""
    if not points:  # nothing to show: one degenerate segment far below the ground
        return np.full((1, 2, 3), -10.0, dtype=np.float32)
    arr = np.array(points, dtype=np.float32).reshape(-1, 2, 2)
    return np.stack([arr[..., 0], np.full(arr.shape[:2], y, np.float32), arr[..., 1]], axis=-1)


def _faded(rgb: tuple[int, int, int], fade: float) -> tuple[int, int, int]:
    """``rgb`` blended ``fade`` (0..1) of the way towards white."""
    r, g, b = (int(round(c + (255 - c) * fade)) for c in rgb)
    return r, g, b


class SceneView:
    """The scene of one browser tab; ``draw(index, t)`` shows the walk as of time t [s]."""

    def __init__(self, scene: viser.SceneApi, model: MeltranModel) -> None:
        self.scene = scene
        self._world = scene.add_frame("/world", show_axes=False)  # slid along x to follow the robot
        self._anchor = 0.0  # [m] world x shown where the camera first looks
        self.robot = RobotView(scene, model)
        self._terrain_nodes: list[viser.SceneNodeHandle] = []
        self._footholds: list[viser.SceneNodeHandle] = []  # one marker per foothold
        self._foothold_labels: list[viser.LabelHandle] = []
        self._lines: dict[str, viser.LineSegmentsHandle] = {}
        self._clouds: dict[str, viser.PointCloudHandle] = {}
        self._labels: dict[str, viser.LabelHandle] = {}
        self._ghosts: dict[str, viser.BoxHandle] = {}
        self._profile_x = np.zeros(0)
        self._profile_z = np.zeros(0)
        self._profile_step = np.zeros(0, dtype=bool)
        self._hip: tuple[float, float] = (0.0, 0.0)  # [m] hip (CoM) of the frame shown
        self.contacts_shown = 0  # contact-force arrows drawn now
        self.invalidate()

    def invalidate(self) -> None:
        """Forget what was drawn from the log (a new walk replaced it)."""
        self._shown: dict[str, object] = {}
        self._n_profile = 0  # profile samples shown (sensed by the playhead)
        self._start_z: float | None = None  # [m] believed height of P0
        self._profile_x = self._profile_x[:0]
        self._profile_z = self._profile_z[:0]
        self._profile_step = self._profile_step[:0]

    # -- terrain ----------------------------------------------------------------------------------

    def draw_terrain(self, terrain: Terrain) -> None:
        """Solid treads as boxes, ditches as gaps with a dark floor, and the goal flag."""
        self._anchor = terrain.start  # the followed hip is shown where it starts (camera.py frames it)
        for node in self._terrain_nodes:
            node.remove()
        self._terrain_nodes = []
        bounds = terrain.tread_bounds()
        heights = [h for _, _, h in bounds if h is not None]
        base = min(heights + [0.0]) - GROUND_DEPTH  # [m] bottom of the drawn ground
        for i, (a, b, h) in enumerate(bounds):
            name = f"/world/terrain/segment{i}"
            if h is None:
                size, z, color = (b - a, TERRAIN_WIDTH, 0.004), base + 0.002, (70, 70, 75)
            else:
                size, z = (b - a, TERRAIN_WIDTH, h - base), (h + base) / 2
                color = (214, 190, 150) if i % 2 == 0 else (196, 170, 128)
            box = self.scene.add_box(name, color=color, dimensions=size, position=((a + b) / 2, 0.0, z))
            self._terrain_nodes.append(box)
        top = max(heights + [0.0])
        post = (terrain.goal, GOAL_POST_Y, top + GOAL_POST_HEIGHT / 2)  # behind the robot, not through it
        self._terrain_nodes += [
            self.scene.add_box("/world/terrain/goal", color=GOAL_RGB, dimensions=(0.006, 0.006, GOAL_POST_HEIGHT),
                               position=post),
            self.scene.add_label("/world/terrain/goal_label", "goal", position=(terrain.goal, GOAL_POST_Y,
                                 goal_label_z(top)), anchor="bottom-center"),
        ]  # fmt: skip

    @property
    def anchor(self) -> float:
        """[m] where the followed hip is shown (the camera is framed around it)."""
        return self._anchor

    def follow(self, x: float | None) -> None:
        """Slide the world so that x [m] sits at the anchor, the start (None: world as it is)."""
        target = 0.0 if x is None else self._anchor - x  # [m] world frame position along x
        current = float(self._world.position[0])
        if abs(target - current) > FOLLOW_DEADBAND or (x is None and current != 0.0):
            self._world.position = (target, 0.0, 0.0)

    # -- per frame --------------------------------------------------------------------------------

    def draw(self, index: LogIndex, t: float, show_reach: bool) -> Frame | None:
        """Update everything to the playhead t [s]; returns the frame shown."""
        frame = index.frame(t)
        if frame is None:
            return None
        if self._shown.get("frame") is not frame:  # paused: nothing to move
            self._shown["frame"] = frame
            self.robot.show(frame.q)
            self._draw_beam(frame)
            self._draw_trail(index, t)
        self._draw_profile(index, t)
        self._draw_map(index.map(t))
        self._draw_footholds(index, t)
        self._hip = frame.com
        self._draw_phase(index.phase(frame.phase))
        decision = index.decision(t)  # the last plan stays drawn, fainter, until the next decision
        self._draw_plan(decision, show_reach, stale=decision is not None and decision.phase != frame.phase)
        return frame

    def show_end(self, fell: tuple[float, float] | None, q: tuple[float, ...] | None = None, note: str = "") -> None:
        """A cross and "fell here" (and ``note``) at (x, z) [m] where a walk that fell ended, the robot drawn
        in configuration ``q`` (fall.py: tipping over, or as simulated); None hides the mark."""
        before = self._shown.get("fell")
        if before == (fell, q, note):
            return
        self._shown["fell"] = (fell, q, note)
        shown = self._shown.get("frame")
        if q is None and isinstance(before, tuple) and before[0] is not None and isinstance(shown, Frame):
            q = shown.q  # the mark goes: the robot stands as logged again
        if q is not None:
            self.robot.show(q)
        if isinstance(shown, Frame):  # a drawn tipping has no sensing: its beam would stand where the head was
            drawn = fell is not None and q is not None and tuple(q) != tuple(shown.q)
            self._draw_beam(None if drawn else shown)
        x, z = fell if fell is not None else (0.0, -10.0)
        d = 0.025  # [m] half size of the cross
        cross = _segments([((x - d, z - d), (x + d, z + d)), ((x - d, z + d), (x + d, z - d))], LINE_Y - 0.004)
        self._line("/world/fell/cross", cross, FALL_RGB, 0.006)
        # under the foothold numbers: above the foot are the R, P1 and P2 labels
        text = "✕ fell here" + (f" ({note})" if note else "")
        self._label("/world/fell/label", text, x, z - FELL_LABEL_DROP, visible=fell is not None)

    def show_outcome(self, text: str, x: float, z: float) -> None:
        """The walk's outcome (``text``) in a label at (x, z) [m] (the replay's last frame)."""
        self._label("/world/outcome", text, x, z)

    def show_contacts(self, contacts: tuple[tuple[tuple[float, float], tuple[float, float]], ...]) -> None:
        """Contact-force arrows (full-body mode): ((point [m], force [N]), ...), drawn 2 mm per newton."""
        if self._shown.get("contacts") == contacts:
            return
        self._shown["contacts"] = contacts
        self.contacts_shown = len(contacts)  # arrows drawn now (tests read it)
        pairs = [((x, z), (x + FORCE_SCALE * fx, z + FORCE_SCALE * fz)) for (x, z), (fx, fz) in contacts]
        self._line("/world/contacts", _segments(pairs, LINE_Y - 0.01), ZMP_RGB, 0.004)

    def show_zmp(self, zmp: tuple[float, float, float, float] | None) -> None:
        """The full-body ZMP (a red tick) and the support polygon (orange) on the ground; None hides them.

        ``zmp`` = (ZMP x, polygon from, to, ground height) [m], from the verdict (``dynamics_view.zmp_at``).
        """
        if self._shown.get("zmp") == zmp:
            return
        self._shown["zmp"] = zmp
        x, lo, hi, z = zmp if zmp is not None else (0.0, 0.0, 0.0, -10.0)
        self._line("/world/zmp/polygon", _segments([((lo, z + 0.002), (hi, z + 0.002))], LINE_Y - 0.006),
                   POLYGON_RGB, 0.006)  # fmt: skip
        self._line("/world/zmp/marker", _segments([((x, z - 0.012), (x, z + 0.016))], LINE_Y - 0.008), ZMP_RGB, 0.008)

    def _line(self, name: str, points: np.ndarray, color: tuple[int, int, int], thickness: float) -> None:
        """Line segments ``name``: created once, then their points, colour and thickness updated."""
        handle = self._lines.get(name)
        if handle is None:
            self._lines[name] = self.scene.add_line_segments(
                name, points, color, thickness=thickness, thickness_units="world"
            )
            return
        handle.points = points
        colors = np.array(color, dtype=np.uint8)  # one colour for all, as add_line_segments stores it
        if handle.colors.shape != colors.shape or not np.array_equal(handle.colors, colors):
            handle.colors = colors
        if handle.thickness != thickness:
            handle.thickness = thickness

    def _cloud(self, name: str, points: np.ndarray, colors: np.ndarray, size: float) -> None:
        handle = self._clouds.get(name)
        if handle is None:
            self._clouds[name] = self.scene.add_point_cloud(
                name,
                points,
                colors,
                point_size=size,
                point_shape="circle",
                precision="float32",  # type: ignore[arg-type]
            )
        else:
            handle.points, handle.colors = points, colors

    def beam_shown(self) -> bool:
        """Whether the sensor beam (or its no-echo stub) is drawn now (tests read it)."""
        handle = self._lines.get("/world/sensor/beam")
        return handle is not None and bool(np.all(handle.points[..., 2] > -9.0))

    def label_shown(self, name: str) -> str | None:
        """The text of the scene label ``name`` if it is shown, else None (labels are drawn in WebGL)."""
        handle = self._labels.get(name)
        return handle.text if handle is not None and handle.visible else None

    def _label(
        self, name: str, text: str, x: float, z: float, visible: bool = True, anchor: str = "bottom-center"
    ) -> None:
        handle = self._labels.get(name)
        if handle is None:
            handle = self._labels[name] = self.scene.add_label(name, text, anchor=anchor)  # type: ignore[arg-type]
        if handle.anchor != anchor:
            handle.anchor = anchor  # type: ignore[assignment]
        handle.text = text
        handle.position = (x, Y_FRONT - 0.01, z)
        handle.visible = visible

    def _draw_beam(self, frame: Frame | None) -> None:
        """The sensor beam of ``frame`` (gold to the ground it hit, a grey stub for no echo); None hides it."""
        if frame is None:
            self._line("/world/sensor/beam", _segments([], 0.0), BEAM_RGB, 0.003)
            return
        o = frame.sensor_origin
        if frame.sensor_hit is not None:
            self._line("/world/sensor/beam", _segments([(o, frame.sensor_hit)], 0.0), BEAM_RGB, 0.003)
        else:  # no echo: a short grey stub
            self._line("/world/sensor/beam", _segments([(o, (o[0], o[1] - 0.08))], 0.0), NO_ECHO_RGB, 0.002)

    def _draw_trail(self, index: LogIndex, t: float) -> None:
        frames = index.frames_between(t - TRAIL_SECONDS, t)
        stride = max(1, len(frames) // TRAIL_POINTS)
        pts = [f.com for f in frames[::stride]] + ([frames[-1].com] if frames else [])
        pairs = list(zip(pts[:-1], pts[1:], strict=True))
        self._line("/world/com_trail", _segments(pairs, Y_FRONT), TRAIL_RGB, 0.003)

    def _sync_profile(self, index: LogIndex) -> None:
        samples = index.log.profile[len(self._profile_x) :]
        if samples:
            self._profile_x = np.concatenate([self._profile_x, [s.x for s in samples]])
            self._profile_z = np.concatenate([self._profile_z, [s.z for s in samples]])
            self._profile_step = np.concatenate([self._profile_step, [s.step for s in samples]])

    def _draw_profile(self, index: LogIndex, t: float) -> None:
        self._sync_profile(index)
        self._start_z = index.log.footholds[0].z if index.log.footholds else None
        n = index.profile_count(t)
        if self._shown.get("profile") == n:
            return
        self._shown["profile"] = self._n_profile = n
        x, z, step = self._profile_x[:n], self._profile_z[:n], self._profile_step[:n]
        if n == 0:
            x, z, step = np.zeros(1), np.full(1, -10.0), np.zeros(1, dtype=bool)
        pts = np.stack([x, np.full_like(x, Y_FRONT), z], axis=-1).astype(np.float32)
        colors = np.where(step[:, None], np.array(STEP_RGB), np.array(PROFILE_RGB)).astype(np.uint8)
        self._cloud("/world/sensing/profile", pts, colors, 0.005)

    def sensed_height(self, a: float, b: float) -> float | None:
        """[m] what the robot believes the ground height is over [a, b].

        The median of the profile samples sensed there; where there are none
        (the stretch around the start it takes as known), the height of P0.
        """
        n = self._n_profile
        x, z, step = self._profile_x[:n], self._profile_z[:n], self._profile_step[:n]
        inside = (x >= a) & (x <= b) & ~step
        if inside.any():
            return float(np.median(z[inside]))
        return self._start_z

    def _draw_map(self, snapshot: MapSnapshot | None) -> None:
        if self._shown.get("map") is snapshot:
            return
        self._shown["map"] = snapshot
        landing = snapshot.landing if snapshot else ()
        inhibited = snapshot.inhibited if snapshot else ()
        m_pairs, ends = [], []
        for a, b in landing:
            z = self.sensed_height(a, b)
            z = -10.0 if z is None else z - MAP_DEPTH
            m_pairs.append(((a, z), (b, z)))
            ends += [(a, z), (b, z)]
        self._line("/world/map/M", _segments(m_pairs, Y_FRONT - 0.005), MAP_RGB, 0.008)
        end_pts = np.array([(x, Y_FRONT - 0.01, z) for x, z in ends] or [(0.0, 0.0, -10.0)], dtype=np.float32)
        self._cloud("/world/map/ends", end_pts, np.array(MAP_RGB, dtype=np.uint8), 0.010)
        i_pairs = []
        for a, b in inhibited:
            z = self.sensed_height(a - 0.02, b + 0.02)
            z = -10.0 if z is None else z - MAP_DEPTH
            i_pairs.append(((a, z), (b, z)))
        self._line("/world/map/inhibited", _segments(i_pairs, Y_FRONT - 0.004), INHIBITED_RGB, 0.006)

    def _draw_footholds(self, index: LogIndex, t: float) -> None:
        footholds = index.footholds(t)
        if len(self._footholds) == len(footholds):
            return
        while len(self._footholds) > len(footholds):
            self._footholds.pop().remove()
        for f in footholds[len(self._footholds) :]:
            self._footholds.append(
                self.scene.add_box(
                    f"/world/footholds/{f.index}/marker",
                    color=PATTERN_RGB.get(f.pattern, (0, 0, 0)),
                    dimensions=(FOOT_LENGTH, 0.004, 0.006),
                    position=(f.x, Y_FRONT, f.z - FOOTHOLD_DEPTH),
                )  # fmt: skip
            )
        labels = foothold_labels(footholds)  # shared and shifted so that no two collide
        while len(self._foothold_labels) > len(labels):
            self._foothold_labels.pop().remove()
        for k, (text, x, z) in enumerate(labels):
            position = (x, Y_FRONT - 0.01, z)
            if k == len(self._foothold_labels):
                name = f"/world/footholds/label{k}"
                self._foothold_labels.append(self.scene.add_label(name, text, position=position, anchor="top-center"))
                continue
            handle = self._foothold_labels[k]
            if handle.text != text:
                handle.text = text
            if tuple(handle.position) != position:
                handle.position = position

    def _draw_phase(self, phase: Phase | None) -> None:
        hip_x = round(self._hip[0], 2)  # [m] the labels move off the body as the hip passes them
        if self._shown.get("phase") is phase and self._shown.get("phase_hip") == hip_x:
            return
        self._shown["phase"], self._shown["phase_hip"] = phase, hip_x
        pairs = []
        if phase is not None:
            pairs.append(phase.line_in)
            if phase.line_out is not None:
                pairs.append(phase.line_out)
        self._line("/world/plan/constraint_lines", _segments(pairs, LINE_Y), LINE_RGB, 0.005)
        points = {}
        if phase is not None:
            points = {"Q1": phase.line_in[0], "Q2": phase.line_in[1], "R": phase.r}
            if phase.line_out is not None:
                points["Q3"] = phase.line_out[1]
        placed = point_labels(points, self._hip)
        for name in ("Q1", "Q2", "Q3", "R"):
            x, z, anchor = placed.get(name, (0.0, 0.0, "top-center"))
            self._label(f"/world/plan/{name}", name, x, z, visible=name in points, anchor=anchor)

    def _draw_plan(self, decision: Decision | None, show_reach: bool, stale: bool = False) -> None:
        """P1, P2 as ghost feet and S1, S2 as lines (§6.3, Fig 9); ``stale``: drawn fainter."""
        key = (decision, show_reach, stale)
        if self._shown.get("plan") == key:
            return
        self._shown["plan"] = key
        fade = PLAN_FADE if stale else 0.0
        for name in ("P1", "P2"):
            x = getattr(decision, name.lower()) if decision is not None else None
            z = self.sensed_height(x - 0.01, x + 0.01) if x is not None else None
            visible = x is not None and z is not None
            ghost = self._ghosts.get(name)
            if ghost is None:
                ghost = self._ghosts[name] = self.scene.add_box(
                    f"/world/plan/{name}", color=GHOST_RGB, dimensions=(FOOT_LENGTH, 0.05, 0.01), opacity=0.45
                )
            if visible:
                assert x is not None and z is not None
                ghost.position = (x, Y_FRONT + 0.03, z + 0.008)
                ghost.opacity = 0.45 * (1.0 - fade)
            ghost.visible = visible
            self._label(f"/world/plan/{name}_label", name, x or 0.0, (z or 0.0) + 0.02, visible=visible)
        for name in ("S1", "S2"):
            areas = getattr(decision, name.lower()) if decision is not None and show_reach else ()
            pairs = []
            for a, b in areas:
                z = self.sensed_height(a, b)
                if z is not None:
                    lift = 0.016 if name == "S1" else 0.024
                    pairs.append(((a, z + lift), (b, z + lift)))
            self._line(f"/world/plan/{name}", _segments(pairs, Y_FRONT - 0.006), _faded(S_RGB[name], fade), 0.005)
