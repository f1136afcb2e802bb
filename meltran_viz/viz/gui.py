"""The walk controls and readouts of one browser tab (docs/formats.md §4).

Buttons ``Walk``, ``Pause``, ``Step``, ``Reset``; speed 0.1x-4x; a time
scrubber over what has been simulated; the status readout (``Pattern: I`` ...
``Pattern: IV``, footholds, stepping-gait uses, time, outcome and reason); the
landing-area map M as text; the planner's latest decision in one line; and the
pattern transitions of Fig 10 with the current pattern lit. Callbacks only put
an input in the session's queue.
"""

from __future__ import annotations

import asyncio
import html
from collections.abc import Callable
from dataclasses import dataclass

import viser

from ..lipm import Pattern, next_pattern
from ..log import Decision, MapSnapshot
from .gui_planners import out_of_time_note
from .inputs import ExportReplay, Input, Press, Scrub, SetSpeed, Toggle
from .page_script import page_script_html
from .palette import PATTERN_HEX, legend_html
from .playback import SPEED_MAX, SPEED_MIN
from .safety import guarded
from .slider_sync import SyncedSlider

Emit = Callable[[Input], None]


def on_user(handle: viser.GuiInputHandle, emit: Emit, make: Callable[[], Input]) -> None:
    """Emit ``make()`` whenever the user (not the server) changes ``handle``."""

    def callback(event: viser.GuiEvent) -> None:
        if event.client is not None:
            emit(make())

    handle.on_update(guarded(callback, f"field {handle.label!r}"))


_FIG10_AT = {"I": (55, 75), "II": (185, 75), "III": (55, 195), "IV": (185, 195)}  # node centres in the SVG
_FIG10_LABEL = {  # where the s2 sign of each transition is written
    ("I", "II"): (120, 60), ("II", "II"): (228, 30), ("II", "III"): (138, 98), ("I", "III"): (82, 139),
    ("III", "I"): (28, 139), ("III", "IV"): (120, 212), ("IV", "I"): (126, 172), ("IV", "IV"): (228, 250),
}  # fmt: skip
_MEANING = {
    "I": "x̄ > 0, v̄ = 0: turns ahead of the foot (start, end, stepping)",
    "II": "x̄ = 0, v̄ > 0: passes over the foot, walking forward",
    "III": "x̄ < 0, v̄ = 0: turns behind the foot (start, end, stepping)",
    "IV": "x̄ = 0, v̄ < 0: passes over the foot, walking backward",
}


@dataclass(frozen=True)
class Status:
    """What the status readout shows, as of the playhead."""

    pattern: str
    footholds: int
    stepping_uses: int
    t: float  # [s] playhead
    simulated: float  # [s] how far the walk has been simulated
    playing: bool
    speed: float
    exchange: int | None  # the playhead stands on this support exchange (1-based)
    outcome: str | None  # shown once the playhead reaches the end of a finished walk
    reason: str
    replan_ms: float | None  # [ms] last edit -> scene updated
    rate_hz: float  # scene updates per second
    session: int = 0  # the client id of the tab (scripts and tests find its session by it)
    dynamics: str = ""  # the full-body verdict line (``dynamics_view.verdict_html``)
    plant: str = "point_mass"  # what moves the robot (``WalkParams.plant``)


PLANT_TEXT = {
    "point_mass": "point mass (the paper's §4 model)",
    "multibody": "full body (multibody, simulated contacts: arrows at the soles)",
}


def status_html(s: Status) -> str:
    """The status readout; data-* attributes carry the same facts for scripts and tests."""
    state = f"playing {s.speed:.1f}×" if s.playing else "paused"
    if not s.playing and s.exchange is not None:
        state = f"paused at support exchange {s.exchange}"
    reason = s.reason + (out_of_time_note(s.reason) if s.outcome == "error" else "")
    outcome = f"<b>Outcome: {html.escape(s.outcome)}</b> — {html.escape(reason)}" if s.outcome else "Outcome: —"
    replan = f"{s.replan_ms:.0f} ms" if s.replan_ms is not None else "—"
    colour = PATTERN_HEX.get(s.pattern, "#000")
    return (
        f'<div id="meltran-status" data-pattern="{s.pattern}" data-footholds="{s.footholds}" '
        f'data-stepping="{s.stepping_uses}" data-t="{s.t:.3f}" data-playing="{int(s.playing)}" '
        f'data-exchange="{s.exchange or ""}" data-outcome="{s.outcome or ""}" data-session="{s.session}" '
        f'data-plant="{html.escape(s.plant)}" '
        f'style="font-size:0.9em;line-height:1.5;padding:0 0.8em">'
        f'<div style="font-size:1.15em"><b style="color:{colour}">Pattern: {s.pattern}</b></div>'
        f"<div>Footholds: {s.footholds} · stepping-gait uses: {s.stepping_uses}</div>"
        f"<div>t = {s.t:.2f} s of {s.simulated:.2f} s simulated · {state}</div>"
        f"<div>Plant: {html.escape(PLANT_TEXT.get(s.plant, s.plant))}</div>"
        f"<div>{outcome}</div>{s.dynamics}"
        f'<details style="color:#888;font-size:0.85em"><summary>details</summary>'
        f"re-plan {replan} · scene {s.rate_hz:.0f} updates/s</details></div>"
    )


def _intervals(intervals: tuple[tuple[float, float], ...]) -> str:
    return ", ".join(f"[{a:.3f}, {b:.3f}]" for a, b in intervals) or "∅"


def map_html(now: MapSnapshot | None, t: float, end: MapSnapshot | None, t_end: float) -> str:
    """M and the inhibited areas at the playhead and at the end of the simulated walk, as text."""

    def rows(m: MapSnapshot | None) -> str:
        if m is None:
            return "M = ∅"
        return f"M = {_intervals(m.landing)}<br>inhibited: {_intervals(m.inhibited)}"

    end_m = _intervals(end.landing) if end else ""
    return (
        f'<div id="meltran-map" data-m-end="{html.escape(end_m)}" style="font-size:0.8em;padding:0 0.8em">'
        f"<b>Landing-area map at t = {t:.2f} s</b><br>{rows(now)}<br>"
        f"<b>… at the end of the simulated walk (t = {t_end:.2f} s)</b><br>{rows(end)}</div>"
    )


def decision_html(decision: Decision | None) -> str:
    """The planner's latest decision in one line (§6.3)."""
    if decision is None:
        text = "No decision yet: the first one is made at the first mid-stance."
    else:  # the reason already states P1, P2 in words; the numbers only when it does not
        plan = ""
        if decision.p1 is not None:
            plan = f"P1 = {decision.p1:.3f} m"
            plan += f", P2 = {decision.p2:.3f} m" if decision.p2 is not None else ""
        said = decision.reason.strip().rstrip(".")
        body = said if said and (decision.p1 is None or "P1" in said) else "; ".join(x for x in (plan, said) if x)
        body = body or "no plan"
        after = f"; next pattern {decision.next_pattern}" if decision.next_pattern else ""
        text = f"t = {decision.t:.2f} s, support {decision.phase}, {decision.kind}: {body}{after}."
    return f'<div id="meltran-decision" style="font-size:0.85em;padding:0 0.8em">{html.escape(text)}</div>'


def _arrow(a: str, b: str, sign: str, lit: bool) -> str:
    (x1, y1), (x2, y2) = _FIG10_AT[a], _FIG10_AT[b]
    colour, width = (PATTERN_HEX[b], 3.5) if lit else ("#999", 1.5)  # the transition just taken: its new pattern
    if a == b:  # self loop above the top row, below the bottom row
        dy = -1 if y1 < 130 else 1
        y_a, y_b = y1 + dy * 18, y1 + dy * 72
        path = f"M{x1 - 12},{y_a} C{x1 - 34},{y_b} {x1 + 34},{y_b} {x1 + 12},{y_a}"
    else:  # straight, shifted sideways so that a->b and b->a do not overlap
        length = ((x2 - x1) ** 2 + (y2 - y1) ** 2) ** 0.5
        ux, uy = (x2 - x1) / length, (y2 - y1) / length
        ox, oy = 7 * uy, -7 * ux  # to the left of the direction of travel
        sx, sy, ex, ey = x1 + ox + 22 * ux, y1 + oy + 22 * uy, x2 + ox - 24 * ux, y2 + oy - 24 * uy
        path = f"M{sx:.1f},{sy:.1f} L{ex:.1f},{ey:.1f}"
    lx, ly = _FIG10_LABEL[(a, b)]
    marker = f"url(#fig10-lit-{b})" if lit else "url(#fig10-arrow)"
    return (
        f'<path d="{path}" fill="none" stroke="{colour}" stroke-width="{width}" marker-end="{marker}"/>'
        f'<text x="{lx:.1f}" y="{ly:.1f}" font-size="11" text-anchor="middle" fill="{colour}">'
        f"s2{sign}0</text>"
    )


def fig10_html(current: str, previous: str | None) -> str:
    """Fig 10 as SVG: the four patterns and the transitions by the sign of s2; current lit."""
    parts = [
        '<svg viewBox="0 0 250 270" width="100%" style="max-width:250px">',
        "<defs>",
        '<marker id="fig10-arrow" markerWidth="8" markerHeight="8" refX="6" refY="3" orient="auto">'
        '<path d="M0,0 L6,3 L0,6 z" fill="#999"/></marker>',
        *(
            f'<marker id="fig10-lit-{p}" markerWidth="8" markerHeight="8" refX="6" refY="3" orient="auto">'
            f'<path d="M0,0 L6,3 L0,6 z" fill="{c}"/></marker>'
            for p, c in PATTERN_HEX.items()
        ),
        "</defs>",
    ]
    for p in Pattern:
        for forward, sign in ((True, "&gt;"), (False, "&lt;")):
            q = next_pattern(p, s2_forward=forward).value
            parts.append(_arrow(p.value, q, sign, lit=(previous == p.value and q == current)))
    for name, (x, y) in _FIG10_AT.items():
        fill = PATTERN_HEX[name] if name == current else "#fff"
        text = "#fff" if name == current else "#333"
        parts.append(
            f'<circle cx="{x}" cy="{y}" r="18" fill="{fill}" '
            f'stroke="{PATTERN_HEX[name]}" stroke-width="2.5"/>'
            f'<text x="{x}" y="{y + 5}" font-size="14" font-weight="bold" text-anchor="middle" '
            f'fill="{text}">{name}</text>'
        )
    parts.append("</svg>")
    meaning = html.escape(_MEANING.get(current, ""))
    return (
        f'<div id="meltran-fig10" data-current="{current}" style="padding:0 0.8em;font-size:0.8em">'
        f"<b>Pattern transitions (Fig 10)</b><br>{''.join(parts)}<br>{current}: {meaning}</div>"
    )


PAGE_TITLE = "Meltran II playground"
# viser's page is titled "Viser"; the browser runs this one-line handler when the (empty) image fails to load.
_SET_TITLE = f'<img alt="" src="data:," style="display:none" onerror="document.title=\'{PAGE_TITLE}\'">'
INTRO = (
    "<b>Meltran II</b> (Kajita &amp; Tani) walks over stairs it has never seen: its sensor reads the ground "
    "30 cm ahead, builds a map of where a foot may land, and picks each foothold two steps ahead. "
    "Press <b>Walk</b> to watch, <b>Step</b> to go one footstep at a time, or open <b>Lessons</b>. "
    "Drag the view to orbit, scroll to zoom."
)


def intro_html() -> str:
    """The short introduction at the top of the panel, the page title and the page's script (page_script.py)."""
    style = "font-size:0.85em;line-height:1.4;padding:0 0.8em"
    return f'<div id="meltran-intro" style="{style}">{INTRO}{_SET_TITLE}{page_script_html()}</div>'


class WalkPanel:
    """Playback controls and readouts; ``emit`` receives every input."""

    def __init__(self, gui: viser.GuiApi, emit: Emit, loop: asyncio.AbstractEventLoop) -> None:
        self._emit = emit
        self._shown: dict[str, object] = {}
        self.gui_intro = gui.add_html(intro_html())
        self.gui_walk = gui.add_button("Walk", color="green")
        self.gui_pause = gui.add_button("Pause")
        self.gui_step = gui.add_button("Step", hint="Run to the next support exchange, then pause")
        self.gui_reset = gui.add_button("Reset", hint="Back to t = 0")
        speed = gui.add_slider("Speed ×", min=SPEED_MIN, max=SPEED_MAX, step=0.1, initial_value=1.0)
        self.speed = SyncedSlider(speed, emit, SetSpeed, loop)
        scrubber = gui.add_slider("Time [s]", min=0.0, max=0.01, step=0.01, initial_value=0.0)
        self.time = SyncedSlider(scrubber, emit, Scrub, loop)  # typed times reach the session as typed
        self.gui_status = gui.add_html("")
        self.gui_export = gui.add_button(
            "Download replay (HTML)", hint="The whole walk as one HTML file that plays in any browser, offline"
        )
        self.gui_export.on_click(guarded(lambda _: emit(ExportReplay()), "button export"))
        buttons = (self.gui_walk, self.gui_pause, self.gui_step, self.gui_reset)
        for name, button in zip(("walk", "pause", "step", "reset"), buttons, strict=True):
            button.on_click(guarded(lambda _, name=name: emit(Press(name))))  # type: ignore[misc]

    def add_explanations(self, gui: viser.GuiApi) -> None:
        """The planner's decision, Fig 10, the map as text, display toggles and the legend."""
        self.gui_decision = gui.add_html(decision_html(None))
        self.gui_fig10 = gui.add_html(fig10_html("I", None))
        self.gui_map = gui.add_html("")
        self.gui_reach = gui.add_checkbox("Show S1, S2", initial_value=True)
        self.gui_follow = gui.add_checkbox("Camera follows", initial_value=True)
        gui.add_html(legend_html())
        on_user(self.gui_reach, self._emit, lambda: Toggle("reach", self.gui_reach.value))
        on_user(self.gui_follow, self._emit, lambda: Toggle("follow", self.gui_follow.value))

    def show(self, key: str, handle: viser.GuiHtmlHandle, content: str) -> None:
        """Send ``content`` only when it changed."""
        if self._shown.get(key) != content:
            self._shown[key] = content
            handle.content = content

    def show_speed(self, speed: float) -> None:
        """Write the speed in force back into the slider (a typed 10 becomes 4)."""
        self.speed.show(speed)

    def show_time(self, t: float, simulated: float) -> None:
        """Move the scrubber to t [s] and stretch it over what has been simulated."""
        top = max(round(simulated, 2), 0.01)
        self.time.show(min(round(t, 2), top), top)
