"""The cache per operating point: editing one profile, one tyre file or one speed reruns only the points
that read it.

A point's key hashes (canonical JSON) the study kind, the point function's name, the point itself, what
the kind says decides it besides (``StudyKind.point_identity``: by default the study with its grids left
out), the tyre set's name and the contents of every file the point reads (``StudyKind.point_files``, plus
the tyre files), the package version and source hash, the Exudyn/numpy/scipy versions and the default
solver settings (the same :func:`cache.versions` as the study key: a code change reruns everything).

An entry is one file ``ROOT/points/kk/KEY.json``: a first line of metadata recording the sha256 of the
rest, the point's row as JSON (tuples and numpy arrays tagged, so the row comes back as it was made).
Written atomically (temporary file, rename); one whose checksum no longer matches is discarded and the
point recomputed. A failed point is stored as the point's result, except a failure of the machine's
(``executor.RETRIED_FAILURES``: its wall-clock limit, a lost worker), which the next run retries.

The study-level cache (``cache.ResultCache``) stays the fast path for an unchanged study; this one
serves the points of a study whose key moved.
"""
from functools import partial
import hashlib
import json
import os
from pathlib import Path
import tempfile

import numpy as np

from ..params.tyre import tyre_files
from ..studies.kinds import kind_of
from .cache import _file_id, versions
from .executor import retried


class NotStorable(TypeError):
    """A row holding a value the JSON encoding cannot bring back exactly: the point is not stored."""


def _encode(v):
    if isinstance(v, (str, bool)) or v is None:
        return v
    if isinstance(v, (int, float)) and type(v) in (int, float):
        return v
    if isinstance(v, np.bool_):
        return bool(v)
    if isinstance(v, np.integer):
        return int(v)
    if isinstance(v, np.floating):
        return float(v)
    if isinstance(v, tuple):
        return {"__tuple__": [_encode(x) for x in v]}
    if isinstance(v, list):
        return [_encode(x) for x in v]
    if isinstance(v, dict) and all(isinstance(k, str) for k in v) and not ({"__tuple__", "__ndarray__"} & set(v)):
        return {k: _encode(x) for k, x in v.items()}
    if isinstance(v, np.ndarray) and v.dtype.kind in "biuf":
        return {"__ndarray__": [_encode(x) for x in v.ravel().tolist()], "dtype": v.dtype.str, "shape": list(v.shape)}
    raise NotStorable(f"{type(v).__name__} value")


def _decode(v):
    if isinstance(v, list):
        return [_decode(x) for x in v]
    if isinstance(v, dict):
        if "__tuple__" in v:
            return tuple(_decode(x) for x in v["__tuple__"])
        if "__ndarray__" in v:
            return np.array(v["__ndarray__"], dtype=np.dtype(v["dtype"])).reshape(v["shape"])
        return {k: _decode(x) for k, x in v.items()}
    return v


def _fn_name(fn) -> str:
    f = fn.func if isinstance(fn, partial) else fn
    owner = f if hasattr(f, "__qualname__") else type(f)
    return f"{owner.__module__}.{owner.__qualname__}"


class PointCache:
    """Entries ``ROOT/kk/KEY.json``. ``warn(line)``: how a discarded entry is said."""

    def __init__(self, root: Path, warn=None):
        from .cache import _to_stderr
        self.root = Path(root)
        self.warn = warn or _to_stderr

    def _file(self, key: str) -> Path:
        return self.root / key[:2] / f"{key}.json"

    def get(self, key: str):
        """The stored row of ``key``, or None (absent; damaged entries are removed and said)."""
        path = self._file(key)
        try:
            raw = path.read_bytes()
        except FileNotFoundError:
            return None
        except OSError as exc:
            return self._discard(path, key, f"unreadable ({exc})")
        head, _, body = raw.partition(b"\n")
        try:
            meta = json.loads(head)
            if hashlib.sha256(body).hexdigest() != meta["row_sha256"]:
                return self._discard(path, key, "row checksum differs from the recorded one")
            return _decode(json.loads(body))
        except (ValueError, TypeError, KeyError) as exc:
            return self._discard(path, key, f"unreadable ({type(exc).__name__})")

    def _discard(self, path, key, problem):
        path.unlink(missing_ok=True)
        self.warn(f"cache: point entry {key[:12]} is damaged ({problem}): discarded, recomputing")
        return None

    def put(self, key: str, row: dict, meta: dict) -> bool:
        """Store ``row`` (False, nothing written, when it holds a value JSON cannot bring back)."""
        try:
            body = json.dumps(_encode(row), sort_keys=False, allow_nan=True).encode()
        except NotStorable:
            return False
        head = json.dumps({**meta, "key": key, "row_sha256": hashlib.sha256(body).hexdigest()}, default=str).encode()
        path = self._file(key)
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{key[:8]}.", dir=path.parent)
        try:
            with os.fdopen(fd, "wb") as f:
                f.write(head + b"\n" + body)
            os.chmod(tmp, 0o644)
            os.replace(tmp, path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
        return True


def points_of(cache) -> PointCache | None:
    """The cache per point under a study cache's root (``ROOT/points/``); None without a cache."""
    return None if cache is None else PointCache(cache.root / "points", cache.warn)


class _FileHashes:
    """sha256 of each file's contents, read once per study run."""

    def __init__(self):
        self.seen = {}

    def __call__(self, files) -> dict:
        out = {}
        for p in files:
            p = Path(p)
            if p not in self.seen:
                self.seen[p] = hashlib.sha256(p.read_bytes()).hexdigest()
            out[_file_id(p)] = self.seen[p]
        return out


def point_key(study, point, fn, quick: bool, tyre=None, hashes=None) -> tuple[str, dict] | None:
    """(key, parts) of one operating point of ``study``; None when the point cannot be named
    reproducibly (its repr holds a memory address), so it is never looked up."""
    from ..rigs.fixed_axle import SolverSettings
    text = repr(point)
    if " at 0x" in text:
        return None
    kind = kind_of(study)
    hashes = hashes or _FileHashes()
    files = list(tyre_files(tyre or study.tyre)) + list(kind.point_files(study, point, tyre))
    parts = {"kind": kind.name, "fn": _fn_name(fn), "point": text, "identity": kind.point_identity(study, point, quick),
             "tyre": str(tyre or study.tyre), "files": hashes(dict.fromkeys(files)), "versions": versions(),
             "solver": SolverSettings().as_dict()}
    blob = json.dumps(parts, sort_keys=True, default=str)
    return hashlib.sha256(blob.encode()).hexdigest()[:32], parts


def point_cached(study, quick: bool, tyre, store: PointCache | None, refresh: bool, map_points):
    """A point mapper (``RunContext.map_points``) for ``study``'s points: each point is served from
    ``store`` when its key is there (not when ``refresh``), the rest go to ``map_points`` (the executor),
    and every point is stored but those whose failure was the machine's (``executor.retried``). ``store`` None: ``map_points`` itself.

    ``stats`` (attribute of the returned mapper): points served and simulated, for the caller's summary."""
    if store is None:
        return map_points

    def mapper(fn, grid, jobs=None, label="", progress=None):
        grid = list(grid)
        hashes = _FileHashes()
        keys = [point_key(study, p, fn, quick, tyre, hashes) for p in grid]
        rows = [None] * len(grid)
        if not refresh:
            for i, k in enumerate(keys):
                if k is not None:
                    rows[i] = store.get(k[0])
        todo = [i for i, r in enumerate(rows) if r is None]
        hits = len(grid) - len(todo)
        mapper.stats["cached_points"] += hits
        mapper.stats["simulated_points"] += len(todo)
        if progress and hits:
            progress(hits, len(grid))
        shifted = (lambda done, total, *rest: progress(hits + done, len(grid), *rest)) if progress else None
        fresh = map_points(fn, [grid[i] for i in todo], jobs, label, shifted) if todo else []
        for i, row in zip(todo, fresh):
            rows[i] = row
            if keys[i] is not None and not retried(row):
                store.put(keys[i][0], row, {"study": study.name, "kind": keys[i][1]["kind"], "point": keys[i][1]["point"]})
        return rows

    mapper.stats = {"cached_points": 0, "simulated_points": 0}
    return mapper
