"""The playhead of a session (meltran_viz.viz.playback): Walk, Pause, Step, Reset, speed."""

from __future__ import annotations

from bisect import bisect_right

from hypothesis import given, settings
from hypothesis import strategies as st

from meltran_viz.viz.playback import SPEED_MAX, SPEED_MIN, Playback

EXCHANGES = [0.0, 0.31, 0.62, 0.95, 1.27]


def next_exchange(t: float) -> float | None:
    i = bisect_right(EXCHANGES, t + 1e-9)
    return EXCHANGES[i] if i < len(EXCHANGES) else None


@settings(max_examples=80, deadline=None)
@given(st.lists(st.floats(0.0, 0.2), min_size=1, max_size=60), st.floats(0.1, 4.0), st.floats(0.0, 3.0))
def test_playhead_moves_at_speed_and_never_passes_the_simulation(
    dts: list[float], speed: float, simulated: float
) -> None:
    """While playing, t grows by dt x speed, never beyond what has been simulated."""
    pb = Playback()
    pb.set_speed(speed)
    pb.walk()
    for dt in dts:
        before = pb.t
        pb.tick(dt, simulated, done=False, next_exchange=next_exchange)
        assert pb.t <= simulated + 1e-12
        assert abs(pb.t - min(before + dt * speed, max(simulated, before))) < 1e-9


def test_step_pauses_exactly_at_the_next_exchange() -> None:
    """Step plays on and pauses on the first exchange after the playhead, then on the next one."""
    pb = Playback()
    for target in EXCHANGES[1:3]:
        pb.step()
        for _ in range(100):
            pb.tick(0.02, 5.0, done=False, next_exchange=next_exchange)
        assert pb.t == target and not pb.playing


def test_step_waits_for_an_exchange_not_simulated_yet() -> None:
    """If the next exchange is not simulated yet, Step waits at the end of the simulation, playing."""
    pb = Playback(t=1.27)
    pb.step()
    pb.tick(1.0, 1.5, done=False, next_exchange=next_exchange)
    assert pb.t == 1.5 and pb.playing


def test_end_of_walk_pauses_and_reset_goes_back() -> None:
    """At the end of a finished walk playback pauses; Reset goes to t = 0, paused; speed is clamped."""
    pb = Playback()
    pb.walk()
    pb.tick(10.0, 2.0, done=True, next_exchange=next_exchange)
    assert pb.t == 2.0 and not pb.playing
    pb.reset()
    assert pb.t == 0.0 and not pb.playing
    pb.set_speed(100.0)
    assert pb.speed == SPEED_MAX
    pb.set_speed(0.0)
    assert pb.speed == SPEED_MIN


def test_scrub_clamps_and_pauses() -> None:
    """Scrubbing jumps within [0, simulated] and pauses."""
    pb = Playback()
    pb.walk()
    pb.scrub(9.0, simulated=3.0)
    assert pb.t == 3.0 and not pb.playing
    pb.scrub(-1.0, simulated=3.0)
    assert pb.t == 0.0
