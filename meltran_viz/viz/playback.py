"""The playhead of one browser session: Walk, Pause, Step, Reset, speed and scrubbing.

Plain state, no viser: the session loop calls ``tick`` with the wall time that
passed and how far the walk has been simulated; the playhead never runs ahead
of the simulation.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

SPEED_MIN = 0.1  # [-] slowest playback, simulated seconds per wall second
SPEED_MAX = 4.0  # [-] fastest playback

NextExchange = Callable[[float], "float | None"]


@dataclass
class Playback:
    """Where the playhead is [s], whether it moves, and how fast."""

    t: float = 0.0  # [s] playhead, in simulated time
    playing: bool = False
    speed: float = 1.0  # [-] simulated seconds per wall second
    step_from: float | None = None  # [s] Step pressed here: pause at the next exchange after it
    until: float | None = None  # [s] play to this time, then pause (a lesson's next key moment)

    def walk(self) -> None:
        """Play on until the end of the walk."""
        self.playing = True
        self.step_from = self.until = None

    def pause(self) -> None:
        self.playing = False
        self.step_from = self.until = None

    def play_to(self, t: float) -> None:
        """Play on to t [s] and pause there (or jump back to it, paused, if it is behind the playhead)."""
        if t <= self.t:
            self.t = max(t, 0.0)
            self.pause()
            return
        self.walk()
        self.until = t

    def step(self) -> None:
        """Play to the next support exchange after the playhead, then pause."""
        self.playing = True
        self.step_from = self.t

    def reset(self) -> None:
        """Back to t = 0, paused."""
        self.t = 0.0
        self.pause()

    def scrub(self, t: float, simulated: float) -> None:
        """Jump to t [s] (clamped to what has been simulated) and pause there."""
        self.t = min(max(t, 0.0), simulated)
        self.pause()

    def set_speed(self, speed: float) -> None:
        self.speed = min(max(speed, SPEED_MIN), SPEED_MAX)

    def tick(self, dt_wall: float, simulated: float, done: bool, next_exchange: NextExchange) -> None:
        """Advance by ``dt_wall`` [s] of wall time at the current speed.

        ``simulated`` [s] is how far the walk has been simulated, ``done`` whether
        it has ended; ``next_exchange(t)`` gives the first exchange after t, if known.
        """
        if not self.playing:
            return
        target = self.t + dt_wall * self.speed
        if self.until is not None and target >= self.until and self.until <= simulated:
            self.t = self.until
            self.pause()
            return
        if self.step_from is not None:
            stop = next_exchange(self.step_from)
            if stop is None and done:
                stop = simulated
            if stop is not None and target >= stop:
                self.t = stop
                self.pause()
                return
        self.t = min(target, simulated)
        if done and self.t >= simulated:
            self.pause()
