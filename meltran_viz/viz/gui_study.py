"""The Study tab of one browser tab: a small study run live, its heatmap filled in as walks finish.

Two parameters from lists on the tab's terrain, or one parameter against random
staircases. The walks run in a process pool (``study.live``), off the session's
thread; the heatmap (goal rate per cell, with the outcome counts) is redrawn
when a walk finishes; each row of cells has a button per column that opens
that cell's walk in the playground. Callbacks only record an input.
"""

from __future__ import annotations

import html
import multiprocessing
from collections.abc import Callable
from concurrent.futures import Executor, ProcessPoolExecutor
from typing import Any

import viser

from ..errors import MeltranError, ParameterError, safe_text
from ..study.live import Cell, LiveStudy
from .inputs import Input, OpenStudyWalk, RunStudy, StopStudy
from .safety import guarded

Emit = Callable[[Input], None]
RANDOM = "random staircases"
SWEEPABLE = (  # parameters a live study can sweep, with what their values mean
    ("s_max", "[m] maximum step length (Table 2)"),
    ("s_min", "[m] minimum step length"),
    ("s_d", "[m] default step length"),
    ("v_bar", "[m/s] mid-stance speed of pattern II"),
    ("y_c", "[m] height of the constraint line"),
    ("x_turn", "[m] turning offset of I/III"),
    ("step_threshold", "[m] eq (11) threshold"),
    ("sensor_noise", "[m] range noise sigma"),
    ("sensor_dropout", "[-] probability of no echo"),
    ("pitch_error", "[rad] body-pitch deflection"),
    ("pitch_correction", "eqs (7)-(8) on (true) or off (false)"),
    ("mass_error", "[-] relative mass error"),
    ("push_impulse", "[N s] push (set push_time in Params)"),
)
_SWEPT = tuple(n for n, _ in SWEEPABLE)
DEFAULTS = {"x": ("s_max", "0.13, 0.14, 0.16, 0.18"), "y": ("sensor_noise", "0, 0.001, 0.002")}
_POOL: list[Executor] = []


def pool() -> Executor:
    """One process for the live studies of every tab of this server (started on first use)."""
    if not _POOL:
        _POOL.append(ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("spawn")))
    return _POOL[0]


def parse_values(name: str, text: str) -> list[Any]:
    """The values of a comma-separated list, typed like the parameter (``WalkParams.parse_value``)."""
    from ..params import parse_value

    parts = [p.strip() for p in text.split(",") if p.strip()]
    if not parts:
        raise ParameterError(name, "give one or more values, separated by commas")
    return list(dict.fromkeys(parse_value(name, p) for p in parts))


def _label(value: Any) -> str:
    return f"{value:g}" if isinstance(value, float) else str(value)


def _colour(rate: float | None) -> str:
    if rate is None:
        return "#eeeeee"
    return f"hsl({round(120 * rate)}, 60%, {72 - 12 * rate:.0f}%)"  # red (0 %) to green (100 %)


def heatmap_html(study: LiveStudy) -> str:
    """The grid as an HTML table: goal rate per cell, coloured, with the outcome counts; data-* for tests."""
    xs, ys, cells = study.grid()
    done = sum(c.walks for c in cells.values())
    total = sum(c.total for c in cells.values())
    head = "".join(f"<th>{html.escape(_label(x))}</th>" for x in xs)
    body = []
    for y in ys:
        tds = []
        for x in xs:
            cell = cells[(x, y)]
            rate, errors = cell.goal_rate, cell.counts.get("error", 0)
            text = "…" if rate is None else f"{rate:.0%}" + (f", {errors} error" if errors else "")
            if errors and errors == cell.walks:  # no walk ran: not a 0 % goal rate (the title says why)
                rate, text = None, "error"
            title = ", ".join(f"{k} {v}" for k, v in sorted(cell.counts.items())) or "running"
            tds.append(
                f'<td style="background:{_colour(rate)};text-align:center;padding:2px 4px" '
                f'title="{html.escape(title)}">{text}</td>'
            )
        body.append(f"<tr><th>{html.escape(_label(y))}</th>{''.join(tds)}</tr>")
    axis = f"{html.escape(study.y_axis)} ↓ · {html.escape(study.x_axis)} →"
    return (
        f'<div id="meltran-study" data-done="{done}" data-total="{total}" style="font-size:0.8em;padding:0 1em">'
        f"<div>goal rate per cell ({done} of {total} walks done); {axis}</div>"
        f'<table style="border-collapse:collapse"><tr><th></th>{head}</tr>{"".join(body)}</table></div>'
    )


class StudyPanel:
    """The controls of the Study tab, the heatmap, and a row of buttons per heatmap row."""

    def __init__(self, gui: viser.GuiApi, emit: Emit) -> None:
        self._gui, self._emit = gui, emit
        names = [n for n, _ in SWEEPABLE]
        gui.add_markdown(
            "Run a **small study**: every combination of two parameters' values on this terrain (its "
            "ground as edited, the other parameters as in Params), or one parameter against random "
            "staircases. Walks run in the background; the heatmap fills in as they finish. "
            "Click a cell's button to open that walk."
        )
        self.x = gui.add_dropdown("parameter →", names, initial_value=DEFAULTS["x"][0])
        self.x_values = gui.add_text("values →", DEFAULTS["x"][1], hint="comma-separated, in the parameter's unit")
        self.y = gui.add_dropdown("against ↓", [RANDOM, *names], initial_value=DEFAULTS["y"][0])
        self.y_values = gui.add_text("values ↓", DEFAULTS["y"][1], hint="values, or how many random staircases")
        self.hint = gui.add_markdown(self._hint())
        for handle in (self.x, self.y):
            handle.on_update(lambda _: setattr(self.hint, "content", self._hint()))
        run, stop = gui.add_button("Run study"), gui.add_button("Stop study")
        run.on_click(guarded(lambda _: emit(self._request()), "button run"))
        stop.on_click(guarded(lambda _: emit(StopStudy()), "button stop"))
        self.message = gui.add_html("")
        self.heatmap = gui.add_html("")
        # Made here, inside the Study tab: added later from the session's thread it would land outside
        # every tab (viser puts an element in the container current in the thread that adds it).
        self._rows_folder = gui.add_folder("Open a cell's walk", expand_by_default=True, visible=False)
        self._rows: list[viser.GuiButtonGroupHandle] = []
        self._shown: tuple[int, int] | None = None

    def _hint(self) -> str:
        meaning = dict(SWEEPABLE)
        lines = [f"`{self.x.value}`: {meaning.get(self.x.value, '')}"]
        if self.y.value == RANDOM:
            lines.append("`random staircases`: how many (Terrain.random, 3 m)")
        else:
            lines.append(f"`{self.y.value}`: {meaning.get(self.y.value, '')}")
        return "  \n".join(lines)

    def _request(self) -> RunStudy:
        """The study the fields ask for, as typed."""
        return RunStudy(self.x.value, self.x_values.value, self.y.value, self.y_values.value)

    def say(self, text: str, ok: bool = False) -> None:
        colour = "#2e7d32" if ok else "#c62828"
        style = f"color:{colour};font-size:0.8em;padding:0 1em"
        content = f'<div class="meltran-study-message" style="{style}">{html.escape(text)}</div>'
        self.message.content = content if text else ""

    def show_grid(self, study: LiveStudy) -> None:
        """A new study: the heatmap and one button row per y value (columns: the x values)."""
        for old in self._rows:
            old.remove()
        xs, ys, _ = study.grid()
        self._shown = None
        with self._rows_folder:  # the folder in the Study tab
            labels = [_label(x) for x in xs]
            self._rows = [self._gui.add_button_group(f"{study.y_axis} = {_label(y)}", labels) for y in ys]
        for r, group in enumerate(self._rows):
            group.on_click(guarded(self._opener(r, labels), "study cell"))
        self._rows_folder.visible = True
        self.refresh(study)

    def _opener(self, row: int, labels: list[str]) -> Callable[[viser.GuiEvent], None]:
        def callback(event: viser.GuiEvent) -> None:
            if event.client is not None:
                self._emit(OpenStudyWalk(row, labels.index(event.target.value)))

        return callback

    def refresh(self, study: LiveStudy) -> None:
        """Redraw the heatmap if a walk finished since the last time."""
        rows = len(study.rows())
        if self._shown != (id(study), rows):
            self._shown = (id(study), rows)
            self.heatmap.content = heatmap_html(study)


def cell_at(study: LiveStudy, row: int, column: int) -> Cell:
    """The cell in row ``row`` (y) and column ``column`` (x) of the study's grid."""
    xs, ys, cells = study.grid()
    return cells[(xs[column], ys[row])]


STUDY_INPUTS = (RunStudy, StopStudy, OpenStudyWalk)


def _counts(study: LiveStudy) -> dict[str, int]:
    counts: dict[str, int] = {}
    for row in study.rows():
        counts[row["outcome"]] = counts.get(row["outcome"], 0) + 1
    return counts


class StudyControl:
    """The Study tab's state: the panel and the live study; turns its inputs into a study or a walk to open."""

    def __init__(self, gui: viser.GuiApi, emit: Emit) -> None:
        self.panel = StudyPanel(gui, emit)
        self.study: LiveStudy | None = None
        self._announced = False  # the end of the current study was said

    def apply(self, item: Input, terrain: Any, params: Any) -> tuple[Any, Any, str] | None:
        """Apply a Study input; for OpenStudyWalk return (terrain, params, what) of the walk to open."""
        try:
            if isinstance(item, RunStudy):
                self._start(item, terrain, params)
            elif isinstance(item, StopStudy):
                self.stop()
                self.panel.say("study stopped: the walks not started yet were dropped", ok=True)
            elif isinstance(item, OpenStudyWalk):
                return self._open(item, params)
        except MeltranError as err:
            self.panel.say(str(err))
        return None

    def _start(self, item: RunStudy, terrain: Any, params: Any) -> None:
        from ..params import WalkParams
        from ..study.live import live_spec

        base = {k: v for k, v in params.to_json().items() if v != getattr(WalkParams(), k) and k != "d"}
        for axis, offered in ((item.x, _SWEPT), (item.y, (RANDOM, *_SWEPT))):  # the dropdowns' (a page may send any)
            if axis not in offered:
                raise ParameterError(safe_text(axis, 40), f"not one the Study tab sweeps ({', '.join(_SWEPT)})")
        x = (item.x, parse_values(item.x, item.x_values))
        if item.y == RANDOM:
            count = parse_values("random staircases", item.y_values) if item.y_values.strip() else [10]
            n = count[0]
            if isinstance(n, bool) or not isinstance(n, int | float) or not float(n).is_integer() or not 1 <= n <= 50:
                raise ParameterError("random staircases", f"a whole number in [1, 50], got {item.y_values!r}")
            spec = live_spec(x, None, {"random": {"seeds": {"from": 0, "count": int(n)}, "length": 3.0}}, base)
            y_axis = "terrain_seed"
        else:
            if item.y == item.x:
                raise ParameterError(item.y, "choose two different parameters")
            y = (item.y, parse_values(item.y, item.y_values))
            spec = live_spec(x, y, {"documents": [terrain.to_dict()]}, base)
            y_axis = item.y
        self.stop()
        self.study, self._announced = LiveStudy(spec, pool(), item.x, y_axis), False
        self.panel.show_grid(self.study)
        self.panel.say(f"running {len(spec.jobs)} walks in the background", ok=True)

    def _open(self, item: OpenStudyWalk, params: Any) -> tuple[Any, Any, str] | None:
        from ..params import WalkParams
        from ..study.walks import build_terrain

        if self.study is None:
            return None
        cell = cell_at(self.study, item.row, item.column)
        if cell.open_job is None:
            self.panel.say("that cell's walk has not finished yet")
            return None
        job = self.study.job(cell.open_job)
        base = {k: v for k, v in params.to_json().items() if k != "d"}
        new = WalkParams(**(base | dict(job.params)))
        setting = ", ".join(f"{k} = {_label(v)}" for k, v in job.params) or "defaults"
        outcome = next(r["outcome"] for r in self.study.rows() if r["index"] == job.index)
        return build_terrain(job.terrain), new, f"opened the study's walk: {job.terrain.label}, {setting} ({outcome})"

    def refresh(self) -> None:
        """Redraw the heatmap as walks finish; say so once the study is done."""
        study = self.study
        if study is None:
            return
        self.panel.refresh(study)
        if study.done and not self._announced:
            self._announced = True
            counts = ", ".join(f"{o} {n}" for o, n in sorted(_counts(study).items()))
            self.panel.say(f"done: {len(study.rows())} walks ({counts})", ok=True)

    def stop(self) -> None:
        if self.study is not None:
            self.study.cancel()
