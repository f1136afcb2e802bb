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
