"""The command line as a tool (issue 11): presets by name, --out, help with units, result keys and rounding."""

from __future__ import annotations

import functools
import json
import math
import re
from pathlib import Path
from typing import Any

import pytest

from meltran_viz.cli import main
from meltran_viz.param_docs import param_docs
from meltran_viz.params import field_names
from meltran_viz.resources import find_terrain, preset_names, preset_path


@functools.cache
def stairs_doc() -> dict[str, Any]:
    """The result document of the paper's stairs, through the CLI (cached: one simulation for the module)."""
    import contextlib
    import io

    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(io.StringIO()):
        assert main(["walk", "paper_stairs"]) == 0
    return json.loads(out.getvalue())


def test_presets_are_found_by_name_from_any_folder(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """A bare preset name, with or without .json, names the preset wherever the command runs."""
    monkeypatch.chdir(tmp_path)
    assert find_terrain("paper_stairs") == preset_path("paper_stairs")
    assert find_terrain("flat.json") == preset_path("flat")
    assert {"flat", "paper_stairs", "ditch_stop", "ditch_cross", "stepping"} <= set(preset_names())
    assert main(["walk", "flat.json", "--max-time", "1", "--out", "r.json"]) == 0
    assert json.loads((tmp_path / "r.json").read_text())["terrain"] == "flat"


def test_a_file_here_wins_over_a_preset_of_the_same_name(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """An existing file named like a preset is that file, not the preset."""
    monkeypatch.chdir(tmp_path)
    own = json.loads(preset_path("flat").read_text())
    own["name"] = "my_flat"
    (tmp_path / "flat.json").write_text(json.dumps(own))
    assert find_terrain("flat.json") == Path("flat.json")


@pytest.mark.parametrize("name", ["no_such_preset", ""])
def test_an_unknown_name_lists_the_presets(name: str, capsys: pytest.CaptureFixture[str]) -> None:
    """A name that is neither a file nor a preset (or none): exit 2, one line naming it and the presets."""
    assert main(["walk", name]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and name in err[0] and "paper_stairs" in err[0]


def test_out_folder_is_refused_before_simulating(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """--out naming a folder: exit 2 with one line, and no walk is simulated first."""
    import meltran_viz.walk

    def no_walk(*args: object, **kwargs: object) -> None:
        raise AssertionError("simulated before refusing --out")

    monkeypatch.setattr(meltran_viz.walk, "simulate", no_walk)
    assert main(["walk", "flat", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "is a folder" in err[0] and "Traceback" not in err[0]
    assert list(tmp_path.iterdir()) == []


def test_out_dash_writes_to_stdout(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]):
    """--out - writes the document to stdout and no file called '-'."""
    monkeypatch.chdir(tmp_path)
    assert main(["walk", "flat", "--max-time", "1", "--out", "-"]) == 0
    assert json.loads(capsys.readouterr().out)["format"] == "meltran-walk/1"
    assert not (tmp_path / "-").exists()


def test_help_explains_every_parameter_with_its_unit(capsys: pytest.CaptureFixture[str]) -> None:
    """'walk --help' lists every WalkParams field with its unit and default; the top help lists the commands."""
    with pytest.raises(SystemExit):
        main(["walk", "--help"])
    text = capsys.readouterr().out
    for row in param_docs():
        line = next((ln for ln in text.splitlines() if ln.strip().startswith(row.name + " ")), "")
        assert line, f"{row.name} missing from walk --help"
        assert f"= {row.default}" in line and row.meaning[:20] in line
        if row.unit not in ("", "-"):
            assert f"[{row.unit}]" in line
    assert "s_max [m] = 0.16" in text
    with pytest.raises(SystemExit):
        main(["--help"])
    top = capsys.readouterr().out
    assert all(command in top for command in ("walk", "app", "figures"))


def test_every_parameter_has_a_meaning_a_unit_and_a_range() -> None:
    """Each WalkParams field has a comment (unit, meaning) and an allowed range (params.RANGES or param_docs.ALLOWED).

    A new field fails here: give it a ``# [unit] meaning`` comment in params.py and a range in
    meltran_viz/param_docs.py ALLOWED, then run ``python tools/param_table.py --write`` for the README.
    """
    rows = {row.name: row for row in param_docs()}
    assert list(rows) == field_names()
    for name, row in rows.items():
        assert row.meaning, f"give WalkParams.{name} a '# [unit] meaning' comment in meltran_viz/params.py"
        assert row.allowed, f"add '{name}' with its allowed range to ALLOWED in meltran_viz/param_docs.py"


def test_result_has_the_feet_x_ref_and_u1_every_10_ms() -> None:
    """feet (left/right sole x, z), com.x_ref and com.u1 share com.t: every 10 ms (the last at the end)."""
    doc = stairs_doc()
    com, feet = doc["com"], doc["feet"]
    n = len(com["t"])
    assert n > 100 and feet["t"] == com["t"]
    assert all(len(v) == n for v in (*com.values(), *feet.values()))
    steps = [b - a for a, b in zip(com["t"], com["t"][1:], strict=False)]
    assert all(math.isclose(s, 0.01, abs_tol=1e-9) for s in steps[:-1]) and 0 < steps[-1] <= 0.01 + 1e-9
    # the reference of eq (3) is tracked within millimetres, the torque bounded by the ZMP limit |u1| <= m g d
    assert max(abs(x - r) for x, r in zip(com["x"], com["x_ref"], strict=True)) < 0.005
    assert max(abs(u) for u in com["u1"]) <= 4.7 * 1.2 * 9.81 * 0.04
    assert any(abs(u) > 0.01 for u in com["u1"])


def test_feet_stand_on_the_footholds() -> None:
    """At each touchdown the landing foot's sole is at that foothold's x (a foot is where the footholds say)."""
    doc = stairs_doc()
    feet, t = doc["feet"], doc["feet"]["t"]
    for f in doc["footholds"][1:]:
        i = min(range(len(t)), key=lambda k: abs(t[k] - f["t"]))
        if abs(t[i] - f["t"]) < 0.006:
            x = feet[f"{f['foot']}_x"][min(i + 1, len(t) - 1)]
            assert x == pytest.approx(f["x"], abs=0.003), f
    assert feet["left_x"][0] == pytest.approx(0.0, abs=0.003) and feet["right_x"][0] == pytest.approx(0.0, abs=0.003)


def _floats(value: Any) -> list[float]:
    if isinstance(value, float):
        return [value]
    if isinstance(value, dict):
        return [x for v in value.values() for x in _floats(v)]
    if isinstance(value, list):
        return [x for v in value for x in _floats(v)]
    return []


def test_result_json_carries_no_float_noise() -> None:
    """Times and positions are rounded to 1 µs / 1 µm: no '2.6390000000000002' in the document."""
    doc = stairs_doc()
    text = json.dumps({k: v for k, v in doc.items() if k != "params"})
    assert not re.search(r"\d\.\d{7,}", text), re.search(r".{20}\d\.\d{7,}", text)
    assert all(round(x, 6) == x for x in _floats(doc["footholds"]) + doc["com"]["t"] + doc["feet"]["left_x"])


def test_rounding_leaves_the_parameters_and_the_outcome_alone() -> None:
    """Rounding changes only the JSON: parameters are given exactly, and the walk is the same as unrounded."""
    from meltran_viz import Terrain, WalkParams, simulate

    result = simulate(Terrain.load(preset_path("flat")), WalkParams(sensor_noise=1e-7, max_time=1.0))
    doc = result.to_json()
    assert doc["params"]["sensor_noise"] == 1e-7
    assert doc["footholds"][-1]["t"] == round(result.log.footholds[-1].t, 6)
    assert len(doc["com"]["t"]) == len(result.log.frames)


def _terrain_file(tmp_path: Path, **changes: object) -> Path:
    doc = {"format": "meltran-terrain/1", "goal": 1.0, "segments": [{"length": 2.0, "height": 0.0}], **changes}
    path = tmp_path / "t.json"
    path.write_text(json.dumps(doc))
    return path


@pytest.mark.parametrize(("start", "goal"), [(0.5, 0.2), (0.5, 0.5)])
def test_a_goal_behind_or_at_the_start_is_refused(
    start: float, goal: float, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The goal must lie ahead of the start: a walk toward a goal behind it is refused (exit 2), not 'reached'."""
    path = _terrain_file(tmp_path, start=start, goal=goal)
    assert main(["walk", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "field 'goal'" in err[0] and "ahead of start" in err[0] and "t.json" in err[0]


def test_the_start_check_names_an_edge_in_good_english(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A terrain ending inside the robot's first view says 'found the end edge' (not 'a end edge')."""
    path = _terrain_file(tmp_path, segments=[{"length": 0.5, "height": 0.0}], goal=0.1)
    assert main(["walk", str(path)]) == 2
    err = capsys.readouterr().err
    assert "found the end edge at x=0.2 m" in err and "a end" not in err


def test_readme_parameter_table_is_in_step_with_walkparams() -> None:
    """README's parameter table is exactly the one made from WalkParams (name, meaning, unit, default, range).

    When it fails: give the new field a '# [unit] meaning' comment in meltran_viz/params.py and a range in
    ALLOWED of meltran_viz/param_docs.py, then run ``python tools/param_table.py --write``.
    """
    import importlib.util

    tool = Path(__file__).resolve().parent.parent / "tools" / "param_table.py"
    spec = importlib.util.spec_from_file_location("param_table", tool)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    from meltran_viz.param_docs import markdown_table

    readme = module.README.read_text(encoding="utf-8")
    assert module.readme_table(readme) == markdown_table(), (
        "README.md's parameter table is out of date: run python tools/param_table.py --write "
        "(a new WalkParams field also needs a '# [unit] meaning' comment and an entry in param_docs.ALLOWED)"
    )
    for name in field_names():
        assert f"| `{name}` |" in readme


def test_the_format_doc_documents_every_result_key() -> None:
    """docs/formats.md names every key of the result document, and its terrain example is a valid terrain."""
    from meltran_viz import Terrain

    doc_text = (Path(__file__).resolve().parent.parent / "docs" / "formats.md").read_text(encoding="utf-8")
    doc = stairs_doc()
    keys = set(doc) | {f"{k}.{c}" for k in ("profile", "com", "feet") for c in doc[k]}
    for key in sorted(keys):
        assert f"`{key.split('.')[-1]}`" in doc_text, f"document the result key '{key}' in docs/formats.md §2"
    example = doc_text.split("```json", 1)[1].split("```", 1)[0]
    assert Terrain.from_dict(json.loads(example)).name == "paper_stairs"


def test_readme_opens_with_exactly_the_two_set_up_commands() -> None:
    """README's first code block is the two set-up commands (start the app; run the whole suite), after the
    preamble that names the Python version and the virtual environment."""
    readme = (Path(__file__).resolve().parent.parent / "README.md").read_text(encoding="utf-8")
    preamble, block = readme.split("```bash\n", 1)
    lines = [ln for ln in block.split("```", 1)[0].splitlines() if ln.strip()]
    assert len(lines) == 2 and "python app.py" in lines[0] and "python -m pytest" in lines[1]
    assert lines[1].startswith("pip install -e '.[test]' && python -m pytest")
    root = Path(__file__).resolve().parent.parent
    needed = re.search(r'requires-python = ">=(\d+\.\d+)"', (root / "pyproject.toml").read_text()).group(1)
    assert f"Python {needed} or newer" in preamble and "python3 -m venv .venv" in preamble


def test_readme_module_table_names_every_module() -> None:
    """README's "How it works" table names every module and subpackage of meltran_viz (a split or a new
    module must say there what it does), and names none that is gone."""
    root = Path(__file__).resolve().parent.parent
    readme = (root / "README.md").read_text(encoding="utf-8")
    section = readme.split("## How it works", 1)[1].split("\n## ", 1)[0]
    table = "\n".join(ln for ln in section.splitlines() if ln.startswith("| "))
    named = set(re.findall(r"`([a-z_]+(?:\.py|/))`", table))
    package = root / "meltran_viz"
    modules = {f.name for f in package.glob("*.py") if f.name != "__init__.py"}
    modules |= {f"{d.name}/" for d in package.iterdir() if (d / "__init__.py").is_file()}
    assert modules - named == set(), f"README's module table does not name {sorted(modules - named)}"
    assert named - modules == set(), f"README's module table names missing modules {sorted(named - modules)}"


def test_a_range_table_in_params_gives_the_allowed_spans(monkeypatch: pytest.MonkeyPatch) -> None:
    """Where params.py has a RANGES table (low, high, low open, high open, unit), the table shows that span
    and adds the limits that depend on other fields."""
    import meltran_viz.params as params_module
    from meltran_viz.param_docs import param_docs as docs

    monkeypatch.setattr(params_module, "RANGES", {"s_max": (0.0, 0.4, True, False, "[m]")}, raising=False)
    rows = {row.name: row for row in docs()}
    assert rows["s_max"].allowed == "(0, 0.4], > s_min"
    assert rows["double_support"].allowed == "true / false"


def test_a_field_without_its_own_comment_takes_the_heading_above(monkeypatch: pytest.MonkeyPatch) -> None:
    """A field whose meaning is in the comment line just above it gets that meaning; one with none gets none."""
    import inspect

    import meltran_viz.param_docs as param_docs_module

    source = (
        "class WalkParams:\n"
        "    # Foothold planner: a built-in's name or MODULE:NAME.\n"
        '    planner: str = "paper"\n'
        "    planner_time_limit: float = 0.5  # [s] wall time one planner call may take\n"
        "    bare: int = 3\n"
    )
    monkeypatch.setattr(inspect, "getsource", lambda obj: source)
    comments = param_docs_module._comments()
    assert comments["planner"] == ("-", "Foothold planner: a built-in's name or MODULE:NAME.")
    assert comments["planner_time_limit"] == ("s", "wall time one planner call may take")
    assert "bare" not in comments
