"""The parameter panel of one browser tab: Table 2, the LIPM, sensing, model errors, PID, exchange.

Each field is typed as text and parsed by ``WalkParams`` (``parse_value``);
a refused value shows its message right under the field and the previous
value stays in force. A change restarts the walk from t = 0.
"""

from __future__ import annotations

import html
from collections.abc import Callable

import viser

from ..params import WalkParams
from .gui import on_user
from .gui_planners import add_planner_choice
from .inputs import Input, SetParam

Emit = Callable[[Input], None]

# (folder, ((field, label), ...)): every WalkParams field the playground lets you change.
GROUPS: tuple[tuple[str, tuple[tuple[str, str], ...]], ...] = (
    ("Planner (§6.3 or yours)", (
        ("planner", "name or MODULE:NAME"), ("planner_time_limit", "time limit per call [s]"),
    )),
    ("Step length (Table 2)", (
        ("s_max", "s_max [m]"), ("s_min", "s_min [m]"), ("s_d", "s_d [m]"), ("s_step", "s_step [m]"),
    )),
    ("LIPM and patterns", (
        ("y_c", "y_c [m]"), ("v_bar", "v̄ [m/s]"), ("x_turn", "|x̄| of I, III [m]"),
        ("swing_clearance", "R above feet [m]"), ("max_step_height", "max step up/down [m]"),
    )),
    ("Sensing and maps", (
        ("step_threshold", "step threshold [m]"), ("d", "d [m] ('model')"), ("landing_margin", "margin on d [m]"),
        ("sensor_noise", "noise σ [m]"),
        ("sensor_dropout", "dropout [-]"), ("pitch_error", "pitch error [rad]"),
        ("pitch_period", "pitch period [s]"), ("pitch_correction", "eqs 7-8 correction"),
    )),
    ("Model errors and push", (
        ("mass_error", "mass error [-]"), ("y_c_error", "y_c error [-]"),
        ("push_time", "push at [s] (<0 none)"), ("push_impulse", "push [N s]"),
    )),
    ("Ankle PID (eq 2)", (("k_p", "K_p [N m/m]"), ("k_d", "K_d [N m s/m]"), ("k_i", "K_i [N m/(m s)]"))),
    ("Exchange", (("double_support", "double support"), ("double_support_fraction", "double support share"))),
)  # fmt: skip


def param_text(value: object) -> str:
    """A parameter value as its field shows it (None for ``d`` is "model")."""
    if value is None:
        return "model"
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def error_html(text: str) -> str:
    style = "color:#c62828;font-size:0.8em;padding:0 1em"
    return f'<div class="meltran-param-error" style="{style}">{html.escape(text)}</div>'


class ParamsPanel:
    """One field per parameter with a message line under it; ``emit`` receives the edits."""

    def __init__(self, gui: viser.GuiApi, params: WalkParams, emit: Emit) -> None:
        self._fields: dict[str, viser.GuiInputHandle] = {}
        self._errors: dict[str, viser.GuiHtmlHandle] = {}
        gui.add_markdown("Changing a parameter **restarts the walk from t = 0**. A refused value keeps the old one.")
        for title, fields in GROUPS:
            with gui.add_folder(title, expand_by_default=title.startswith(("Step", "Planner"))):
                for name, label in fields:
                    value = getattr(params, name)
                    field: viser.GuiInputHandle = (
                        add_planner_choice(gui, params, label, emit)  # a dropdown of built-ins above the text
                        if name == "planner"
                        else gui.add_checkbox(label, initial_value=value)
                        if isinstance(value, bool)
                        else gui.add_text(label, param_text(value), hint=name)
                    )
                    on_user(field, emit, self._reader(name, field))
                    self._fields[name] = field
                    self._errors[name] = gui.add_html("", visible=False)

    @staticmethod
    def _reader(name: str, field: viser.GuiInputHandle) -> Callable[[], Input]:
        typed = not isinstance(field.value, bool)  # text fields are debounced, checkboxes are not
        return lambda: SetParam(name, str(field.value), typed=typed)

    def show_error(self, name: str, message: str) -> None:
        """Show (or clear, with '') the message under the field ``name``."""
        handle = self._errors.get(name)
        if handle is not None:
            handle.content, handle.visible = error_html(message), bool(message)

    def show_params(self, params: WalkParams, only: str | None = None) -> None:
        """Put the values in force back into the fields (all, or only the field ``only``, after a refusal)."""
        for name, handle in self._fields.items():
            if only is not None and name != only:
                continue
            value = getattr(params, name)
            shown = value if isinstance(value, bool) else param_text(value)
            if handle.value != shown:
                handle.value = shown  # type: ignore[misc]
