"""The verdict's browser pieces (viz/dynamics_view.py): the status line and the chart columns, cut from the verdict."""

from __future__ import annotations

import functools

import numpy as np
import pytest

from meltran_viz import Terrain, WalkParams, simulate
from meltran_viz.dynamics import Verdict
from meltran_viz.resources import preset_path
from meltran_viz.viz.dynamics_view import torque_columns, verdict_html, zmp_at, zmp_columns


@functools.cache
def verdict(**changes: object) -> Verdict:
    v = simulate(Terrain.load(preset_path("flat")), WalkParams().replace(**changes)).dynamics
    assert v is not None
    return v


def test_status_line_says_feasible_or_the_first_violation() -> None:
    """`Dynamics: feasible` for a feasible walk; the kind, time and detail of the first violation otherwise."""
    assert ">Dynamics: feasible<" in verdict_html(verdict()) and 'data-feasible="1"' in verdict_html(verdict())
    pushed = verdict_html(verdict(push_time=2.0, push_impulse=0.6))
    assert 'data-feasible="0"' in pushed and 'data-kind="zmp"' in pushed and "Dynamics: zmp at t=2.08 s" in pushed
    assert "Dynamics: —" in verdict_html(None)


def test_columns_stop_at_the_playhead_and_keep_the_limits() -> None:
    """The ZMP and torque columns end at the playhead, ZMP between the polygon's ends, limits from the URDF."""
    v = verdict()
    t, zmp, front, back = zmp_columns(v, 3.0)
    assert t[-1] <= 3.0 and t[-1] > 2.9 and len(t) <= 800
    assert np.all((back <= zmp) & (zmp <= front))
    cols = torque_columns(v, 3.0)
    assert len(cols) == 11 and np.allclose(cols[7], 6.1) and np.allclose(cols[10], -1.78)
    x, lo, hi, _ = zmp_at(v, 3.0) or (0.0, 0.0, 0.0, 0.0)
    assert lo <= x <= hi and hi - lo >= 0.08 - 1e-9
    assert zmp_at(v, -1.0) is None and zmp_at(None, 1.0) is None


def test_contact_arrows_come_from_the_multibody_plant_only() -> None:
    """Full-body mode: the arrows are the simulated heel/toe forces, carrying the weight; point mass: none."""
    from meltran_viz.dynamics import contact_forces_at
    from meltran_viz.params import GRAVITY
    from meltran_viz.walk import default_model

    model = default_model()
    r = simulate(Terrain.load(preset_path("flat")), WalkParams(plant="multibody", max_time=0.5))
    arrows = contact_forces_at(r.log, 0.2, model)
    assert 2 <= len(arrows) <= 4
    assert sum(f[1] for _, f in arrows) == pytest.approx(model.mass * GRAVITY, rel=0.3)
    assert all(abs(z) < 0.002 for (_, z), _ in arrows)  # at the soles, on the ground
    point_mass = simulate(Terrain.load(preset_path("flat")), WalkParams(max_time=0.5))
    assert contact_forces_at(point_mass.log, 0.2, model) == ()


def test_every_chart_leaves_room_above_its_top_tick() -> None:
    """Each chart of the Plots tab (the walk's and the full body's: ZMP, torques) has a top padding of at least
    half a tick label's height (uPlot centres the label on the top tick; viser's default 0 cut it in half)."""
    import viser

    from meltran_viz.viz.dynamics_view import DynamicsPlots
    from meltran_viz.viz.plots import Plots

    server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    try:
        plots, dynamics = Plots(server.gui), DynamicsPlots(server.gui, tuple(f"joint{k}" for k in range(6)))
        charts = [v for v in (*vars(plots).values(), *vars(dynamics).values()) if isinstance(v, viser.GuiUplotHandle)]
        assert len(charts) >= 6
        assert all(c.padding is not None and c.padding[0] >= 7 for c in charts)  # [px] a 12 px label's half + 1
    finally:
        server.stop()
