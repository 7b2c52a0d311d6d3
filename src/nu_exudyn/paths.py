"""Where the package finds its parameter data (``vehicle/``) and templates, and a user's own data.

The data live at the repository top level (design card). Three ways to reach them, first match wins:

1. ``NU_EXUDYN_ROOT``: a folder holding ``vehicle/`` and ``templates/`` (tests point it at a copy);
2. the checkout this module sits in (``src/nu_exudyn/`` two levels below a folder with ``pyproject.toml``
   and ``vehicle/``): an editable install reads the files you edit;
3. the copy the wheel carries as package data, ``nu_exudyn/_data/{vehicle,templates}`` (``setup.py``
   copies them in at build time), found through :mod:`importlib.resources`.

A user's own named sets (e.g. ``tyres/MY_TYRE.toml``, laid out like ``vehicle/``) are looked up first in
the folders named by ``NU_EXUDYN_DATA`` (``os.pathsep``-separated; ``nu-report --data-dir DIR`` sets it,
so worker processes see it too), then in the package's ``vehicle/``.
"""
from contextlib import contextmanager
from importlib import resources
import os
from pathlib import Path

from .errors import InputError

DATA_ENV = "NU_EXUDYN_DATA"
CACHE_ENV = "NU_EXUDYN_CACHE"
ROOT_ENV = "NU_EXUDYN_ROOT"
PACKAGED = "_data"


def _checkout() -> Path | None:
    root = Path(__file__).resolve().parents[2]
    if (root / "pyproject.toml").is_file() and (root / "vehicle").is_dir():
        return root
    return None


def _packaged() -> Path:
    # An installed wheel is unpacked on disk, so the resource root is a real folder; a zipped install
    # would need as_file() around every glob and is not supported.
    return Path(str(resources.files("nu_exudyn").joinpath(PACKAGED)))


def project_root() -> Path:
    """The folder holding ``vehicle/`` and ``templates/`` (see the module docstring for the order)."""
    env = os.environ.get(ROOT_ENV)
    if env:
        return Path(env)
    return _checkout() or _packaged()


def vehicle_dir() -> Path:
    return project_root() / "vehicle"


def templates_dir() -> Path:
    return project_root() / "templates"


def user_data_dirs() -> list[Path]:
    """The user's data folders from ``NU_EXUDYN_DATA``, in order; each must exist."""
    dirs = []
    for part in os.environ.get(DATA_ENV, "").split(os.pathsep):
        if not part:
            continue
        d = Path(part).expanduser()
        if not d.is_dir():
            raise InputError(DATA_ENV, part, "data folder does not exist")
        dirs.append(d)
    return dirs


def data_dirs() -> list[Path]:
    """Every folder a named set is looked up in: the user's, then the package's ``vehicle/``."""
    return user_data_dirs() + [vehicle_dir()]


def data_names(kind: str, suffix: str) -> list[str]:
    """Names of the ``KIND/*SUFFIX`` sets over every data folder (``kind=""``: the folder itself)."""
    return sorted({p.stem for d in data_dirs() for p in (d / kind).glob(f"*{suffix}")})


def find_data(kind: str, name: str, suffix: str, what: str) -> Path:
    """``KIND/NAME+SUFFIX`` from the first data folder that has it, else an InputError naming the known
    sets and every folder looked in (``what``: the field the error names, e.g. ``tyre``)."""
    looked = []
    for d in data_dirs():
        folder = d / kind
        candidate = folder / f"{name}{suffix}"
        if candidate.is_file():
            return candidate
        looked.append(str(folder))
    known = ", ".join(data_names(kind, suffix)) or "none"
    raise InputError(what, name, f"unknown {what} set; known: {known}; looked in: {', '.join(looked)} "
                     f"(add a folder with --data-dir or ${DATA_ENV})")


@contextmanager
def using_data_dir(path):
    """Put ``path`` (None: nothing) first in ``NU_EXUDYN_DATA`` for the duration, e.g. for ``--data-dir``;
    through the environment, so that worker processes look there too."""
    if path is None:
        yield
        return
    if not Path(path).is_dir():
        raise InputError("--data-dir", path, "not a folder")
    old = os.environ.get(DATA_ENV)
    os.environ[DATA_ENV] = os.pathsep.join([str(Path(path).resolve())] + ([old] if old else []))
    try:
        yield
    finally:
        if old is None:
            os.environ.pop(DATA_ENV, None)
        else:
            os.environ[DATA_ENV] = old


def cache_dir() -> Path | None:
    """The result cache's folder from ``NU_EXUDYN_CACHE`` (the pipeline sets it for its run, so worker
    processes see it too), or None: lower layers (rigs) keep shared states on disk only when it is set."""
    env = os.environ.get(CACHE_ENV)
    return Path(env) if env else None


@contextmanager
def using_cache_dir(path):
    """``NU_EXUDYN_CACHE`` = ``path`` (None: unchanged) for the duration: the pipeline's cache folder
    made known to the rigs, through the environment for worker processes."""
    if path is None:
        yield
        return
    old = os.environ.get(CACHE_ENV)
    os.environ[CACHE_ENV] = str(Path(path).resolve())
    try:
        yield
    finally:
        if old is None:
            os.environ.pop(CACHE_ENV, None)
        else:
            os.environ[CACHE_ENV] = old
