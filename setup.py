"""Copies the top-level terrains/ and static/meltran2/ into the wheel (see resources.py), and builds the engine's
compiled kernels (meltran_viz/_c/*.c, see meltran_viz/native.py): optional, so a machine without a C compiler
installs the same package and walks on the pure-Python code the kernels mirror."""

import shutil
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_py import build_py

ROOT = Path(__file__).parent


class BuildWithData(build_py):
    def run(self) -> None:
        super().run()
        target = Path(self.build_lib) / "meltran_viz" / "data"
        for src, name in ((ROOT / "terrains", "terrains"), (ROOT / "static" / "meltran2", "meltran2")):
            if src.is_dir():
                shutil.copytree(src, target / name, dirs_exist_ok=True)


# IEEE double arithmetic in the order the C source writes it, as numpy's elementwise operations do: no fused
# multiply-adds, no reassociation (the kernels must give the Python code's floats, not nearly them).
_FLAGS = [] if sys.platform == "win32" else ["-O2", "-ffp-contract=off", "-fno-fast-math", "-std=c99"]
KERNELS = [
    Extension(f"meltran_viz._c_{s.stem}", [str(s.relative_to(ROOT))], extra_compile_args=_FLAGS, optional=True)
    for s in sorted((ROOT / "meltran_viz" / "_c").glob("*.c"))
]

setup(cmdclass={"build_py": BuildWithData}, ext_modules=KERNELS)
