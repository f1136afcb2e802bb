"""The full-body verdict in the browser: its line in the status readout, the ZMP plot, the joint-torque plot
with the limits, and the ZMP marker with the support polygon on the ground.

Everything drawn comes from ``dynamics.Verdict`` (the core computes it from the log); here it is only cut
at the playhead, decimated and put on screen.
"""

from __future__ import annotations

import html

import numpy as np
import viser
import viser.uplot as uplot

from ..dynamics import Verdict
from .plots import PADDING, chart_title

MAX_POINTS = 400  # per chart
_X_TIME: dict[str, uplot.Scale] = {"x": {"time": False, "auto": True}}
_JOINT_COLOURS = ("#3866cc", "#5c8ae6", "#1f3f80", "#cc4d38", "#e6785c", "#80301f")  # left blues, right reds
ZMP_RGB = (220, 30, 30)
POLYGON_RGB = (250, 170, 30)


def verdict_html(verdict: Verdict | None) -> str:
    """``Dynamics: feasible`` or the first violation, with data-* attributes for scripts and tests."""
    if verdict is None:
        return '<div id="meltran-dynamics" data-feasible="" style="padding:0 0.8em">Dynamics: —</div>'
    colour = "#2e7d32" if verdict.feasible else "#c62828"
    kind = "" if verdict.first_violation is None else verdict.first_violation.kind
    return (
        f'<div id="meltran-dynamics" data-feasible="{int(verdict.feasible)}" data-kind="{kind}" '
        f'style="padding:0 0.8em;color:{colour}"><b>{html.escape(verdict.summary())}</b></div>'
    )


def _upto(verdict: Verdict, t: float) -> np.ndarray:
    """Indices of the verdict's ticks up to t [s], decimated to about MAX_POINTS."""
    n = int(np.searchsorted(verdict.t, t, side="right"))
    stride = max(1, n // MAX_POINTS)
    return np.arange(0, n, stride)


def zmp_columns(verdict: Verdict, t: float) -> tuple[np.ndarray, ...]:
    """(t, ZMP, support polygon's front, its back) [s, m, m, m], from the support sole's centre, up to the
    playhead: the bounds are the sole's +-d, wider in double support (both soles)."""
    i = _upto(verdict, t)
    x = verdict.support_x[i]
    front, back = verdict.polygon[i, 1] - x, verdict.polygon[i, 0] - x
    return verdict.t[i], np.clip(verdict.zmp[i] - x, back - 0.2, front + 0.2), front, back


def torque_columns(verdict: Verdict, t: float) -> tuple[np.ndarray, ...]:
    """(t, six joint torques, +leg limit, -leg limit, +ankle limit, -ankle limit) [s, N m] up to the playhead."""
    i = _upto(verdict, t)
    limits = [j.torque_limit for j in verdict.joints.values()]
    ones = np.ones(len(i))
    leg, ankle = max(limits), min(limits)
    return (verdict.t[i], *verdict.tau[i].T, leg * ones, -leg * ones, ankle * ones, -ankle * ones)


def _series(label: str, stroke: str, **extra: object) -> uplot.Series:
    return {"label": label, "stroke": stroke, "width": 1.5, **extra}  # type: ignore[typeddict-item]


class DynamicsPlots:
    """The ZMP and joint-torque charts of the Plots tab."""

    def __init__(self, gui: viser.GuiApi, joint_names: tuple[str, ...]) -> None:
        def chart(title: str, series: tuple[uplot.Series, ...]) -> viser.GuiUplotHandle:
            data = tuple(np.zeros(1) for _ in series)
            chart_title(gui, title)
            return gui.add_uplot(data, series, scales=_X_TIME, aspect=1.7, padding=PADDING)  # type: ignore[arg-type]

        bound = {"dash": (3, 3)}
        self.zmp = chart(
            "Full-body ZMP from the support sole [m], support polygon (±d; both soles in double support)",
            ({"label": "t [s]"}, _series("ZMP", "#dc1e1e"), _series("front", "#999999", **bound),
             _series("back", "#999999", **bound)),
        )  # fmt: skip
        joints = tuple(_series(name, c) for name, c in zip(joint_names, _JOINT_COLOURS, strict=True))
        self.torque = chart(
            "Joint torques [N m], limits (URDF effort)",
            ({"label": "t [s]"}, *joints, _series("+leg", "#777777", **bound), _series("-leg", "#777777", **bound),
             _series("+ankle", "#bbbbbb", **bound), _series("-ankle", "#bbbbbb", **bound)),
        )  # fmt: skip

    def update(self, verdict: Verdict | None, t: float) -> None:
        """Show the verdict's series up to the playhead t [s]."""
        if verdict is None or len(verdict.t) == 0 or t < verdict.t[0]:
            return
        self.zmp.data = zmp_columns(verdict, t)
        self.torque.data = torque_columns(verdict, t)


def zmp_at(verdict: Verdict | None, t: float) -> tuple[float, float, float, float] | None:
    """(ZMP x, support polygon from, to, its height) [m] at the playhead; None before or without a verdict."""
    if verdict is None or len(verdict.t) == 0 or t < verdict.t[0]:
        return None
    i = min(int(np.searchsorted(verdict.t, t)), len(verdict.t) - 1)
    lo, hi = verdict.polygon[i]
    return float(np.clip(verdict.zmp[i], lo - 0.2, hi + 0.2)), float(lo), float(hi), float(verdict.ground_z[i])
