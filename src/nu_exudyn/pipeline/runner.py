"""Run studies through the cache: simulate what changed, reuse the rest, write each study's folder."""
from dataclasses import dataclass
from pathlib import Path
import shutil
import time

import pandas as pd

from ..output import atomic_dir, write_json
from ..params.tyre import load_tyre
from ..paths import using_cache_dir
from ..studies import get_study, run_study
from ..studies.kinds import kind_of
from ..studies.run import study_summary
from .cache import ResultCache, cache_key
from .executor import any_retried, map_points
from .point_cache import point_cached, points_of


@dataclass
class StudyRun:
    study: object
    df: pd.DataFrame
    summary: dict
    cached: bool
    key: str

    @property
    def failed(self) -> bool:
        """A study failed when none of its points ran or its figure could not be drawn (partial
        failures are reported, not fatal)."""
        return self.summary["failed_points"] == self.summary["points"] or "figure_error" in self.summary


def run_cached(study, quick: bool, jobs=None, tyre=None, cache: ResultCache | None = None,
               refresh: bool = False, progress=None, inputs: dict | None = None) -> StudyRun:
    """One study: from ``cache`` when its key is there (unless ``refresh``), else simulated and stored.
    ``inputs`` (study name -> table): finished tables that a study reading others (``depends_on``) uses
    instead of looking them up or simulating them again.

    Raises InputError on bad input before anything is simulated or written. A table with failed points
    is not stored, so the next run retries them.
    """
    params = load_tyre(tyre or study.tyre)
    stats = {}
    # the rigs keep states shared across points (the car's rolling equilibria) in the same folder
    with using_cache_dir(cache.root if cache is not None else None):
        df, wall, cached, key = _table(study, quick, jobs, tyre, cache, refresh, progress, inputs, stats)
    # the kind's summary (resonances: eigen-analyses) is part of the entry when JSON brings it back as it was
    summary = stats.get("summary") or study_summary(study, df, params)
    summary.update({"study": study.name, "figure": study.figure, "title": study.title, "kind": study.kind,
                    "quick": quick, "tyre": params.name, "tyre_file": params.source_file,
                    "tyre_description": params.description, "wall_s": wall, "cached": cached,
                    "cache_key": key,
                    "simulated_points": 0 if cached else _simulated(stats, summary["points"])})
    return StudyRun(study, df, summary, cached, key)


def _simulated(stats: dict, points: int) -> int:
    """Points simulated in this run: those the cache per point did not serve (a kind that runs no
    points through it, e.g. a table computed from others, computed all of its rows)."""
    if stats.get("cached_points", 0) + stats.get("simulated_points", 0) == 0:
        return points
    return stats["simulated_points"]


def _table(study, quick, jobs, tyre, cache, refresh, progress, inputs, stats=None):
    """(table, wall seconds, from the cache?, key): the cached table, else simulated and stored.
    ``stats`` (a dict) receives the points simulated and served by the cache per point."""
    key, parts = cache_key(study, quick, tyre)
    hit = None if cache is None or refresh else cache.get(key)
    if hit is not None:
        df, meta = hit
        if stats is not None and isinstance(meta.get("summary"), dict):
            stats["summary"] = meta["summary"]
        return df, meta.get("wall_s", 0.0), True, key
    inputs = dependency_tables(study, quick, jobs, tyre, cache, refresh, progress, inputs)
    t0 = time.time()
    # the study's key moved: its points that did not are served from the cache per point
    mapper = point_cached(study, quick, tyre, points_of(cache), refresh, map_points)
    df = run_study(study, quick=quick, jobs=jobs, tyre=tyre,
                   progress=progress.points(study.name) if progress else None,
                   inputs=inputs, map_points=mapper)
    wall = round(time.time() - t0, 2)
    if stats is not None:
        stats.update(getattr(mapper, "stats", {}))
    # a table is kept unless a point failed for the machine's reasons (executor.retried): those rerun
    if cache is not None and not any_retried(df):
        summary = study_summary(study, df, load_tyre(tyre or study.tyre))
        if stats is not None:
            stats["summary"] = summary
        cache.put(key, df, {"study": study.name, "quick": quick, "wall_s": wall, "parts": parts,
                            **({"summary": summary} if _json_exact(summary) else {})})
    return df, wall, False, key


def _json_exact(v) -> bool:
    """Does JSON bring ``v`` back with the same types (no tuples, numpy ints, objects)?"""
    if v is None or isinstance(v, (str, bool, float)) or type(v) is int:
        return True
    if isinstance(v, list):
        return all(_json_exact(x) for x in v)
    if isinstance(v, dict):
        return all(isinstance(k, str) and _json_exact(x) for k, x in v.items())
    return False


def dependency_tables(study, quick, jobs=None, tyre=None, cache=None, refresh=False, progress=None,
                      inputs=None) -> dict:
    """The tables of the studies ``study`` depends on: from ``inputs`` (finished in this run), else from
    ``cache`` or simulated now with the same refresh (``--cache-dir``, ``--no-cache``). The pipeline
    hands them over: a study never looks them up itself."""
    tables = dict(inputs or {})
    for name in kind_of(study).depends_on(study):
        if name not in tables:
            tables[name] = _table(get_study(name), quick, jobs, tyre, cache, refresh, progress, tables)[0]
    return tables


def simulate(study, quick: bool = False, jobs=None, tyre=None, progress=None, inputs=None):
    """:func:`nu_exudyn.studies.run_study` with the pipeline's executor (``jobs`` processes or a dask
    backend; failed points become rows): the front door's ``run_study``."""
    return run_study(study, quick, jobs, tyre, progress, inputs, map_points=map_points)


def write_study(out: Path, run: StudyRun, cache: ResultCache | None = None) -> Path:
    """OUT/NAME/{data.csv, figure.png, summary.json}, atomically. With ``cache``, the figure of a
    table is drawn once per (study key, drawing code) and then copied, as the table is kept: unless a
    point failed for the machine's reasons (``executor.retried``, rerun next time); a table the cache
    served is its entry's data.csv, copied."""
    final = Path(out) / run.study.name
    with atomic_dir(final) as tmp:
        if run.cached and cache is not None and cache.table_file(run.key).is_file():
            shutil.copyfile(cache.table_file(run.key), tmp / "data.csv")
        else:
            run.df.to_csv(tmp / "data.csv", index=False)
        scalars = _scalar_rows(run.df)
        if scalars is not None:
            scalars.to_csv(tmp / "summary.csv", index=False)
        stored = cache.figure(run.key) if cache is not None and not any_retried(run.df) else None
        if stored is not None and stored.is_file():
            shutil.copyfile(stored, tmp / "figure.png")
        elif _draw(run, tmp / "figure.png") and stored is not None:
            cache.put_figure(run.key, tmp / "figure.png")
        write_json(tmp / "summary.json", run.summary)
    return final


def _draw(run: StudyRun, path: Path) -> bool:
    """The study's figure into ``path`` (a placeholder naming the error if it fails: False)."""
    from ..report.figures import study_figure
    from ..report.plotting import save
    try:
        fig, ok = study_figure(run.df, run.study, run.summary), True
    except Exception as exc:  # noqa: BLE001 - one study's broken figure must not sink the report
        run.summary["figure_error"] = f"{type(exc).__name__}: {exc}".replace("\n", " ")[:300]
        fig, ok = _placeholder(run.summary["figure_error"]), False
    save(fig, path)
    return ok


def _scalar_rows(df):
    """The scalar metrics of a tidy long table (``quantity, x, y, unit``: the rows without x), as
    ``summary.csv`` beside data.csv (issue 7); None for other tables."""
    if not {"quantity", "x", "y", "unit"} <= set(df.columns):
        return None
    rows = df[df["x"].isna()]
    keep = [c for c in ("load_state", "variant", "status", "quantity", "y", "unit", "thesis_value") if c in rows]
    return rows[keep].rename(columns={"y": "value"})


def _placeholder(message: str):
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 1.5))
    ax.axis("off")
    ax.text(0.01, 0.5, f"figure failed: {message}", fontsize=8, wrap=True, va="center")
    return fig


def run_studies(names, out: Path, quick: bool, jobs=None, cache: ResultCache | None = None,
                refresh: bool = False, progress=None, tyre=None) -> list[StudyRun]:
    """Every named study, in order, each written to OUT/NAME/ as soon as it is done."""
    studies = [get_study(n) for n in names]      # unknown names fail before any work
    for s in studies:
        load_tyre(tyre or s.tyre)                 # and so do bad parameter files
    runs = []
    for s in studies:
        run = run_cached(s, quick, jobs, tyre, cache, refresh, progress, inputs={r.study.name: r.df for r in runs})
        where = write_study(out, run, cache)
        if progress:
            progress.done(s.name, run.summary["points"], run.summary["failed_points"],
                          run.summary["wall_s"], run.cached, str(where), run.summary["simulated_points"])
        runs.append(run)
    return runs
