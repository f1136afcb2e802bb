"""``meltran-viz figures`` (issue 11): the paper's Figs 6, 11, 12 and x/x_ref from a result JSON."""

from __future__ import annotations

import functools
import json
import sys
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import pytest

from meltran_viz import Terrain, WalkParams, simulate
from meltran_viz.cli import main
from meltran_viz.figures import STICK_PERIOD, FigureError, draw_fig6, draw_fig11, draw_fig12, load_result
from meltran_viz.resources import preset_path

pytest.importorskip("matplotlib")
from matplotlib.figure import Figure  # noqa: E402


@functools.cache
def stairs_doc() -> dict[str, Any]:
    return simulate(Terrain.load(preset_path("paper_stairs"))).to_json()


@pytest.fixture
def result_file(tmp_path: Path) -> Path:
    path = tmp_path / "r.json"
    path.write_text(json.dumps(stairs_doc()))
    return path


def test_figures_are_written_as_png_and_svg(result_file: Path, tmp_path: Path) -> None:
    """Four figures, each a real PNG and a well-formed SVG, into a folder made for them; exit 0."""
    out = tmp_path / "figs" / "new"
    assert main(["figures", str(result_file), "--out", str(out)]) == 0
    names = {"fig06_landing_area_map", "fig11_stick_picture", "fig12_feet_from_hip", "x_ref"}
    assert {p.name for p in out.iterdir()} == {f"{n}.{e}" for n in names for e in ("png", "svg")}
    for name in names:
        assert (out / f"{name}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert ET.parse(out / f"{name}.svg").getroot().tag.endswith("svg")


def test_fig6_draws_m_with_one_segment_per_interval_and_the_detected_steps() -> None:
    """Fig 6: one thick segment per interval of M (ends at the interval's ends) and every detected step."""
    doc = stairs_doc()
    fig = Figure()
    draw_fig6(fig, doc)
    top = fig.axes[0]
    segments = [ln for ln in top.lines if ln.get_linewidth() > 3]
    assert [tuple(ln.get_xdata()) for ln in segments] == [tuple(i) for i in doc["landing_area_map"]]
    steps = next(ln for ln in top.lines if ln.get_label() == "step detected (eq 11)")
    assert len(steps.get_xdata()) == sum(doc["profile"]["step"]) > 0


def test_fig11_draws_a_stick_figure_every_tenth_of_a_second() -> None:
    """Fig 11: two legs (hip to each sole) every STICK_PERIOD, and one marker per foothold."""
    doc = stairs_doc()
    fig = Figure()
    draw_fig11(fig, doc)
    ax = fig.axes[0]
    legs = [ln for ln in ax.lines if len(ln.get_xdata()) == 2 and ln.get_linestyle() == "-"]
    expected = int(doc["com"]["t"][-1] / STICK_PERIOD + 1e-6) + 1
    assert abs(len(legs) / 2 - expected) <= 1
    first = legs[0]
    assert tuple(first.get_xdata()) == (doc["com"]["x"][0], doc["feet"]["left_x"][0])
    markers = [ln for ln in ax.lines if ln.get_marker() == "^"]
    assert len(markers) == len(doc["footholds"])


def test_fig12_plots_each_foot_minus_the_hip() -> None:
    """Fig 12: the curves are left_x - x and right_x - x of the result, against t."""
    doc = stairs_doc()
    fig = Figure()
    draw_fig12(fig, doc)
    curves = {ln.get_label(): ln for ln in fig.axes[0].lines}
    left = curves["left foot − hip"].get_ydata()
    i = len(left) // 2
    assert left[i] == pytest.approx(doc["feet"]["left_x"][i] - doc["com"]["x"][i])
    assert max(abs(v) for v in left) < 0.15  # a foot stays within a step of the hip


@pytest.mark.parametrize(
    ("content", "words"),
    [
        (None, "cannot read"),
        ("{not json", "not a JSON result"),
        ('{"format": "meltran-terrain/1"}', "not a meltran-walk/1 result"),
        ("drop-feet", "'feet' lacks"),
        ("nan-x", "finite numbers"),
    ],
)
def test_a_bad_result_file_exits_2_with_one_line(
    content: str | None, words: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A missing, malformed, foreign or older result file: exit 2, one line naming the file, nothing drawn."""
    path = tmp_path / "bad.json"
    if content == "drop-feet":
        content = json.dumps({k: v for k, v in stairs_doc().items() if k != "feet"})
    elif content == "nan-x":
        doc = json.loads(json.dumps(stairs_doc()))
        doc["com"]["x"][3] = float("nan")
        content = json.dumps(doc)
    if content is not None:
        path.write_text(content)
    out = tmp_path / "figs"
    assert main(["figures", str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and words in err[0] and "bad.json" in err[0] and "Traceback" not in err[0]
    assert not out.exists()


def test_out_that_is_a_file_is_refused(result_file: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """--out naming an existing file: exit 2 with one line."""
    assert main(["figures", str(result_file), "--out", str(result_file)]) == 2
    assert "is a file" in capsys.readouterr().err


def test_missing_matplotlib_is_one_line(
    result_file: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Without matplotlib the command says how to install it (exit 2), not an ImportError traceback."""
    monkeypatch.setitem(sys.modules, "matplotlib.figure", None)
    assert main(["figures", str(result_file), "--out", str(tmp_path / "f")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "pip install 'meltran_viz[figures]'" in err[0]
    with pytest.raises(FigureError):
        from meltran_viz.figures import draw_figures

        draw_figures(load_result(result_file), tmp_path / "g")


def test_fig11_marks_where_a_walk_fell() -> None:
    """A walk that fell gets a red cross at the foremost sole where it ended; one that did not gets none."""
    fell = simulate(Terrain.load(preset_path("paper_stairs")), WalkParams(d=0.01)).to_json()
    assert fell["outcome"] == "fell"
    marks = {}
    for name, doc in (("fell", fell), ("goal", stairs_doc())):
        fig = Figure()
        draw_fig11(fig, doc)
        marks[name] = [ln for ln in fig.axes[0].lines if ln.get_label() == "fell here"]
    assert marks["goal"] == [] and len(marks["fell"]) == 1
    x_end = max(fell["feet"]["left_x"][-1], fell["feet"]["right_x"][-1])
    assert tuple(marks["fell"][0].get_xdata()) == (x_end,)


def test_fig11_foothold_numbers_never_overlap() -> None:
    """Fig 11 on paper_stairs: foothold numbers in one row are at least LABEL_GAP apart in x (7 and 9, 1.5 cm
    apart, used to merge into "79"), and every label keeps its foothold's x."""
    from meltran_viz.figures import LABEL_GAP

    doc = stairs_doc()
    fig = Figure()
    draw_fig11(fig, doc)
    labels = [(a.xy[0], a.xyann[1], a.get_text()) for a in fig.axes[0].texts]
    assert sorted(text for _, _, text in labels) == sorted(str(f["index"]) for f in doc["footholds"])
    for i, (x, row, text) in enumerate(labels):
        for x2, row2, text2 in labels[i + 1 :]:
            assert row != row2 or abs(x - x2) >= LABEL_GAP, (text, text2)


@pytest.mark.parametrize("preset", ["stepping", "paper_stairs"])
def test_fig11_png_keeps_its_title(preset: str, tmp_path: Path) -> None:
    """The saved Fig 11 has a white margin above its title (the title was cut by the top edge on `stepping`)
    and dark title pixels just below it."""
    import numpy as np
    from matplotlib.image import imread

    from meltran_viz.figures import draw_figures

    doc = simulate(Terrain.load(preset_path(preset))).to_json()
    draw_figures(doc, tmp_path)
    image = np.asarray(imread(tmp_path / "fig11_stick_picture.png"))[..., :3].min(axis=2)  # (H, W) in [0, 1]
    assert (image[:3] > 0.94).all()
    assert (image[3:40] < 0.4).any()
