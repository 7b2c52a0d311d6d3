"""The uniform car's rolling equilibria on disk, shared across processes and runs (issue 15).

:func:`~.full_vehicle.rolling_equilibrium` settles the car for seconds of simulated time per speed; it is
the one cost of a full-vehicle point that the twin start does not remove, and every process (each worker
of a ``--jobs`` run, each ``nu-report`` run) paid it again. Here it is stored once per key.

The key hashes (canonical JSON) everything the equilibrium reads: the vehicle file and its damper
curves, the tyre file (its content hash), the Magic-Formula file, the load case, the front-left tyre body, the speed, the step, the
settling time, the source of the code that computes it (``vehicle/``, ``models/``, ``params/``,
``driver/`` and the full-vehicle rig modules) and the Exudyn and numpy versions: a change of any of them
is a new key, so a stale entry is never served (it stays on disk until the cache folder is cleared).

An entry is ``ROOT/equilibria/kk/KEY.npz`` (numpy arrays only, no pickle), written atomically (temporary
file, rename); it records its own key parts, and one that does not load or whose parts differ is ignored
and recomputed. ROOT is the result cache's folder (``pipeline.cache``): passed in, or ``NU_EXUDYN_CACHE``
(:func:`~nu_exudyn.paths.cache_dir`, which the pipeline sets for its run); None: memory only.
"""
from functools import lru_cache
import hashlib
import json
import math
import os
from pathlib import Path
import tempfile
import zipfile

import numpy as np

from ..driver.controllers import PIDState
from ..paths import cache_dir

PACKAGE_DIR = Path(__file__).resolve().parents[1]
#: the code an equilibrium depends on (package-relative): the car, its tyres, data, driver and this rig
CODE = ("vehicle", "models", "params", "driver", "rigs/full_vehicle.py", "rigs/full_vehicle_start.py",
        "rigs/equilibrium_store.py")
SUBDIR = "equilibria"


@lru_cache(maxsize=1)
def code_hash() -> str:
    h = hashlib.sha256()
    for part in CODE:
        path = PACKAGE_DIR / part
        for f in sorted(path.rglob("*.py")) if path.is_dir() else [path]:
            h.update(f.relative_to(PACKAGE_DIR).as_posix().encode() + b"\0" + f.read_bytes() + b"\0")
    return h.hexdigest()[:16]


def _file_hash(path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()[:16]


def key_parts(speed_kmh: float, case: str, tyre_params, tyre_model: str, settle_s: float, step_s: float,
              vehicle_file, mf_file, damper_files=()) -> dict:
    """Everything an equilibrium reads (module docstring); ``damper_files``: the damper curves the
    vehicle's struts look up."""
    import exudyn
    return {"speed_kmh": float(speed_kmh), "case": case, "tyre": tyre_params.content_hash,
            "tyre_model": tyre_model, "settle_s": float(settle_s), "step_s": float(step_s),
            "vehicle": _file_hash(vehicle_file), "magic_formula": _file_hash(mf_file),
            "dampers": {Path(f).name: _file_hash(f) for f in sorted(damper_files)}, "code": code_hash(),
            "exudyn": exudyn.__version__, "numpy": np.__version__}


def key_of(parts: dict) -> str:
    return hashlib.sha256(json.dumps(parts, sort_keys=True).encode()).hexdigest()[:32]


def store_root(root=None):
    """ROOT/equilibria of the given cache folder, else of ``NU_EXUDYN_CACHE``; None: no disk store."""
    base = Path(root) if root is not None else cache_dir()
    return None if base is None else base / SUBDIR


def _path(root: Path, key: str) -> Path:
    return Path(root) / key[:2] / f"{key}.npz"


def _write(root: Path, parts: dict, arrays: dict) -> Path:
    """The entry of ``parts``: its arrays and the parts themselves, written atomically."""
    path = _path(root, key_of(parts))
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            np.savez(f, parts=np.array(json.dumps(parts, sort_keys=True)), **arrays)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def _read(root: Path, parts: dict):
    """{name: array} of the entry of ``parts``, or None (absent, damaged, or recorded for other parts)."""
    path = _path(root, key_of(parts))
    if not path.is_file():
        return None
    try:
        with open(path, "rb") as f, np.load(f, allow_pickle=False) as z:
            if json.loads(str(z["parts"])) != json.loads(json.dumps(parts, sort_keys=True)):
                return None
            return {k: np.array(z[k]) for k in z.files if k != "parts"}
    except (OSError, EOFError, ValueError, KeyError, IndexError, zipfile.BadZipFile):
        return None


def save(root: Path, parts: dict, state, Omega_radps: float, settle_s: float, wall_s: float) -> Path:
    """Write one equilibrium (a :class:`~nu_exudyn.vehicle.rolling_car.CarState`) atomically."""
    d = state.drive
    arrays = {f"system_{i}": np.asarray(x, float) for i, x in enumerate(state.system)}
    arrays.update(tyre_names=np.array(list(state.tyres), dtype="U8"),
                  tyre_states=np.array([state.tyres[n] for n in state.tyres], float),
                  drive=np.array([] if d is None else
                                 [d.integral, math.nan if d.last_measurement is None else d.last_measurement,
                                  d.derivative], float),
                  scalars=np.array([Omega_radps, settle_s, wall_s], float))
    return _write(root, parts, arrays)


def load(root: Path, parts: dict):
    """(CarState, Omega [rad/s], settle_s, wall_s) of the entry for ``parts``, or None (absent, damaged,
    or recorded for other parts)."""
    from ..vehicle.rolling_car import CarState
    z = _read(root, parts)
    if z is None:
        return None
    try:
        n = sum(1 for k in z if k.startswith("system_"))
        system = tuple(np.array(z[f"system_{i}"], float) for i in range(n))
        tyres = {str(name): tuple(float(x) for x in s) for name, s in zip(z["tyre_names"], z["tyre_states"])}
        dv = z["drive"]
        drive = None if dv.size == 0 else PIDState(float(dv[0]), None if math.isnan(dv[1]) else float(dv[1]),
                                                    float(dv[2]))
        Omega, settle_s, wall_s = (float(x) for x in z["scalars"])
    except (ValueError, KeyError, IndexError, TypeError):
        return None
    return CarState(system=system, tyres=tyres, drive=drive), Omega, settle_s, wall_s


def save_arrays(root: Path, parts: dict, arrays: dict) -> Path:
    """Write named float arrays (e.g. the twin's matrices at a speed) under the key of ``parts``."""
    return _write(root, parts, {k: np.asarray(v, float) for k, v in arrays.items()})


def load_arrays(root: Path, parts: dict):
    """{name: array} stored by :func:`save_arrays` for ``parts``, or None (absent, damaged, other parts)."""
    z = _read(root, parts)
    return None if z is None else {k: np.asarray(v, float) for k, v in z.items()}
