"""The planner choice (Params tab) and the planner comparison (Compare tab) of one browser tab (docs/formats.md §6).

The comparison walks two planners on the ground in force, headless, in a
worker thread (``simulate``: the engine's physics, none here), so that a slow
or hanging planner never freezes the tab: each planner call is bounded by
``planner_time_limit`` and a failure is shown as that planner's row. Both
sets of footholds are drawn under the walk's own, in two colours.
"""

from __future__ import annotations

import html
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass

import viser

from ..errors import MeltranError, PlannerError, safe_text
from ..params import WalkParams
from ..planning import BUILTINS
from ..terrain import Terrain
from ..walk import simulate
from .inputs import ComparePlanners, Input, SetParam
from .safety import guarded

Emit = Callable[[Input], None]
CUSTOM = "your own (MODULE:NAME)"
COMPARE_RGB = {"A": (25, 25, 25), "B": (160, 82, 0)}  # dark grey and brown: not a pattern colour, not S1/S2
COMPARE_HEX = {k: "#{:02x}{:02x}{:02x}".format(*v) for k, v in COMPARE_RGB.items()}
# [m] drawn this far below the tread: under the walk's foothold numbers (labels.py: first two rows, to
# TOP_DROP + 2 ROW_HEIGHT = 0.063 m), not touching them
COMPARE_DEPTH = {"A": 0.074, "B": 0.088}
COMPARE_Y = -0.14  # [m] the overlay plane of scene.py (Y_FRONT)
MARK = (0.03, 0.004, 0.008)  # [m] size of one compared foothold marker


@dataclass(frozen=True)
class Entry:
    """One planner's walk in a comparison."""

    label: str  # "A" or "B"
    planner: str
    outcome: str  # goal, stopped, fell, timeout, or "error" (the planner failed; ``reason`` says how)
    reason: str
    footholds: tuple[tuple[float, float], ...]  # (x, z) [m]
    sim_time: float  # [s] simulated
    wall_time: float  # [s]
    cpu_time: float  # [s] of this worker thread (a planner not built in runs in a thread of its own)


@dataclass(frozen=True)
class PlannerPolicy:
    """The planners a tab may choose: the built-ins, those named when the playground started (``--planner``,
    loaded then), and any other MODULE:NAME only when ``imports`` (served on loopback: the page's user is this
    machine's). Beyond loopback a name typed in a page would make the server import code chosen by whoever
    holds the URL, so only the offered ones are walked."""

    named: tuple[str, ...] = ()  # MODULE:NAME planners offered besides the built-ins
    imports: bool = True  # may a page name any other importable planner?

    @property
    def offered(self) -> tuple[str, ...]:
        """The dropdown's planners: the built-ins, then the named ones."""
        return (*BUILTINS, *(n for n in self.named if n not in BUILTINS))

    def check(self, name: str) -> None:
        """Raise ``PlannerError`` (one line) for a planner this playground does not walk."""
        name = name.strip()
        if self.imports or name in self.offered:
            return
        raise PlannerError(
            safe_text(name, 60),
            "this playground serves other machines, so it walks only the planners it offers"
            f" ({', '.join(self.offered)}); start it with --planner MODULE:NAME to offer yours",
        )


ON_LOOPBACK = PlannerPolicy()  # the built-ins, and any MODULE:NAME a page names


def add_planner_choice(
    gui: viser.GuiApi, params: WalkParams, label: str, emit: Emit, policy: PlannerPolicy = ON_LOOPBACK
) -> viser.GuiInputHandle:
    """A dropdown of the planners offered above the planner's text field (returned: the panel owns it)."""
    offered = policy.offered
    options = (*offered, CUSTOM) if policy.imports else offered
    initial = params.planner if params.planner in offered else options[-1]
    choice = gui.add_dropdown("planner", options, initial_value=initial, hint="the planners this playground offers")
    hint = "a built-in's name or MODULE:NAME (an importable callable)" if policy.imports else "one of the offered"
    text = gui.add_text(label, params.planner, hint=hint)

    def picked(event: viser.GuiEvent) -> None:
        if event.client is not None and choice.value in offered:
            text.value = choice.value  # type: ignore[misc]
            emit(SetParam("planner", choice.value, typed=False))

    def typed(_: viser.GuiEvent) -> None:
        shown = text.value.strip() if text.value.strip() in offered else options[-1]
        if choice.value != shown:
            choice.value = shown  # type: ignore[misc]

    choice.on_update(guarded(picked, "field planner"))
    text.on_update(guarded(typed, "field planner name"))
    return text


def walk_entry(
    label: str, planner: str, terrain: Terrain, params: WalkParams, seed: int, policy: PlannerPolicy = ON_LOOPBACK
) -> Entry:
    """Walk ``planner`` on ``terrain`` headless; a planner that fails (or is not offered) is an ``error`` entry,
    never a raise."""
    start, cpu = time.perf_counter(), time.thread_time()
    try:
        policy.check(planner)
        result = simulate(terrain, params.replace(planner=planner), seed=seed)
    except MeltranError as err:
        wall, used = time.perf_counter() - start, time.thread_time() - cpu
        return Entry(label, planner, "error", str(err), (), 0.0, wall, used)
    steps = tuple((f.x, f.z) for f in result.log.footholds)
    wall, used = time.perf_counter() - start, time.thread_time() - cpu
    return Entry(label, planner, result.outcome, result.reason, steps, result.sim_time, wall, used)


_TOO_LONG = "took longer than planner_time_limit"  # planning._too_long's words


def out_of_time_note(reason: str) -> str:
    """For a walk ended by a planner that ran out of time: what became of it (planning._Worker.stop stops it
    at its next Python instruction; one that catches BaseException and goes on cannot be stopped)."""
    if _TOO_LONG not in reason:
        return ""
    return (
        " The planner was stopped; one that catches BaseException and goes on keeps running and slows every"
        " tab: restart the playground then."
    )


def cpu_words(entry: Entry) -> str:
    """The CPU time shown for a walk: a built-in planner runs in the walk's thread, so it is all of it; a planner
    of one's own runs in a worker thread of its own (planning.call_planner) that this clock does not see."""
    if entry.planner.strip() in BUILTINS:
        return f"CPU {entry.cpu_time:.2f} s"
    return f"CPU {entry.cpu_time:.2f} s, not counting the planner's own thread"


def compare_html(entries: tuple[Entry, ...] | None, running: str = "") -> str:
    """The side-by-side table; its data-* attributes carry each planner's outcome and foothold count."""
    if entries is None:
        note = html.escape(running) or "Press <b>Compare planners</b> to walk both on this terrain."
        state = "running" if running else "idle"
        return f'<div id="meltran-compare" data-state="{state}" style="font-size:0.85em;padding:0 1em">{note}</div>'
    attrs = " ".join(
        f'data-planner-{e.label.lower()}="{html.escape(e.planner)}" data-outcome-{e.label.lower()}="{e.outcome}" '
        f'data-footholds-{e.label.lower()}="{len(e.footholds)}"'
        for e in entries
    )
    rows = "".join(  # three columns, the times on a line of their own: the table fits the panel (1280x800)
        f'<tr><td><span style="color:{COMPARE_HEX[e.label]}">■</span> {e.label}: '
        f"<code>{html.escape(e.planner)}</code></td><td><b>{e.outcome}</b></td><td>{len(e.footholds)}</td></tr>"
        f'<tr><td colspan="3" style="color:#555">{html.escape(e.reason + out_of_time_note(e.reason))}</td></tr>'
        f'<tr><td colspan="3" style="color:#555">simulated {e.sim_time:.2f} s · wall {e.wall_time:.2f} s '
        f"({cpu_words(e)})</td></tr>"
        for e in entries
    )
    head = "<tr><th>planner</th><th>outcome</th><th>footholds</th></tr>"
    table = (
        f'<table style="width:100%;table-layout:fixed;border-collapse:collapse;overflow-wrap:anywhere">'
        f"{head}{rows}</table>"
    )
    return f'<div id="meltran-compare" data-state="done" {attrs} style="font-size:0.8em;padding:0 1em">{table}</div>'


class ComparePanel:
    """Two planner fields, a Compare button, the table; ``poll`` draws a finished comparison."""

    def __init__(
        self, gui: viser.GuiApi, scene: viser.SceneApi, emit: Emit, policy: PlannerPolicy = ON_LOOPBACK
    ) -> None:
        self.scene = scene
        self.policy = policy
        gui.add_markdown("Walk **two planners on the same terrain**; both sets of footholds are drawn.")
        self.gui_a = gui.add_text("planner A", "paper", hint="a built-in's name or MODULE:NAME")
        self.gui_b = gui.add_text("planner B", "longest_step", hint="a built-in's name or MODULE:NAME")
        button = gui.add_button("Compare planners")
        button.on_click(
            guarded(lambda _: emit(ComparePlanners(self.gui_a.value.strip(), self.gui_b.value.strip())), "compare")
        )
        self.gui_table = gui.add_html(compare_html(None))
        self._lock = threading.Lock()
        self._request = 0  # the newest comparison asked for; older ones finishing are dropped
        self._done: tuple[int, tuple[Entry, ...]] | None = None
        self._nodes: list[viser.SceneNodeHandle] = []

    def start(self, item: ComparePlanners, terrain: Terrain, params: WalkParams, seed: int) -> None:
        """Walk both planners in a worker thread (called from the session loop)."""
        with self._lock:
            self._request += 1
            request = self._request
        self.gui_table.content = compare_html(None, running=f"walking {item.a} and {item.b} ...")

        def work() -> None:
            pairs = (("A", item.a), ("B", item.b))
            entries = tuple(walk_entry(k, p, terrain, params, seed, self.policy) for k, p in pairs)
            with self._lock:
                if request == self._request:
                    self._done = (request, entries)

        threading.Thread(target=work, name="compare-planners", daemon=True).start()

    def poll(self) -> bool:
        """Show a comparison that finished since the last call (session thread); True if one was shown."""
        with self._lock:
            done, self._done = self._done, None
        if done is None:
            return False
        entries = done[1]
        self.gui_table.content = compare_html(entries)
        self._draw(entries)
        return True

    def _draw(self, entries: tuple[Entry, ...]) -> None:
        for node in self._nodes:
            node.remove()
        self._nodes = []
        for e in entries:
            if e.footholds:  # the row's name at its start, in the row's colour on the table
                x0, z0 = e.footholds[0]
                label = self.scene.add_label(
                    f"/world/compare/{e.label}/name", f"{e.label}: {e.planner}",
                    position=(x0 - 0.03, COMPARE_Y, z0 - COMPARE_DEPTH[e.label]), anchor="center-right",
                )  # fmt: skip
                self._nodes.append(label)
            for i, (x, z) in enumerate(e.footholds):
                node = self.scene.add_box(
                    f"/world/compare/{e.label}/{i}", color=COMPARE_RGB[e.label], dimensions=MARK,
                    position=(x, COMPARE_Y, z - COMPARE_DEPTH[e.label]),
                )  # fmt: skip
                self._nodes.append(node)
