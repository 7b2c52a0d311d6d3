"""The notebook surface: run a study through the cache, roll a tyre on the fixed axle, get typed
results and figures back.

    import nu_exudyn as nu
    res = nu.run("fixed-axle-runout", quick=True)      # a StudyResult (cached like the CLI's)
    res.to_frame(); res.summary; res.figure()
    fa = nu.fixed_axle("bias_ply", speed_kmh=100)      # a FixedAxleResult
    fa.scalars["Fz_pp_N"]; fa.figure(ax=my_axes)

Units: SI inside; at the public surface every quantity with a unit carries it in its name
(``speed_kmh``, ``speed_mps``, ``Fz_pp_N``, ``az_amp_mps2``), the same in arguments and table columns.
Nothing here picks a matplotlib backend: figures are ``matplotlib.figure.Figure`` objects (or drawn
into the axes you pass), so a notebook keeps its own.
"""
from dataclasses import dataclass, field
import math
from pathlib import Path

import numpy as np
import pandas as pd

from .errors import InputError
from .report.columns import MACHINE_NAMES


@dataclass
class StudyResult:
    """One study's table and summary, as ``nu-report study`` writes them (data.csv, summary.json)."""

    study: object
    table: pd.DataFrame
    summary: dict
    cached: bool

    @property
    def name(self) -> str:
        return self.study.name

    @property
    def failed(self) -> bool:
        return self.summary["failed_points"] == self.summary["points"]

    def to_frame(self) -> pd.DataFrame:
        """A copy of the table (one row per operating point, units in the column names)."""
        return self.table.copy()

    def figure(self):
        """The study's thesis-style figure (a new matplotlib Figure; the backend is left alone)."""
        from .report.figures import study_figure
        return study_figure(self.table, self.study, self.summary)

    def save(self, out) -> Path:
        """Write OUT/NAME/{data.csv, figure.png, summary.json} like the CLI; returns the folder."""
        from .output import check_can_create_dir
        from .pipeline.runner import StudyRun, write_study
        check_can_create_dir(out, "out")
        return write_study(Path(out), StudyRun(self.study, self.table, self.summary, self.cached,
                                               self.summary.get("cache_key", "")))


def run(name: str, quick: bool = False, cache_dir=None, cache: bool = True, refresh: bool = False,
        jobs=None, tyre=None) -> StudyResult:
    """Run study ``name`` (``nu.STUDIES``), served from the result cache when nothing changed.

    ``cache_dir``: the cache folder (default: $NU_EXUDYN_CACHE, else ``.nu_cache`` in the current folder,
    the CLI's default); ``cache=False``: no cache at all; ``refresh``: simulate anew and store.
    ``jobs``: worker processes (default all cores); ``tyre``: a tyre set name or path instead of the
    study's. Raises InputError on bad input before anything is simulated.
    """
    from .pipeline.cache import ResultCache, default_cache_dir
    from .pipeline.runner import run_cached
    from .studies import get_study
    study = get_study(name)
    store = None
    if cache:
        store = ResultCache(Path(cache_dir) if cache_dir is not None else default_cache_dir(Path("reports")))
    r = run_cached(study, quick, jobs, tyre, store, refresh)
    return StudyResult(study, r.df, r.summary, r.cached)


@dataclass
class FixedAxleResult:
    """A tyre rolled at constant speed on the fixed axle until two revolutions repeat.

    ``scalars``: peak-to-peak, mean and harmonics h1..h4 of Fx, Fz on the rim [N] (as ``steady_rolling``);
    ``steady``: the steady state reached (its last run and the analysed window of revolutions)."""

    tyre: object
    nonuniformity: object
    speed_kmh: float
    tyre_model: str
    scalars: dict
    steady: object = field(repr=False)

    def revolutions(self) -> pd.DataFrame:
        """The analysed steady-state revolutions: angle from the window's start [deg], the tyre rotation
        angle phi in [0, 360) as a uniformity machine records it [deg], and the rim forces [N]."""
        res = self.steady.result
        phi = np.asarray(res["phi"], float)
        start, end = self.steady.window_rad
        keep = (phi >= start) & (phi <= end)
        out = {"angle_deg": np.degrees(phi[keep] - start), "phi_deg": np.degrees(phi[keep]) % 360.0}
        for k in ("Fx", "Fz"):
            out[f"{k}_{res.units[k]}"] = np.asarray(res[k], float)[keep]
        return pd.DataFrame(out)

    def figure(self, ax=None):
        """Fx and Fz on the rim over the steady-state revolutions (those the scalars are taken from).

        ``ax``: two axes to draw into (Fx, Fz); default a new ``matplotlib.figure.Figure``. Returns the
        figure."""
        return plot_fixed_axle(self, ax)


def fixed_axle(tyre="bias_ply", speed_kmh: float = 100.0, nonuniformity=None,
               tyre_model: str = "single_point", n_rev: int = 2) -> FixedAxleResult:
    """Roll ``tyre`` (a name, a path or TyreParams) with ``nonuniformity`` (a Nonuniformity, a catalogue
    name, or None for 2.5 mm first-harmonic runout) at ``speed_kmh`` on the fixed axle."""
    from .models.catalogue import named_nonuniformity
    from .models.contact import ContactLaw
    from .models.nonuniformity import Nonuniformity
    from .models.tyre_body import check_tyre_model
    from .params.tyre import load_tyre
    from .rigs.fixed_axle import ORDERS, make_rig
    from .rigs.steady import steady_point, with_rule
    speed = float(speed_kmh)
    if not (math.isfinite(speed) and speed > 0):
        raise InputError("fixed_axle", "speed_kmh", f"must be a finite speed > 0 km/h, got {speed_kmh!r}")
    params = load_tyre(tyre)
    check_tyre_model(tyre_model)
    if nonuniformity is None:
        nonuniformity = Nonuniformity.first_harmonic_runout(2.5e-3)
    elif isinstance(nonuniformity, str):
        nonuniformity = named_nonuniformity(nonuniformity, params)
    rig = make_rig(ContactLaw(params, nonuniformity), params.Iw_nonuniformity_kgm2, speed / 3.6, tyre_model)
    # the same steady state as steady_rolling (its scalars), kept so the plot shows those revolutions
    st = steady_point(rig, with_rule(rig, n_rev=n_rev))
    return FixedAxleResult(params, nonuniformity, speed, tyre_model, st.scalars(ORDERS), st)


def plot_fixed_axle(result: FixedAxleResult, ax=None):
    """The fixed-axle rig plot: Fx and Fz on the rim over the steady-state revolutions, the uniformity
    machine's names (TFV, RFV) beside the peak-to-peak. ``ax``: two axes (Fx, Fz), else a new Figure."""
    if ax is None:
        from matplotlib.figure import Figure
        fig = Figure(figsize=(7, 5))
        ax = fig.subplots(2, 1, sharex=True)
    else:
        fig = ax[0].figure
    rev = result.revolutions()
    for a, k in zip(ax, ("Fx", "Fz")):
        col = f"{k}_N"
        a.plot(rev["angle_deg"], rev[col])
        a.set_ylabel(f"{k} on the rim [N]")
        a.set_title(f"{k} peak-to-peak ({MACHINE_NAMES[k]}) {result.scalars[f'{k}_pp_N']:.1f} N", fontsize=8)
    ax[-1].set_xlabel("tyre rotation angle [deg] over the steady-state revolutions")
    label = getattr(result.nonuniformity, "label", "") or "uniform"
    fig.suptitle(f"Fixed axle, {result.tyre.name} ({result.tyre_model}), V = {result.speed_kmh:g} km/h, "
                 f"{label}", fontsize=9)
    fig.tight_layout()
    return fig
