"""Diagnosis of a high-speed uniformity (HSU) table: per speed, RFV/TFV/LFV harmonics, with or without
phases, at two or more speeds.

RFV is the radial force (Fz, z up) and TFV the tangential force (Fx, forward) at the axle; harmonic k's
peak-to-peak pp_k is 2 |X_k|. The in-plane model has no lateral force: LFV columns are reported as
not explained, never fitted. Total peak-to-peak columns (RFV_N, ...) mix all harmonics and are listed,
not fitted. The fit is linear; the diagnosed model is then re-run once on the nonlinear Exudyn fixed axle
at the table's highest speed (:func:`confirm_nonlinear`, ~0.2 s on the single point, ~2 s on the ring)
and its harmonics compared with the linear model's (``confirmation``; ``gain.verified_by`` says which).
"""
import math
import time

import numpy as np

from ..errors import InputError
from ..models.contact import ContactLaw
from ..params.tyre import load_tyre
from ..models.tyre_body import RigidRing
from .causes import CHANNELS, RING, RING_BOUNDS_HZ, Observations, fit_nonuniformity, plant, ring_tyre, rms_N
from .confirm import rig_phasors
from .predict import predict_fixed_axle
from .selection import PRACTICAL_FRACTION, identifiability_notes, json_bound, residual_reduction, select

FAMILY_CHANNEL = {"TFV": "Fx", "RFV": "Fz"}
#: the nonlinear rig confirms the linear model when every harmonic the file has agrees to this fraction of
#: the largest harmonic of its channel (the linearisation's own error at these runouts is ~1 %; a choice)
CONFIRM_REL = 0.05


def observations(table) -> Observations:
    speeds = np.array(table.speeds_kmh, float)
    # phases are used when every fitted (RFV, TFV) column has one; LFV's do not matter
    phases = all(col.phase_rad is not None for s in table.speeds for (fam, _), col in s.harmonics.items()
                 if fam in FAMILY_CHANNEL)
    orders = tuple(sorted({k for s in table.speeds for f, k in s.harmonics if f in FAMILY_CHANNEL}))
    if not orders:
        raise InputError(table.source, "header", "no H{k}RFV_N or H{k}TFV_N harmonic columns: the diagnosis fits "
                         "harmonics (totals mix them, and LFV the in-plane model cannot explain)")
    vals = np.zeros((len(speeds), len(orders), 2), complex)
    pres = np.zeros(vals.shape, bool)
    for i, s in enumerate(table.speeds):
        for (fam, k), col in s.harmonics.items():
            if fam not in FAMILY_CHANNEL:
                continue
            c = CHANNELS.index(FAMILY_CHANNEL[fam])
            j = orders.index(k)
            vals[i, j, c] = col.phasor() if phases else col.amplitude
            pres[i, j, c] = True
    return Observations(speeds, orders, vals, pres, phases)


def lateral_report(table) -> list:
    """LFV entries the model cannot explain (no lateral degree of freedom in the in-plane tyre)."""
    out = []
    for s in table.speeds:
        for (fam, k), col in sorted(s.harmonics.items()):
            if fam == "LFV":
                out.append({"speed_kmh": s.speed_kmh, "order": k, "pp_N": col.pp})
        if "LFV" in s.total_pp_N:
            out.append({"speed_kmh": s.speed_kmh, "order": "total", "pp_N": s.total_pp_N["LFV"]})
    return out


def _fit_summary(f, obs) -> dict:
    return {"name": f.name, "body": f.body, "params": f.params(),
            "ci95": {k: [json_bound(x) for x in v] for k, v in f.intervals().items()},
            "rms_residual_N": rms_N(f, obs), "bic": f.bic, "dof": f.dof,
            "terms": [f"{c} H{n}" for c, n in f.terms],
            **({"ring_model": "the rigid ring linearised on the fixed axle (models.linear_body); vertical and "
                "rotational (twist) mode frequencies fitted within their bounds "
                f"{ {k: list(v) for k, v in RING_BOUNDS_HZ.items()} } Hz, the twist only with TFV"}
               if f.body == "rigid_ring" else {})}




def confirm_nonlinear(f, obs: Observations, params, speed_kmh: float | None = None) -> dict:
    """The diagnosed model re-run on the nonlinear Exudyn fixed axle (rigs.fixed_axle, the single point
    or the fitted ring) at one speed of the file (the highest, where the dynamics matter most), its
    harmonic amplitudes against the linear model's. Without phases each order's phase is the fit's
    reference: only amplitudes are compared."""
    t0 = time.time()
    i = int(np.argmax(obs.speeds_kmh)) if speed_kmh is None else int(np.argmin(np.abs(obs.speeds_kmh - speed_kmh)))
    v = float(obs.speeds_kmh[i])
    nu = fit_nonuniformity(f.terms, f.p)
    body = RigidRing(ring_tyre(params, f.ring_hz), nu) if f.body == RING else None
    law = ContactLaw(params, nu)
    out = {"rig": f"Exudyn fixed axle, nonlinear contact law ({f.body})", "model": f.name, "speed_kmh": v,
           "orders": list(obs.orders), "tolerance_rel": CONFIRM_REL}
    try:
        r = rig_phasors(law, params.Iw_nonuniformity_kgm2, v, obs.orders, body=body)
    except Exception as exc:          # noqa: BLE001 - the linear diagnosis stands; the check says why not
        return {**out, "status": "failed", "reason": f"{type(exc).__name__}: {exc}", "wall_s": round(time.time() - t0, 3)}
    lin, non, worst = {}, {}, 0.0
    for c, ch in enumerate(CHANNELS):
        a_lin = np.abs(f.predicted[i, :, c])
        a_non = np.abs(np.asarray(r[ch]))
        lin[ch], non[ch] = a_lin.tolist(), a_non.tolist()
        have = obs.present[i, :, c]
        if have.any():
            worst = max(worst, float(np.max(np.abs(a_non - a_lin)[have]) / max(float(np.max(a_lin[have])), 1e-12)))
    if not math.isfinite(worst):
        return {**out, "status": "failed", "reason": "the rig's harmonics are not finite", "wall_s": round(time.time() - t0, 3)}
    ok = bool(r["converged"]) and worst <= CONFIRM_REL
    return {**out, "linear_N": lin, "nonlinear_N": non, "max_relative_difference": worst,
            "periodicity_error": r["periodicity_error"], "converged": bool(r["converged"]),
            "status": "confirmed" if ok else "failed", "wall_s": round(time.time() - t0, 3)}


def diagnose_orders(obs: Observations, params, source: str, extra: dict | None = None, *, car: bool = True,
                    confirm: bool = True) -> tuple:
    """Selection, confidence, identifiability and prediction for any order observations:
    (summary for diagnosis.json, arrays for the figures)."""
    t0 = time.time()
    law = ContactLaw(params)
    pl = plant(law, params.Iw_nonuniformity_kgm2, obs.speeds_kmh, obs.orders)
    h1 = obs.orders.index(1) if 1 in obs.orders else 0
    ref = np.abs(obs.values[:, h1, 1])[obs.present[:, h1, 1]]
    threshold = PRACTICAL_FRACTION * float(ref.max() if ref.size else np.abs(obs.values[obs.present]).max())
    sel = select(obs, pl, threshold)
    base, ext = sel["baseline"], sel["extended"]
    rivals = sel["rivals"]
    cause = sel["cause"]
    verdict = "identified" if cause != "none" and not rivals else ("not separable" if rivals else "none")
    summary = {
        "cause": cause, "verdict": verdict, "candidates": sel["candidates"], "data_file": source, "tyre": params.name,
        "speeds_kmh": obs.speeds_kmh.tolist(), "orders": list(obs.orders), "phases": obs.phases,
        "baseline": {**_fit_summary(base, obs),
                     "assumption": "every harmonic is runout on the single point (rc_n refitted to all speeds)"},
        "extended": _fit_summary(ext, obs),
        "moves": sel["moves"], "steps": sel["steps"], "rivals": rivals,
        "identifiability": identifiability_notes(obs),
        "gain": {"residual_reduction": residual_reduction(base, ext, obs), "verified_by": "linear model",
                 "on": "every harmonic the file has (no held-out speeds: HSU tables have too few)"},
        "rules": {"practical_threshold_N": threshold, "selection": "forward selection, see diagnose/selection.py"},
        "prediction": predict_fixed_axle(ext, law, params.Iw_nonuniformity_kgm2, obs.orders, car=car),
        **(extra or {}),
    }
    if confirm:
        summary["confirmation"] = confirm_nonlinear(ext, obs, params)
        c = summary["confirmation"]
        if c["status"] == "confirmed":
            summary["gain"]["verified_by"] = f"linear model; nonlinear fixed axle at {c['speed_kmh']:g} km/h"
    summary["discrepancy"] = _text(summary)
    arrays = {"speeds_kmh": obs.speeds_kmh, "orders": obs.orders, "measured": obs.values, "present": obs.present,
              "baseline": base.predicted, "extended": ext.predicted,
              "prediction": summary["prediction"].pop("phasors"), "fits": (base, ext)}
    for ch in CHANNELS:
        for key in ("sd_N", "high_N"):
            summary["prediction"][ch][key] = [[json_bound(x) for x in r] for r in summary["prediction"][ch][key]]
    summary["wall_s"] = round(time.time() - t0, 3)
    return summary, arrays


def diagnose_hsu(table, tyre="bias_ply", *, car: bool = True, confirm: bool = True) -> tuple:
    """(summary, arrays) of an HSU table (formats.HSUTable)."""
    params = tyre if hasattr(tyre, "CFz_N_per_m") else load_tyre(tyre)
    obs = observations(table)
    extra = {"format": "hsu_table", "not_explained": {"LFV": lateral_report(table)},
             "unused_columns": list(table.unused_columns),
             "not_fitted": sorted({f"{f}_N (total peak-to-peak)" for s in table.speeds for f in s.total_pp_N})}
    return diagnose_orders(obs, params, table.source, extra, car=car, confirm=confirm)


def _text(s: dict) -> str:
    words = [f"Baseline (all harmonics runout, single point): rms residual {s['baseline']['rms_residual_N']:.3g} N."]
    if s["cause"] == "none":
        words.append("No extension is admissible: cause none.")
    else:
        words.append(f"Extended ({', '.join(s['moves'])}): rms residual {s['extended']['rms_residual_N']:.3g} N, "
                     f"{100 * s['gain']['residual_reduction']:.0f} % lower.")
    for r in s["rivals"]:
        words.append(f"Not separable: {r['chosen']} and {r['rival']} explain the data alike "
                     f"(BIC {r['bic_chosen']:.1f} vs {r['bic_rival']:.1f}); measure {r['separate_by']}.")
    c = s.get("confirmation")
    if c:
        words.append(f"Nonlinear fixed axle at {c['speed_kmh']:g} km/h: {c['status']}" +
                     (f" (harmonics within {100 * c['max_relative_difference']:.1f} % of the linear model's)."
                      if "max_relative_difference" in c else f" ({c.get('reason', '')})."))
    car = s["prediction"].get("car", {})
    if car.get("status") == "ok" and RING in {c for part in s["cause"].split("+") for c in part.split("|")}:
        # the car twin linearises the single-point tyre only (vehicle.linear_car.LinearCar)
        words.append("The full car's prediction at customer speed takes the single-point tyre (the car twin has "
                     "no ring): " + ("it carries the amplitudes fitted on the ring, not the ring's frequencies."
                                     if s["extended"]["body"] == RING else "it is the chosen single-point model's."))
    words += s["identifiability"]
    lat = s.get("not_explained", {}).get("LFV")
    if lat:
        words.append(f"LFV ({len(lat)} values, up to {max(x['pp_N'] for x in lat):.3g} N pp) is not explained: the "
                     "in-plane model has no lateral force.")
    return " ".join(words)

