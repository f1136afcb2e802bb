"""Fast "as of time t" look-ups into a growing walk log.

The walker only appends to its ``WalkLog`` lists, so each time column is
extended incrementally and every query is a bisection. Nothing here computes
physics: it only finds which logged records exist at a playhead time [s].
"""

from __future__ import annotations

from bisect import bisect_right
from collections.abc import Sequence
from typing import Any

from ..log import Decision, Foothold, Frame, MapSnapshot, Phase, ProfileSample, WalkLog

_EPS = 1e-9  # [s] tolerance when comparing logged times with the playhead


class _Column:
    """The time column of one appended-to list of records with a ``.t`` [s]."""

    def __init__(self) -> None:
        self.times: list[float] = []

    def sync(self, records: Sequence[Any]) -> None:
        if len(records) < len(self.times):  # the log was replaced: start over
            self.times = []
        self.times.extend(r.t for r in records[len(self.times) :])

    def count(self, t: float) -> int:
        """How many records have a time <= t."""
        return bisect_right(self.times, t + _EPS)


class LogIndex:
    """Index over one ``WalkLog``; call ``sync()`` after the walker appended to it."""

    def __init__(self, log: WalkLog) -> None:
        self.log = log
        self._frames = _Column()
        self._footholds = _Column()
        self._decisions = _Column()
        self._profile = _Column()
        self._maps = _Column()
        self._phase_by_index: dict[int, Phase] = {}
        self.sync()

    def sync(self) -> None:
        """Catch up with records appended since the last call."""
        log = self.log
        self._frames.sync(log.frames)
        self._footholds.sync(log.footholds)
        self._decisions.sync(log.decisions)
        self._profile.sync(log.profile)
        self._maps.sync(log.maps)
        for phase in log.phases[len(self._phase_by_index) :]:
            self._phase_by_index[phase.index] = phase
        # A phase's t_end may be filled in later: refresh the last few entries.
        for phase in log.phases[-2:]:
            self._phase_by_index[phase.index] = phase

    @property
    def t_end(self) -> float:
        """[s] time of the last logged frame (0 before the first)."""
        return self._frames.times[-1] if self._frames.times else 0.0

    def frame(self, t: float) -> Frame | None:
        """The last frame at or before t (the first one before it starts)."""
        if not self.log.frames:
            return None
        return self.log.frames[max(self._frames.count(t) - 1, 0)]

    def frames_between(self, t0: float, t1: float) -> list[Frame]:
        """Frames with t0 <= t <= t1."""
        i0 = bisect_right(self._frames.times, t0 - _EPS)
        return self.log.frames[i0 : self._frames.count(t1)]

    def footholds(self, t: float) -> list[Foothold]:
        """Footholds touched down at or before t, in landing order."""
        return self.log.footholds[: self._footholds.count(t)]

    def profile(self, t: float) -> list[ProfileSample]:
        """Profile samples sensed at or before t."""
        return self.log.profile[: self._profile.count(t)]

    def profile_count(self, t: float) -> int:
        return self._profile.count(t)

    def decisions(self, t: float) -> list[Decision]:
        """Planner decisions made at or before t."""
        return self.log.decisions[: self._decisions.count(t)]

    def stepping_uses(self, t: float) -> int:
        """Stepping gaits chosen at or before t: decisions "stepping" that pick P2 behind P1 (§6.1).

        The decision that later carries out the committed step back to P2 is of kind
        "step_back"; it is not a new use.
        """
        return sum(1 for d in self.decisions(t) if d.kind == "stepping")

    def decision(self, t: float) -> Decision | None:
        """The latest planner decision at or before t."""
        n = self._decisions.count(t)
        return self.log.decisions[n - 1] if n else None

    def map(self, t: float) -> MapSnapshot | None:
        """The landing-area map in force at t."""
        n = self._maps.count(t)
        return self.log.maps[n - 1] if n else None

    def phase(self, index: int) -> Phase | None:
        """The support phase with this index, if logged."""
        return self._phase_by_index.get(index)

    def next_exchange(self, t: float) -> float | None:
        """[s] the first support exchange strictly after t, if simulated yet."""
        times = self.log.exchanges
        i = bisect_right(times, t + _EPS)
        return times[i] if i < len(times) else None

    def exchange_number(self, t: float) -> int | None:
        """k if the playhead stands on the k-th support exchange (foothold k's touchdown), else None.

        The start (P0 at t = 0) is not an exchange.
        """
        times = self.log.exchanges
        i = bisect_right(times, t + _EPS) - 1
        if i >= 0 and abs(times[i] - t) <= 1e-6 and times[i] > 0.0:
            return i
        return None
