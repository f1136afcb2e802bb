"""Where the robot description and the terrain presets are, in a checkout or installed.

In a checkout they are the top-level ``static/`` and ``terrains/`` folders; an
installed wheel carries copies under ``meltran_viz/data/`` (``setup.py`` puts
them there at build time). ``resource_dir`` is the one place that decides.
"""

from __future__ import annotations

from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent
_CHECKOUT = _PACKAGE.parent

# kind -> (folder in a checkout, folder in an installed package)
_KINDS = {
    "terrains": (_CHECKOUT / "terrains", _PACKAGE / "data" / "terrains"),
    "meltran2": (_CHECKOUT / "static" / "meltran2", _PACKAGE / "data" / "meltran2"),
}


def resource_dir(kind: str) -> Path:
    """The folder holding resources of ``kind`` ("terrains" or "meltran2")."""
    checkout, installed = _KINDS[kind]
    if (_CHECKOUT / "pyproject.toml").is_file() and checkout.is_dir():
        return checkout
    return installed


def urdf_path() -> Path:
    """The URDF of Meltran II."""
    return resource_dir("meltran2") / "meltran2.urdf"


def terrains_dir() -> Path:
    """The folder of terrain presets (``terrains/`` in a checkout)."""
    return resource_dir("terrains")


def preset_path(name: str) -> Path:
    """The preset terrain file called ``name`` (with or without ``.json``)."""
    stem = name[:-5] if name.endswith(".json") else name
    return terrains_dir() / f"{stem}.json"


def preset_names() -> list[str]:
    """The names of the terrain presets, sorted."""
    return sorted(p.stem for p in terrains_dir().glob("*.json"))


def find_terrain(text: str | Path) -> Path:
    """The terrain file that ``text`` names: an existing path, else a preset's name (``paper_stairs``).

    A bare name (no folder) that is not a file here is looked up among the presets,
    with or without ``.json``, so ``meltran-viz walk paper_stairs`` works from any
    folder and from an installed wheel. Anything else is returned as given, for
    the loader to refuse with the file's name.
    """
    path = Path(text)
    if path.exists() or path.name != str(text) or not path.name:
        return path
    preset = preset_path(path.name)
    return preset if preset.is_file() else path
