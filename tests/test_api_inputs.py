"""The Python API (docs/formats.md §3) given the wrong kind of argument: a one-line ParameterError saying what
to pass, never an AttributeError from deep inside."""

from __future__ import annotations

import pytest

from meltran_viz import Terrain, WalkParams, simulate
from meltran_viz.errors import ParameterError
from meltran_viz.resources import preset_path


@pytest.mark.parametrize("terrain", ["paper_stairs", str(preset_path("flat")), None, {"format": "meltran-terrain/1"}])
def test_simulate_with_a_name_path_or_dict_for_the_terrain_says_to_load_it(terrain: object) -> None:
    """`simulate("paper_stairs")` (a preset's name, a path, a dict, None) is a ParameterError naming `terrain`
    and Terrain.load (it was AttributeError: 'str' object has no attribute 'check_start')."""
    with pytest.raises(ParameterError) as info:
        simulate(terrain)  # type: ignore[arg-type]
    assert info.value.name == "terrain" and "Terrain.load" in str(info.value) and "\n" not in str(info.value)


def test_simulate_with_a_dict_of_params_says_to_make_walkparams() -> None:
    """`simulate(terrain, {"s_max": 0.14})` is a ParameterError naming `params` (it was an AttributeError)."""
    with pytest.raises(ParameterError) as info:
        simulate(Terrain.load(preset_path("flat")), {"s_max": 0.14})  # type: ignore[arg-type]
    assert info.value.name == "params" and "WalkParams" in str(info.value)


def test_the_right_arguments_still_walk() -> None:
    """A Terrain and WalkParams (or None for the defaults) walk as before."""
    terrain = Terrain.load(preset_path("flat"))
    assert simulate(terrain, None).outcome == simulate(terrain, WalkParams()).outcome == "goal"


@pytest.mark.parametrize("until", [1e300, 1e20, 7.5])
def test_advancing_past_max_time_ends_the_walk_as_run_does(until: float) -> None:
    """Walker.advance(t) for t beyond max_time (1e300 looped for ever in first_tick) or advance_to_exchange with
    a huge limit ends the walk at max_time, exactly as run() does."""
    from meltran_viz.walk import Walker

    terrain, params = Terrain.load(preset_path("flat")), WalkParams(max_time=5.0)
    ran = Walker(terrain, params)
    ran.run()
    advanced = Walker(terrain, params)
    advanced.advance(until)
    assert advanced.done and (advanced.outcome, advanced.t) == (ran.outcome, ran.t)
    assert [f.x for f in advanced.log.footholds] == [f.x for f in ran.log.footholds]
    stepped = Walker(terrain, params)
    while not stepped.done:
        stepped.advance_to_exchange(limit=1e300)
    assert (stepped.outcome, stepped.t) == (ran.outcome, ran.t)
