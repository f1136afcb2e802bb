"""The readouts and panels of the playground, without a browser (gui, gui_params, plots)."""

from __future__ import annotations

import re

import numpy as np
import pytest

from meltran_viz.lipm import Pattern, next_pattern
from meltran_viz.log import Frame, MapSnapshot, ProfileSample
from meltran_viz.params import WalkParams, field_names
from meltran_viz.viz.gui import Status, fig10_html, map_html, status_html
from meltran_viz.viz.gui_params import GROUPS
from meltran_viz.viz.phase_portrait import phase_svg
from meltran_viz.viz.plots import profile_columns


def status(**changes: object) -> Status:
    base = dict(pattern="II", footholds=5, stepping_uses=1, t=1.5, simulated=7.9, playing=False, speed=1.0,
                exchange=None, outcome=None, reason="", replan_ms=12.0, rate_hz=40.0)  # fmt: skip
    base.update(changes)
    return Status(**base)  # type: ignore[arg-type]


@pytest.mark.parametrize("pattern", ["I", "II", "III", "IV"])
def test_status_shows_the_contract_text(pattern: str) -> None:
    """The readout says 'Pattern: X', the foothold count and the simulated time (docs/formats.md §4)."""
    text = re.sub(r"<[^>]+>", " ", status_html(status(pattern=pattern)))
    assert f"Pattern: {pattern} " in text
    assert "Footholds: 5" in text and "stepping-gait uses: 1" in text and "t = 1.50 s" in text


def test_status_shows_the_outcome_and_the_exchange() -> None:
    """Once ended, the outcome and its reason are shown; a pause on an exchange says which one."""
    html = status_html(status(outcome="goal", reason="foothold 11 reached the goal", exchange=3))
    assert "Outcome: goal" in html and "foothold 11 reached the goal" in html
    assert "paused at support exchange 3" in html and 'data-exchange="3"' in html
    assert "Outcome: —" in status_html(status())


def test_status_names_the_plant_that_moves_the_robot() -> None:
    """The readout says which plant moves the robot, in words and as data-plant (point mass by default)."""
    assert "Plant: point mass" in status_html(status()) and 'data-plant="point_mass"' in status_html(status())
    html = status_html(status(plant="multibody"))
    assert "Plant: full body" in html and 'data-plant="multibody"' in html


def test_fig10_draws_every_transition_and_lights_the_current_pattern() -> None:
    """The diagram has one arrow per (pattern, sign of s2) of lipm.next_pattern, the current node filled."""
    svg = fig10_html("III", "II")
    assert svg.count("marker-end=") == 2 * len(Pattern)
    assert svg.count('marker-end="url(#fig10-lit-III)"') == 1  # II -> III, the transition just taken
    assert next_pattern(Pattern.II, s2_forward=False) is Pattern.III
    assert 'data-current="III"' in svg


def test_map_readout_lists_the_intervals() -> None:
    """M and the inhibited areas are written as [start, end] lists, now and at the end of the walk."""
    now = MapSnapshot(1.0, ((0.0, 0.357),), ((0.357, 0.441),), ((0.0, 0.5),))
    html = map_html(now, 1.0, now, 7.9)
    assert "[0.000, 0.357]" in html and "[0.357, 0.441]" in html and 'data-m-end="[0.000, 0.357]"' in html


def test_parameter_panel_names_real_fields() -> None:
    """Every field of the parameter panel is a WalkParams field, each listed once."""
    names = [name for _, fields in GROUPS for name, _ in fields]
    assert len(names) == len(set(names))
    assert set(names) <= set(field_names())
    asked = "s_max s_min s_d s_step y_c v_bar step_threshold d sensor_noise pitch_error pitch_correction"
    asked += " mass_error y_c_error k_p k_d k_i double_support"
    assert set(asked.split()) <= set(names)
    for name in names:  # each default prints as text that parses back to itself
        value = getattr(WalkParams(), name)
        text = "model" if value is None else str(value)
        assert WalkParams().with_text(name, text) == WalkParams()


def frame(t: float, x: float, v: float) -> Frame:
    return Frame(t=t, phase=0, pattern="I", com=(x, 0.25), com_vx=v, x_ref=x, vx_ref=v, u1=0.0, pitch=0.0,
                 left=(0.0, 0.0), right=(0.0, 0.0), double_support=False, q=(), tau=(), sensor_origin=(0, 0),
                 sensor_hit=None)  # fmt: skip


def test_phase_portrait_draws_a_turning_orbit_whole() -> None:
    """A turning orbit (pattern I) is drawn as one polyline through every logged point, in time order."""
    ts = np.linspace(-1.0, 1.0, 101)
    xs, vs = 0.02 * np.cosh(3 * ts), 0.06 * np.sinh(3 * ts)
    frames = [frame(t, x, v) for t, x, v in zip(ts, xs, vs, strict=True)]
    svg = phase_svg(frames, foothold=0.0, t_c=0.16, index=4)
    assert 'data-points="101"' in svg and "support 4 (pattern I)" in svg
    polylines = re.findall(r'<polyline points="([^"]+)" stroke="#784828"', svg)
    assert len(polylines) == 1
    points = [tuple(map(float, p.split(","))) for p in polylines[0].split()]
    assert len(points) == 101
    xs_px = [p[0] for p in points]
    assert 40 <= xs_px.index(min(xs_px)) <= 60  # the turn is mid-way in time, not sorted away
    for name in ("I", "II", "III", "IV"):
        assert f">{name}</text>" in svg


def test_profile_columns_are_sorted_and_keep_steps() -> None:
    """The profile chart is sorted by x and keeps every detected step even when decimated."""
    samples = [ProfileSample(t=i * 0.01, x=(i * 37 % 1000) / 1000, z=0.0, dy=0.0, step=(i % 97 == 0))
               for i in range(3000)]  # fmt: skip
    x, z, dy, up, down = profile_columns(samples, 0.002)
    assert np.all(np.diff(x) >= 0)
    assert sum(1 for s in samples if s.step) <= len(x) < len(samples)
    assert np.all(up == 0.002) and np.all(down == -0.002)


def test_the_decision_line_says_the_plan_once() -> None:
    """P1/P2 appear once in the decision line; a decision without a plan gives its reason, never "rest:."."""
    from meltran_viz.log import Decision
    from meltran_viz.viz.gui import decision_html

    walk = Decision(0.45, 1, "walk", "footholds two steps ahead: P1 = 0.240 m, P2 = 0.360 m", 0.24, 0.36, "II")
    text = decision_html(walk)
    assert text.count("P1") == 1 and text.count("P2") == 1 and "next pattern II" in text
    rest = decision_html(Decision(3.0, 9, "rest", "", None, None, None))
    assert "rest: no plan." in rest and "rest:." not in rest
    bare = decision_html(Decision(3.0, 9, "walk", "", 0.5, None, "II"))
    assert "P1 = 0.500 m" in bare


def test_plans_fade() -> None:
    """A faded colour is lighter; no fade leaves it as it is."""
    from meltran_viz.viz.scene import _faded

    assert _faded((0, 190, 190), 0.0) == (0, 190, 190)
    assert all(f > c for f, c in zip(_faded((0, 190, 190), 0.5), (0, 190, 190), strict=True))


def test_each_meaning_has_its_own_colour_and_the_legend_shows_them() -> None:
    """No two meanings share a colour (patterns, profile, steps, M, inhibited, beam, trail, lines, S1, S2,
    ghosts, fall, goal), and the legend has one swatch per meaning in the colour drawn."""
    from meltran_viz.viz import palette

    colours = [c for c, _ in palette.LEGEND]
    assert len(set(colours)) == len(colours)
    html = palette.legend_html()
    assert html.count('class="meltran-swatch"') == len(colours)
    for c in (palette.STEP_RGB, palette.INHIBITED_RGB, palette.FALL_RGB, palette.MAP_RGB, palette.PATTERN_RGB["I"]):
        assert f'data-colour="{palette.hex_of(c)}"' in html
    svg = fig10_html("III", "II")  # the lit arrow takes the new pattern's colour, not a red of its own
    assert f'stroke="{palette.PATTERN_HEX["III"]}" stroke-width="3.5"' in svg


def test_the_status_keeps_developer_metrics_in_details() -> None:
    """Re-plan latency and update rate are inside a collapsed details element, not the readout itself."""
    html = status_html(status())
    before, _, inside = html.partition("<details")
    assert "updates/s" not in before and "updates/s" in inside


def test_every_parameter_field_says_what_it_means_with_a_unit() -> None:
    """Each field of the panel has a hint in words (not just its internal name), with a unit or a range."""
    from meltran_viz.viz.gui_params import HINTS, hint

    for _, fields in GROUPS:
        for name, _label in fields:
            assert name in HINTS, name
            text = hint(name)
            assert len(text.split()) >= 4 and text.endswith(name)
            assert "[" in text or "eqs" in text or "exchange" in text, name


class _Recorder:
    """A stand-in for viser's GuiApi that records, in order, the HTML rows and the charts added."""

    def __init__(self) -> None:
        self.rows: list[tuple[str, object]] = []

    def add_html(self, content: str) -> object:
        self.rows.append(("html", content))
        return object()

    def add_uplot(self, *args: object, **kwargs: object) -> object:
        self.rows.append(("chart", kwargs.get("title")))
        return object()


def test_every_chart_title_is_a_row_above_its_chart_not_under_its_icon() -> None:
    """Each chart of the Plots tab (the four of plots.py, the ZMP and joint torques of dynamics_view.py) has
    its title in an HTML row just above it, which wraps in the panel; none is drawn by uPlot, whose title
    runs under the chart's expand icon (the ZMP title read "... support sole [m], supp" at 1280x800)."""
    from typing import cast

    import viser

    from meltran_viz.viz.dynamics_view import DynamicsPlots
    from meltran_viz.viz.plots import Plots

    gui = _Recorder()
    Plots(cast(viser.GuiApi, gui))
    DynamicsPlots(cast(viser.GuiApi, gui), ("a", "b", "c", "d", "e", "f"))
    charts = [i for i, (kind, _) in enumerate(gui.rows) if kind == "chart"]
    assert len(charts) == 6
    for i in charts:
        assert gui.rows[i][1] is None, gui.rows[i]
        kind, content = gui.rows[i - 1]
        assert kind == "html" and 'class="meltran-plot-title"' in str(content), gui.rows[i - 1]
    titles = " ".join(str(c) for k, c in gui.rows if k == "html")
    assert "support polygon (±d; both soles in double support)" in titles and "Joint torques [N m]" in titles
