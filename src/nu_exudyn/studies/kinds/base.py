"""What a study kind declares: its grid, how it runs (points, table), its summary, the files it reads,
its figure, caption and the report part it belongs to.

A study (``definitions.Study``) is frozen data naming its kind; the kind is the code. Nothing outside
``studies/kinds`` asks a study which kind it is: it asks the kind (``kind_of(study)``).
"""
from dataclasses import dataclass, field, replace
from typing import Callable

import pandas as pd

from ...params.tyre import TyreParams

KMH = 1 / 3.6
#: the Study fields that only say which operating points run (a point's result does not depend on them)
GRID_FIELDS = ("speeds_kmh", "quick_speeds_kmh", "speeds_mps", "freqs_hz", "quick_freqs_hz", "radius_offsets_mm",
               "quick_radius_offsets_mm")


def grid_range(start, stop, step) -> tuple:
    """start, start + step, ..., stop (rounded to 1e-9 so that grid values print and compare cleanly)."""
    n = int(round((stop - start) / step))
    return tuple(round(start + i * step, 9) for i in range(n + 1))


@dataclass(frozen=True)
class RunContext:
    """What the caller hands a kind for one run. ``map_points(fn, grid, jobs, label, progress)`` runs
    operating points (the pipeline's executor: processes or dask; failed points become rows with
    status/error); ``inputs`` are the finished tables of the studies it depends on, by name."""
    quick: bool
    map_points: Callable
    jobs: object = None
    tyre: str | None = None
    progress: Callable | None = None
    inputs: dict = field(default_factory=dict)

    def points(self, fn, grid, label: str, cost: Callable | None = None) -> list:
        """``fn`` over ``grid`` through ``map_points``, rows in grid order. ``cost(point)``: an estimate of
        a point's CPU seconds (for the order only): the points are handed out most expensive first
        (longest processing time first), so that a study ends on short points and no core idles while
        one long point (the ring car at walking speed: a minute) finishes alone."""
        if cost is None or len(grid) < 2:
            return self.map_points(fn, grid, self.jobs, label, self.progress)
        order = sorted(range(len(grid)), key=lambda i: -cost(grid[i]))
        rows = self.map_points(fn, [grid[i] for i in order], self.jobs, label, self.progress)
        out = [None] * len(grid)
        for i, row in zip(order, rows):
            out[i] = row
        return out


class StudyKind:
    """Defaults of a kind; a subclass sets ``name`` (the ``Study.kind`` it serves) and overrides what
    differs. ``figure`` / ``caption`` name the report's drawer and caption writer (the report holds the
    plotting code: studies import no matplotlib); ``caption`` None is the generic caption."""
    name: str = ""
    report_part: str = "further"
    figure: str | None = None
    caption: str | None = None

    def part(self, study) -> str:
        """The report part (``report.structure.PARTS`` id) the study belongs to."""
        return self.report_part

    def grid(self, study, quick: bool) -> list:
        return list(study.quick_speeds_kmh if quick else study.speeds_kmh)

    def files(self, study) -> list:
        """Data files this kind reads beyond the tyre set, the catalogue and the vehicle models'
        (``Study.parameter_files`` adds those)."""
        return []

    def point_files(self, study, point, tyre=None) -> list:
        """The data files one operating point reads: their contents are part of its key in the cache per
        point (``pipeline.point_cache``; the tyre files are always added). Default: every file the study
        reads. A kind whose points read less says so, so that editing one file reruns only its points."""
        return list(study.parameter_files(tyre))

    def point_identity(self, study, point, quick: bool) -> dict:
        """What decides a point's result besides the point itself, its files, the tyre and the code
        (JSON-able; part of its cache key). Default: the study with its speed/frequency grids left out
        (one more speed reruns only that point) and the quick flag. A kind whose point tuple says all
        (chapter 5) returns less, and its points are shared between studies."""
        return {"study": repr(replace(study, **{f: () for f in GRID_FIELDS})), "quick": quick}

    def depends_on(self, study) -> tuple:
        return tuple(study.depends_on)

    def run(self, study, params: TyreParams, ctx: RunContext) -> pd.DataFrame:
        raise NotImplementedError(f"study kind {self.name!r} does not run")

    def summary(self, study, df: pd.DataFrame, params: TyreParams) -> dict:
        return {}


class FromTables(StudyKind):
    """A kind without operating points: its table is computed from the tables of the studies it depends
    on (``compute(tables)``, study name -> table); its grid, and so its cache key, names them."""

    def grid(self, study, quick):
        return list(study.models or study.depends_on)

    def run(self, study, params, ctx):
        return self.compute({n: ctx.inputs[n] for n in self.depends_on(study)})

    def compute(self, tables: dict) -> pd.DataFrame:
        raise NotImplementedError


def inertia_of(tyre: TyreParams, which: str) -> float:
    return tyre.Iw_axle_height_kgm2 if which == "axle_height" else tyre.Iw_nonuniformity_kgm2


def first_harmonic_runout(law) -> float:
    return abs(law.nonuniformity.contact_phasor("rc", 1))
