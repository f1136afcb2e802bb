"""The servo-loop check (checks.check_servo_loop): gains under which eq (1) with eq (2)'s PID diverges at
dt_control are refused before the walk, in one line, by the CLI, simulate and the playground's runner."""

from __future__ import annotations

import math
import subprocess
import sys

import pytest

from meltran_viz import Terrain, WalkParams, simulate
from meltran_viz.checks import check_servo_loop, default_model
from meltran_viz.controller import Plant
from meltran_viz.errors import ParameterError
from meltran_viz.resources import preset_path
from meltran_viz.viz.runner import WalkRunner

FLAT = Terrain.load(preset_path("flat"))


def linear_loop_grows(p: WalkParams, ticks: int = 20000) -> bool:
    """Whether eq (2)'s PID without its torque limit, tick by tick around eq (1) (controller.Plant, the true
    mass), lets a 1 mm error grow instead of decaying: an independent run of the loop the check judges."""
    model = default_model()
    body = Plant(model.mass * (1 + p.mass_error), p.y_c * (1 + p.y_c_error), p.dt_control)
    x, v, integral = 1e-3, 0.0, 0.0
    for _ in range(ticks):
        integral -= x * p.dt_control
        u = -p.k_p * x - p.k_d * v + p.k_i * integral
        x, v = body.step(x, v, u)
        if not math.isfinite(x) or abs(x) > 1.0:
            return True
    return abs(x) > 1e-3


@pytest.mark.parametrize(
    "changes",
    [
        {},
        {"k_d": 2000.0},
        {"k_d": 3000.0},
        {"k_d": 6000.0},
        {"k_p": 0.0, "k_d": 0.0, "k_i": 0.0},
        {"k_p": 40.0},
        {"k_d": 100.0, "dt_control": 0.005, "dt_sense": 0.01},
        {"k_d": 1000.0, "dt_control": 0.005, "dt_sense": 0.01},
        {"mass_error": 0.9, "k_p": 60.0},
    ],
)
def test_the_check_refuses_exactly_the_loops_that_diverge(changes: dict[str, float]) -> None:
    """check_servo_loop refuses a parameter set if and only if the unsaturated loop, run tick by tick, lets an
    error grow (defaults and k_d = 2000 converge; k_d = 3000 or 6000 at 1 ms, no gains, k_p below m g diverge)."""
    p = WalkParams().replace(**changes)
    grows = linear_loop_grows(p)
    try:
        check_servo_loop(p, default_model())
        refused = False
    except ParameterError as err:
        refused = True
        assert "spectral radius" in str(err) and "dt_control" in str(err)
    assert refused == grows, (changes, grows)


@pytest.mark.parametrize("changes", [{"k_d": 6000.0}, {"k_d": 3000.0, "dt_control": 0.005, "dt_sense": 0.01}])
def test_simulate_refuses_an_unstable_loop_before_the_walk(changes: dict[str, float]) -> None:
    """simulate raises a one-line ParameterError naming k_d (not a bare AssertionError from the plant)."""
    with pytest.raises(ParameterError) as err:
        simulate(FLAT, WalkParams().replace(**changes))
    assert err.value.name == "k_d" and "\n" not in str(err.value) and "spectral radius" in str(err.value)


def test_the_cli_refuses_an_unstable_loop_with_exit_2() -> None:
    """`walk paper_stairs --set k_d=6000`: exit 2, one line naming k_d and why, no result and no warning."""
    cmd = [sys.executable, "-m", "meltran_viz", "walk", "paper_stairs", "--set", "k_d=6000", "--out", "-"]
    run = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert run.returncode == 2 and run.stdout == ""
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1, run.stderr
    assert lines[0].startswith("meltran-viz: error: parameter 'k_d':") and "spectral radius" in lines[0]
    assert len(lines[0]) < 300


def test_the_playground_refuses_the_edit_and_keeps_its_walk() -> None:
    """The runner behind the Params tab (session_inputs._set_param) gets the ParameterError on restart and
    keeps the walk it had, which still simulates."""
    runner = WalkRunner(FLAT, WalkParams(), default_model())
    walker, generation = runner.walker, runner.generation
    with pytest.raises(ParameterError, match="spectral radius"):
        runner.restart(FLAT, runner.params.with_text("k_d", "6000"))
    assert runner.walker is walker and runner.generation == generation and runner.params.k_d == 53.0
    runner.extend(0.5, budget=30.0)
    assert runner.walker.t >= 0.5 - 1e-9
