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


def _axle_point(law, Iw, z0, point):
    V, f = point
    return axle_excitation(law, Iw, V, z0, f)


def run_study(study: Study, quick: bool = False, jobs: int | None = None,
              tyre: str | None = None, progress=None) -> pd.DataFrame:
    """Simulate every point of ``study`` and return its table. ``tyre`` overrides the study's set."""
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
    from ..models.nonuniformity import Nonuniformity
    from ..rigs.fixed_axle_ring import RingFixedAxleRig
    rig = RingFixedAxleRig(params, Nonuniformity(), Iw, 10.0)
    freqs = rig.ring_frequencies_fixed_rim_hz()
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
