"""The phase portrait x-xdot of the current support phase, as SVG, with the four patterns' regions.

x is the CoM relative to the support foothold [m], xdot its speed [m/s]. The
lines xdot = +-x / T_c are where the orbital energy of eq (3) is zero; they cut
the plane into the regions of Table 1's patterns: II (E > 0, moving forward
over the foot), IV (E > 0, backward), I (E < 0, turning ahead of the foot) and
III (E < 0, turning behind it). The logged CoM and the reference of eq (3) are
drawn over them. (uPlot needs x sorted, which a turning orbit is not.)
"""

from __future__ import annotations

import html
from collections.abc import Sequence

from ..log import Frame
from .palette import PATTERN_HEX, REF_RGB, TRAIL_RGB, hex_of

COM, REF = hex_of(TRAIL_RGB), hex_of(REF_RGB)

W, H, PAD = 300, 210, 26  # SVG size and margin [px]
MIN_X, MIN_V = 0.06, 0.35  # [m], [m/s] smallest half-ranges of the axes


def _poly(points: Sequence[tuple[float, float]], sx: float, sv: float) -> str:
    return " ".join(f"{W / 2 + x * sx:.1f},{H / 2 - v * sv:.1f}" for x, v in points)


def phase_svg(frames: Sequence[Frame], foothold: float, t_c: float, index: int) -> str:
    """SVG of support phase ``index`` on the foothold at x = ``foothold`` [m]; T_c = ``t_c`` [s]."""
    actual = [(f.com[0] - foothold, f.com_vx) for f in frames]
    ref = [(f.x_ref - foothold, f.vx_ref) for f in frames]
    x_max = max([MIN_X] + [1.2 * abs(x) for x, _ in actual + ref])
    v_max = max([MIN_V] + [1.2 * abs(v) for _, v in actual + ref])
    sx, sv = (W / 2 - PAD) / x_max, (H / 2 - PAD / 2) / v_max  # [px/m], [px/(m/s)]
    pattern = frames[-1].pattern if frames else "I"
    corner = min(x_max, v_max * t_c)  # the E = 0 lines end in the plot's corners
    parts = [
        f'<svg viewBox="0 0 {W} {H}" width="100%" style="max-width:{W}px;background:#fafafa">',
        f'<line x1="{PAD / 2}" y1="{H / 2}" x2="{W - PAD / 2}" y2="{H / 2}" stroke="#bbb"/>',
        f'<line x1="{W / 2}" y1="4" x2="{W / 2}" y2="{H - 4}" stroke="#bbb"/>',
    ]
    for sign in (1, -1):  # E = 0: xdot = sign * x / T_c
        ends = [(-corner, -sign * corner / t_c), (corner, sign * corner / t_c)]
        parts.append(f'<polyline points="{_poly(ends, sx, sv)}" stroke="#999" stroke-dasharray="3,3" fill="none"/>')
    for name, (x, y) in {
        "II": (W / 2, 14),
        "IV": (W / 2, H - 6),
        "I": (W - 16, H / 2 - 6),
        "III": (16, H / 2 - 6),
    }.items():
        weight = "bold" if name == pattern else "normal"
        parts.append(f'<text x="{x}" y="{y}" font-size="12" font-weight="{weight}" text-anchor="middle" '
                     f'fill="{PATTERN_HEX[name]}">{name}</text>')  # fmt: skip
    if len(ref) > 1:
        parts.append(
            f'<polyline points="{_poly(ref, sx, sv)}" stroke="{REF}" stroke-width="6" '
            'stroke-opacity="0.35" stroke-linecap="round" fill="none"/>'
        )  # wide under the CoM: seen
    if len(actual) > 1:
        parts.append(f'<polyline points="{_poly(actual, sx, sv)}" stroke="{COM}" stroke-width="1.6" fill="none"/>')
    if actual:
        x, v = actual[-1]
        parts.append(f'<circle cx="{W / 2 + x * sx:.1f}" cy="{H / 2 - v * sv:.1f}" r="3.5" fill="{COM}"/>')
    parts.append(f'<text x="{W - 4}" y="{H / 2 + 12}" font-size="10" text-anchor="end" fill="#666">'
                 f"x−p [m] ±{x_max:.2f}</text>")  # fmt: skip
    parts.append(
        f'<text x="{W / 2 - 6}" y="12" font-size="10" text-anchor="end" fill="#666">ẋ [m/s] ±{v_max:.2f}</text>'
    )
    parts.append("</svg>")
    title = html.escape(
        f"Phase portrait of support {index} (pattern {pattern}): CoM (brown), eq 3 reference (light blue)"
    )
    return (
        f'<div id="meltran-phase" data-points="{len(actual)}" style="padding:0 0.8em;font-size:0.8em">'
        f"<b>{title}</b><br>{''.join(parts)}<br>dashed: E = 0 of eq (3), the borders of the patterns' regions</div>"
    )
