"""Where the package finds its parameter data (``vehicle/``) and templates.

The data live at the repository top level (design card). ``NU_EXUDYN_ROOT`` overrides the root, e.g. for
a non-editable install next to a copy of ``vehicle/``.
"""
import os
from pathlib import Path


def project_root() -> Path:
    env = os.environ.get("NU_EXUDYN_ROOT")
    if env:
        return Path(env)
    return Path(__file__).resolve().parents[2]


def vehicle_dir() -> Path:
    return project_root() / "vehicle"


def templates_dir() -> Path:
    return project_root() / "templates"
