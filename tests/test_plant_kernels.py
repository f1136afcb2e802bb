"""The loop's compiled kernels (meltran_viz/_c/loop.c) against the Python code they mirror, bit for bit.

Each test runs the Python path (the module's ``_K`` set to None) and the kernel on the same inputs and compares
with ``==`` on the bytes (NaN included); the kernels' argument checks raise instead of crashing. Whole walks on
both paths: tests/test_engine.py (every existing test passes with ``MELTRAN_NATIVE=0`` and without it).
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterator
from types import ModuleType

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from meltran_viz import native, plant, point_mass
from meltran_viz.checks import default_model
from meltran_viz.controller import ConstraintLine
from meltran_viz.lipm import Orbit
from meltran_viz.params import WalkParams
from meltran_viz.plant import Motion, PitchDeflection

KERNEL = native.load("loop")
needs_kernel = pytest.mark.skipif(KERNEL is None, reason="the loop kernel is not built here (pure Python)")


@contextlib.contextmanager
def _kernel(module: ModuleType, kernel: ModuleType | None) -> Iterator[None]:
    """``module`` walks on ``kernel`` (None: its Python code) inside the block (hypothesis's examples share a
    test's fixtures: no monkeypatch)."""
    saved = module._K
    module._K = kernel
    try:
        yield
    finally:
        module._K = saved


def _same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    return a.shape == b.shape and a.tobytes() == b.tobytes()


def _plant(mass_error: float, y_c_error: float, k_i: float) -> point_mass.PointMassPlant:
    params = WalkParams().replace(mass_error=mass_error, y_c_error=y_c_error, k_i=k_i)
    orbit = Orbit(0.0, params.v_bar, 0.2, params.t_c)
    line = ConstraintLine((-1.0, 0.25), (1.0, 0.25))
    motion = Motion("right", (0.0, 0.0), orbit, None, line, None, 0.0, None, (0.0, 0.0))
    return point_mass.PointMassPlant(params, default_model(), motion, PitchDeflection(0.0, 1.0, 0.0))


_PLANTS = {(m, y, k): _plant(m, y, k) for m in (0.0, 0.1) for y in (0.0, -0.05) for k in (WalkParams().k_i, 0.0)}
_scale = st.floats(-50.0, 50.0, allow_nan=False)


def _anchors(
    which: tuple[float, float, float], hold: bool, k: int, z: list[float], size: int
) -> tuple[point_mass._Anchor, point_mass._Anchor]:
    pm = _PLANTS[which]
    table = pm._table(hold)
    made = []
    for kernel in (KERNEL, None):
        with _kernel(point_mass, kernel):
            made.append(point_mass._Anchor(k, z, hold, pm.motion, table, pm.pid.u_max, pm.dt, size))
    return made[0], made[1]


@needs_kernel
@settings(max_examples=300, deadline=None)
@given(
    which=st.sampled_from(sorted(_PLANTS)),
    hold=st.booleans(),
    k=st.one_of(st.integers(0, 5000), st.integers((1 << 17) - 600, (1 << 18) + 10)),
    scales=st.tuples(_scale, _scale, _scale, _scale, _scale),
    size=st.sampled_from([point_mass._SHORT, point_mass._CHUNK]),
)
def test_the_compiled_anchor_is_the_numpy_anchor(
    which: tuple[float, float, float],
    hold: bool,
    k: int,
    scales: tuple[float, ...],
    size: int,
) -> None:
    """The block (x, v, u, x_ref, v_ref, |x_ref - x|, t of every tick), the saturated ticks and the lost ticks:
    from small states (nothing saturates) to large ones (the torque saturates, the CoM is lost), short and
    whole anchors, before and past the end of the first clock."""
    z = [s * unit for s, unit in zip(scales, (0.001, 0.01, 0.0002, 0.001, 0.01), strict=True)]
    fast, slow = _anchors(which, hold, k, z, size)
    assert _same_bits(fast.block, slow.block)
    assert fast.over == slow.over and fast.lost == slow.lost
    assert type(fast.over) is list and all(type(j) is int for j in fast.over + fast.lost)


@needs_kernel
def test_the_compiled_anchor_finds_saturation_and_loss_as_numpy_does() -> None:
    """The cases the search above must reach, and NaN and infinite states (numpy's maxima are NaN then, and no
    tick is listed): the same lists both ways."""
    which = sorted(_PLANTS)[0]
    seen = {"over": False, "lost": False}
    for z in (
        [0.0, 0.0, 0.0, 0.0, 0.0],
        [0.02, 0.3, 0.0, 0.0, 0.3],
        [0.04, 0.0, 0.0, -0.04, 0.0],
        [0.2, 1.0, 0.0, 0.0, 0.0],
        [math.nan, 0.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, math.inf, 0.0],
        [0.0, -math.inf, 0.0, 0.0, 0.0],
    ):
        for size in (point_mass._SHORT, point_mass._CHUNK):
            with np.errstate(invalid="ignore"):  # inf - inf, 0 inf: NaN both ways
                fast, slow = _anchors(which, False, 10, z, size)
            assert _same_bits(fast.block, slow.block)
            assert (fast.over, fast.lost) == (slow.over, slow.lost)
            seen["over"] |= bool(fast.over)
            seen["lost"] |= bool(fast.lost)
    assert seen == {"over": True, "lost": True}


@needs_kernel
def test_the_compiled_anchor_refuses_wrong_arguments() -> None:
    rows = _PLANTS[sorted(_PLANTS)[0]]._table(False).rows
    block = np.empty((point_mass._ROWS, 128))
    z = [0.0] * 5
    assert KERNEL is not None
    KERNEL.anchor(rows, z, block, 128, 1, 0.001, 10.0, 0.05)
    with pytest.raises(TypeError, match="8 arguments"):
        KERNEL.anchor(rows, z, block, 128, 1, 0.001, 10.0)
    with pytest.raises(ValueError, match="5 floats"):
        KERNEL.anchor(rows, [0.0] * 4, block, 128, 1, 0.001, 10.0, 0.05)
    with pytest.raises(TypeError):
        KERNEL.anchor(rows, [0.0, 0.0, "x", 0.0, 0.0], block, 128, 1, 0.001, 10.0, 0.05)
    with pytest.raises(ValueError, match="block"):
        KERNEL.anchor(rows, z, block, 512, 1, 0.001, 10.0, 0.05)  # a block of 128 ticks for 512
    with pytest.raises(ValueError, match="block"):
        KERNEL.anchor(rows[:4], z, block, 128, 1, 0.001, 10.0, 0.05)  # not (5, 5, chunk)
    with pytest.raises(TypeError, match="float64"):
        KERNEL.anchor(rows.astype(np.float32), z, block, 128, 1, 0.001, 10.0, 0.05)
    frozen = block.copy()
    frozen.flags.writeable = False
    with pytest.raises(TypeError, match="writable"):
        KERNEL.anchor(rows, z, frozen, 128, 1, 0.001, 10.0, 0.05)
    with pytest.raises(TypeError, match="float64"):
        KERNEL.anchor(rows, z, block[:, ::2], 64, 1, 0.001, 10.0, 0.05)  # not contiguous


_coordinate = st.floats(-2.0, 2.0, allow_nan=False)
_lines = st.tuples(_coordinate, _coordinate, _coordinate, _coordinate).map(
    lambda c: ConstraintLine((c[0], c[1]), (c[2], c[3]))
)


@needs_kernel
@settings(max_examples=500, deadline=None)
@given(
    line_in=_lines,
    line_out=st.one_of(st.none(), _lines),
    t_mid=st.floats(0.0, 3.0),
    blend=st.one_of(st.just(0.0), st.floats(-0.1, 0.3), st.floats(1e-6, 1e-3)),
    start=st.floats(0.0, 3.0),
    step=st.sampled_from([0.001, 0.01, 0.037]),
    n=st.integers(0, 25),
    stride=st.sampled_from([1, 3, 10]),
    x_rel=st.lists(st.floats(-1.0, 1.0, allow_nan=False), min_size=1, max_size=3),
    support_x=st.floats(-5.0, 30.0),
)
def test_the_compiled_hips_are_the_numpy_hips(
    line_in: ConstraintLine,
    line_out: ConstraintLine | None,
    t_mid: float,
    blend: float,
    start: float,
    step: float,
    n: int,
    stride: int,
    x_rel: list[float],
    support_x: float,
) -> None:
    """Before, across and after the blend of the lines at mid-stance, no blend, a negative one, vertical
    lines (slope 0), samples that are strided views of a trace (as ``Sampling._rows`` passes them)."""
    orbit = Orbit(0.0, 0.3, 1.0, 0.16)
    motion = Motion("left", (support_x, 0.02), orbit, None, line_in, line_out, t_mid, None, (0.0, 0.0), blend=blend)
    ticks = start + step * np.arange(n * stride)
    xs = np.resize(np.array(x_rel), n * stride) + 0.001 * np.arange(n * stride)
    t, x = ticks[::stride], xs[::stride]
    got = []
    for kernel in (KERNEL, None):
        out = np.full((n, 2), np.nan)
        with _kernel(plant, kernel), np.errstate(all="ignore"):  # near-vertical lines overflow both ways
            hx, hz = motion.hips(t, x, out=out)
        assert n == 0 or (np.shares_memory(hx, out) and np.shares_memory(hz, out))  # the caller's columns
        got.append(out)
    assert _same_bits(got[0], got[1])


@needs_kernel
def test_the_compiled_hips_refuse_wrong_arguments() -> None:
    import dataclasses

    assert KERNEL is not None
    t, x, out = np.arange(4.0), np.zeros(4), np.empty((4, 2))
    orbit = Orbit(0.0, 0.3, 1.0, 0.16)
    line = ConstraintLine((0.0, 0.25), (1.0, 0.35))
    motion = Motion("left", (0.1, 0.02), orbit, None, line, line, 1.0, None, (0.0, 0.0), blend=0.1)
    KERNEL.hips(motion, t, x, out)
    with pytest.raises(TypeError, match="4 arguments"):
        KERNEL.hips(motion, t, x)
    with pytest.raises(ValueError, match="as many samples"):
        KERNEL.hips(motion, t, x[:3], out)
    with pytest.raises(ValueError, match="as many samples"):
        KERNEL.hips(motion, t, x, np.empty((3, 2)))
    for odd in ((t.astype(np.int64), x, out), (t, x.tolist(), out), (t, x, np.empty((2, 4)).T)):
        assert KERNEL.hips(motion, *odd) is NotImplemented  # left to the numpy code, which takes them:
        with _kernel(plant, None):
            want = motion.hips(*odd)
        assert all(_same_bits(np.asarray(a), np.asarray(b)) for a, b in zip(motion.hips(*odd), want, strict=True))
    with pytest.raises(AttributeError):
        KERNEL.hips(orbit, t, x, out)  # not a Motion
    with pytest.raises(TypeError, match="pair"):
        KERNEL.hips(dataclasses.replace(motion, line_out=ConstraintLine((0.0,), (1.0, 0.3))), t, x, out)
    with pytest.raises(TypeError):
        KERNEL.hips(dataclasses.replace(motion, blend="0.1"), t, x, out)


@needs_kernel
@settings(max_examples=300, deadline=None)
@given(
    size=st.sampled_from([1, 5, point_mass._SHORT, point_mass._CHUNK]),
    o=st.integers(0, point_mass._CHUNK - 1),
    n=st.integers(1, point_mass._CHUNK),
    nan_at=st.one_of(st.none(), st.integers(0, point_mass._CHUNK - 1)),
)
def test_the_compiled_window_is_the_numpy_copy_and_maximum(size: int, o: int, n: int, nan_at: int | None) -> None:
    """An anchor's ticks o..end-1 and their largest |x_ref - x|, as ``_from_anchor`` and ``_stretch`` take them
    with numpy (a NaN error anywhere in the window: NaN, as np.maximum.reduce gives)."""
    assert KERNEL is not None
    o, end = min(o, size - 1), min(o + n, size)
    block = np.random.default_rng(size + 7 * o + n).normal(size=(point_mass._ROWS, size))
    block[point_mass._ERR] = np.abs(block[point_mass._ERR])
    if nan_at is not None:
        block[point_mass._ERR, nan_at % size] = math.nan
    cols = np.full((point_mass._ROWS, end - o), 7.0)
    top = KERNEL.window(block, o, end, cols)
    want = block[:, o:end].copy()
    assert _same_bits(cols, want)
    expected = float(np.maximum.reduce(want[point_mass._ERR]))
    assert top == expected or (math.isnan(top) and math.isnan(expected))
    with pytest.raises(ValueError, match="window"):
        KERNEL.window(block, o, end, np.empty((point_mass._ROWS, end - o + 1)))
    with pytest.raises(ValueError, match="window"):
        KERNEL.window(block, o, size + 1, np.empty((point_mass._ROWS, size + 1 - o)))
    with pytest.raises(ValueError, match="window"):
        KERNEL.window(block, o, o, np.empty((point_mass._ROWS, 0)))
    with pytest.raises(TypeError, match="4 arguments"):
        KERNEL.window(block, o, end)


@needs_kernel
@settings(max_examples=60, deadline=None)
@given(
    steps=st.lists(
        st.tuples(st.integers(1, 700), st.sampled_from(["advance", "push", "exchange", "hold"]), _scale),
        min_size=1,
        max_size=12,
    ),
    which=st.sampled_from(sorted(_PLANTS)),
)
def test_a_plant_on_the_kernels_moves_as_on_numpy(
    steps: list[tuple[int, str, float]], which: tuple[float, float, float]
) -> None:
    """Whole sequences of stretches (short and long, across anchors' ends, with pushes that saturate the torque
    or lose the CoM, exchanges onto a new foothold and rests): the same trace, tracking error, fall and state
    after each stretch on the kernels and on the numpy code."""
    import dataclasses

    base = _PLANTS[which]
    runs = []
    for kernel in (KERNEL, None):
        with _kernel(point_mass, kernel):
            pm = point_mass.PointMassPlant(base_params(which), default_model(), base.motion, base.pitch)
            pm.x_rel, pm.v = base.motion.orbit.state(0.0)
            motion, seen = pm.motion, []
            for ticks, what, amount in steps:
                if what == "push":
                    pm.push(amount * 0.05)
                elif what == "exchange":
                    motion = dataclasses.replace(motion, support=(motion.support[0] + amount * 0.002, 0.0))
                    pm.exchange(motion)
                elif what == "hold":
                    motion = dataclasses.replace(motion, hold_from=(pm.k + ticks // 2) * pm.dt)
                stretch = pm.advance((pm.k + ticks) * pm.dt, motion, np.empty(0))
                tr = stretch.trace
                arrays = [tr.t, tr.x_rel, tr.vx, tr.u1, tr.x_ref, tr.v_ref]
                seen.append(
                    (
                        b"".join(np.asarray(x).tobytes() for x in arrays),
                        stretch.tracking,
                        stretch.fall,
                        (pm.k, pm.x_rel, pm.v, pm.u1, pm.x_ref, pm.v_ref, pm.pid.integral),
                    )
                )
                if stretch.fall is not None:
                    break
            runs.append(seen)
    assert runs[0] == runs[1]


def base_params(which: tuple[float, float, float]) -> WalkParams:
    m, y, k = which
    return WalkParams().replace(mass_error=m, y_c_error=y, k_i=k)


@needs_kernel
@settings(max_examples=2000, deadline=None)
@given(
    threshold=st.one_of(
        st.floats(-1e3, 1e3),
        st.integers(-(10**6), 10**6).map(lambda k: k * 0.001),  # on a tick (k dt rounds either way)
        st.integers(-(10**6), 10**6).map(lambda k: k * 0.001 - 1e-9),  # just before one, as the walker asks
        st.sampled_from([math.nan, -math.inf, -1e300]),  # the Python code answers after + 1 at once
    ),
    dt=st.sampled_from([0.001, 0.002, 0.0005, 1e-3 / 3, 0.01]),
    after=st.one_of(st.integers(-5, 10**6), st.integers(-(2**60), -(2**52))),
)
def test_the_compiled_first_tick_is_the_python_first_tick(threshold: float, dt: float, after: int) -> None:
    """The same tick wherever the kernel answers (the walk's thresholds: on a tick, just before one, anywhere);
    where it defers (not finite, ticks past 2^52), the Python code answers. (Inputs where the Python code itself
    counts for ever, a threshold of 1e300 s, are not asked.)"""
    assert KERNEL is not None
    got = plant.first_tick(threshold, dt, after)
    with _kernel(plant, None):
        want = plant.first_tick(threshold, dt, after)
    assert got == want and type(got) is int
    k = KERNEL.first_tick(threshold, dt, after)
    assert k is None or k == want
    if abs(after) < 2**40 and abs(threshold) <= 1e3:
        assert k is not None  # the walk's own cases never fall back


@needs_kernel
def test_the_compiled_first_tick_defers_where_python_raises_or_waits() -> None:
    assert KERNEL is not None
    for threshold, dt, after in ((1.0, 0.0, 0), (1.0, -0.001, 0), (math.inf, 0.001, 0), (1.0, math.nan, 0)):
        assert KERNEL.first_tick(threshold, dt, after) is None
    assert KERNEL.first_tick(1.0, 0.001, 2**70) is None
    with pytest.raises(TypeError, match="3 arguments"):
        KERNEL.first_tick(1.0, 0.001)
    with pytest.raises(TypeError):
        KERNEL.first_tick(1.0, 0.001, 1.5)
