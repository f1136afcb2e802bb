"""Fuzzed terrain files: every one is walked or refused with one clean line naming a field; never a crash."""

from __future__ import annotations

import json
import os
import stat
from pathlib import Path

import pytest
from fuzzing import FUZZ, assert_one_line
from hypothesis import given
from hypothesis import strategies as st

from meltran_viz.cli import main
from meltran_viz.errors import ParameterError, TerrainError
from meltran_viz.files import MAX_FILE_BYTES
from meltran_viz.params import WalkParams
from meltran_viz.terrain import FORMAT, MAX_SEGMENTS, Terrain
from meltran_viz.walk import check_terrain, simulate

SHORT = WalkParams(max_time=0.5)  # [s] accepted terrains are walked briefly

NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-(10**30), max_value=10**30),
    st.sampled_from([0, -0.0, 1e-300, 5e-324, 1e59, 10**400, -(10**400), 0.3, 1.0, 2.0, 0.18, 0.019]),
)
TEXT = st.text(alphabet=st.characters(codec="utf-8"), max_size=30) | st.sampled_from(
    ["a\nb", "\x1b[31mred", "x" * 5000, "\u2028", ""]
)
JUNK = st.one_of(st.none(), st.booleans(), NUMBERS, TEXT, st.lists(st.integers(), max_size=3), st.just({}))
HEIGHT = st.one_of(st.none(), NUMBERS, st.sampled_from([0.0, 0.02, -0.02, 0.038]), JUNK)
SEGMENT = st.one_of(
    st.fixed_dictionaries({"length": NUMBERS | st.sampled_from([0.2, 0.5, 1.0]), "height": HEIGHT}),
    st.dictionaries(TEXT | st.sampled_from(["length", "height"]), JUNK, max_size=3),
    JUNK,
)
DOCUMENT = st.fixed_dictionaries(
    {"format": st.just(FORMAT) | TEXT, "goal": NUMBERS | JUNK, "segments": st.lists(SEGMENT, max_size=6) | JUNK},
    optional={"x0": NUMBERS | JUNK, "start": NUMBERS | JUNK, "name": TEXT | JUNK, "description": TEXT | JUNK},
).flatmap(lambda doc: st.dictionaries(TEXT, JUNK, max_size=2).map(lambda extra: {**doc, **extra}))
PLAUSIBLE = st.builds(
    lambda segments, goal, name: {"format": FORMAT, "goal": goal, "segments": segments, "name": name},
    st.lists(
        st.builds(lambda lo, h: {"length": lo, "height": h}, st.floats(0.05, 1.0), HEIGHT), min_size=1, max_size=6
    ).map(lambda s: [{"length": 0.9, "height": 0.0}, *s]),
    st.floats(0.1, 2.0) | NUMBERS,
    TEXT,
)


def raw_text(doc: object) -> bytes:
    return json.dumps(doc, allow_nan=True).encode("utf-8", "surrogatepass")


MUTATIONS = st.sampled_from(["none", "bom", "latin1", "truncate", "dup", "nest", "nan-token"])


def mutate(data: bytes, how: str) -> bytes:
    """Spoil the bytes of a document the ways a hand-edited or hostile file would be."""
    if how == "bom":
        return b"\xef\xbb\xbf" + data
    if how == "latin1":
        return data.replace(b"a", b"\xe9", 1)
    if how == "truncate":
        return data[: len(data) // 2]
    if how == "dup":
        return data.replace(b'"goal":', b'"goal": 1, "goal":', 1)
    if how == "nest":
        return data.replace(b'"segments": [', b'"segments": [' + b"[" * 990 + b"]" * 990 + b",", 1)
    if how == "nan-token":
        return data.replace(b'"goal": ', b'"goal": NaN, "x": ', 1)
    return data


def check_file(path: Path) -> str:
    """Load and walk ``path``; 'walked' or 'refused', asserting the refusal's shape."""
    try:
        terrain = Terrain.load(path)
        check_terrain(terrain, SHORT)
    except TerrainError as err:
        assert_one_line(str(err))
        assert "field '" in str(err) and err.field, str(err)
        return "refused"
    except ParameterError as err:
        assert_one_line(str(err))
        return "refused"
    result = simulate(terrain, SHORT)
    assert result.outcome in ("goal", "stopped", "fell", "timeout")
    return "walked"


@FUZZ
@given(doc=DOCUMENT | PLAUSIBLE, how=MUTATIONS)
def test_fuzzed_terrain_files_are_walked_or_refused_in_one_line(
    tmp_path_factory: pytest.TempPathFactory, doc: object, how: str
) -> None:
    """Any document (wrong types, NaN/Inf, huge ints, BOM, duplicates, deep nesting): walked, or one-line refusal."""
    path = tmp_path_factory.mktemp("fuzz") / "t.json"
    path.write_bytes(mutate(raw_text(doc), how))
    before = sorted(path.parent.iterdir())
    assert check_file(path) in ("walked", "refused")
    assert sorted(path.parent.iterdir()) == before  # nothing written beside it


@pytest.mark.parametrize("kind", ["fifo", "dir", "dev-zero", "symlink-dev-zero", "symlink-fifo", "big", "socket-less"])
def test_special_files_are_refused_without_blocking(tmp_path: Path, kind: str) -> None:
    """FIFOs, directories, devices (also behind symlinks) and files over the size cap: refused, nothing blocks."""
    path = tmp_path / "t.json"
    if kind in ("fifo", "symlink-fifo"):
        fifo = tmp_path / "pipe"
        os.mkfifo(fifo)
        if kind == "fifo":
            path = fifo
        else:
            path.symlink_to(fifo)
    elif kind == "dir":
        path.mkdir()
    elif kind == "dev-zero":
        path = Path("/dev/zero")
    elif kind == "symlink-dev-zero":
        path.symlink_to("/dev/zero")
    elif kind == "big":
        doc = {"format": FORMAT, "goal": 1.0, "segments": [{"length": 1.0, "height": 0.0}]}
        path.write_text(json.dumps(doc) + " " * MAX_FILE_BYTES)
    else:
        path.symlink_to(tmp_path / "nowhere")
    with pytest.raises(TerrainError) as err:
        Terrain.load(path)
    assert_one_line(str(err.value))
    assert err.value.field == "<file>"
    if kind.endswith("fifo"):
        assert stat.S_ISFIFO(os.stat(path).st_mode)


@pytest.mark.parametrize(
    ("doc", "field"),
    [
        ({"goal": int("1" + "0" * 400)}, "goal"),
        ({"x0": 1e59}, "x0"),
        ({"segments": [{"length": 1.0, "height": 10**400}]}, "segments[0].height"),
        ({"segments": [{"length": 1e-300, "height": 0.0}]}, "segments[0].length"),
        ({"segments": [{"length": 0.01, "height": 0.0}] * (MAX_SEGMENTS + 1)}, "segments"),
        ({"name": "two\nlines"}, "name"),
        ({"name": "\x1b[2J"}, "name"),
        ({"description": "x" * 10**5}, "description"),
        ({"segments": [[[[[[1]]]]]]}, "segments[0]"),
    ],
)
def test_the_crash_classes_of_issue_12_are_refused_by_field(tmp_path: Path, doc: dict, field: str) -> None:
    """Huge ints, huge/tiny numbers, 1000+ segments, control characters, deep values: refused naming the field."""
    base = {"format": FORMAT, "goal": 1.0, "segments": [{"length": 2.0, "height": 0.0}]}
    path = tmp_path / "t.json"
    path.write_text(json.dumps({**base, **doc}))
    with pytest.raises(TerrainError) as err:
        Terrain.load(path)
    assert err.value.field == field
    assert_one_line(str(err.value))
    assert len(str(err.value)) < 300


def test_a_huge_integer_through_the_cli_is_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`"goal": 1` with 400 zeros: exit 2 and one line (was OverflowError)."""
    path = tmp_path / "t.json"
    path.write_text(
        '{"format": "meltran-terrain/1", "goal": 1' + "0" * 400 + ', "segments": [{"length": 2, "height": 0}]}'
    )
    assert main(["walk", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "goal" in err and "Traceback" not in err
