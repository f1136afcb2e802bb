"""Fuzzed command lines: exit 0 with a result, or exit 2 with one clean line and nothing written."""

from __future__ import annotations

import contextlib
import io
import json
from pathlib import Path

import pytest
from fuzzing import FUZZ, PREFIX, assert_one_line
from hypothesis import given
from hypothesis import strategies as st

from meltran_viz.cli import main
from meltran_viz.errors import ParameterError
from meltran_viz.params import RANGES, WalkParams, field_names
from meltran_viz.resources import preset_path

NAMES = [n for n in field_names() if n != "max_time"]  # the walk's length is bounded by --max-time below
UGLY = ["", " ", "nan", "inf", "-inf", "1e308", "5e-324", "-0", "1" * 500, "0x10", "true", "model", "\x1b[31m", "a\nb"]
VALUE = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(-(10**40), 10**40).map(str),
    st.sampled_from(UGLY),
    st.text(max_size=12),
)
SETTING = st.one_of(
    st.builds(lambda n, v: f"{n}={v}", st.sampled_from(NAMES), VALUE),
    st.builds(lambda n, v: f"{n}={v}", st.text(max_size=10), VALUE),
    st.text(max_size=15),
)
TERRAIN = st.sampled_from(["flat", "paper_stairs", "missing", "dir", "garbage", "empty"])
SEED = st.one_of(st.integers(-5, 10**20).map(str), st.sampled_from(["x", "1.5", "", "-1", "9" * 30]))
MAX_TIME = st.one_of(st.floats(0.05, 0.6).map(repr), st.sampled_from(["0", "-1", "nan", "inf", "1e400", "x"]))


def terrain_arg(tmp: Path, kind: str) -> str:
    if kind in ("flat", "paper_stairs"):
        return str(preset_path(kind))
    if kind == "dir":
        return str(tmp)
    path = tmp / f"{kind}.json"
    if kind == "garbage":
        path.write_bytes(b"\x00\xff{not json")
    elif kind == "empty":
        path.write_text("")
    return str(path)


def run(argv: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(argv)
    return code, out.getvalue(), err.getvalue()


@FUZZ
@given(
    kind=TERRAIN,
    settings=st.lists(SETTING, max_size=4),
    seed=st.none() | SEED,
    max_time=MAX_TIME,
    out_kind=st.sampled_from(["file", "missing-dir", "stdout"]),
    extra=st.lists(st.sampled_from(["--bogus", "-x", "--set", "--seed", "--out"]), max_size=1),
)
def test_fuzzed_command_lines_exit_0_or_2_with_one_line(
    tmp_path_factory: pytest.TempPathFactory,
    kind: str,
    settings: list[str],
    seed: str | None,
    max_time: str,
    out_kind: str,
    extra: list[str],
) -> None:
    """Any --set list, seed, time limit, terrain and output: exit 0 with a result, or exit 2, one line, no file."""
    tmp = tmp_path_factory.mktemp("cli")
    out = {"file": tmp / "r.json", "missing-dir": tmp / "no" / "r.json", "stdout": None}[out_kind]
    argv = ["walk", terrain_arg(tmp, kind), "--max-time", max_time]
    for item in settings:
        argv += ["--set", item]
    argv += [] if seed is None else [f"--seed={seed}"]
    argv += [] if out is None else ["--out", str(out)]
    argv += extra
    before = sorted(tmp.rglob("*"))
    code, stdout, stderr = run(argv)
    assert code in (0, 2), (argv, stderr)
    assert "Traceback" not in stderr
    lines = stderr.splitlines()
    assert len(lines) == 1, (argv, stderr)
    assert_one_line(lines[0])
    if code == 2:
        assert lines[0].startswith(PREFIX) and stdout == ""
        assert sorted(tmp.rglob("*")) == before  # nothing written
    else:
        document = json.loads(stdout) if out is None else json.loads(out.read_text())
        assert document["format"] == "meltran-walk/1"


@pytest.mark.parametrize(
    ("setting", "name"),
    [
        ("pitch_period=0", "pitch_period"),
        ("sensor_noise=1e308", "sensor_noise"),
        ("x_turn=5e-324", "x_turn"),
        ("s_max=1e308", "s_max"),
        ("y_c=1e308", "y_c"),
        ("k_p=1e300", "k_p"),
        ("push_impulse=1e10", "push_impulse"),
        ("max_stepping_cycles=99999999999999999999", "max_stepping_cycles"),
        ("s_m\x1b[31max=1", "s_m\\x1b[31max"),
        ("s_max=" + "1" * 10**5, "s_max"),
    ],
)
def test_issue_12s_argument_crashes_name_the_parameter(setting: str, name: str) -> None:
    """Each --set of issue 12 that crashed mid-walk or named the wrong field: exit 2, naming that parameter."""
    code, stdout, stderr = run(["walk", str(preset_path("flat")), "--set", "pitch_error=0.017", "--set", setting])
    assert code == 2 and stdout == ""
    line = stderr.strip()
    assert_one_line(line)
    assert f"parameter '{name}'" in line, line
    assert len(line) < 300


@pytest.mark.parametrize("name", list(RANGES))
def test_every_range_is_enforced_by_name(name: str) -> None:
    """Just outside each parameter's range (and at 1e308): refused, naming that parameter and no other."""
    lo, hi, _, _, _ = RANGES[name]
    for value in (hi * 2 + 1, lo - 1, 1e308, -1e308):
        if isinstance(WalkParams().__getattribute__(name), int) and not isinstance(value, int):
            value = int(min(max(value, -1e18), 1e18))
        with pytest.raises(ParameterError) as err:
            WalkParams().replace(**{name: value})
        assert err.value.name == name, (name, value, str(err.value))
        assert_one_line(str(err.value))
