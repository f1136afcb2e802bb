"""Paper-style figures of one walk, drawn from its result JSON (docs/formats.md) with matplotlib.

``meltran-viz figures RESULT.json --out DIR`` writes, as PNG and SVG:

- ``fig06_landing_area_map``: the sensed ground profile (eqs 9-10) with the
  detected steps, dy of eq (11) against the threshold, and the landing-area map
  M as thick segments with circles on their ends (Fig 6, §5.2);
- ``fig11_stick_picture``: the robot as two lines from the hip to each sole,
  every 0.1 s, over the sensed ground, with the footholds numbered and coloured
  by their support-phase pattern (Fig 11, §7);
- ``fig12_feet_from_hip``: each foot's horizontal displacement from the hip,
  with the support exchanges as broken lines and the pattern of each phase
  (Fig 12, §7);
- ``x_ref``: the CoM x and the reference x_ref of eq (3) with the support
  foothold, and the ankle torque u1 of eq (2).

Only the result is read: nothing is simulated here. matplotlib is an optional
extra (``pip install 'meltran_viz[figures]'``).
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

from .errors import MeltranError

PATTERN_COLOURS = {"I": "#1f77b4", "II": "#2ca02c", "III": "#ff7f0e", "IV": "#9467bd"}  # as in the playground
STEP_COLOUR = "#d62728"  # detected steps (eq 11)
MAP_COLOUR = "#1f3f9f"  # the landing-area map M
STICK_PERIOD = 0.10  # [s] time between two stick figures of Fig 11
FORMATS = ("png", "svg")
LABEL_GAP = 0.03  # [m] foothold numbers closer than this in x are stacked, not overlaid

_REQUIRED = {
    "profile": ("x", "z", "dy", "step"),
    "com": ("t", "x", "z", "x_ref", "u1"),
    "feet": ("t", "left_x", "left_z", "right_x", "right_z"),
}


class FigureError(MeltranError):
    """A result file the figures cannot be drawn from, or matplotlib missing."""


def load_result(path: Path) -> dict[str, Any]:
    """Read a ``meltran-walk/1`` document and check it has what the figures draw; ``FigureError`` if not."""
    try:
        doc = json.loads(Path(path).read_text(encoding="utf-8"))
    except OSError as err:
        raise FigureError(f"{path}: cannot read the result file ({err.strerror or err})") from None
    except (UnicodeDecodeError, json.JSONDecodeError) as err:
        raise FigureError(f"{path}: not a JSON result file ({err})") from None
    if not isinstance(doc, dict) or doc.get("format") != "meltran-walk/1":
        raise FigureError(f"{path}: not a meltran-walk/1 result (write one with: meltran-viz walk ... --out FILE)")
    for key, columns in _REQUIRED.items():
        block = doc.get(key) or {}
        missing = [c for c in columns if not isinstance(block, dict) or not isinstance(block.get(c), list)]
        if missing:
            raise FigureError(
                f"{path}: '{key}' lacks {', '.join(missing)} (an older result? run meltran-viz walk again)"
            )
        lengths = {len(block[c]) for c in columns}
        if len(lengths) != 1:
            raise FigureError(f"{path}: the columns of '{key}' differ in length")
    if not isinstance(doc.get("footholds"), list) or not doc["footholds"]:
        raise FigureError(f"{path}: 'footholds' must be a non-empty list")
    _check_numbers(doc, path)
    return doc


def _check_numbers(doc: dict[str, Any], path: Path) -> None:
    for key, columns in _REQUIRED.items():
        for c in columns:
            if c == "step":
                continue
            if not all(isinstance(v, int | float) and math.isfinite(v) for v in doc[key][c]):
                raise FigureError(f"{path}: '{key}.{c}' must hold finite numbers")
    for i, f in enumerate(doc["footholds"]):
        ok = isinstance(f, dict) and all(isinstance(f.get(k), int | float) for k in ("x", "z", "t"))
        if not ok:
            raise FigureError(f"{path}: footholds[{i}] needs numbers x, z, t")


def _figure_class() -> Any:
    try:
        from matplotlib.figure import Figure
    except ImportError:
        raise FigureError("figures need matplotlib: pip install 'meltran_viz[figures]'") from None
    return Figure


def draw_figures(doc: dict[str, Any], out: Path) -> list[Path]:
    """Draw every figure of ``doc`` into the folder ``out`` (made if missing); return the files written."""
    figure = _figure_class()
    out.mkdir(parents=True, exist_ok=True)
    written = []
    drawers: dict[str, Callable[[Any, dict[str, Any]], None]] = {
        "fig06_landing_area_map": draw_fig6,
        "fig11_stick_picture": draw_fig11,
        "fig12_feet_from_hip": draw_fig12,
        "x_ref": draw_x_ref,
    }
    for name, draw in drawers.items():
        fig = figure(figsize=(10.0, 3.4) if name == "fig11_stick_picture" else (8.0, 5.0), layout="constrained")
        draw(fig, doc)
        for ext in FORMATS:
            path = out / f"{name}.{ext}"
            fig.savefig(path, dpi=120, bbox_inches="tight", pad_inches=0.05)  # the title too, whatever the aspect
            written.append(path)
    return written


def _title(doc: dict[str, Any], what: str) -> str:
    return f"{what} — {doc.get('terrain', '?')}, outcome {doc.get('outcome', '?')}"


def _pattern_legend(ax: Any, patterns: set[str]) -> None:
    for p in ("I", "II", "III", "IV"):
        if p in patterns:
            ax.plot([], [], "o", color=PATTERN_COLOURS[p], label=f"pattern {p}")


def _map_heights(doc: dict[str, Any], a: float, b: float) -> float:
    """The sensed height [m] under the landing interval [a, b] (median of the samples in it)."""
    xs, zs = doc["profile"]["x"], doc["profile"]["z"]
    inside = sorted(z for x, z in zip(xs, zs, strict=True) if a <= x <= b)
    return inside[len(inside) // 2] if inside else 0.0


def draw_fig6(fig: Any, doc: dict[str, Any]) -> None:
    """Fig 6 (§5.2): the profile, dy of eq (11) with its threshold, and M with circles on the ends."""
    prof = doc["profile"]
    top, bottom = fig.subplots(2, 1, sharex=True, height_ratios=(2, 1))
    top.plot(prof["x"], prof["z"], ".", ms=2.5, color="0.2", label="sensed profile (eqs 9-10)")
    steps = [(x, z) for x, z, s in zip(prof["x"], prof["z"], prof["step"], strict=True) if s]
    if steps:
        top.plot(*zip(*steps, strict=True), "o", ms=4, mfc="none", color=STEP_COLOUR, label="step detected (eq 11)")
    for i, (a, b) in enumerate(doc.get("landing_area_map", [])):
        z = _map_heights(doc, a, b) - 0.004
        top.plot([a, b], [z, z], "-o", lw=3.5, ms=5, mfc="white", color=MAP_COLOUR, label="M" if i == 0 else None)
    for i, (a, b) in enumerate(doc.get("inhibited", [])):
        top.axvspan(a, b, color=STEP_COLOUR, alpha=0.12, lw=0, label="inhibited (eq 12)" if i == 0 else None)
    top.set_ylabel("height z [m]")
    top.set_title(_title(doc, "Fig 6: ground profile and landing-area map"))
    top.legend(loc="best", fontsize=8)
    bottom.plot(prof["x"], [1000 * v for v in prof["dy"]], "-", lw=1, color="0.2", label="dy (eq 11)")
    threshold = doc.get("params", {}).get("step_threshold")
    if isinstance(threshold, int | float):
        for sign in (1, -1):
            bottom.axhline(sign * 1000 * threshold, ls="--", lw=0.8, color=STEP_COLOUR)
    bottom.set_xlabel("x [m]")
    bottom.set_ylabel("dy [mm]")
    for ax in (top, bottom):
        ax.grid(alpha=0.3)


def draw_fig11(fig: Any, doc: dict[str, Any]) -> None:
    """Fig 11 (§7): stick picture of the walk, footholds numbered and coloured by pattern."""
    ax = fig.subplots()
    com, feet = doc["com"], doc["feet"]
    prof = doc["profile"]
    ax.plot(prof["x"], prof["z"], ".", ms=1.5, color="0.6", label="sensed ground")
    t_next = -math.inf
    for i, t in enumerate(com["t"]):
        if t + 1e-9 < t_next:
            continue
        t_next = t + STICK_PERIOD
        hip = (com["x"][i], com["z"][i])
        for side, shade in (("left", "0.15"), ("right", "0.55")):
            ax.plot([hip[0], feet[f"{side}_x"][i]], [hip[1], feet[f"{side}_z"][i]], "-", lw=0.7, color=shade)
    ax.plot(com["x"], com["z"], "-", lw=1, color="#c2188c", label="hip (= CoM)")
    ax.plot([], [], "-", color="0.15", label="left leg")
    ax.plot([], [], "-", color="0.55", label="right leg")
    seen: set[str] = set()
    holds = doc["footholds"]
    rows: list[list[float]] = []  # x [m] of the labels in each row under the footholds
    for f in holds:
        colour = PATTERN_COLOURS.get(str(f.get("pattern")), "black")
        seen.add(str(f.get("pattern")))
        below = _label_row(rows, f["x"])  # stack labels of nearby footholds
        ax.plot(f["x"], f["z"], "^", ms=6, color=colour)
        ax.annotate(str(f.get("index", "")), (f["x"], f["z"]), xytext=(0, -11 - 8 * below),
                    textcoords="offset points", ha="center", fontsize=7, color=colour)  # fmt: skip
    _pattern_legend(ax, seen)
    if doc.get("outcome") == "fell":  # where the walk ended: the foremost sole at the last sample
        side = "left" if feet["left_x"][-1] >= feet["right_x"][-1] else "right"
        end = (feet[f"{side}_x"][-1], feet[f"{side}_z"][-1])
        ax.plot(*end, "x", ms=11, mew=2.5, color=STEP_COLOUR, label="fell here")
    z_low = min(min(prof["z"], default=0.0), min(f["z"] for f in holds))
    ax.set_ylim(z_low - 0.07, max(com["z"], default=0.3) + 0.12)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")
    ax.set_title(_title(doc, f"Fig 11: stick picture every {STICK_PERIOD:g} s"))
    ax.legend(loc="upper left", fontsize=7, ncol=2)
    ax.grid(alpha=0.3)


def _label_row(rows: list[list[float]], x: float) -> int:
    """The first row of labels with none within LABEL_GAP of x (a new row if every one has); x joins it."""
    for k, row in enumerate(rows):
        if all(abs(x - other) >= LABEL_GAP for other in row):
            row.append(x)
            return k
    rows.append([x])
    return len(rows) - 1


def _exchanges(ax: Any, doc: dict[str, Any], label_y: float) -> None:
    """Broken lines at the support exchanges and the pattern of each support phase between them."""
    holds = doc["footholds"]
    t_end = doc["com"]["t"][-1] if doc["com"]["t"] else 0.0
    for k, f in enumerate(holds):
        if k > 0:
            ax.axvline(f["t"], ls="--", lw=0.6, color="0.5")
        t1 = holds[k + 1]["t"] if k + 1 < len(holds) else t_end
        p = str(f.get("pattern", ""))
        ax.text((f["t"] + t1) / 2, label_y, p, ha="center", va="bottom", fontsize=7,
                color=PATTERN_COLOURS.get(p, "black"))  # fmt: skip


def draw_fig12(fig: Any, doc: dict[str, Any]) -> None:
    """Fig 12 (§7): the horizontal displacement of each foot from the hip against time."""
    ax = fig.subplots()
    com, feet = doc["com"], doc["feet"]
    for side, style in (("left", "-"), ("right", "--")):
        dx = [f - h for f, h in zip(feet[f"{side}_x"], com["x"], strict=True)]
        ax.plot(feet["t"], dx, style, lw=1.3, color="0.1", label=f"{side} foot − hip")
    ax.axhline(0.0, lw=0.6, color="0.3")
    top = ax.get_ylim()[1]
    _exchanges(ax, doc, top)
    ax.set_ylim(ax.get_ylim()[0], top * 1.15)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("foot x − hip x [m]")
    ax.set_title(_title(doc, "Fig 12: horizontal motion of the feet"))
    ax.legend(loc="lower left", fontsize=8)
    ax.grid(alpha=0.3)


def draw_x_ref(fig: Any, doc: dict[str, Any]) -> None:
    """x and the reference x_ref of eq (3) with the support foothold; their difference; the ankle torque u1 (eq 2)."""
    top, middle, bottom = fig.subplots(3, 1, sharex=True, height_ratios=(2.2, 1, 1))
    com = doc["com"]
    top.plot(com["t"], com["x"], "-", lw=1.4, color="#c2188c", label="x (CoM)")
    top.plot(com["t"], com["x_ref"], "--", lw=1.0, color="#1f77b4", label="x_ref (eq 3)")
    holds = doc["footholds"]
    ts = [f["t"] for f in holds] + ([com["t"][-1]] if com["t"] else [])
    xs = [f["x"] for f in holds] + [holds[-1]["x"]]
    top.step(ts, xs, where="post", lw=0.9, color="0.4", label="support foothold")
    top.set_ylabel("x [m]")
    top.set_title(_title(doc, "x and x_ref of eq (3)"))
    top.legend(loc="upper left", fontsize=8)
    error = [1000 * (x - r) for x, r in zip(com["x"], com["x_ref"], strict=True)]
    middle.plot(com["t"], error, "-", lw=0.9, color="#c2188c")
    middle.set_ylabel("x − x_ref [mm]")
    bottom.plot(com["t"], com["u1"], "-", lw=0.9, color="0.2", label="u1 (eq 2)")
    bottom.set_xlabel("t [s]")
    bottom.set_ylabel("u1 [N m]")
    for ax in (top, middle, bottom):
        ax.grid(alpha=0.3)
