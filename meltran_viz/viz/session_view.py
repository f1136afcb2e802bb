"""What one tab shows, as of its playhead: the scene, the status readout, the panels and the plots.

A mixin of ``session.Session``, called by its loop inside ``client.atomic()``.
Drawing only: the walk (runner.py) computed everything shown; a fall is shown
as fall.py says (drawn tipping for the point mass, as simulated for the
multibody plant).
"""

from __future__ import annotations

import time
from collections import deque

import viser

from ..dynamics import Verdict, contact_forces_at
from ..log import Frame
from ..terrain import Terrain
from .dynamics_view import DynamicsPlots, verdict_html, zmp_at
from .fall import DRAWN_NOTE, SIMULATED_NOTE, FallDrawing
from .gui import Status, WalkPanel, decision_html, fig10_html, map_html, status_html
from .gui_lessons import LessonsPanel, lesson_html
from .gui_planners import ComparePanel
from .lessons import Lesson, Moment
from .playback import Playback
from .plots import Plots
from .runner import WalkRunner
from .scene import SceneView
from .session_inputs import END_SLACK
from .timeline import LogIndex

PLOT_PERIOD = 0.25  # [s] between plot refreshes while playing


class SessionView:
    """The drawing of ``Session``; the attributes below are the session's (set in its ``__init__``)."""

    client: viser.ClientHandle
    runner: WalkRunner
    playback: Playback
    index: LogIndex
    scene: SceneView
    panel: WalkPanel
    plots: Plots
    dynamics_plots: DynamicsPlots
    lessons_panel: LessonsPanel
    compare: ComparePanel
    fall: FallDrawing
    replan_ms: deque[float]
    show_reach: bool
    follow: bool
    _verdict: tuple[object, Verdict | None]
    _ground: Terrain | None
    _plots_at: float
    _plots_t: float
    _lesson: Lesson | None
    _moments: list[Moment]
    _moment: int

    _update_times: deque[float]

    @property
    def update_rate(self) -> float:
        """[Hz] scene updates per second over the last couple of seconds."""
        times = self._update_times
        if len(times) < 2 or times[-1] == times[0]:
            return 0.0
        return (len(times) - 1) / (times[-1] - times[0])

    def verdict(self) -> Verdict | None:
        """The full-body verdict of the walk, once it is simulated to its end (computed once per walk)."""
        w = self.runner.walker
        key = (self.runner.generation, id(w), w.t)
        if not w.done:
            return None
        if self._verdict[0] != key:
            self._verdict = (key, w.result().dynamics)
        return self._verdict[1]

    def status(self) -> Status:
        """The status readout as of the playhead."""
        t, w, index = self.playback.t, self.runner.walker, self.index
        frame = index.frame(t)
        at_end = w.done and t >= w.t - END_SLACK
        exchange = index.exchange_number(t)
        return Status(
            pattern=frame.pattern if frame else "I",
            footholds=len(index.footholds(t)),
            stepping_uses=index.stepping_uses(t),
            t=min(t, w.t),  # past a point-mass fall the playhead is in the drawn tipping: no simulated time
            simulated=w.t,
            playing=self.playback.playing,
            speed=self.playback.speed,
            exchange=exchange if exchange else None,
            outcome=w.outcome if at_end else None,
            reason=w.reason if at_end else "",
            replan_ms=self.replan_ms[-1] if self.replan_ms else None,
            rate_hz=self.update_rate,
            session=self.client.client_id,
            dynamics=verdict_html(self.verdict()),
            plant=w.params.plant,
        )

    def _fall_mark(self, frame: Frame | None) -> tuple[float, float] | None:
        """(x, z) [m] of the foremost sole when the playhead is at the end of a walk that fell, else None."""
        w = self.runner.walker
        if frame is None or not (w.done and w.outcome == "fell" and self.playback.t >= w.t - END_SLACK):
            return None
        sole = max(frame.left, frame.right, key=lambda p: p[0])
        return (sole[0], sole[1])

    def _show_fall(self, frame: Frame | None) -> None:
        """At the end of a walk that fell: the mark, and the robot falling (fall.py) — as simulated by the
        multibody plant (its log holds the fall), drawn tipping over for the point mass (its log stops)."""
        mark, w = self._fall_mark(frame), self.runner.walker
        if mark is None or frame is None:
            self.fall.reset()
            self.scene.show_end(None)
        elif w.params.plant == "multibody":
            self.scene.show_end(mark, frame.q, SIMULATED_NOTE)
        else:
            self.fall.at((self.runner.generation, id(w), w.t), self.playback.t - w.t)  # on the timeline
            self.scene.show_end(mark, self.fall.pose(frame, self.runner.model.d), DRAWN_NOTE)

    def _draw(self, force_plots: bool) -> None:
        t, index, panel = self.playback.t, self.index, self.panel
        ground = self.runner.ground_at(t)
        with self.client.atomic():
            self.compare.poll()
            if ground is not self._ground:  # the ground in force at the playhead (edits have a time)
                self._ground = ground
                self.scene.draw_terrain(ground)
            frame = self.scene.draw(index, t, self.show_reach)
            self._show_fall(frame)
            self.scene.show_zmp(zmp_at(self.verdict(), t))
            self.scene.show_contacts(contact_forces_at(index.log, t, self.runner.model))
            panel.show("status", panel.gui_status, status_html(self.status()))
            panel.show("decision", panel.gui_decision, decision_html(index.decision(t)))
            if frame is not None:
                footholds = index.log.footholds
                previous = footholds[frame.phase - 1].pattern if 0 < frame.phase <= len(footholds) else None
                panel.show("fig10", panel.gui_fig10, fig10_html(frame.pattern, previous))
                self.scene.follow(frame.com[0] if self.follow else None)
            maps = index.log.maps
            end = maps[-1] if maps else None
            panel.show("map", panel.gui_map, map_html(index.map(t), t, end, self.runner.walker.t))
            panel.show_time(t, self.runner.play_end)
            self.lessons_panel.show(lesson_html(self._lesson, self._moments, self._moment, self.playback.playing))
        now = time.perf_counter()
        moved = t != self._plots_t
        due = now - self._plots_at >= PLOT_PERIOD or not self.playback.playing
        if force_plots or (moved and due):
            self._plots_at, self._plots_t = now, t
            params = self.runner.walker.params
            self.plots.update(index, t, params.step_threshold, params.t_c)
            self.dynamics_plots.update(self.verdict(), t)
