"""Copies the top-level terrains/ and static/meltran2/ into the wheel (see resources.py)."""

import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py


class BuildWithData(build_py):
    def run(self) -> None:
        super().run()
        root = Path(__file__).parent
        target = Path(self.build_lib) / "meltran_viz" / "data"
        for src, name in ((root / "terrains", "terrains"), (root / "static" / "meltran2", "meltran2")):
            if src.is_dir():
                shutil.copytree(src, target / name, dirs_exist_ok=True)


setup(cmdclass={"build_py": BuildWithData})
