"""A study's pictures (matplotlib, the optional ``figures`` extra) and its self-contained HTML report.

A two-axis grid gets a heatmap of the goal rate (each cell also says the
stopped and fell rates); a one-axis sweep gets the rates against the value.
Both as PNG and SVG; ``report.html`` shows the summary table and the SVGs
inline, so it opens with no server and no network.
"""

from __future__ import annotations

import html
from collections import Counter, defaultdict
from pathlib import Path
from typing import Any

from .spec import StudySpec
from .tables import OUTCOMES

RATE_COLOURS = {"goal": "#1b7837", "stopped": "#e08214", "fell": "#b2182b", "timeout": "#7f7f7f", "error": "#542788"}


def _label(value: Any) -> str:
    return f"{value:g}" if isinstance(value, float) else str(value)


def _rates(rows: list[dict[str, Any]], axes: tuple[str, ...]) -> dict[tuple[Any, ...], dict[str, float]]:
    """Outcome rates and mean stepping gaits per combination of ``axes`` (the other axes pooled)."""
    groups: dict[tuple[Any, ...], list[dict[str, Any]]] = defaultdict(list)
    for row in rows:
        groups[tuple(row.get(a) for a in axes)].append(row)
    rates = {}
    for key, group in groups.items():
        counts = Counter(r["outcome"] for r in group)
        entry = {o: counts.get(o, 0) / len(group) for o in OUTCOMES}
        gaits = [r.get("stepping_gait_uses") or 0 for r in group]
        entry["stepping"] = sum(gaits) / len(gaits)
        rates[key] = entry
    return rates


def _ordered(values: set[Any]) -> list[Any]:
    try:
        return sorted(values)
    except TypeError:
        return sorted(values, key=str)


def _save(fig: Any, out: Path, stem: str) -> list[Path]:
    paths = [out / f"{stem}.png", out / f"{stem}.svg"]
    fig.savefig(paths[0], dpi=120, bbox_inches="tight")
    fig.savefig(paths[1], bbox_inches="tight")
    return paths


def _heatmap(spec: StudySpec, rows: list[dict[str, Any]], out: Path, what: str) -> list[Path]:
    import matplotlib.pyplot as plt
    import numpy as np

    ax_x, ax_y = spec.axes[0], spec.axes[1]
    rates = _rates(rows, (ax_x, ax_y))
    xs, ys = _ordered({k[0] for k in rates}), _ordered({k[1] for k in rates})
    grid = np.full((len(ys), len(xs)), np.nan)
    for (x, y), r in rates.items():
        grid[ys.index(y), xs.index(x)] = r["goal"] if what == "goal" else r["stepping"]
    fig, axes = plt.subplots(figsize=(1.2 + 1.1 * len(xs), 1.2 + 0.6 * len(ys)))
    vmax = 1.0 if what == "goal" else max(1.0, float(np.nanmax(grid)))
    image = axes.imshow(grid, origin="lower", aspect="auto", cmap="viridis", vmin=0.0, vmax=vmax)
    for (x, y), r in rates.items():
        text = f"{r['goal']:.0%}\ns {r['stopped']:.0%} f {r['fell']:.0%}" if what == "goal" else f"{r['stepping']:.1f}"
        colour = "white" if (grid[ys.index(y), xs.index(x)] < 0.6 * vmax) else "black"
        axes.text(xs.index(x), ys.index(y), text, ha="center", va="center", fontsize=7, color=colour)
    axes.set_xticks(range(len(xs)), [_label(v) for v in xs], rotation=45 if len(xs) > 6 else 0)
    axes.set_yticks(range(len(ys)), [_label(v) for v in ys])
    axes.set_xlabel(ax_x)
    axes.set_ylabel(ax_y)
    title = "goal rate (s: stopped, f: fell)" if what == "goal" else "stepping gaits per walk (mean)"
    pooled = f"; pooled over {', '.join(spec.axes[2:])}" if len(spec.axes) > 2 else ""
    axes.set_title(f"{spec.name}: {title}{pooled}", fontsize=9)
    fig.colorbar(image, ax=axes, label="goal rate" if what == "goal" else "stepping gaits")
    paths = _save(fig, out, f"heatmap_{what}_{ax_x}_{ax_y}")
    plt.close(fig)
    return paths


def _sweep(spec: StudySpec, rows: list[dict[str, Any]], out: Path, axis: str) -> list[Path]:
    import matplotlib.pyplot as plt

    rates = _rates(rows, (axis,))
    values = _ordered({k[0] for k in rates})
    numeric = all(isinstance(v, int | float) and not isinstance(v, bool) for v in values)
    xs = values if numeric else list(range(len(values)))
    fig, axes = plt.subplots(figsize=(6.0, 3.6))
    for outcome in ("goal", "stopped", "fell", "timeout", "error"):
        ys = [rates[(v,)][outcome] for v in values]
        if any(ys):
            axes.plot(xs, ys, marker="o", label=outcome, color=RATE_COLOURS[outcome])
    if not numeric:
        axes.set_xticks(xs, [_label(v) for v in values])
    axes.set_ylim(-0.03, 1.03)
    axes.set_xlabel(axis)
    axes.set_ylabel("share of walks")
    axes.set_title(f"{spec.name}: outcomes against {axis}", fontsize=9)
    axes.grid(alpha=0.3)
    axes.legend(fontsize=8)
    paths = _save(fig, out, f"sweep_{axis}")
    plt.close(fig)
    return paths


def plots(spec: StudySpec, rows: list[dict[str, Any]], out: Path) -> list[Path]:
    """The study's plots: a heatmap for the first two axes (and of stepping gaits where any), a sweep per axis."""
    import matplotlib

    matplotlib.use("Agg")
    paths: list[Path] = []
    if len(spec.axes) >= 2:
        paths += _heatmap(spec, rows, out, "goal")
        if any(r.get("stepping_gait_uses") for r in rows):
            paths += _heatmap(spec, rows, out, "stepping")
    for axis in spec.axes[:3]:
        paths += _sweep(spec, rows, out, axis)
    return paths


def _table_html(cells: list[dict[str, Any]]) -> str:
    if not cells:
        return "<p>No walks.</p>"
    head = "".join(f"<th>{html.escape(k)}</th>" for k in cells[0])
    body = "".join(
        "<tr>" + "".join(f"<td>{html.escape(_label(v) if v is not None else '')}</td>" for v in c.values()) + "</tr>"
        for c in cells
    )
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def write_report(spec: StudySpec, cells: list[dict[str, Any]], rows: list[dict[str, Any]], out: Path) -> list[Path]:
    """The plots and report.html; without matplotlib, the report alone says how to get the plots."""
    try:
        paths = plots(spec, rows, out)
        note = ""
    except ImportError:
        paths, note = [], "<p>Plots need matplotlib: <code>pip install 'meltran_viz[figures]'</code>.</p>"
    counts = Counter(r["outcome"] for r in rows)
    totals = ", ".join(f"{o} {counts[o]}" for o in OUTCOMES if counts.get(o))
    figures = "".join(
        f"<figure>{p.read_text(encoding='utf-8').split('?>', 1)[-1]}</figure>" for p in paths if p.suffix == ".svg"
    )
    cpu = sum(r.get("cpu_time") or 0.0 for r in rows)
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>Study {html.escape(spec.name)}</title>
<style>body{{font-family:sans-serif;margin:2em;max-width:70em}}table{{border-collapse:collapse;font-size:90%}}
td,th{{border:1px solid #ccc;padding:2px 6px;text-align:right}}figure{{display:inline-block;margin:1em}}
figure svg{{max-width:100%;height:auto}}</style></head><body>
<h1>Study {html.escape(spec.name)}</h1><p>{html.escape(spec.description)}</p>
<p>{len(rows)} walks ({html.escape(totals)}); grid axes: {html.escape(", ".join(spec.axes) or "none")};
{cpu:.1f} s of walk CPU time in all.</p>{note}{figures}
<h2>Summary per grid cell</h2>{_table_html(cells)}
<p>One row per walk: <code>walks.csv</code> / <code>walks.parquet</code> beside this page.</p>
</body></html>
"""
    report = out / "report.html"
    report.write_text(page, encoding="utf-8")
    return [*paths, report]
