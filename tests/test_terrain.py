"""HC terrain: validation of terrain files, atomic save, geometry, random terrains and the presets."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from meltran_viz.errors import ParameterError, TerrainError
from meltran_viz.resources import preset_path, terrains_dir
from meltran_viz.terrain import FORMAT, Edge, Segment, Terrain, load_terrain_file

D, REACH = 0.04, 0.30  # [m] half foot length and sensor look-ahead used for the presets
PRESETS = ("flat", "paper_stairs", "ditch_cross", "ditch_stop", "stepping")


def hand_made() -> Terrain:
    """Boundaries at -0.3, 0.2, 0.4, 0.5, 0.8, 1.0: floor, raised tread, ditch, floor, ditch."""
    segments = (
        Segment(0.5, 0.0),
        Segment(0.2, 0.02),
        Segment(0.1, None),
        Segment(0.3, 0.0),
        Segment(0.2, None),
    )
    return Terrain(segments, goal=0.7, name="hand", description="made by hand")


def document(**changes: object) -> dict:
    doc = {
        "format": FORMAT,
        "name": "t",
        "x0": -0.30,
        "start": 0.0,
        "goal": 0.60,
        "segments": [
            {"length": 0.70, "height": 0.0},
            {"length": 0.05, "height": None},
            {"length": 0.5, "height": 0.0},
        ],
    }
    doc.update(changes)
    return doc


def segment_doc(i: int, **changes: object) -> list:
    segments = [dict(s) for s in document()["segments"]]
    segments[i].update(changes)
    return segments


# -- files ---------------------------------------------------------------------------------------------


def test_save_load_round_trip(tmp_path: Path) -> None:
    """A saved terrain loads back equal, with "format" as the first key and the file's fields."""
    terrain = hand_made()
    path = tmp_path / "hand.json"
    terrain.save(path)
    assert Terrain.load(path) == terrain == load_terrain_file(path)
    data = json.loads(path.read_text())
    assert next(iter(data)) == "format" and data == terrain.to_dict()
    assert Terrain.from_dict(terrain.to_dict()) == terrain


def test_save_refuses_to_overwrite(tmp_path: Path) -> None:
    """Saving onto an existing file is refused (field "<file>") unless overwrite=True."""
    path = tmp_path / "t.json"
    path.write_text("keep me")
    with pytest.raises(TerrainError) as info:
        hand_made().save(path)
    assert info.value.field == "<file>" and info.value.source == str(path)
    assert path.read_text() == "keep me"
    hand_made().save(path, overwrite=True)
    assert Terrain.load(path) == hand_made()


@pytest.mark.parametrize("target", ["fsync", "replace", "dumps"])
def test_failed_save_leaves_old_file_and_no_temp(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, target: str) -> None:
    """A save failing mid-write (fsync, rename, serialising) keeps the old file and leaves no temp file."""
    path = tmp_path / "t.json"
    Terrain.from_dict(document()).save(path)
    before = path.read_text()

    def fail(*args: object, **kwargs: object) -> None:
        raise OSError(5, "simulated I/O error") if target != "dumps" else RuntimeError("simulated")

    if target == "dumps":
        monkeypatch.setattr(json, "dumps", fail)
    else:
        monkeypatch.setattr(os, target, fail)
    with pytest.raises(TerrainError if target != "dumps" else RuntimeError) as info:
        hand_made().save(path, overwrite=True)
    monkeypatch.undo()
    if target != "dumps":
        assert "simulated I/O error" in str(info.value)
    assert path.read_text() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["t.json"]


def test_save_into_missing_folder_is_a_terrain_error(tmp_path: Path) -> None:
    """Saving where no folder exists raises TerrainError naming the file, and creates nothing."""
    path = tmp_path / "no" / "t.json"
    with pytest.raises(TerrainError) as info:
        hand_made().save(path)
    assert info.value.field == "<file>" and str(path) in str(info.value)
    assert list(tmp_path.iterdir()) == []


BAD_DOCUMENTS = [
    ([1, 2], "<top>", "JSON object"),
    ({k: v for k, v in document().items() if k != "format"}, "format", "required"),
    (document(format="meltran-terrain/2"), "format", FORMAT),
    (document(colour="red"), "colour", "allowed keys: format, name"),
    (document(segments=segment_doc(1, heigth=1.0)), "segments[1].heigth", "allowed keys: length, height"),
    (document(segments=segment_doc(0, length=True)), "segments[0].length", "number"),
    (document(segments=segment_doc(0, length="0.7")), "segments[0].length", "number"),
    (document(segments=segment_doc(2, length=0)), "segments[2].length", "> 0"),
    (document(segments=segment_doc(2, length=-0.1)), "segments[2].length", "> 0"),
    (document(segments=segment_doc(0, height="low")), "segments[0].height", "null"),
    (document(segments=segment_doc(0, height=False)), "segments[0].height", "number"),
    (document(segments=[{"height": 0.0}]), "segments[0].length", "required"),
    (document(segments=[{"length": 1.0}]), "segments[0].height", "required"),
    (document(segments=[]), "segments", "non-empty"),
    (document(segments={"length": 1.0}), "segments", "list"),
    (document(segments=[[1.0, 0.0]]), "segments[0]", "object"),
    ({k: v for k, v in document().items() if k != "goal"}, "goal", "required"),
    ({k: v for k, v in document().items() if k != "segments"}, "segments", "required"),
    (document(goal="far"), "goal", "number"),
    (document(goal=1.5), "goal", "within the terrain"),
    (document(goal=-0.5), "goal", "within the terrain"),
    (document(start=-0.4), "start", "within the terrain"),
    (document(start=0.42), "start", "over a ditch"),
    (document(x0=None), "x0", "number"),
    (document(name=3), "name", "string"),
    (document(description=["a"]), "description", "string"),
]


@pytest.mark.parametrize(("doc", "field", "expected"), BAD_DOCUMENTS)
def test_bad_file_names_the_field(tmp_path: Path, doc: object, field: str, expected: str) -> None:
    """Each malformed terrain file gives a TerrainError naming the file, the field and what was expected."""
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(TerrainError) as info:
        Terrain.load(path)
    assert (info.value.source, info.value.field) == (str(path), field)
    assert expected in info.value.expected
    assert str(path) in str(info.value) and f"'{field}'" in str(info.value)


@pytest.mark.parametrize(
    ("text", "field"),
    [
        ('{"format": "meltran-terrain/1", "goal": NaN, "segments": [{"length": 1, "height": 0}]}', "goal"),
        ('{"format": "meltran-terrain/1", "goal": 0, "segments": [{"length": Infinity, "height": 0}]}',
         "segments[0].length"),
        ('{"format": "meltran-terrain/1", "goal": 0, "segments": [{"length": 1, "height": -1e400}]}',
         "segments[0].height"),
    ],
)  # fmt: skip
def test_non_finite_numbers_are_refused(tmp_path: Path, text: str, field: str) -> None:
    """NaN, Infinity and overflowing numbers (which json accepts) are refused as not finite."""
    path = tmp_path / "bad.json"
    path.write_text(text)
    with pytest.raises(TerrainError) as info:
        Terrain.load(path)
    assert info.value.field == field and "finite" in info.value.expected


def test_malformed_json_names_line_and_column(tmp_path: Path) -> None:
    """Broken JSON gives field "<json>" with the line and column of the fault."""
    path = tmp_path / "bad.json"
    path.write_text('{\n  "format": "meltran-terrain/1",\n  "goal": 1,,\n}')
    with pytest.raises(TerrainError) as info:
        Terrain.load(path)
    assert info.value.field == "<json>"
    assert info.value.expected.startswith("valid JSON: ") and "at line 3 column 13" in info.value.expected


def test_unreadable_files(tmp_path: Path) -> None:
    """A missing file and a non-UTF-8 file are TerrainErrors with field "<file>"."""
    for path, content in ((tmp_path / "missing.json", None), (tmp_path / "latin1.json", b"\xff\xfe{")):
        if content is not None:
            path.write_bytes(content)
        with pytest.raises(TerrainError) as info:
            Terrain.load(path)
        assert info.value.field == "<file>" and info.value.source == str(path)


def test_direct_construction_is_validated() -> None:
    """Segments and terrains built in Python are checked like files (source "<terrain>")."""
    with pytest.raises(TerrainError, match="'length'"):
        Segment(0.0, 0.0)
    with pytest.raises(TerrainError, match="'height'"):
        Segment(0.1, float("nan"))
    with pytest.raises(TerrainError, match="'segments'"):
        Terrain((), goal=0.0)
    with pytest.raises(TerrainError, match=r"'segments\[0\]'"):
        Terrain(((1.0, 0.0),), goal=0.0)  # type: ignore[arg-type]
    with pytest.raises(TerrainError, match="'goal'"):
        hand_made().with_segments([Segment(0.5, 0.0)])


# -- geometry ------------------------------------------------------------------------------------------


def test_tread_bounds_and_x_end() -> None:
    """tread_bounds lists every segment's extent and height; x_end is the last boundary."""
    t = hand_made()
    assert t.x_end == pytest.approx(1.0)
    bounds = t.tread_bounds()
    assert [b[2] for b in bounds] == [0.0, 0.02, None, 0.0, None]
    assert [b[0] for b in bounds] == pytest.approx([-0.3, 0.2, 0.4, 0.5, 0.8])
    assert [b[1] for b in bounds] == pytest.approx([0.2, 0.4, 0.5, 0.8, 1.0])


def test_height_at() -> None:
    """Heights inside segments; None over ditches and off the terrain; the higher side on a boundary."""
    t = hand_made()
    assert [t.height_at(x) for x in (-0.3, 0.0, 0.3, 0.45, 0.6, 0.9)] == [0.0, 0.0, 0.02, None, 0.0, None]
    assert t.height_at(0.2) == 0.02  # floor | raised tread
    assert t.height_at(0.4) == 0.02  # raised tread | ditch
    assert t.height_at(0.5) == 0.0  # ditch | floor
    assert t.height_at(1.0) is None  # ditch | nothing
    assert t.height_at(-0.31) is None and t.height_at(1.01) is None and t.height_at(float("nan")) is None


def test_edges() -> None:
    """Edges: the start at x0, steps, both sides of each ditch; none where neither side has ground."""
    assert hand_made().edges() == [
        Edge(-0.3, "start", None, 0.0),
        Edge(0.2, "step", 0.0, 0.02),
        Edge(0.4, "ditch", 0.02, None),
        Edge(0.5, "ditch", None, 0.0),
        Edge(0.8, "ditch", 0.0, None),
    ]
    flat = Terrain((Segment(1.0, 0.0), Segment(1.0, 0.0)), goal=1.0)
    assert [(e.x, e.kind) for e in flat.edges()] == [(-0.3, "start"), (1.7, "end")]


def test_check_start() -> None:
    """check_start passes when [start-d, start+reach] lies on one tread and names the edge otherwise."""
    t = hand_made()
    t.check_start(0.04, 0.20)  # the step at 0.2 is the end of the range: allowed
    with pytest.raises(TerrainError) as info:
        t.check_start(0.04, 0.30, source="hand.json")
    assert (info.value.source, info.value.field) == ("hand.json", "start")
    assert "start-d=-0.04" in info.value.expected and "start+reach=0.3" in info.value.expected
    assert "step edge at x=0.2" in info.value.expected
    with pytest.raises(TerrainError, match="start edge at x=-0.3"):
        t.check_start(0.31, 0.1)
    on_tread = Terrain(t.segments, goal=0.7, start=0.6)
    with pytest.raises(TerrainError, match="ditch edge at x=0.5"):
        on_tread.check_start(0.15, 0.10)
    with pytest.raises(ParameterError):
        t.check_start(-0.04, 0.1)


def test_with_segments_keeps_the_rest() -> None:
    """with_segments swaps the segments and keeps start, goal, x0 and the texts."""
    t = hand_made().with_segments([Segment(2.0, 0.01)])
    assert t.segments == (Segment(2.0, 0.01),)
    assert (t.goal, t.start, t.x0, t.name, t.description) == (0.7, 0.0, -0.3, "hand", "made by hand")


# -- random terrains -----------------------------------------------------------------------------------


def test_random_is_deterministic_per_seed() -> None:
    """The same seed gives the same terrain; different seeds give different ones."""
    assert Terrain.random(7) == Terrain.random(7)
    assert Terrain.random(7) != Terrain.random(8)


@settings(max_examples=60, deadline=None)
@given(
    seed=st.integers(min_value=0, max_value=2**32),
    ditch_probability=st.sampled_from([0.0, 0.15, 0.5, 1.0]),
    length=st.floats(min_value=1.5, max_value=6.0),
)
def test_random_terrain_respects_its_ranges(seed: int, ditch_probability: float, length: float) -> None:
    """Random terrains are valid, pass check_start, and keep treads, steps, ditches and heights in range."""
    tread, step, ditch = (0.10, 0.40), (0.005, 0.04), (0.02, 0.07)
    t = Terrain.random(seed, length=length, ditch_probability=ditch_probability)
    assert Terrain.from_dict(t.to_dict()) == t
    t.check_start(D, REACH)
    first, *middle, last = t.segments
    assert (first.height, first.length) == (0.0, pytest.approx(0.80))
    assert last.height is not None and last.length == pytest.approx(0.60)
    assert t.goal == pytest.approx(t.x_end - 0.30)
    assert t.x_end - t.x0 >= length - 1e-9
    for s in middle:
        lo, hi = tread if s.height is not None else ditch
        assert lo <= s.length <= hi
    for a, b in zip(t.segments, t.segments[1:], strict=False):
        assert not (a.is_ditch and b.is_ditch)
    heights = [s.height for s in t.segments if s.height is not None]
    for za, zb in zip(heights, heights[1:], strict=False):
        assert step[0] - 1e-12 <= abs(zb - za) <= step[1] + 1e-12
        assert abs(zb) <= 0.2 + 1e-12
    if ditch_probability == 0.0:
        assert not any(s.is_ditch for s in t.segments)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"tread": (0.4, 0.1)},
        {"tread": (0.0, 0.1)},
        {"step": (-0.01, 0.02)},
        {"step": (0.01, 0.5)},
        {"ditch_width": (0.05, 0.02)},
        {"ditch_probability": 1.5},
        {"start_flat": 0.0},
        {"length": 1.0},
        {"length": float("nan")},
    ],
)
def test_random_refuses_impossible_ranges(kwargs: dict) -> None:
    """Reversed, non-positive or impossible ranges raise ParameterError naming the argument."""
    with pytest.raises(ParameterError) as info:
        Terrain.random(0, **kwargs)
    assert info.value.name == next(iter(kwargs))


# -- presets -------------------------------------------------------------------------------------------


@pytest.mark.parametrize("path", sorted(terrains_dir().glob("*.json")), ids=lambda p: p.stem)
def test_preset_loads_and_passes_check_start(path: Path) -> None:
    """Each preset loads, is named after its file, is written in canonical form and passes check_start."""
    t = Terrain.load(path)
    assert t.name == path.stem and t.description
    assert t.to_dict() == json.loads(path.read_text())
    t.check_start(D, REACH, source=str(path))
    last_tread = max((b for b in t.tread_bounds() if b[2] is not None), key=lambda b: b[0])
    assert t.goal >= last_tread[0] + 0.30 and t.goal <= last_tread[1] - 0.30


def test_required_presets_exist() -> None:
    """The presets DESIGN.md asks for are all there."""
    assert all(preset_path(name).is_file() for name in PRESETS)


def test_preset_shapes() -> None:
    """The stairs have the paper's steps; one ditch can be strided over (<= s_max - 2d), the other cannot."""
    stairs = Terrain.load(preset_path("paper_stairs"))
    assert [s.height for s in stairs.segments] == [0.0, 0.019, 0.038, 0.0]
    s_max = 0.16  # [m] Table 2
    for name, crossable in (("ditch_cross", True), ("ditch_stop", False)):
        ditches = [s.length for s in Terrain.load(preset_path(name)).segments if s.is_ditch]
        assert len(ditches) == 1 and (ditches[0] <= s_max - 2 * D) == crossable


@pytest.mark.parametrize(
    ("segments", "field"),
    [
        ('[{"length": 2, "height": 0, "height": 1}]', "segments[0].height"),
        ('[{"length": 2, "height": 0}, {"length": 1, "length": 1, "height": 0}]', "segments[1].length"),
        ('[{"length": 2, "height": 0, "": 1, "": 2}]', 'segments[0].""'),
    ],
)
def test_a_key_given_twice_is_refused_naming_its_full_field(tmp_path: Path, segments: str, field: str) -> None:
    """A key repeated inside a segment is named with its segment (`segments[1].length`), not as a bare key."""
    path = tmp_path / "twice.json"
    path.write_text(f'{{"format": "{FORMAT}", "goal": 1.0, "segments": {segments}}}', encoding="utf-8")
    with pytest.raises(TerrainError) as info:
        Terrain.load(path)
    assert info.value.field == field and "twice" in str(info.value)


def test_a_file_of_90000_keys_is_refused_at_once(tmp_path: Path) -> None:
    """90,000 distinct keys in 1 MB are refused by name (the unknown first key), in linear time: the duplicate
    check compared every key with every other (4e9 comparisons; the CLI hung)."""
    path = tmp_path / "keys.json"
    path.write_text("{" + ",".join(f'"k{i}":0' for i in range(90_000)) + "}", encoding="utf-8")
    with pytest.raises(TerrainError) as info:
        Terrain.load(path)
    assert info.value.field == "k0" and "no such key" in str(info.value)


def test_a_utf8_byte_order_mark_is_read_as_utf8(tmp_path: Path) -> None:
    """A file saved with a UTF-8 BOM (Windows editors) loads as the same terrain as without it (RFC 8259 §8.1
    lets a parser ignore it); it was refused with Python's "decode using utf-8-sig"."""
    plain = preset_path("paper_stairs").read_bytes()
    path = tmp_path / "bom.json"
    path.write_bytes(b"\xef\xbb\xbf" + plain)
    assert Terrain.load(path) == Terrain.load(preset_path("paper_stairs"))
