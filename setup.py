"""Build step that pyproject.toml cannot declare: copy the top-level configs/ and urdf/ into the
wheel as package data (impedance_lab/_data/), so a plain `pip install .` runs the shipped
configs from any folder. Everything else is in pyproject.toml."""

import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py


class BuildPyWithData(build_py):
    def run(self):
        super().run()
        if getattr(self, "editable_mode", False):
            return  # an editable install reads configs/ and urdf/ in place
        here = Path(__file__).resolve().parent
        target = Path(self.build_lib) / "impedance_lab" / "_data"
        for name in ("configs", "urdf"):
            shutil.copytree(here / name, target / name, dirs_exist_ok=True)


setup(cmdclass={"build_py": BuildPyWithData})
