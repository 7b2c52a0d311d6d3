"""Build step: the wheel carries ``vehicle/`` and ``templates/`` as package data.

The design card keeps the data at the repository's top level; a build copies them to
``nu_exudyn/_data/{vehicle,templates}`` inside the built package, where ``nu_exudyn.paths`` finds them
through importlib.resources. An editable install skips the copy: it reads the checkout's own files.
Everything else is declared in pyproject.toml.
"""
from pathlib import Path
import shutil

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = Path(__file__).resolve().parent
DATA = ("vehicle", "templates")


class build_py_with_data(build_py):
    def run(self):
        super().run()
        if getattr(self, "editable_mode", False):
            return
        target = Path(self.build_lib) / "nu_exudyn" / "_data"
        for name in DATA:
            src = HERE / name
            if not src.is_dir():
                raise SystemExit(f"setup.py: {src} is missing: the wheel would carry no data")
            shutil.rmtree(target / name, ignore_errors=True)
            shutil.copytree(src, target / name, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))


setup(cmdclass={"build_py": build_py_with_data})
