"""The parameters of ``WalkParams`` explained: meaning, unit, default, allowed range.

Meaning and unit come from each field's comment in ``params.py`` (``# [m] ...``),
so they are written once. The allowed range is the physical span of
``params.RANGES`` where that table exists, plus the limits that depend on other
fields (``COMBINATIONS``); otherwise the words of ``ALLOWED``, which mirror
``WalkParams.__post_init__``. The README's parameter table and the CLI's
``--set`` help are made from here (``python tools/param_table.py``).
"""

from __future__ import annotations

import dataclasses
import inspect
import re
from dataclasses import dataclass

from . import params as _params_module
from .params import WalkParams

# field -> limits that depend on other fields (added to the physical span of params.RANGES)
COMBINATIONS: dict[str, str] = {
    "s_max": "> s_min",
    "s_min": "< s_max",
    "s_d": "within [s_min, s_max]",
    "s_step": "< s_min",
    "d": "< s_min/2 (model: from the URDF)",
    "y_c": "the legs must reach it",
    "v_bar": "< omega sqrt(s_min² - x_turn²) (eq 4)",
    "x_turn": "< s_min/2",
    "dt_sense": ">= dt_control, a whole multiple of it",
    "k_p": "with k_d, k_i, dt_control: the eq (1)-(2) servo loop must converge (checks.py)",
    "k_d": "with k_p, k_i, dt_control: the eq (1)-(2) servo loop must converge (checks.py)",
    "k_i": "with k_p, k_d, dt_control: the eq (1)-(2) servo loop must converge (checks.py)",
}

# field -> allowed range in words, for fields without a span in params.RANGES (keep in step with params.py)
ALLOWED: dict[str, str] = {
    "s_max": "> s_min",
    "s_min": "> 0, < s_max",
    "s_d": "s_min ... s_max",
    "s_step": "> 0, < s_min",
    "d": "model, or (0, s_min/2)",
    "step_threshold": "> 0",
    "max_step_height": "(0, 0.10]",
    "y_c": "> 0 (the legs must reach it)",
    "v_bar": "(0, omega sqrt(s_min² - x_turn²))",
    "x_turn": "(0, s_min/2)",
    "k_p": ">= 0",
    "k_d": ">= 0",
    "k_i": ">= 0",
    "dt_control": "[0.0001, 0.005]",
    "dt_sense": "[dt_control, 0.02], a whole multiple of dt_control",
    "swing_clearance": "(0, 0.10]",
    "rest_swing_time": "> 0",
    "double_support": "true / false",
    "double_support_fraction": "(0, 0.5)",
    "sensor_noise": ">= 0",
    "sensor_dropout": "[0, 1)",
    "pitch_error": "[0, 0.0873] (5°)",
    "pitch_period": "any",
    "pitch_correction": "true / false",
    "mass_error": "(-0.5, 1.0)",
    "y_c_error": "(-0.3, 0.3)",
    "push_time": "any (< 0: no push)",
    "push_impulse": ">= 0",
    "max_stepping_cycles": ">= 1",
    "max_time": "(0, 600]",
    # fields other branches add (their ranges as their checks say)
    "swing_margin": "[0, swing_clearance]",
    "line_blend": "[0, 0.2]",
    "mu": ">= 0",
    "landing_margin": "[0, 0.03]",
    "bridge_gap": "[0, 0.022]",
    "planner": "paper, longest_step, or MODULE:NAME",
    "planner_time_limit": "(0, 60]",
    "plant": "point_mass or multibody",
}

_FIELD = re.compile(r"^\s+(\w+)\s*:[^=]+=")
_COMMENT = re.compile(r"^\s+(\w+)\s*:[^=]+=[^#]*#\s*(?:\[([^\]]*)\])?\s*(.*)$")


@dataclass(frozen=True)
class ParamDoc:
    """One row of the parameter table."""

    name: str
    meaning: str
    unit: str  # "m", "N m / m", "-" for none
    default: str
    allowed: str


def _comments() -> dict[str, tuple[str, str]]:
    """field -> (unit, meaning) from the field comments of WalkParams' source.

    A field without a comment of its own takes the comment line just above it
    (a group heading such as ``# Foothold planner: ...``).
    """
    out: dict[str, tuple[str, str]] = {}
    heading = ""
    for line in inspect.getsource(_params_module.WalkParams).splitlines():
        stripped = line.strip()
        if stripped.startswith("#"):
            heading = stripped.lstrip("# ").strip()
            continue
        match = _COMMENT.match(line)
        if match:
            out[match.group(1)] = ((match.group(2) or "-").strip() or "-", match.group(3).strip())
        else:
            field = _FIELD.match(line)
            if field and heading:
                out[field.group(1)] = ("-", heading)
        heading = heading if not stripped else ""
    return out


def _default(value: object) -> str:
    if value is None:
        return "model"
    if isinstance(value, bool):
        return str(value).lower()
    return f"{value:g}" if isinstance(value, float) else str(value)


def param_docs() -> list[ParamDoc]:
    """One row per field of ``WalkParams``, in declaration order; missing facts are left empty."""
    comments = _comments()
    rows = []
    for f in dataclasses.fields(WalkParams):
        unit, meaning = comments.get(f.name, ("", ""))
        if not meaning and f.name in _PID:
            meaning = _PID[f.name]
        rows.append(ParamDoc(f.name, meaning, unit, _default(f.default), _allowed(f.name)))
    return rows


def _allowed(name: str) -> str:
    """The allowed range of ``name`` as the table shows it ('' if nothing says)."""
    spans = getattr(_params_module, "RANGES", None)
    if isinstance(spans, dict) and name in spans:
        lo, hi, lo_open, hi_open = spans[name][:4]
        text = _params_module.span_text(lo, hi, lo_open, hi_open)
        extra = COMBINATIONS.get(name)
        return f"{text}, {extra}" if extra else text
    return ALLOWED.get(name, "")


_PID = {
    "k_p": "proportional gain of the ankle-torque PID, eq (2)",
    "k_d": "derivative gain of the ankle-torque PID, eq (2)",
    "k_i": "integral gain of the ankle-torque PID, eq (2)",
}


def markdown_table() -> str:
    """The README's parameter table (Markdown), one line per field."""
    lines = ["| name | meaning | unit | default | allowed |", "|---|---|---|---|---|"]
    for row in param_docs():
        unit = "—" if row.unit in ("-", "") else row.unit
        cells = (f"`{row.name}`", row.meaning, unit, row.default, row.allowed)
        lines.append("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
    return "\n".join(lines)


def parameters_help() -> str:
    """The parameter list of ``meltran-viz walk --help``: name [unit] default, meaning, allowed range."""
    lines = ["parameters for --set NAME=VALUE (SI units):"]
    for row in param_docs():
        unit = "" if row.unit in ("-", "") else f" [{row.unit}]"
        meaning = row.meaning.rstrip(".")  # a sentence-like heading: no "(...).; allowed"
        lines.append(f"  {row.name}{unit} = {row.default}: {meaning}; allowed {row.allowed}")
    return "\n".join(lines)
