"""Diagnosis of end-of-line (low-speed) records: per tyre and order, how much of the loaded RFV is the
geometric runout and how much a radial stiffness variation.

At the machine's low speed the single point's radial force of order k is linear in the two causes,
    RFV_k = G_rc rr_k + G_cfz cfza_k,
with G the linearised fixed-axle responses (models.linear.order_phasors at the record's speed: ~CFz and
~rho0) and rr_k the unloaded geometric runout, which *is* the free-radius variation rc_k. So
    cfza_k = (RFV_k - G_rc rr_k) / G_cfz,
one complex division per order and tyre, vectorised over the file (1000 tyres take milliseconds).

Uncertainty (stated choices, no machine data sheet at hand): the runout gauge and the force channel
each have an error of :data:`SIGMA_RR_M` + :data:`SIGMA_REL` of the value and :data:`SIGMA_RFV_N` +
``SIGMA_REL``, and the tyre sheet's CFz and rho0 are known to :data:`SHEET_REL` (the +-10 % a real
tyre is off its sheet, as a uniform spread: sd = 10 % / sqrt 3); they are propagated to first order.
Verdict per order: ``runout`` when the stiffness share is within :data:`Z_NAME` sd of zero, ``stiffness
variation`` when the runout's is, ``both`` otherwise; without phases or without the runout the split
is ``not separable`` and says what would separate it.
The tyres with a stiffness variation named also get the full car at customer speed (``car`` per row,
``car_prediction`` for the file; diagnose.car_prediction.end_of_line_car, vectorised over them).
"""
import math
import time

import numpy as np

from ..errors import InputError
from ..models.contact import ContactLaw
from ..params.tyre import load_tyre
from .car_prediction import HUB_FZ, bands, end_of_line_car
from .causes import fit_nonuniformity, plant
from ..analysis.periodic import product_phasors
from .confirm import rig_phasors
from .hsu_diagnosis import CONFIRM_REL
from .predict import CUSTOMER_SPEEDS_KMH

SIGMA_RR_M = 0.01e-3 / 2          # gauge resolution 0.01 mm peak-to-peak (a choice)
SIGMA_RFV_N = 1.0 / 2             # force channel 1 N peak-to-peak (a choice)
SIGMA_REL = 0.01
SHEET_REL = 0.10 / math.sqrt(3)
Z95 = 1.96
Z_NAME = 3.0          # a share is named only beyond 3 sd: at 1.96 one order in twenty of a clean tyre would be
                      # "stiffness variation" (a choice; the intervals stay 95 %)
NEED_RR = "the unloaded geometric radial runout H{k}RR_mm with its phase H{k}RR_phase_deg"
NEED_PHASE = "the phases H{k}RR_phase_deg and H{k}RFV_phase_deg"


def _arrays(records, orders):
    n, m = len(records), len(orders)
    rr = np.full((n, m), np.nan, complex)
    rfv = np.full((n, m), np.nan, complex)
    rr_amp = np.full((n, m), np.nan)
    rfv_amp = np.full((n, m), np.nan)
    for i, r in enumerate(records):
        for j, k in enumerate(orders):
            if k in r.runout_m:
                c = r.runout_m[k]
                rr_amp[i, j] = c.amplitude
                if c.phase_rad is not None:
                    rr[i, j] = c.phasor()
            if k in r.rfv_N:
                c = r.rfv_N[k]
                rfv_amp[i, j] = c.amplitude
                if c.phase_rad is not None:
                    rfv[i, j] = c.phasor()
    return rr, rfv, rr_amp, rfv_amp


def channel_sd(rr, rfv) -> tuple:
    """sd of the runout gauge [m] and of the force channel [N] per value (see the module docstring)."""
    return SIGMA_RR_M + SIGMA_REL * np.abs(rr), SIGMA_RFV_N + SIGMA_REL * np.abs(rfv)


def split(rr, rfv, G_rc, G_cfz, orders=None, n_iter: int = 2):
    """cfza per tyre and order, the runout's and the stiffness variation's share of RFV [N] and their sd.

    The linear split books the product of stiffness variation and runout, CFza(phi) rc(phi) (thesis eq.
    4.12 times the deflection), as stiffness variation of the sum and difference orders (CFza_1 rc_1 / 2
    at order 2); with ``orders`` given it is taken out again, a fixed point of ``n_iter`` steps."""
    run_N = G_rc * rr
    stiff_N = rfv - run_N
    cfza = stiff_N / G_cfz
    for _ in range(n_iter if orders is not None else 0):
        cfza = (stiff_N - product_phasors(cfza, rr, orders)) / G_cfz
    stiff_N = cfza * G_cfz
    # first-order error: gauge, force channel, sheet scale of G_rc (CFz) and of G_cfz (rho0)
    s_rr, s_rfv = channel_sd(rr, rfv)
    s_run = np.sqrt((np.abs(G_rc) * s_rr) ** 2 + (SHEET_REL * np.abs(run_N)) ** 2)
    s_stiff = np.sqrt(s_run ** 2 + s_rfv ** 2)
    s_cfza = np.sqrt((s_stiff / np.abs(G_cfz)) ** 2 + (SHEET_REL * np.abs(cfza)) ** 2)
    return cfza, run_N, stiff_N, s_run, s_stiff, s_cfza


def verdicts(run_N, stiff_N, s_run, s_stiff) -> np.ndarray:
    stiff_sig = np.abs(stiff_N) > Z_NAME * s_stiff
    run_sig = np.abs(run_N) > Z_NAME * s_run
    return np.where(stiff_sig & run_sig, "both", np.where(stiff_sig, "stiffness_variation", "runout"))


def confirm_record(params, rec, orders, rr, cfza, rfv, ok) -> dict:
    """One record's split re-run on the nonlinear Exudyn fixed axle (single point, at the record's speed):
    its RFV harmonics (phasors on the absolute angle) against the measured ones, which the linear split
    reproduces by construction."""
    t0 = time.time()
    js = [j for j in range(len(orders)) if ok[j]]
    terms = [("runout", orders[j]) for j in js] + [("radial_stiffness_variation", orders[j]) for j in js]
    nu = fit_nonuniformity(terms, [rr[j] for j in js] + [cfza[j] for j in js])
    out = {"rig": "Exudyn fixed axle, nonlinear contact law (single_point)", "tyre_id": rec.tyre_id,
           "speed_kmh": rec.speed_kmh, "orders": [orders[j] for j in js], "tolerance_rel": CONFIRM_REL}
    try:
        r = rig_phasors(ContactLaw(params, nu), params.Iw_nonuniformity_kgm2, rec.speed_kmh, orders)
    except Exception as exc:          # noqa: BLE001 - the linear split stands; the check says why not
        return {**out, "status": "failed", "reason": f"{type(exc).__name__}: {exc}", "wall_s": round(time.time() - t0, 3)}
    X = np.asarray(r["Fz"])[js]
    y = np.asarray(rfv)[js]
    worst = float(np.max(np.abs(X - y)) / max(float(np.max(np.abs(y))), 1e-12))
    if not math.isfinite(worst):
        return {**out, "status": "failed", "reason": "the rig's harmonics are not finite", "wall_s": round(time.time() - t0, 3)}
    ok_all = bool(r["converged"]) and worst <= CONFIRM_REL
    return {**out, "measured_RFV_N": np.abs(y).tolist(), "nonlinear_RFV_N": np.abs(X).tolist(),
            "max_relative_difference": worst, "converged": bool(r["converged"]),
            "periodicity_error": r["periodicity_error"], "status": "confirmed" if ok_all else "failed",
            "wall_s": round(time.time() - t0, 3)}


def _confirm_one(params, recs, orders, rr, cfza, rfv, ok, stiff_N, verdict) -> dict:
    """The record to confirm: the one with the largest stiffness share named, else the first with a split."""
    named = ok & np.isin(verdict, ("stiffness_variation", "both"))
    if named.any():
        i = int(np.argmax(np.where(named, np.abs(np.nan_to_num(stiff_N)), -1.0).max(axis=1)))
    elif ok.any():
        i = int(np.flatnonzero(ok.any(axis=1))[0])
    else:
        return {"status": "not computed", "reason": "no record has runout and RFV with phases"}
    return confirm_record(params, recs[i], orders, rr[i], cfza[i], rfv[i], ok[i])


def diagnose_eol(eol, tyre="bias_ply", *, confirm: bool = True, car: bool = True) -> dict:
    t0 = time.time()
    params = tyre if hasattr(tyre, "CFz_N_per_m") else load_tyre(tyre)
    recs = eol.records
    orders = tuple(sorted({k for r in recs for k in r.rfv_N}))
    if not orders:
        raise InputError(eol.source, "header", "no H{k}RFV_N columns: the split needs the loaded radial force "
                         "harmonics (the runout alone says nothing about the stiffness)")
    rr, rfv, rr_amp, rfv_amp = _arrays(recs, orders)
    speeds = sorted({r.speed_kmh for r in recs})
    law = ContactLaw(params)
    pl = plant(law, params.Iw_nonuniformity_kgm2, speeds, orders, ("runout", "radial_stiffness_variation"))
    rows = []
    by_speed = {v: i for i, v in enumerate(speeds)}
    si = np.array([by_speed[r.speed_kmh] for r in recs])
    G_rc = np.stack([pl.unit[("runout", k)][si, 1] for k in orders], axis=1)
    G_cfz = np.stack([pl.unit[("radial_stiffness_variation", k)][si, 1] for k in orders], axis=1)
    cfza, run_N, stiff_N, s_run, s_stiff, s_cfza = split(rr, rfv, G_rc, G_cfz, np.array(orders))
    ok = np.isfinite(cfza)
    verdict = verdicts(run_N, stiff_N, s_run, s_stiff)
    for i, r in enumerate(recs):
        per = []
        for j, k in enumerate(orders):
            if ok[i, j]:
                per.append({"order": k, "verdict": str(verdict[i, j]),
                            "rc_m": float(np.abs(rr[i, j])), "cfza_N_per_m": float(np.abs(cfza[i, j])),
                            "cfza_phase_rad": float(np.angle(cfza[i, j])),
                            "cfza_ci95_N_per_m": [float(max(abs(cfza[i, j]) - Z95 * s_cfza[i, j], 0.0)),
                                                  float(abs(cfza[i, j]) + Z95 * s_cfza[i, j])],
                            "runout_share_N": float(np.abs(run_N[i, j])),
                            "stiffness_share_N": float(np.abs(stiff_N[i, j])),
                            "stiffness_share_sd_N": float(s_stiff[i, j])})
            else:
                per.append(_not_separable(k, rr_amp[i, j], rfv_amp[i, j], abs(G_rc[i, j]), abs(G_cfz[i, j])))
        rows.append({"tyre_id": r.tyre_id, "line": r.line, "speed_kmh": r.speed_kmh, "orders": per})
    car = _car(params, orders, rr, rfv, cfza, G_rc, G_cfz, verdict, ok, rows) if car else \
        {"status": "not computed", "reason": "diagnose_eol(..., car=False)"}
    check = _confirm_one(params, recs, orders, rr, cfza, rfv, ok, stiff_N, verdict) if confirm else \
        {"status": "not computed", "reason": "diagnose_eol(..., confirm=False)"}
    counts = {}
    for row in rows:
        for o in row["orders"]:
            counts.setdefault(f"H{o['order']}", {}).setdefault(o["verdict"], 0)
            counts[f"H{o['order']}"][o["verdict"]] += 1
    return {"format": "end_of_line", "data_file": eol.source, "tyre": params.name, "orders": list(orders),
            "tyres": rows, "verdict_counts": counts, "unused_columns": list(eol.unused_columns),
            "cause": _file_cause(counts), "car_prediction": car, "confirmation": check,
            "verified_by": "linear model" + (f"; nonlinear fixed axle on tyre {check['tyre_id']} at "
                                             f"{check['speed_kmh']:g} km/h" if check["status"] == "confirmed" else ""),
            "rules": {"sigma_rr_m": SIGMA_RR_M, "sigma_rfv_N": SIGMA_RFV_N, "sigma_rel": SIGMA_REL,
                      "sheet_rel_sd": SHEET_REL, "model": "single point, linearised at the record's speed"},
            "wall_s": round(time.time() - t0, 3)}


def _car(params, orders, rr, rfv, cfza, G_rc, G_cfz, verdict, ok, rows) -> dict:
    """The full car at customer speed for the tyres with a stiffness variation named (vectorised over
    them): each such row gets ``car``; the file's entry says for whom and shows the worst tyre."""
    flagged = np.flatnonzero(np.any(ok & np.isin(verdict, ("stiffness_variation", "both")), axis=1))
    if not flagged.size:
        return {"status": "not computed", "reason": "no tyre has a stiffness variation named"}
    s_rr, s_rfv = channel_sd(rr, rfv)
    try:
        Y, sd, z, facts = end_of_line_car(params, orders, *(np.where(ok, x, np.nan)[flagged] for x in (rr, cfza)),
                                          G_rc[flagged], G_cfz[flagged], s_rr[flagged], s_rfv[flagged],
                                          CUSTOMER_SPEEDS_KMH)
    except Exception as exc:          # noqa: BLE001 - the fixed-axle split stands without the car
        return {"status": "failed", "reason": f"{type(exc).__name__}: {exc}"}
    worst = int(np.nanargmax(np.nanmax(np.abs(Y[..., HUB_FZ]), axis=(1, 2))))
    for t, i in enumerate(flagged):
        rows[i]["car"] = bands(Y[t], sd[t], z)
    return {**facts, "for": "tyres with a stiffness variation named (verdict stiffness_variation or both)",
            "n_tyres": int(flagged.size), "worst": {**facts, "tyre_id": rows[flagged[worst]]["tyre_id"],
                                                   **rows[flagged[worst]]["car"]}}


def _file_cause(counts) -> str:
    found = {v for c in counts.values() for v in c if v in ("stiffness_variation", "both")}
    if found:
        return "radial_stiffness_variation"
    if any("not separable" in v for c in counts.values() for v in c):
        return "not separable"
    return "none"


def _not_separable(k, rr_amp, rfv_amp, g_rc, g_cfz) -> dict:
    out = {"order": k, "verdict": "not separable"}
    if not math.isfinite(rfv_amp):
        out["reason"] = f"no H{k}RFV_N"
        return out
    if not math.isfinite(rr_amp):
        out.update(rivals=[f"all runout: rc = {rfv_amp / g_rc * 1e3:.3g} mm",
                           f"all stiffness variation: CFza = {rfv_amp / g_cfz:.4g} N/m", "any mix of the two"],
                   separate_by=NEED_RR.format(k=k))
        return out
    lo = abs(rfv_amp - g_rc * rr_amp) / g_cfz
    hi = (rfv_amp + g_rc * rr_amp) / g_cfz
    out.update(cfza_range_N_per_m=[lo, hi], rivals=[f"CFza anywhere in {lo:.4g}..{hi:.4g} N/m, by the unknown "
                                                    "angle between runout and force"],
               separate_by=NEED_PHASE.format(k=k))
    return out
