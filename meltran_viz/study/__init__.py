"""Studies: many walks over terrains x parameter grids x seeds, on Dask (the README section "Studies").

``load_spec(path)`` reads a ``meltran-study/1`` TOML spec; ``run_study(spec, out)``
runs what is not yet in ``out`` and writes the tables, summary, plots and report.
"""

from .runner import StudyInterrupted, StudyRun, read_parts, run_study
from .spec import StudyError, StudySpec, WalkJob, load_spec, parse_spec
from .tables import summary

__all__ = [
    "StudyError",
    "StudyInterrupted",
    "StudyRun",
    "StudySpec",
    "WalkJob",
    "load_spec",
    "parse_spec",
    "read_parts",
    "run_study",
    "summary",
]
