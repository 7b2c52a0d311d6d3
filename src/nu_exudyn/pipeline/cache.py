"""Content-addressed result cache: a study's table is reused while nothing that made it has changed.

The key hashes (as canonical JSON): the study value (its frozen-dataclass repr) and the grid it runs,
the tyre override, the contents of every file ``study.parameter_files()`` names, the package version and
a hash of the package's source (all ``*.py`` except ``report/``, which only draws), the Exudyn, numpy and
scipy versions, and the default solver settings. An entry is ``ROOT/kk/KEY/{data.csv,meta.json}``,
written atomically, so a killed run never leaves a half entry; meta.json records the row count and the
checksum of data.csv, so an entry damaged afterwards (a cut file, a full disk, a hand edit) is discarded
and recomputed instead of served. CSV + JSON: no pickle.

The cache per operating point (``point_cache``) lives under the same root, in ``ROOT/points/``, and so
do the drawn figures (``ROOT/figures/``, keyed by the study key and the ``report/`` source).

Default ROOT: ``.nu_cache/`` beside the output folder (``reports/`` -> ``./.nu_cache/``, git-ignored);
``NU_EXUDYN_CACHE`` or ``--cache-dir`` override it.
"""
from functools import lru_cache
import hashlib
import io
import json
import os
from pathlib import Path
import shutil
import sys

import pandas as pd

from ..output import atomic_dir, write_json
from ..paths import project_root

PACKAGE_DIR = Path(__file__).resolve().parents[1]
TEXT_COLUMNS = ("tyre", "status", "error")     # an all-empty error column must not come back as NaN floats


def default_cache_dir(out: Path) -> Path:
    env = os.environ.get("NU_EXUDYN_CACHE")
    return Path(env) if env else Path(out).resolve().parent / ".nu_cache"


@lru_cache(maxsize=1)
def source_hash() -> str:
    h = hashlib.sha256()
    for path in sorted(PACKAGE_DIR.rglob("*.py")):
        rel = path.relative_to(PACKAGE_DIR).as_posix()
        if rel.startswith("report/"):
            continue
        h.update(rel.encode() + b"\0" + path.read_bytes() + b"\0")
    return h.hexdigest()[:16]


@lru_cache(maxsize=1)
def report_source_hash() -> str:
    """The drawing code's hash (``report/``): a figure is redrawn when it changes."""
    h = hashlib.sha256()
    for path in sorted((PACKAGE_DIR / "report").rglob("*.py")):
        h.update(path.relative_to(PACKAGE_DIR).as_posix().encode() + b"\0" + path.read_bytes() + b"\0")
    return h.hexdigest()[:16]


def _file_id(path: Path) -> str:
    """Name a parameter file independently of where the checkout lies (so a moved root keeps its cache)."""
    path = Path(path).resolve()
    try:
        return path.relative_to(project_root().resolve()).as_posix()
    except ValueError:
        return str(path)


def versions() -> dict:
    import exudyn
    import numpy
    import scipy
    from .._version import __version__
    return {"nu_exudyn": __version__, "source": source_hash(), "exudyn": exudyn.__version__,
            "numpy": numpy.__version__, "scipy": scipy.__version__, "python": "%d.%d" % sys.version_info[:2]}


def key_parts(study, quick: bool, tyre=None) -> dict:
    from ..rigs.fixed_axle import SolverSettings
    files = {_file_id(p): hashlib.sha256(Path(p).read_bytes()).hexdigest() for p in study.parameter_files(tyre)}
    return {"study": repr(study), "grid": repr(study.grid(quick)), "tyre_override": None if tyre is None else str(tyre),
            "parameter_files": files, "versions": versions(), "solver": SolverSettings().as_dict()}


def cache_key(study, quick: bool, tyre=None) -> tuple[str, dict]:
    parts = key_parts(study, quick, tyre)
    text = json.dumps(parts, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:32], parts


class ResultCache:
    """Entries ``ROOT/kk/KEY/{data.csv,meta.json}``; meta.json records the table's row count and the
    sha256 of data.csv's bytes, and :meth:`get` serves an entry only when both still match.

    ``warn(line)``: how a discarded entry is said (default: one line on stderr)."""

    def __init__(self, root: Path, warn=None):
        self.root = Path(root)
        self.warn = warn or _to_stderr

    def figure(self, key: str) -> Path:
        """Where the figure of study key ``key`` drawn by the present report code is kept (it may not
        exist yet): ``ROOT/figures/kk/FIGKEY.png``, FIGKEY hashing the study key, the source of
        ``report/`` (which the study key leaves out) and the matplotlib version."""
        import matplotlib
        text = json.dumps([key, report_source_hash(), matplotlib.__version__])
        fig = hashlib.sha256(text.encode()).hexdigest()[:32]
        return self.root / "figures" / fig[:2] / f"{fig}.png"

    def put_figure(self, key: str, png: Path):
        dest = self.figure(key)
        dest.parent.mkdir(parents=True, exist_ok=True)
        tmp = dest.with_name(f".{dest.name}.{os.getpid()}.tmp")
        shutil.copyfile(png, tmp)
        os.replace(tmp, dest)

    def _dir(self, key: str) -> Path:
        return self.root / key[:2] / key

    def table_file(self, key: str) -> Path:
        """The data.csv of entry ``key`` (checked by :meth:`get` when it served the entry)."""
        return self._dir(key) / "data.csv"

    def get(self, key: str):
        """(table, meta) of a stored, intact entry, or None. A damaged entry (cut, edited, unreadable)
        is removed and said once, so the caller recomputes and stores it afresh."""
        folder = self._dir(key)
        if not folder.exists():
            return None
        meta = None
        try:
            meta = json.loads((folder / "meta.json").read_text())
            raw = (folder / "data.csv").read_bytes()
            problem = _damage(meta, raw)
            text = _text_columns_of(meta)
            if problem is None:
                df = pd.read_csv(io.BytesIO(raw), dtype={c: str for c in text})
                if len(df) != meta["rows"]:
                    problem = f"{len(df)} rows, {meta['rows']} recorded"
        except (OSError, ValueError, TypeError, KeyError) as exc:
            problem = f"unreadable ({type(exc).__name__}: {exc})"
        if problem is not None:
            shutil.rmtree(folder, ignore_errors=True)
            study = meta.get("study", "?") if isinstance(meta, dict) else "?"
            self.warn(f"cache: entry {key[:12]} of study {study} is damaged ({problem}): discarded, recomputing")
            return None
        for col in text:
            if col in df:
                df[col] = df[col].fillna("")
        return df, meta

    def put(self, key: str, df: pd.DataFrame, meta: dict):
        with atomic_dir(self._dir(key)) as tmp:
            df.to_csv(tmp / "data.csv", index=False)
            digest = hashlib.sha256((tmp / "data.csv").read_bytes()).hexdigest()
            write_json(tmp / "meta.json", {**meta, "key": key, "rows": len(df), "data_sha256": digest,
                                           "text_columns": _text_columns(df)})


def _text_columns(df: pd.DataFrame) -> list:
    """The columns of strings only (no missing values): the CSV writes their "" as nothing, which would
    come back as NaN (an all-empty ``variant`` as a float column, whose NaN keys a groupby then drops)."""
    return [c for c in df.columns if (df[c].dtype == object or pd.api.types.is_string_dtype(df[c]))
            and df[c].map(lambda v: isinstance(v, str)).all()]


def _text_columns_of(meta) -> tuple:
    """:data:`TEXT_COLUMNS` and the text columns the entry recorded."""
    cols = meta.get("text_columns") if isinstance(meta, dict) else None
    return TEXT_COLUMNS + tuple(c for c in (cols if isinstance(cols, list) else ()) if c not in TEXT_COLUMNS)


def _damage(meta: dict, raw: bytes):
    """Why an entry's bytes do not match its record (None: they do)."""
    if "data_sha256" not in meta or "rows" not in meta:
        return "no checksum recorded"
    if hashlib.sha256(raw).hexdigest() != meta["data_sha256"]:
        return "data.csv checksum differs from the recorded one"
    return None


def _to_stderr(line: str):
    print(line, file=sys.stderr, flush=True)
