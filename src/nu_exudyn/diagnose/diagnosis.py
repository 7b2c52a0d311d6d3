"""The diagnosis of a fixed-axle time series (``speed_kmh,angle_deg,Fx_N,Fz_N``): each speed's block
reduced to its order harmonics with phases, then diagnosed like an HSU table with phases (Fx is TFV,
Fz is RFV) by the one cause catalogue and selection (:mod:`.causes`, :mod:`.selection`, through
:func:`.hsu_diagnosis.diagnose_orders`): the rigid ring, rival verdicts, 95 % intervals, the prediction.

What the time series adds over a table is kept: phases at every order, orders 1-4 (:data:`.data.ORDERS`),
the sensor noise the harmonic series leaves (the phasors' standard errors, reported), and the mean
forces per speed (the mean Fz against the tyre's nominal load: the axle is set for Fz0 on the sheet's
loaded radius, so a mean off Fz0 says the real tyre's loaded radius or CFz differ from its sheet; the
in-plane model's mean Fx is zero). The harmonics are the synchronous average of all whole revolutions
of a speed (a least-squares Fourier series in the angle, :func:`.data.harmonics_of`).

Returns plain data (a JSON-able summary plus arrays for the report); writes nothing.
"""
from dataclasses import dataclass, field
import time

import numpy as np

from ..errors import InputError
from ..params.tyre import load_tyre
from .causes import CHANNELS, Observations
from .confirm import confirm_gain, rms_per_channel
from .data import Measurement, harmonics_of
from .hsu_diagnosis import diagnose_orders

MEAN_LOAD_NOTE = 0.05      # a mean Fz this far off Fz0 is stated (the axle height is set for Fz0)


@dataclass
class Diagnosis:
    summary: dict            # what diagnosis.json holds
    arrays: dict             # what the figures take (report.orders_figure)
    notes: tuple = field(default_factory=tuple)   # what reading left out (formats.input_notes)


def observations(harm) -> Observations:
    """The harmonics of every speed as observations with phases, all present (unit weights like an HSU
    table: model-form error, not the sensor noise, dominates a real tyre's residual)."""
    vals = np.stack([harm.Fx, harm.Fz], axis=-1)
    return Observations(harm.speeds_kmh, harm.orders, vals, np.ones(vals.shape, bool), True)


def _lateral(harm) -> dict:
    """Fy harmonics, when the file has Fy_N: the in-plane model has no lateral force, so they are
    reported, never fitted."""
    if getattr(harm, "Fy", None) is None:
        return {}
    return {"Fy (LFV)": [{"speed_kmh": float(v), "order": n, "amplitude_N": float(abs(harm.Fy[i, j]))}
                         for i, v in enumerate(harm.speeds_kmh) for j, n in enumerate(harm.orders)],
            "why": "the in-plane tyre has no lateral force"}


def _means(harm, Fz0_N: float) -> dict:
    mz = harm.mean_Fz_N
    removed = bool(np.all(np.abs(mz) < 0.5 * Fz0_N))
    out = {"speeds_kmh": harm.speeds_kmh.tolist(), "Fx_N": harm.mean_Fx_N.tolist(), "Fz_N": mz.tolist(),
           "Fz0_N": Fz0_N, "mean_removed": removed}
    if not removed:
        out["Fz_over_Fz0"] = (mz / Fz0_N).tolist()
    return out


def _mean_note(means: dict) -> list:
    if means["mean_removed"]:
        return ["The file has its mean removed: the mean load says nothing here."]
    off = np.array(means["Fz_over_Fz0"]) - 1.0
    if np.max(np.abs(off)) <= MEAN_LOAD_NOTE:
        return []
    return [f"Mean Fz is {100 * np.mean(off):+.1f} % off the nominal load Fz0 = {means['Fz0_N']:g} N (the axle is "
            "set for Fz0 on the sheet's loaded radius): the real tyre's loaded radius or CFz differ from its sheet."]


def _reduction(base: float, ext: float) -> float:
    return 0.0 if base == 0 else 1.0 - ext / base


def diagnose(data, tyre="bias_ply", exudyn: bool = True) -> Diagnosis:
    """Read and validate (a path, through ``formats.read_data`` with the tyre's scales; or a
    ``data.Measurement`` already read), reduce to harmonics, diagnose; raises InputError for bad input
    before any fit. ``exudyn``: re-simulate the baseline and the extended model
    in the Exudyn fixed-axle rig (``gain["exudyn"]``, the nonlinear check of the linear gain)."""
    from .formats import input_notes, read_data
    t0 = time.time()
    params = tyre if hasattr(tyre, "CFz_N_per_m") else load_tyre(tyre)
    meas = data if isinstance(data, Measurement) else read_data(data, params)
    if not isinstance(meas, Measurement):
        raise InputError(getattr(meas, "source", data), "header", "not a time series (speed_kmh,angle_deg,Fx_N,"
                         "Fz_N): HSU tables and end-of-line records go through hsu_diagnosis / eol_diagnosis "
                         "(or nu-report diagnose, which recognises the format)")
    harm = harmonics_of(meas)
    obs = observations(harm)
    means = _means(harm, params.Fz0_N)
    extra = {"format": "time_series", "unused_columns": list(meas.unused_columns),
             "revolutions_per_speed": [r.n_rev for r in meas.records],
             "samples_dropped": {f"{v:g}": n for v, n in meas.dropped.items()},
             "mean": means,
             "noise_N": {ch: float(np.median(getattr(harm, f"noise_{ch}_N"))) for ch in CHANNELS},
             "phasor_sd_N": {ch: harm.phasor_error(ch).tolist() for ch in CHANNELS},
             "not_explained": _lateral(harm)}
    summary, arrays = diagnose_orders(obs, params, meas.source, extra)
    summary["gain"]["on"] = "every harmonic of every speed (orders " + ", ".join(map(str, obs.orders)) + ")"
    base, ext = arrays["fits"]
    lin = {k: rms_per_channel(obs.values, f.predicted) for k, f in (("baseline", base), ("extended", ext))}
    check = confirm_gain(params, base, ext, obs) if exudyn else \
        {"status": "not run", "reason": "diagnose(..., exudyn=False)"}
    sims = check.pop("phasors", None)
    if sims is not None:
        arrays["exudyn"] = sims
    # issue 9's keys: the Fx residual reduction, re-simulated in Exudyn where it ran
    ok = check["status"] == "ok"
    rms = {k: check[f"{k}_rms_N"] for k in ("baseline", "extended")} if ok else lin
    summary["gain"].update(exudyn=check, verified_by="exudyn" if ok else "linear model",
                           fx_residual_reduction=_reduction(rms["baseline"]["Fx"], rms["extended"]["Fx"]),
                           fz_residual_reduction=_reduction(rms["baseline"]["Fz"], rms["extended"]["Fz"]))
    for k in ("baseline", "extended"):
        summary[k]["rms_residual_per_channel_N"] = rms[k]
    # issue 9's candidate list: every move the forward selection weighed, in the order it weighed them
    summary["candidates"] = [{"name": st["move"], "criterion": st["bic"], "criterion_kind": "BIC",
                              "rms_residual_N": st["rms_N"], "admissible": st["admissible"],
                              "verdict": st["verdict"]} for st in summary["steps"]]
    summary["exudyn"] = {"steps": check.get("steps", 0), "periodicity_error": check.get("periodicity_error")}
    summary["wall_s"] = round(time.time() - t0, 3)
    notes = _mean_note(means)
    if extra["not_explained"]:
        fy = max(r["amplitude_N"] for r in extra["not_explained"]["Fy (LFV)"])
        notes.append(f"Fy (LFV) harmonics up to {fy:.3g} N are not explained: the in-plane model has no lateral force.")
    if notes:
        summary["discrepancy"] += " " + " ".join(notes)
    return Diagnosis(summary=summary, arrays=arrays, notes=tuple(input_notes(meas)))
