"""One colour per meaning, for the scene, the panels and the legend (no colour means two things).

Patterns I-IV keep the colours of the footholds (Fig 11) everywhere they
appear; every other meaning has its own colour, and the legend is built from
this table so that what it shows is what is drawn.
"""

from __future__ import annotations

import html

RGB = tuple[int, int, int]

PATTERN_RGB: dict[str, RGB] = {"I": (52, 120, 246), "II": (40, 167, 69), "III": (245, 121, 0), "IV": (142, 68, 173)}
PATTERN_HEX = {k: "#{:02x}{:02x}{:02x}".format(*v) for k, v in PATTERN_RGB.items()}

PROFILE_RGB: RGB = (30, 30, 30)  # sensed profile, eqs 9-10
STEP_RGB: RGB = (220, 30, 30)  # detected steps, eq 11
MAP_RGB: RGB = (0, 137, 123)  # landing-area map M (teal)
INHIBITED_RGB: RGB = (236, 64, 160)  # landing-inhibited areas, eq 12 (pink)
BEAM_RGB: RGB = (230, 190, 0)  # sensor beam (gold)
NO_ECHO_RGB: RGB = (150, 150, 150)
TRAIL_RGB: RGB = (120, 72, 40)  # centre-of-mass trail and CoM x (brown)
REF_RGB: RGB = (0, 150, 200)  # x_ref of eq 3 in the plots and the phase portrait (sky blue, plots only)
LINE_RGB: RGB = (120, 110, 0)  # constraint lines Q1Q2, Q2Q3 and R (olive)
S_RGB: dict[str, RGB] = {"S1": (0, 190, 230), "S2": (150, 210, 0)}  # landing areas of §6.3 (cyan, lime)
GHOST_RGB: RGB = (90, 90, 90)  # planned P1, P2
FALL_RGB: RGB = (0, 0, 0)  # where a walk fell (black cross)
GOAL_RGB: RGB = (60, 60, 60)  # the goal post


def hex_of(rgb: RGB) -> str:
    return "#{:02x}{:02x}{:02x}".format(*rgb)


LEGEND: tuple[tuple[RGB, str], ...] = (
    *((PATTERN_RGB[p], f"foothold / pattern {p} (Table 1, Fig 11)") for p in PATTERN_RGB),
    (PROFILE_RGB, "sensed profile (eqs 9–10)"),
    (STEP_RGB, "detected step (eq 11)"),
    (MAP_RGB, "landing-area map M, dots at its ends (Fig 6)"),
    (INHIBITED_RGB, "landing inhibited (eq 12)"),
    (BEAM_RGB, "sensor beam (grey stub: no echo)"),
    (TRAIL_RGB, "centre-of-mass trail, last 4 s"),
    (LINE_RGB, "constraint lines Q1Q2, Q2Q3 and R (Fig 2)"),
    (S_RGB["S1"], "landing area S1, one step ahead (Fig 9)"),
    (S_RGB["S2"], "landing area S2, two steps ahead (Fig 9)"),
    (GHOST_RGB, "planned footholds P1, P2 (ghost feet)"),
    (FALL_RGB, "✕ where a walk fell"),
    (GOAL_RGB, "goal"),
)


def legend_html() -> str:
    """The legend as swatches with their meaning."""
    rows = "".join(
        f'<div style="display:flex;align-items:center;gap:0.5em;margin:1px 0">'
        f'<span class="meltran-swatch" data-colour="{hex_of(c)}" style="display:inline-block;width:1.6em;'
        f'height:0.7em;background:{hex_of(c)};border-radius:2px"></span>{html.escape(text)}</div>'
        for c, text in LEGEND
    )
    soles = "Robot soles: light grey = left, dark grey = right."
    return f'<div id="meltran-legend" style="font-size:0.8em;padding:0 0.8em"><b>Legend</b>{rows}{soles}</div>'
