"""Huge study specs are refused from their sizes, before anything is listed or built (docs/study.md)."""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from meltran_viz import Terrain
from meltran_viz.errors import ParameterError
from meltran_viz.study import StudyError, load_spec
from meltran_viz.study.spec import MAX_WALKS

HEAD = 'format = "meltran-study/1"\nname = "big"\n'


def _load(tmp_path: Path, body: str):
    path = tmp_path / "spec.toml"
    path.write_text(HEAD + textwrap.dedent(body), encoding="utf-8")
    return load_spec(path)


def test_three_long_parameter_axes_are_refused_by_their_product(tmp_path: Path) -> None:
    """Three valid 10,000-value axes (10^12 walks) are refused naming the count; they were listed first (15 GB)."""
    body = """
        [terrains]
        presets = ["flat"]
        [params]
        s_max = { from = 0.13, to = 0.16, count = 10000 }
        s_d = { from = 0.11, to = 0.12, count = 10000 }
        sensor_noise = { from = 0.0, to = 0.001, count = 10000 }
        """
    with pytest.raises(StudyError) as info:
        _load(tmp_path, body)
    assert info.value.field == "<top>" and "1000000000000 walks" in str(info.value)


def test_a_generator_grid_too_large_is_refused_before_its_terrains_are_built(tmp_path: Path) -> None:
    """A stairs grid of 10^8 terrains is refused naming terrains.stairs (it built terrains until memory ran out)."""
    body = """
        [terrains]
        stairs.height = { from = 0.01, to = 0.02, count = 10000 }
        stairs.tread = { from = 0.15, to = 0.2, count = 10000 }
        """
    with pytest.raises(StudyError) as info:
        _load(tmp_path, body)
    assert info.value.field == "terrains.stairs" and "100000000 terrains" in str(info.value)


def test_random_terrain_seeds_beyond_the_walk_limit_are_refused_by_name(tmp_path: Path) -> None:
    """Random terrain seeds that with the params grid exceed MAX_WALKS are refused naming terrains.random.seeds."""
    body = f"""
        [terrains]
        random = {{ seeds = {{ from = 0, count = {MAX_WALKS} }} }}
        [params]
        s_max = [0.15, 0.16]
        """
    with pytest.raises(StudyError) as info:
        _load(tmp_path, body)
    assert info.value.field == "terrains.random.seeds"


def test_a_random_terrain_too_long_is_refused_at_once(tmp_path: Path) -> None:
    """`random = {length = 1e9}` is a one-line refusal naming the field (it drew segments until memory ran out)."""
    with pytest.raises(StudyError) as info:
        _load(tmp_path, "[terrains]\nrandom = { length = 1e9 }\n")
    assert info.value.field == "terrains.random" and "length" in str(info.value)


@pytest.mark.parametrize("kwargs", [{"length": 1e9}, {"length": 900.0, "tread": (1e-4, 1e-4)}])
def test_terrain_random_stops_at_the_segment_limit(kwargs: dict) -> None:
    """Terrain.random raises ParameterError on `length` once it would need more than MAX_SEGMENTS segments."""
    with pytest.raises(ParameterError) as info:
        Terrain.random(0, **kwargs)
    assert info.value.name == "length"


def test_the_largest_random_terrains_still_build() -> None:
    """A 200 m random terrain (882 segments, under the limit) is built as before."""
    assert len(Terrain.random(0, length=200.0).segments) == 882


def test_each_grid_cell_is_checked_and_refused_once_in_order(tmp_path: Path) -> None:
    """A combination WalkParams refuses is named (field params) whatever the number of terrains and seeds."""
    body = """
        seeds = { from = 0, count = 50 }
        [terrains]
        presets = ["flat", "paper_stairs"]
        [params]
        s_max = [0.14, 0.16]
        s_d = [0.12, 0.15]
        """
    with pytest.raises(StudyError) as info:
        _load(tmp_path, body)
    assert info.value.field == "params" and "'s_max': 0.14, 's_d': 0.15" in str(info.value)


@pytest.mark.parametrize("value", ["[" * 100_000 + "]" * 100_000, "{a=" * 5000 + "1" + "}" * 5000])
def test_a_spec_nested_too_deeply_is_refused_naming_the_file(tmp_path: Path, value: str) -> None:
    """100,000 nested arrays (or 5,000 inline tables) are a StudyError naming the spec and '<toml>' (it was a
    bare 'maximum recursion depth exceeded')."""
    path = tmp_path / "deep.toml"
    path.write_text(HEAD + f"seeds = {value}\n", encoding="utf-8")
    with pytest.raises(StudyError) as info:
        load_spec(path)
    assert info.value.field == "<toml>" and "nested too deeply" in str(info.value) and str(path) in str(info.value)


def test_a_live_study_too_large_is_refused_before_any_job_is_listed(monkeypatch: pytest.MonkeyPatch) -> None:
    """The browser's Study tab with 10,000 x 100 values (1,000,000 walks, its limit 400) is refused naming the
    limit without building one WalkJob (it listed all 1,000,000 first: seconds of a frozen tab)."""
    import meltran_viz.study.spec as spec_module
    from meltran_viz.study.live import MAX_LIVE_WALKS, live_spec

    built: list[object] = []
    real = spec_module.WalkJob
    monkeypatch.setattr(spec_module, "WalkJob", lambda *a, **k: built.append(a) or real(*a, **k))
    xs = [0.14 + i * 1e-6 for i in range(10_000)]
    with pytest.raises(StudyError) as info:
        live_spec(("s_max", xs), ("sensor_noise", [i * 1e-7 for i in range(100)]), {"presets": ["flat"]})
    assert f"at most {MAX_LIVE_WALKS}" in str(info.value) and built == []
    assert len(live_spec(("s_max", xs[:2]), ("sensor_noise", [0.0, 0.001]), {"presets": ["flat"]}).jobs) == 4
    assert len(built) == 4
