"""One study walk, run where a Dask worker runs it: a job in, one table row out, never an exception."""

from __future__ import annotations

import contextlib
import time
from collections.abc import Callable
from typing import Any

from .spec import TerrainSource, WalkJob

ROW_FIRST = ("index", "key", "terrain", "seed")  # the columns every row starts with
RESULT_COLUMNS = (
    "outcome",
    "reason",
    "footholds",
    "stepping_gait_uses",
    "distance",
    "sim_time",
    "feasible",
    "first_violation",
    "wall_time",
    "cpu_time",
)


def build_terrain(source: TerrainSource) -> Any:
    """The Terrain of a job (loaded from its document, or generated)."""
    from .. import terrain_gen
    from ..terrain import Terrain

    args = dict(source.args)
    if source.kind == "file":
        return Terrain.from_dict(args["document"], source=source.label)
    if source.kind == "random":
        for key in ("tread", "step", "ditch_width"):
            if key in args:
                args[key] = tuple(args[key])
        seed = args.pop("seed")
        return Terrain.random(seed, name=source.label, **args)
    return getattr(terrain_gen, source.kind)(**args)


def simulate_job(job: WalkJob) -> dict[str, Any]:
    """The result columns of one walk (raises whatever the simulation raises)."""
    from ..params import WalkParams
    from ..walk import simulate

    terrain = build_terrain(job.terrain)
    result = simulate(terrain, WalkParams(**dict(job.params)), seed=job.seed)
    doc = result.to_json()
    dynamics = doc.get("dynamics") or {}
    violation = dynamics.get("first_violation") or {}
    footholds = doc["footholds"]
    return {
        "outcome": result.outcome,
        "reason": result.reason,
        "footholds": len(footholds),
        "stepping_gait_uses": result.stepping_gait_uses,
        "distance": footholds[-1]["x"] - terrain.start,
        "sim_time": result.sim_time,
        "feasible": dynamics.get("feasible"),
        "first_violation": violation.get("kind"),
        "params": doc["params"],
    }


def job_row(job: WalkJob, walk: Callable[[WalkJob], dict[str, Any]] = simulate_job) -> dict[str, Any]:
    """The table row of one job: identity, generator columns, every parameter, the outcome, the cost."""
    row: dict[str, Any] = {"index": job.index, "key": job.key, "terrain": job.terrain.label, "seed": job.seed}
    row |= dict(job.terrain.columns)
    wall, cpu = time.perf_counter(), time.process_time()
    try:
        out = walk(job)
    except Exception as err:  # a walk that raises becomes a row, never a lost study
        out = {"outcome": "error", "reason": error_message(err), "params": _all_params(job)}
    params = out.pop("params", {})
    row |= {name: value for name, value in params.items() if name not in row}
    row |= {name: out.get(name) for name in RESULT_COLUMNS}
    row["wall_time"] = time.perf_counter() - wall
    row["cpu_time"] = time.process_time() - cpu
    return row


def error_message(err: BaseException) -> str:
    """One printable line of at most 300 characters saying what went wrong."""
    return " ".join(f"{type(err).__name__}: {err}".split())[:300]


def _all_params(job: WalkJob) -> dict[str, Any]:
    """Every parameter of a job whose walk raised, as a walk that ran reports them (``d`` from the URDF when the
    spec leaves it to the model, as the walk would have taken it), so an error row's columns match the others'."""
    from ..checks import default_model
    from ..params import WalkParams

    try:
        params = WalkParams(**dict(job.params)).to_json()
    except Exception:
        return dict(job.params)
    if params.get("d") is None:
        with contextlib.suppress(Exception):  # the row is written whatever the model does
            params["d"] = default_model().d  # [m] half the sole's length
    return params


def failed_row(job: WalkJob, err: BaseException) -> dict[str, Any]:
    """The error row of a job whose worker failed (died, or its task could not run)."""

    def raise_it(_: WalkJob) -> dict[str, Any]:
        raise RuntimeError(f"the walk's worker failed: {error_message(err)}")

    return job_row(job, raise_it)


def run_batch(jobs: list[WalkJob], walk: Callable[[WalkJob], dict[str, Any]] | None = None) -> list[dict[str, Any]]:
    """The rows of a batch of jobs (what one Dask task does)."""
    return [job_row(job, walk or simulate_job) for job in jobs]
