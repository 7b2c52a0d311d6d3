"""Run a study into a tidy table (one row per operating point, units in the column names)."""
from functools import partial
import math

import numpy as np
import pandas as pd

from ..models.contact import ContactLaw
from ..models import linear
from ..params.tyre import load_tyre, TyreParams
from ..rigs.fixed_axle import steady_rolling, axle_excitation
from .definitions import Study
from .executor import map_points

KMH = 1 / 3.6


def inertia_of(tyre: TyreParams, which: str) -> float:
    return tyre.Iw_axle_height_kgm2 if which == "axle_height" else tyre.Iw_nonuniformity_kgm2


def _steady_point(law, Iw, speed_kmh):
    return steady_rolling(law, Iw, speed_kmh * KMH)


def _tyre_model_point(law, Iw, point):
    tyre_model, speed_kmh = point
    return steady_rolling(law, Iw, speed_kmh * KMH, tyre_model=tyre_model)


def _chapter5_point(tyre, point):
    """One chapter-5 operating point; lift-off is recorded as a skipped point with its reason."""
    from ..params.nonuniformity_data import named_nonuniformity
    from ..rigs.fixed_axle import steady_state, make_rig
    from ..rigs.quarter_car import QuarterCarRig
    model, tyre_model, name, phase, speed_kmh = point
    nonuni = named_nonuniformity(name, tyre, phase)
    V = speed_kmh * KMH
    if model == "full_vehicle":
        out = _full_vehicle_point(tyre, tyre_model, nonuni, speed_kmh)
    else:
        if model == "fixed_axle":
            rig = make_rig(ContactLaw(tyre, nonuni), tyre.Iw_nonuniformity_kgm2, V, tyre_model)
        elif model == "quarter_car":
            rig = QuarterCarRig(tyre, nonuni, V, tyre_model)
        else:
            raise ValueError(f"unknown vehicle model {model!r}")
        out = steady_state(rig)
    out["Fx_amp_N"] = out["Fx_pp_N"] / 2
    out["Fz_amp_N"] = out["Fz_pp_N"] / 2
    if "az_body_pp_mps2" in out:
        out["az_body_amp_mps2"] = out["az_body_pp_mps2"] / 2
    if out["lift_off"]:
        out.update(status="skipped", error=f"tyre lift-off (min contact Fz {out['contact_Fz_min_N']:.0f} N)")
    return out


def _full_vehicle_point(tyre, tyre_model, nonuni, speed_kmh):
    """Straight running of the full car; a run that does not settle is a failed point."""
    from ..rigs.full_vehicle import straight_run
    out = straight_run(tyre.name, nonuni, speed_kmh, tyre_model=tyre_model)
    if out["periodicity_error"] > 0.5:
        # at walking speed the staggered longitudinal tyre loop is barely damped (|V|/sigma ~ 4/s)
        # and the run does not settle: its amplitudes are not a steady state
        out.update(status="failed", error=f"not periodic: the two half-windows differ by "
                                          f"{100 * out['periodicity_error']:.0f} % of peak-to-peak")
    return out


def _axle_point(law, Iw, z0, point):
    V, f = point
    return axle_excitation(law, Iw, V, z0, f)


# Tables simulated in this process, by study name, with the content key they were made under: a study
# that reads others (conclusions) reuses them instead of simulating them again. The pipeline's cache
# covers other processes; a table is only reused under an identical key (study, grid, files, code).
_RECENT: dict = {}


def _content_key(study: Study, quick: bool, tyre) -> str:
    from ..pipeline.cache import cache_key
    return cache_key(study, quick, tyre)[0]


def dependency_tables(study: Study, quick: bool, jobs=None, tyre=None, inputs=None) -> dict:
    """The tables of ``study.depends_on``: given in ``inputs``, else made in this process, else from the
    pipeline's default cache (``NU_EXUDYN_CACHE`` or ./.nu_cache), else simulated now."""
    from ..pipeline.cache import ResultCache, default_cache_dir
    from pathlib import Path
    from .definitions import get_study
    cache = ResultCache(default_cache_dir(Path("reports")))
    out = {}
    for name in study.depends_on:
        if inputs and name in inputs:
            out[name] = inputs[name]
            continue
        dep = get_study(name)
        key = _content_key(dep, quick, tyre)
        recent = _RECENT.get(name)
        hit = recent[1] if recent and recent[0] == key else (cache.get(key) or (None,))[0]
        out[name] = hit if hit is not None else run_study(dep, quick, jobs, tyre)
    return out


def run_study(study: Study, quick: bool = False, jobs: int | None = None,
              tyre: str | None = None, progress=None, inputs: dict | None = None) -> pd.DataFrame:
    """Simulate every point of ``study`` and return its table. ``tyre`` overrides the study's set;
    ``inputs`` (study name -> table) hands a study that reads others (conclusions) their tables."""
    df = _run_study(study, quick, jobs, tyre, progress, inputs)
    _RECENT[study.name] = (_content_key(study, quick, tyre), df.copy())
    return df


def _run_study(study, quick, jobs, tyre, progress, inputs):
    params = load_tyre(tyre or study.tyre)
    law = ContactLaw(params, study.nonuniformity)
    Iw = inertia_of(params, study.inertia)
    grid = study.grid(quick)
    if study.kind in ("fixed_axle_sweep", "frf_runout"):
        rows = map_points(partial(_steady_point, law, Iw), grid, jobs, study.name, progress)
        df = pd.DataFrame(rows)
        df.insert(0, "speed_kmh", grid)
        rc1 = _first_harmonic_runout(law)
        lin = np.array([linear.fx_per_rc_eq427(law, v * KMH, Iw) for v in grid])
        if study.kind == "frf_runout":
            df["gain_linear_N_per_m"] = np.abs(lin)
            df["gain_nonlinear_N_per_m"] = df["Fx_h1_N"] / rc1 if "Fx_h1_N" in df else np.nan
        else:
            df["Fx_h1_linear_N"] = np.abs(lin) * rc1
            df["Fz_pp_linear_N"] = 2 * (params.CFz_N_per_m * rc1 + law.nonuniformity.cfza_N_per_m * params.rho0_m)
    elif study.kind == "frf_axle_height":
        rows = map_points(partial(_axle_point, law, Iw, study.z0_m), grid, jobs, study.name, progress)
        df = pd.DataFrame(rows)
        df.insert(0, "freq_hz", [f for _, f in grid])
        df.insert(0, "speed_mps", [v for v, _ in grid])
        df = df.rename(columns={"gain_N_per_m": "gain_nonlinear_N_per_m", "phase_rad": "phase_nonlinear_rad"})
        H = np.array([linear.fx_per_z_eq426(law, v, 2 * math.pi * f, Iw) for v, f in grid])
        df["gain_linear_N_per_m"] = np.abs(H)
        df["phase_linear_rad"] = np.angle(H)
    elif study.kind == "chapter5":
        rows = map_points(partial(_chapter5_point, params), grid, jobs, study.name, progress)
        df = pd.DataFrame(rows)
        for i, col in reversed(list(enumerate(("model", "tyre_model", "nonuniformity", "phase_rad", "speed_kmh")))):
            df.insert(0, col, [p[i] for p in grid])
        df["phase_rad"] = df["phase_rad"].astype(float)
    elif study.kind == "kc":
        from ..rigs.kc import run_kc
        df = run_kc(study.axle, quick)
        df.insert(0, "error", "")
        df.insert(0, "status", "ok")
    elif study.kind == "vehicle_campbell":
        from .campbell import run_campbell
        df = run_campbell(study, params, tyre)
    elif study.kind == "conclusions":
        from .conclusions import evaluate
        df = evaluate(dependency_tables(study, quick, jobs, tyre, inputs))
    elif study.kind == "ch5_accelerations":
        from .accelerations import accelerations
        df = accelerations(dependency_tables(study, quick, jobs, tyre, inputs))
    elif study.kind == "manoeuvre":
        from .manoeuvres import run_manoeuvre_study
        df = run_manoeuvre_study(study, quick, jobs, progress)
    elif study.kind == "fixed_axle_tyre_models":
        rows = map_points(partial(_tyre_model_point, law, Iw), grid, jobs, study.name, progress)
        df = pd.DataFrame(rows)
        df.insert(0, "speed_kmh", [v for _, v in grid])
        df.insert(0, "tyre_model", [m for m, _ in grid])
    else:
        raise ValueError(f"unknown study kind {study.kind!r}")
    df.insert(0, "tyre", params.name)
    return df


def _first_harmonic_runout(law: ContactLaw) -> float:
    for h in law.nonuniformity.runout.series():
        if h.order == 1:
            return h.amplitude_m
    return 0.0


def study_summary(study: Study, df: pd.DataFrame, tyre: TyreParams | None = None) -> dict:
    """Scalars a reader wants beside the curve (predictions of the linear model, failed points)."""
    params = tyre or load_tyre(study.tyre)
    law = ContactLaw(params, study.nonuniformity)
    Iw = inertia_of(params, study.inertia)
    out = {"points": int(len(df)), "failed_points": int((df["status"] != "ok").sum())}
    if study.kind in ("fixed_axle_sweep", "frf_runout") and _first_harmonic_runout(law):
        out["eq429_min_speed_kmh"] = linear.runout_minimum_speed_eq429(law, Iw) * 3.6
        out["eq428_low_speed_limit_N_per_m"] = abs(linear.fx_per_rc_low_speed_eq428(law))
    if study.kind == "fixed_axle_tyre_models":
        out.update(ring_resonances(params, Iw, max(study.speeds_kmh)))
    if study.kind == "chapter5":
        out.update(quarter_car_resonances(params, study.tyre_models))
        if "full_vehicle" in study.models:
            from ..rigs.full_vehicle import full_vehicle_resonances
            out.update(full_vehicle_resonances(params.name))
        if any("stiffness" in n for n in study.nonuniformity_names):
            out["cfza_for_180N_N_per_m"] = 180.0 / params.rho0_m
            out["cfza_note"] = ("CFza = 180 N / rho0 with rho0 = Fz0/CFz = %.1f mm; the thesis's 10721 N/m "
                                "implies rho0 = %.1f mm (180/10721), a loaded radius of %.4f m, which is "
                                "neither rf0 - Fz0/CFz (%.4f m) nor Table C.3's r0 = %.4f m"
                                % (params.rho0_m * 1e3, 180 / 10721 * 1e3, params.rf0_m - 180 / 10721,
                                   params.axle_height_m, params.r0_m))
    if study.kind == "vehicle_campbell":
        from .campbell import campbell_summary
        out.update(campbell_summary(df))
    if study.kind == "conclusions":
        from .conclusions import conclusions_summary
        out.update(conclusions_summary(df))
    if study.kind == "ch5_accelerations":
        from .accelerations import accelerations_summary
        from ..rigs.full_vehicle import full_vehicle_resonances
        out.update(accelerations_summary(df))
        out.update(full_vehicle_resonances(params.name))    # the figure's dotted resonance speeds
    if study.kind == "manoeuvre":
        from .manoeuvres import manoeuvre_summary
        out.update(manoeuvre_summary(study, df))
    if study.kind == "frf_axle_height":
        for v in study.speeds_mps:
            lin = linear.linearise_fixed_axle(law, v, Iw)
            out[f"linear_peak_hz_at_{v:g}mps"] = lin.natural_frequency_hz
            sub = df[(df["speed_mps"] == v) & (df["status"] == "ok")]
            if len(sub):
                out[f"nonlinear_peak_hz_at_{v:g}mps"] = float(sub.loc[sub["gain_nonlinear_N_per_m"].idxmax(), "freq_hz"])
    return out


def ring_resonances(params: TyreParams, Iw: float, v_max_kmh: float) -> dict:
    """Ring modes on a fixed rim (Exudyn eigen-analysis) and the speeds where wheel orders 1-4 meet them."""
    from ..rigs.fixed_axle import make_rig
    rig = make_rig(ContactLaw(params), Iw, 10.0, "rigid_ring")
    freqs = rig.body_frequencies_fixed_rim_hz()
    names = ("ring_rotation_hz", "ring_translation_1_hz", "ring_translation_2_hz")
    out = {n: float(f) for n, f in zip(names, freqs)}
    crossings = []
    for f in sorted(set(round(float(x), 3) for x in freqs)):
        for order in (1, 2, 3, 4):
            v_kmh = 2 * math.pi * f * rig.law.re0_m / order * 3.6
            if v_kmh <= v_max_kmh:
                crossings.append({"freq_hz": f, "order": order, "speed_kmh": v_kmh})
    out["ring_resonance_speeds"] = crossings
    return out


def quarter_car_resonances(params: TyreParams, tyre_models) -> dict:
    """Bounce and wheel-hop modes of the quarter car (Exudyn eigen-analysis) and their wheel-order-1 speeds."""
    from ..rigs.quarter_car import QuarterCarRig
    out = {}
    for tm in tyre_models:
        rig = QuarterCarRig(params, None, 10.0, tm)
        modes = rig.eigenmodes()
        re = rig.V / rig.Omega0
        for label, dominant in (("bounce", "body_z"), ("wheel_hop", "hub_z")):
            m = next(m for m in modes if m["dominant"] == dominant)
            out[f"quarter_car_{tm}_{label}_hz"] = float(m["freq_hz"])
            out[f"quarter_car_{tm}_{label}_damping_ratio"] = float(m["damping_ratio"])
            out[f"quarter_car_{tm}_{label}_speed_kmh"] = float(2 * math.pi * m["freq_hz"] * re * 3.6)
    return out
