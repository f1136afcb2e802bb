"""The parameter panel of one browser tab: Table 2, the LIPM, sensing, model errors, PID, exchange.

Each field is typed as text and parsed by ``WalkParams`` (``parse_value``);
a refused value shows its message right under the field and the previous
value stays in force. A change restarts the walk from t = 0.
"""

from __future__ import annotations

import html
from collections.abc import Callable

import viser

from ..params import WalkParams, field_names
from .gui import on_user
from .gui_planners import ON_LOOPBACK, PlannerPolicy, add_planner_choice
from .inputs import Input, RestoreDefaults, SetParam
from .safety import guarded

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
        ("bridge_gap", "bridged echo hole [m]"),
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


PLANTS = ("point_mass", "multibody")  # the values of ``params.plant``


HINTS: dict[str, str] = {
    "s_max": "longest step allowed [m] (Table 2)",
    "s_min": "shortest step allowed [m] (Table 2)",
    "s_d": "desired step length on open ground [m] (Table 2)",
    "s_step": "step back of the stepping gait [m] (Table 2, §6.3)",
    "y_c": "height of the constraint line above the footholds [m] (§4, Fig 2)",
    "v_bar": "mid-stance speed of patterns II and IV [m/s] (Table 1)",
    "x_turn": "turning point of patterns I and III from the foot [m] (Table 1)",
    "swing_clearance": "swing foot clearance R above the highest sensed ground [m] (Fig 2)",
    "max_step_height": "highest step up or down the legs can take [m]",
    "step_threshold": "jump in the profile that counts as a step [m] (eq 11)",
    "d": "half the foot length, the margin of eq 12 [m]; 'model' takes it from the URDF",
    "sensor_noise": "standard deviation of the sensor reading [m] (§5.1)",
    "sensor_dropout": "share of readings lost [-] (0..1)",
    "pitch_error": "amplitude of the body's pitch wobble [rad] (§5.1: about 1° = 0.017)",
    "pitch_period": "period of the pitch wobble [s]",
    "pitch_correction": "correct the sensed point for the body pitch, eqs 7-8",
    "mass_error": "relative error of the mass the controller assumes [-]",
    "y_c_error": "relative error of the height the controller assumes [-]",
    "push_time": "time of a push on the body [s]; negative: no push",
    "push_impulse": "impulse of the push [N s]",
    "k_p": "ankle PID proportional gain [N m/m] (eq 2)",
    "k_d": "ankle PID derivative gain [N m s/m] (eq 2)",
    "k_i": "ankle PID integral gain [N m/(m s)] (eq 2)",
    "double_support": "keep both feet down around each exchange (§7) instead of exchanging at once",
    "double_support_fraction": "share of a nominal step spent in double support [-]",
    "planner": "foothold planner: a built-in's name (paper = §6.3) or MODULE:NAME [-]",
    "planner_time_limit": "longest CPU time one planner call may take [s]",
    "bridge_gap": "a hole in the echoes (lost readings) up to this wide is ground the sole spans; wider: a ditch [m]",
    "landing_margin": "extra distance kept from every detected edge, beyond d [m] (eq 12 plus sensing tolerance)",
    "swing_margin": "the swing sole clears the highest sensed ground by this much [m]",
    "line_blend": "time over which the constraint line's mid-stance corner is blended [s] (§4(a))",
    "mu": "friction coefficient of sole on ground [-] (rubber on plywood: 0.8)",
    "plant": "what moves the robot: point_mass (the paper's §4 model) or multibody (Pinocchio contacts)",
}


def hint(name: str) -> str:
    """What field ``name`` means, with its unit, and the name ``--set`` knows it by."""
    return f"{HINTS.get(name, name)} — {name}"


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

    def __init__(
        self, gui: viser.GuiApi, params: WalkParams, emit: Emit, planners: PlannerPolicy = ON_LOOPBACK
    ) -> None:
        self._fields: dict[str, viser.GuiInputHandle] = {}
        self._errors: dict[str, viser.GuiHtmlHandle] = {}
        gui.add_markdown("Changing a parameter **restarts the walk from t = 0**. A refused value keeps the old one.")
        self._add_plant(gui, params, emit)
        self.gui_defaults = gui.add_button("Restore defaults", hint="Every parameter back to its default; a new walk")
        self.gui_defaults.on_click(guarded(lambda _: emit(RestoreDefaults()), "button defaults"))
        for title, fields in GROUPS:
            with gui.add_folder(title, expand_by_default=title.startswith(("Step", "Planner"))):
                for name, label in fields:
                    value = getattr(params, name)
                    field: viser.GuiInputHandle = (
                        add_planner_choice(gui, params, label, emit, planners)  # the offered ones above the text
                        if name == "planner"
                        else gui.add_checkbox(label, initial_value=value, hint=hint(name))
                        if isinstance(value, bool)
                        else gui.add_text(label, param_text(value), hint=hint(name))
                    )
                    on_user(field, emit, self._reader(name, field))
                    self._fields[name] = field
                    self._errors[name] = gui.add_html("", visible=False)

    def _add_plant(self, gui: viser.GuiApi, params: WalkParams, emit: Emit) -> None:
        """The plant switch: point mass (§4, the default) or the full-body multibody plant."""
        current = str(getattr(params, "plant", "point_mass"))
        field = gui.add_dropdown(
            "plant", PLANTS, initial_value=current, hint="point_mass: §4 model; multibody: full body"
        )
        self._errors["plant"] = gui.add_html("", visible=False)

        def chosen(event: viser.GuiEvent) -> None:
            if event.client is None:  # written back by the server, not chosen
                return
            if "plant" in field_names():
                emit(SetParam("plant", str(field.value), typed=False))
            elif field.value != "point_mass":
                self.show_error("plant", "the multibody plant is not in this build yet: the walk stays point_mass")
                field.value = "point_mass"  # type: ignore[misc]

        field.on_update(guarded(chosen, "field plant"))

        if "plant" in field_names():
            self._fields["plant"] = field

    @staticmethod
    def _reader(name: str, field: viser.GuiInputHandle) -> Callable[[], Input]:
        typed = not isinstance(field.value, bool)  # text fields are debounced, checkboxes are not
        return lambda: SetParam(name, str(field.value), typed=typed)

    def clear_errors(self) -> None:
        for name in self._errors:
            self.show_error(name, "")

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
