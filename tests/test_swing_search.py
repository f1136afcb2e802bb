"""The swing path search made cheap (issue 9) chooses what the search before it chose, bit for bit.

``tests/swing_reference.py`` keeps the search as it was; each test runs both on the same input.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import meltran_viz.swing_legs as swing_legs
from meltran_viz import Terrain, WalkParams
from meltran_viz.resources import preset_path
from meltran_viz.swing import Ground, Profile, Quintic, Reach, SwingPath, land_path, lift_path
from meltran_viz.walk import Walker, default_model
from tests import ik_reference
from tests import swing_reference as ref


def _same_path(new: SwingPath | None, old: ref.SwingPath | None) -> None:
    """Two half swings are equal in every number (ends, times, apex and every quintic coefficient)."""
    assert (new is None) == (old is None)
    if new is None or old is None:
        return
    assert (new.start, new.end, new.t0, new.t1, new.apex) == (old.start, old.end, old.t0, old.t1, old.apex)
    for a, b in ((new.x, old.x), (new.z, old.z)):
        assert [(q.t0, q.t1, q.c) for q in a.pieces] == [(q.t0, q.t1, q.c) for q in b.pieces]
    ts = np.linspace(new.t0 - 0.05, new.t1 + 0.05, 157)
    assert np.array_equal(new.sample(ts), old.sample(ts))  # what the recorder logs, bit for bit


def test_profile_position_is_the_position_of_state_bit_for_bit() -> None:
    """Profile.position equals Profile.state's position exactly, on sorted times (the slice path), unsorted
    times (the mask path), times outside the pieces and a zero-length piece (the later piece wins)."""
    rng = np.random.default_rng(3)
    a = Quintic.between(0.0, 0.3, (0.1, 0.0, 0.0), (0.4, 1.2, 0.0))
    b = Quintic.between(0.3, 0.3, (0.4, 1.2, 0.0), (0.4, 0.0, 0.0))
    c = Quintic.between(0.3, 0.55, (0.4, 1.2, 0.0), (0.6, 0.0, 0.0))
    for profile in (Profile((a,)), Profile((a, c)), Profile((a, b, c))):
        for t in (np.linspace(-0.1, 0.7, 61), rng.uniform(-0.1, 0.7, 40), np.array([0.3, 0.3, 0.3]), np.array([])):
            assert np.array_equal(profile.position(t), profile.state(t)[0])


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(0, 300), spread=st.sampled_from([0.02, 0.15, 0.6]))
def test_configurations_equal_the_reference_bit_for_bit(seed: int, n: int, spread: float) -> None:
    """MeltranModel.configurations returns exactly the reference's q and first unreachable index, on soles
    within reach, at the edge of it and far out of it (past the knee limits, out of reach), any body pitch."""
    model = default_model()
    rng = np.random.default_rng(seed)
    hip = np.column_stack([rng.uniform(-0.1, 0.1, n), rng.uniform(0.2, 0.35, n)])
    pitch = rng.uniform(-0.3, 0.3, n) * (rng.uniform(size=n) < 0.7)
    left = np.column_stack([rng.normal(0.0, spread, n), rng.normal(0.0, spread / 4, n)])
    right = np.column_stack([rng.normal(0.0, spread, n), rng.normal(0.0, spread / 4, n)])
    q, bad = model.configurations(hip, pitch, left, right)
    q_ref, bad_ref = ik_reference.configurations(model, hip, pitch, left, right)
    assert bad == bad_ref
    assert np.array_equal(q, q_ref)


def _reach(model_joints: bool) -> tuple[Reach, ref.Reach]:
    """The same leg reach for both searches: a hip gliding forward at 0.48 m, the model's joint limits."""
    model = default_model()

    def hip(t: np.ndarray) -> np.ndarray:
        return np.stack([0.1 + 0.3 * t, 0.48 + 0.01 * np.sin(4 * t)], axis=1)

    def joints(hips: np.ndarray, soles: np.ndarray) -> bool:
        support = np.tile((0.1, 0.0), (len(soles), 1))
        return model.configurations(hips, np.zeros(len(soles)), soles, support)[1] == len(soles)

    r_min, r_max = model.reach
    j = joints if model_joints else None
    return (
        Reach(hip, r_min + 0.004, r_max - 0.004, model.ankle_height, j),
        ref.Reach(hip, r_min + 0.004, r_max - 0.004, model.ankle_height, j),
    )


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    seed=st.integers(0, 10_000),
    blocks=st.integers(0, 4),
    step=st.floats(0.05, 0.35),
    rise=st.floats(-0.06, 0.06),
    reach=st.sampled_from([None, "distance", "joints"]),
)
def test_search_chooses_the_reference_paths_on_random_sensed_ground(
    seed: int, blocks: int, step: float, rise: float, reach: str | None
) -> None:
    """On random sensed profiles (blocks of random height, width and place between and beyond the footholds),
    lift_path (strict or not) and land_path return exactly the reference's path, whichever candidate fits
    (the first, a later one or none), with and without the leg's reach and joint limits."""
    rng = np.random.default_rng(seed)
    x = np.sort(rng.uniform(-0.2, step + 0.3, 400))
    z = np.zeros_like(x) + np.where(x > step / 2, rise, 0.0)
    for _ in range(blocks):
        lo = rng.uniform(-0.05, step + 0.1)
        z = np.where((x > lo) & (x < lo + rng.uniform(0.01, 0.1)), rng.uniform(0.0, 0.09), z)
    z = np.round(z, 3)  # sensed heights come in steps: ties between points are common
    new_g, old_g = Ground(x, z, 0.05), ref.Ground(x, z, 0.05)
    new_r, old_r = _reach(reach == "joints") if reach is not None else (None, None)
    top = float(z.max())
    for strict in (True, False):
        args = ((0.0, 0.0), step / 2, 0.0, 0.4)
        new = lift_path(*args, new_g, top, 0.02, 0.03, new_r, strict)  # type: ignore[arg-type]
        old = ref.lift_path(*args, old_g, top, 0.02, 0.03, old_r, strict)  # type: ignore[arg-type]
        _same_path(new, old)
    start = new.state(0.4) if new is not None else ((step / 2, 0.5, 0.0), (top + 0.03, 0.0, 0.0))
    for end_z in (rise, top):
        end = (step, end_z)
        _same_path(
            land_path(start, end, 0.4, 0.8, new_g, top, 0.02, 0.03, new_r),  # type: ignore[arg-type]
            ref.land_path(start, end, 0.4, 0.8, old_g, top, 0.02, 0.03, old_r),  # type: ignore[arg-type]
        )
    grounded = ((0.0, 0.0, 0.0), (float(z[np.searchsorted(x, 0.0)]), 0.0, 0.0))  # a sole at rest, stepping
    _same_path(
        land_path(grounded, (step, rise), 0.1, 0.6, new_g, top, 0.02, 0.03, new_r),  # type: ignore[arg-type]
        ref.land_path(grounded, (step, rise), 0.1, 0.6, old_g, top, 0.02, 0.03, old_r),  # type: ignore[arg-type]
    )


def _checked(fast, slow, calls: list[int]):  # type: ignore[no-untyped-def]
    """fast, asserting on each call that it returns what slow returns."""

    def both(*args, **kwargs):  # type: ignore[no-untyped-def]
        new, old = fast(*args, **kwargs), slow(*args, **kwargs)
        _same_path(new, old)
        calls.append(1)
        return new

    return both


@pytest.mark.parametrize("name", ["paper_stairs", "stepping", "ditch_cross", "random"])
def test_walks_choose_the_reference_paths_at_every_step(name: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """On the presets and a random course, every half swing the walker asks for (with its real sensed ground,
    reach and joint-limit checks) is exactly the reference search's path."""
    calls: list[int] = []
    monkeypatch.setattr(swing_legs, "lift_path", _checked(lift_path, ref.lift_path, calls))
    monkeypatch.setattr(swing_legs, "land_path", _checked(land_path, ref.land_path, calls))
    if name == "random":
        terrain = Terrain.random(11, length=6.0, tread=(0.26, 0.40), ditch_width=(0.02, 0.04))
    else:
        terrain = Terrain.load(preset_path(name))
    walker = Walker(terrain, WalkParams(), seed=1)
    walker.run()
    assert len(calls) > 10


@settings(max_examples=80, deadline=None)
@given(i=st.integers(0, 59), delta=st.sampled_from([-2e-3, -1e-9, -5e-10, 0.0, 5e-10, 1e-9, 2e-9, 1e-3]))
def test_search_agrees_with_the_reference_at_the_clearance_boundary(i: int, delta: float) -> None:
    """A sensed point placed right at the height the first candidate's sample i clears by (delta [m] off the
    boundary, both sides of the 1e-9 m slack): both searches reject or keep that candidate alike and choose the
    same path."""
    x = np.linspace(-0.1, 0.4, 101)
    new_g = Ground(x, np.zeros_like(x), 0.001)
    first = lift_path((0.0, 0.0), 0.15, 0.0, 0.4, new_g, 0.0, 0.02, 0.03)
    assert first is not None
    ts = np.linspace(0.0, 0.4, 60)
    sx, sz = first.sample(ts)[i]
    if abs(sx) <= 0.001 + 1e-6:
        return  # under the lift-off sole: left out by both
    need = sz + delta  # the sole height the new point asks for: its own height + margin (it is an obstacle)
    z = need - 0.02 if need - 0.02 > 0.0021 else need + 0.001  # an obstacle asks 20 mm more, the tread 1 mm less
    if 0.0019 < z < 0.0021:
        return  # at the obstacle threshold itself: which of the two it asks is not this test's question
    order = np.argsort(np.append(x, sx), kind="stable")
    gx, gz = np.append(x, sx)[order], np.append(np.zeros_like(x), z)[order]
    for strict in (True, False):
        _same_path(
            lift_path((0.0, 0.0), 0.15, 0.0, 0.4, Ground(gx, gz, 0.001), 0.0, 0.02, 0.03, None, strict),
            ref.lift_path((0.0, 0.0), 0.15, 0.0, 0.4, ref.Ground(gx, gz, 0.001), 0.0, 0.02, 0.03, None, strict),
        )
