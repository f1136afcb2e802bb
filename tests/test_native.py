"""The compiled kernels (meltran_viz/native.py): built where the tests run in CI, switched off by MELTRAN_NATIVE=0,
and rounding as numpy does (no fused multiply-add). Each kernel's equality with the Python code it mirrors is
tested next to that code's own tests."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from meltran_viz import native

ROOT = Path(__file__).resolve().parents[1]


def test_the_kernel_list_names_every_c_source() -> None:
    assert sorted(native._KERNELS) == sorted(p.stem for p in (ROOT / "meltran_viz" / "_c").glob("*.c"))


@pytest.mark.skipif(os.environ.get("CI") != "true", reason="a machine without a C compiler walks on Python")
def test_ci_builds_every_kernel() -> None:
    """CI installs with a compiler: a kernel that did not build there would hide behind the Python fallback."""
    assert native.ENABLED, "MELTRAN_NATIVE is set to off in CI"
    missing = [name for name in native._KERNELS if native.load(name) is None]
    assert not missing, f"kernels not built: {missing} (pip install -e . prints the compiler's error)"
    assert native.status().startswith("kernels: compiled")


def test_the_kernels_round_after_each_operation() -> None:
    probe = native.load("probe")
    if probe is None:
        pytest.skip("kernels not built here")
    a, b, c = 0.1, 3.0, -0.30000000000000004  # 0.1 * 3.0 rounds to 0.30000000000000004; fused, it would not
    assert probe.fma_free(a, b, c) == a * b + c == 0.0
    with pytest.raises(TypeError, match="3 floats"):
        probe.fma_free(1.0, 2.0)


def test_meltran_native_0_switches_them_off() -> None:
    code = "from meltran_viz import native; print(native.load('probe'), native.status())"
    env = {**os.environ, "MELTRAN_NATIVE": "0"}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120, check=True)
    assert out.stdout.strip() == "None kernels: off (MELTRAN_NATIVE=0), pure Python"
