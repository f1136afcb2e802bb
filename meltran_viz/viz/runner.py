"""The walk of one session: a ``Walker`` simulated ahead of the playhead, re-planned on edits.

The browser never computes physics: it plays back the log of this walker.
After a parameter change the walk starts again from t = 0. After a terrain edit
only the future changes: a walker whose past is the same (same terrain so far,
same seed) is brought to the playhead on the old ground, then the new ground
takes over (``Walker.set_terrain``). To make that fast at any playhead, the
runner keeps checkpoints, deep copies of its walker every ``CHECKPOINT_EVERY``
of simulated time; the frozen log records and the robot model are shared, not
copied (a copy costs O(1) in the log, see ``WalkLog.__deepcopy__``).
"""

from __future__ import annotations

import copy
import time
from bisect import bisect_right

from ..params import WalkParams
from ..robot import MeltranModel
from ..terrain import Terrain
from ..walk import Walker
from .fall import timeline_end

CHECKPOINT_EVERY = 0.5  # [s] of simulated time between checkpoints
CHUNK = 0.2  # [s] of simulated time advanced between wall-clock checks (~1 ms of CPU; each check ends a stretch)
EDIT_SLACK = 0.005  # [s] an edit takes effect at the walker's next step after the playhead, up to this later


def _clone(walker: Walker) -> Walker:
    """A deep copy of ``walker`` that shares its immutable parts (log records, model, terrain).

    ``Walker.__deepcopy__`` and ``WalkLog.__deepcopy__`` share the records already
    written, so a checkpoint costs about the same early and late in a walk.
    """
    memo: dict[int, object] = {id(walker.model): walker.model, id(walker.terrain): walker.terrain}
    return copy.deepcopy(walker, memo)


class WalkRunner:
    """Owns the walker of one session and keeps it simulated ahead of the playhead."""

    def __init__(self, terrain: Terrain, params: WalkParams, model: MeltranModel, seed: int = 0) -> None:
        self.model = model
        self.seed = seed
        self.generation = 0  # bumped whenever ``walker`` is replaced
        self._checkpoints: list[Walker] = []
        self._checkpoint_times: list[float] = []
        self._clones = True
        self.restart(terrain, params)

    @property
    def terrain(self) -> Terrain:
        """The true ground in force now."""
        return self.walker.terrain

    @property
    def play_end(self) -> float:
        """[s] how far the playhead may go: the walk simulated so far, and past a point-mass fall its drawn
        tipping (``fall.timeline_end``)."""
        w = self.walker
        return timeline_end(w.t, w.done and w.outcome == "fell", w.params.plant)

    @property
    def params(self) -> WalkParams:
        """The parameters as given (``d`` None when it comes from the model)."""
        return self._params

    def ground_at(self, t: float) -> Terrain:
        """The true ground in force at time t [s]: the walk's start terrain changed by the edits made by t."""
        ground = self._base
        for t_edit, edited in self._edits:
            if t_edit > t + EDIT_SLACK:
                break
            ground = edited
        return ground

    def ground_changes(self) -> list[tuple[float, Terrain]]:
        """The ground edits of this walk: (t [s] from which it holds, the ground), in time order."""
        return list(self._edits)

    @property
    def start_ground(self) -> Terrain:
        """The true ground at t = 0 (before any edit)."""
        return self._base

    def restart(self, terrain: Terrain, params: WalkParams) -> None:
        """A new walk from t = 0; raises ``TerrainError``/``ParameterError`` and keeps the old one."""
        walker = Walker(terrain, params, seed=self.seed, model=self.model)
        self._params = params
        self._base = terrain
        self._edits: list[tuple[float, Terrain]] = []  # (t [s], ground from then on)
        self._install(walker)

    def edit_terrain(self, terrain: Terrain, t_now: float) -> None:
        """The ground becomes ``terrain`` from ``t_now`` [s] on; the walk up to it is kept."""
        walker = self._walker_at(t_now)
        walker.set_terrain(terrain)
        self._edits = [e for e in self._edits if e[0] < walker.t] + [(walker.t, terrain)]
        self._install(walker)

    def _walker_at(self, t: float) -> Walker:
        """A walker at time ``t`` [s] with the same past as the current one."""
        i = bisect_right(self._checkpoint_times, t + 1e-9) - 1
        if i >= 0 and self._clones:
            walker = _clone(self._checkpoints[i])
        else:  # re-simulate: same seed, same ground changes at the same times
            walker = Walker(self._base, self._params, seed=self.seed, model=self.model)
            for t_edit, ground in self._edits:
                if t_edit > t:
                    break
                walker.advance(t_edit)
                walker.set_terrain(ground)
        walker.advance(t)
        return walker

    def _install(self, walker: Walker) -> None:
        self.walker = walker
        self.generation += 1
        # A checkpoint at the edit itself: later edits must start from the new ground.
        keep = bisect_right(self._checkpoint_times, walker.t - 1e-9)
        del self._checkpoints[keep:], self._checkpoint_times[keep:]
        self._maybe_checkpoint(force=True)

    def _maybe_checkpoint(self, force: bool = False) -> None:
        w = self.walker
        last = self._checkpoint_times[-1] if self._checkpoint_times else -float("inf")
        due = force or w.t >= last + CHECKPOINT_EVERY - 1e-9
        if self._clones and not w.done and due:
            try:
                self._checkpoints.append(_clone(w))
            except (TypeError, RuntimeError, copy.Error):
                self._clones = False  # something in the walker cannot be copied: re-simulate instead
                return
            self._checkpoint_times.append(w.t)

    def extend(self, until: float, budget: float) -> None:
        """Simulate towards ``until`` [s] for at most about ``budget`` [s] of wall time."""
        w = self.walker
        deadline = time.perf_counter() + budget
        while not w.done and w.t < until - 1e-9 and time.perf_counter() < deadline:
            last = self._checkpoint_times[-1] if self._checkpoint_times else 0.0
            w.advance(min(until, w.t + CHUNK, max(last + CHECKPOINT_EVERY, w.t + 1e-3)))
            self._maybe_checkpoint()
