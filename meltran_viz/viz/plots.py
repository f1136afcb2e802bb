"""uPlot charts of the walk as of the playhead (viser ``gui.add_uplot``).

* x and x_ref of eq (3) against time, with the support foothold, whose jumps
  mark the exchanges;
* each foot's horizontal displacement from the hip (the paper's Fig 12);
* the sensed ground profile and its dy of eq (11) with the step threshold (Fig 6);
* the ankle torque u1 of eq (2);
* the phase portrait x-xdot of the current support phase (SVG: ``phase_portrait``).

The series are cut from the log; nothing is computed but differences and sorting.
"""

from __future__ import annotations

import html
from collections.abc import Sequence

import numpy as np
import viser
import viser.uplot as uplot

from ..log import Frame, ProfileSample
from .palette import REF_RGB, TRAIL_RGB, hex_of
from .phase_portrait import phase_svg
from .timeline import LogIndex

MAX_POINTS = 400  # per chart: the series are decimated to about this many points
_X_TIME: dict[str, uplot.Scale] = {"x": {"time": False, "auto": True}}
_LEGEND: uplot.Legend = {"show": True, "live": False}  # series names and colours, no "--" until hovered
# [px] top, right, bottom, left around each chart: viser's default top of 0 cut the top tick's label in half
PADDING = (10, 24, 0, 0)
_X_AXIS: uplot.Axis = {"space": 40}  # [px] between x ticks: several, even on a short range

Columns = tuple[np.ndarray, ...]


def _decimate(frames: Sequence[Frame]) -> list[Frame]:
    stride = max(1, len(frames) // MAX_POINTS)
    out = list(frames[::stride])
    if frames and out[-1] is not frames[-1]:
        out.append(frames[-1])
    return out


def com_columns(frames: Sequence[Frame], foothold_x: Sequence[float]) -> Columns:
    """(t, x, x_ref, support foothold x) [s, m, m, m]; ``foothold_x`` indexed by phase."""
    fs = _decimate(frames)
    t = np.array([f.t for f in fs])
    return (
        t,
        np.array([f.com[0] for f in fs]),
        np.array([f.x_ref for f in fs]),
        np.array([foothold_x[min(f.phase, len(foothold_x) - 1)] for f in fs]),
    )


def feet_columns(frames: Sequence[Frame]) -> Columns:
    """(t, left sole x - hip x, right sole x - hip x) [s, m, m], as in Fig 12."""
    fs = _decimate(frames)
    return (
        np.array([f.t for f in fs]),
        np.array([f.left[0] - f.com[0] for f in fs]),
        np.array([f.right[0] - f.com[0] for f in fs]),
    )


def torque_columns(frames: Sequence[Frame]) -> Columns:
    """(t, u1) [s, N m]: the ankle torque of eq (2)."""
    fs = _decimate(frames)
    return np.array([f.t for f in fs]), np.array([f.u1 for f in fs])


def profile_columns(samples: Sequence[ProfileSample], threshold: float) -> Columns:
    """(x, z, dy, +threshold, -threshold) [m], sorted by x, as in Fig 6."""
    stride = max(1, len(samples) // MAX_POINTS)
    picked = sorted(samples[::stride], key=lambda s: s.x)
    # keep every detected step even when decimating
    picked = sorted({id(s): s for s in picked + [s for s in samples if s.step]}.values(), key=lambda s: s.x)
    x = np.array([s.x for s in picked])
    ones = np.ones_like(x)
    return (
        x,
        np.array([s.z for s in picked]),
        np.array([s.dy for s in picked]),
        threshold * ones,
        -threshold * ones,
    )


_TITLE = "font-size:0.85em;font-weight:600;padding:0.4em 0.8em 0;margin-right:2.2em"


def chart_title(gui: viser.GuiApi, title: str) -> None:
    """A chart's title as a row of its own above it, wrapping in the panel's width: uPlot's own title runs
    under the chart's expand icon, which hid its end ("... support sole [m], supp")."""
    gui.add_html(f'<div class="meltran-plot-title" style="{_TITLE}">{html.escape(title)}</div>')


def _series(label: str, stroke: str, **extra: object) -> uplot.Series:
    return {"label": label, "stroke": stroke, "width": 1.5, **extra}  # type: ignore[typeddict-item]


class Plots:
    """The five charts of one session, refreshed by ``update``."""

    def __init__(self, gui: viser.GuiApi) -> None:
        def chart(title: str, n: int, series: tuple[uplot.Series, ...], **kw: object) -> viser.GuiUplotHandle:
            data = tuple(np.zeros(1) for _ in range(n))
            chart_title(gui, title)
            kw.setdefault("axes", (_X_AXIS, {}))
            return gui.add_uplot(data, series, scales=_X_TIME, legend=_LEGEND, aspect=1.7, padding=PADDING, **kw)  # type: ignore[arg-type]

        self.com = chart(
            "CoM x and x_ref [m]; foothold (jumps = exchanges)", 4,
            ({"label": "t [s]"}, _series("x", hex_of(TRAIL_RGB)), _series("x_ref", hex_of(REF_RGB), dash=(4, 3)),
             _series("foothold", "#555555")),
        )  # fmt: skip
        self.feet = chart(
            "Feet from the hip [m] (Fig 12)", 3,
            ({"label": "t [s]"}, _series("left", "#3866cc"), _series("right", "#cc4d38")),
        )  # fmt: skip
        self.profile = chart(
            "Sensed profile z and dy [m] (Fig 6)", 5,
            ({"label": "x [m]"}, _series("z", "#222222", scale="z"), _series("dy", "#dd2222", scale="dy"),
             _series("+thr", "#999999", scale="dy", dash=(2, 3)),
             _series("-thr", "#999999", scale="dy", dash=(2, 3))),
            axes=(_X_AXIS, {"scale": "z", "label": "z [m]"}, {"scale": "dy", "side": 1, "label": "dy [m]"}),
        )  # fmt: skip
        self.torque = chart("Ankle torque u1 [N m] (eq 2)", 2, ({"label": "t [s]"}, _series("u1", "#7744aa")))
        self._phase_shown = phase_svg([], 0.0, 1.0, 0)
        self.phase = gui.add_html(self._phase_shown)

    def update(self, index: LogIndex, t: float, step_threshold: float, t_c: float) -> None:
        """Show the walk up to the playhead t [s] (threshold of eq (11) [m], T_c of eq (6) [s])."""
        frames = index.frames_between(0.0, t)
        if not frames:
            return
        foothold_x = [f.x for f in index.log.footholds]
        self.com.data = com_columns(frames, foothold_x)
        self.feet.data = feet_columns(frames)
        self.torque.data = torque_columns(frames)
        samples = index.profile(t)
        if samples:
            self.profile.data = profile_columns(samples, step_threshold)
        current = frames[-1].phase
        in_phase = [f for f in frames[-1000:] if f.phase == current]
        if current < len(foothold_x):
            content = phase_svg(in_phase, foothold_x[current], t_c, current)
            if content != self._phase_shown:
                self.phase.content = self._phase_shown = content
