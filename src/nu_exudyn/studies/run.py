"""Run a study into a tidy table (one row per operating point, units in the column names).

The kind (``kinds.kind_of``) does the work; this module is the entry point. It knows no pipeline: the
caller injects the point mapper (the pipeline passes its executor: processes, dask) and the tables of
the studies a study depends on (the pipeline takes them from its cache or runs them).
"""
import pandas as pd

from ..params.tyre import load_tyre, TyreParams
from .definitions import Study, get_study
from .kinds import RunContext, kind_of


def in_process(fn, grid, jobs=None, label: str = "", progress=None) -> list:
    """The simplest point mapper: one point after another in this process, a failure raises. The
    pipeline's executor (processes or dask, failed points as rows) is what production runs inject."""
    out = []
    for p in grid:
        out.append({"status": "ok", "error": "", **fn(p)})
        if progress:
            progress(len(out), len(grid))
    return out


def run_study(study: Study, quick: bool = False, jobs=None, tyre: str | None = None, progress=None,
              inputs: dict | None = None, map_points=None) -> pd.DataFrame:
    """Simulate every point of ``study`` and return its table. ``tyre`` overrides the study's set;
    ``inputs`` (study name -> table) hands a study that reads others (conclusions) their tables: any
    it lacks are run here with the same arguments. ``map_points`` runs the points (default
    :func:`in_process`)."""
    map_points = map_points or in_process
    kind = kind_of(study)
    inputs = dict(inputs or {})
    for name in kind.depends_on(study):
        if name not in inputs:
            inputs[name] = run_study(get_study(name), quick, jobs, tyre, None, inputs, map_points)
    params = load_tyre(tyre or study.tyre)
    ctx = RunContext(quick=quick, map_points=map_points, jobs=jobs, tyre=tyre, progress=progress,
                     inputs={n: inputs[n] for n in kind.depends_on(study)})
    df = kind.run(study, params, ctx)
    df.insert(0, "tyre", params.name)
    return df


def study_summary(study: Study, df: pd.DataFrame, tyre: TyreParams | None = None) -> dict:
    """Scalars a reader wants beside the curve (predictions of the linear model, failed points), and
    typed records (``resonances``) where the kind has them."""
    params = tyre or load_tyre(study.tyre)
    out = {"points": int(len(df)), "failed_points": int((df["status"] != "ok").sum())}
    out.update(kind_of(study).summary(study, df, params))
    return out
