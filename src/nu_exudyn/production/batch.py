"""A batch of end-of-line records through to the customer (issue 19 item 1): per tyre the diagnosed
causes, the car twin's hub forces and rack acceleration per order at 80-120 km/h, the factory's verdict
and the customer's, and over the batch the confusion table.

The causes are the end-of-line split (:mod:`~nu_exudyn.diagnose.eol_diagnosis`: per order the runout's
and the stiffness variation's share of the low-speed RFV); the car is the frequency-domain twin fed the
measured runout and the split stiffness variation (:func:`~nu_exudyn.diagnose.car_prediction.end_of_line_car`,
one matrix product for the whole batch once the twin's unit responses are cached). The nonlinear car
(:func:`~nu_exudyn.rigs.full_vehicle.straight_run`) runs for a small sample when asked (``nonlinear``
tyres, the worst ones first) to show the twin still holds for these tyres; it costs about a minute a
tyre, so it is off by default.
"""
from dataclasses import dataclass, field
import math
import time

import numpy as np
import pandas as pd

from ..diagnose.car_prediction import CASE, end_of_line_car
from ..diagnose.causes import plant, unit_nonuniformity
from ..diagnose.eol_diagnosis import _arrays, channel_sd, split, verdicts
from ..diagnose.formats import EOLFile, read_data
from ..diagnose.predict import CUSTOMER_SPEEDS_KMH
from ..diagnose.table import read_table
from ..errors import InputError
from ..models.contact import ContactLaw
from ..params.tyre import load_tyre
from ..vehicle.linear_car import OUTPUTS
from .verdicts import cell_of, confusion, customer_limits, metric_values, severity, synthesised_pp

RFV_LIMIT_COLUMN = "RFV_limit_N"
CHECK_SPEED_KMH = 100.0           # the nonlinear sample's speed: the middle of the complaint range
_HUB = {"hub_Fx": "Fx", "hub_Fz": "Fz", "hub_Fy": "Fy", "rack_ay_rel": "rack_ay_rel"}


@dataclass
class Batch:
    tyres: pd.DataFrame            # one row per tyre (batch_tyres.csv)
    orders: pd.DataFrame           # one row per tyre, speed and order (batch_orders.csv)
    summary: dict
    Y: np.ndarray = field(repr=False)     # car phasors (tyre, speed, order, output in OUTPUTS order)
    rfv: np.ndarray = field(repr=False)   # the file's RFV phasors (tyre, order) [N]
    params: object = field(repr=False, default=None)


def read_batch(path, tyre) -> tuple:
    """(EOLFile, per-tyre RFV limit from the file or None, notes): the end-of-line file validated, every
    order with runout and force and both phases (the car needs the split, the split needs the phases)."""
    data = read_data(path, tyre)
    if not isinstance(data, EOLFile):
        raise InputError(path, "header", "not an end-of-line file (tyre_id,speed_kmh,H1RR_mm,H1RR_phase_deg,"
                         "H1RFV_N,H1RFV_phase_deg,...)")
    orders = sorted({k for r in data.records for k in r.rfv_N} | {k for r in data.records for k in r.runout_m})
    for k in orders:
        for fam, attr, unit in (("RR", "runout_m", "mm"), ("RFV", "rfv_N", "N")):
            for r in data.records:
                c = getattr(r, attr).get(k)
                if c is None:
                    raise InputError(path, f"H{k}{fam}_{unit}", "missing: the batch needs runout and force for every "
                                     "order it reads (the car is fed the split of the two)")
                if c.phase_rad is None:
                    raise InputError(path, f"H{k}{fam}_phase_deg", "missing: without the phases runout and "
                                     "stiffness variation cannot be told apart, nor the orders summed")
    limit = None
    unused = data.unused_columns
    if RFV_LIMIT_COLUMN in unused:
        table = read_table(path)
        limit = table.numbers(RFV_LIMIT_COLUMN)
        if (limit <= 0).any():
            i = int(np.flatnonzero(limit <= 0)[0])
            raise InputError(path, RFV_LIMIT_COLUMN, f"line {table.lines[i]}: {limit[i]:g} (a limit is > 0 N)")
        unused = tuple(c for c in unused if c != RFV_LIMIT_COLUMN)
    notes = ["not used: " + ", ".join(unused)] if unused else []
    return data, limit, notes


def _machine_plant(params, recs, orders):
    """The fixed-axle responses G_rc, G_cfz (tyre, order) at each record's machine speed."""
    speeds = sorted({r.speed_kmh for r in recs})
    pl = plant(ContactLaw(params), params.Iw_nonuniformity_kgm2, speeds, orders, ("runout", "radial_stiffness_variation"))
    si = np.array([speeds.index(r.speed_kmh) for r in recs])
    G_rc = np.stack([pl.unit[("runout", k)][si, 1] for k in orders], axis=1)
    G_cfz = np.stack([pl.unit[("radial_stiffness_variation", k)][si, 1] for k in orders], axis=1)
    return G_rc, G_cfz


def run_batch(eol: EOLFile, tyre, rfv_limit_N=None, limits=None, case: str = CASE, speeds_kmh=CUSTOMER_SPEEDS_KMH,
              rim=None, nonlinear: int = 0) -> Batch:
    """The batch (module docstring). ``rfv_limit_N``: a number or one per tyre; ``limits``: {metric:
    Limit} (default :func:`~.verdicts.customer_limits`); ``rim``: a :class:`~.mounting.Rim` for match
    mounting; ``nonlinear``: how many tyres the nonlinear car checks."""
    t0 = time.time()
    params = tyre if hasattr(tyre, "CFz_N_per_m") else load_tyre(tyre)
    limits = customer_limits() if limits is None else limits
    if rfv_limit_N is None:
        raise InputError(eol.source, RFV_LIMIT_COLUMN, "no factory RFV limit: give --rfv-limit-N or a "
                         f"{RFV_LIMIT_COLUMN} column")
    recs = eol.records
    orders = tuple(sorted({k for r in recs for k in r.rfv_N}))
    rr, rfv, _, _ = _arrays(recs, orders)
    G_rc, G_cfz = _machine_plant(params, recs, orders)
    cfza, run_N, stiff_N, s_run, s_stiff, _ = split(rr, rfv, G_rc, G_cfz, np.array(orders))
    cause = verdicts(run_N, stiff_N, s_run, s_stiff)
    s_rr, s_rfv = channel_sd(rr, rfv)
    Y, sd, _, facts = end_of_line_car(params, orders, rr, cfza, G_rc, G_cfz, s_rr, s_rfv, speeds_kmh, case)

    rfv_pp = synthesised_pp(rfv, orders)
    factory_limit = np.broadcast_to(np.asarray(rfv_limit_N, float), rfv_pp.shape)
    factory_pass = rfv_pp <= factory_limit
    values = metric_values(Y, orders, limits)
    sev = severity(values, limits)
    fine = sev <= 1.0

    ids = [r.tyre_id or f"line{r.line}" for r in recs]
    rows = {"tyre_id": ids, "line": [r.line for r in recs], "machine_speed_kmh": [r.speed_kmh for r in recs],
            "causes": [";".join(f"H{k}:{cause[i, j]}" for j, k in enumerate(orders)) for i in range(len(recs))],
            "stiffness_variation_named": np.isin(cause, ("stiffness_variation", "both")).any(axis=1),
            "rfv_pp_N": rfv_pp, "rfv_limit_N": factory_limit,
            "factory": np.where(factory_pass, "pass", "scrap")}
    for j, k in enumerate(orders):
        rows[f"H{k}_cfza_N_per_m"] = np.abs(cfza[:, j])
        rows[f"H{k}_cfza_phase_rad"] = np.angle(cfza[:, j])
        rows[f"H{k}_stiffness_share_N"] = np.abs(stiff_N[:, j])
    stems = list(OUTPUTS)
    for key, stem in _HUB.items():
        unit = OUTPUTS[stem]
        amp = np.abs(Y[..., stems.index(stem)])                # (tyre, speed, order)
        for j, k in enumerate(orders):
            rows[f"{key}_h{k}_max_{unit}"] = amp[:, :, j].max(axis=1)
    for metric, (v, at) in values.items():
        rows[metric] = v
        rows[f"{metric}_at_speed_kmh"] = np.asarray(speeds_kmh)[at]
    rows["customer_severity"] = sev
    rows["customer"] = np.where(fine, "fine", "would_shake")
    rows["cell"] = [cell_of(f, c) for f, c in zip(factory_pass, fine)]
    tyres = pd.DataFrame(rows)
    long = _orders_table(ids, Y, sd, orders, speeds_kmh)

    counts = confusion(factory_pass, fine)
    summary = {"data_file": eol.source, "tyre": params.name, "case": case, "n_tyres": len(recs), "orders": list(orders),
               "speeds_kmh": [float(v) for v in speeds_kmh], "confusion": counts,
               "scrap_rate": float(np.mean(~factory_pass)), "would_shake_rate": float(np.mean(~fine)),
               "factory_rule": {"quantity": "peak-to-peak of the RFV signal made of the file's harmonics "
                                            f"H{orders[0]}-H{orders[-1]} at the machine's speed",
                                "limit_N": (float(factory_limit[0]) if np.ptp(factory_limit) == 0 else "per tyre"),
                                "from": "file" if np.ndim(rfv_limit_N) else "option"},
               "customer_limits": [{"metric": lim.metric, "limit": lim.limit, "source": lim.source}
                                   for lim in limits.values()],
               "customer_rule": "would shake when any metric (largest over the customer speeds) exceeds its limit",
               "car": {k: facts[k] for k in ("rig", "tyre", "static_Fz_N", "lift_off")},
               "stiffness_variation_named": int(tyres["stiffness_variation_named"].sum())}
    batch = Batch(tyres, long, summary, Y, rfv, params)
    if rim is not None:
        from .mounting import match_mount
        match_mount(batch, rim, limits, speeds_kmh, case)
    if nonlinear:
        check = summary["nonlinear_check"] = twin_check(batch, rr, cfza, int(nonlinear), case)
        dev = {r["tyre_id"]: r.get("max_rel_dev", math.nan) for r in check.get("tyres", [])}
        tyres["twin_check_max_rel_dev"] = [dev.get(t, math.nan) for t in tyres["tyre_id"]]
    else:
        summary["nonlinear_check"] = {"status": "not run", "reason": "off by default (about a minute a tyre); "
                                      "--nonlinear N runs the nonlinear car for the N worst tyres"}
    summary["wall_s"] = round(time.time() - t0, 3)
    return batch


def _orders_table(ids, Y, sd, orders, speeds_kmh) -> pd.DataFrame:
    n, s, m = Y.shape[:3]
    stems = list(OUTPUTS)
    out = {"tyre_id": np.repeat(ids, s * m), "speed_kmh": np.tile(np.repeat(speeds_kmh, m), n),
           "order": np.tile(orders, n * s)}
    for key, stem in _HUB.items():
        i, unit = stems.index(stem), OUTPUTS[stem]
        out[f"{key}_amp_{unit}"] = np.abs(Y[..., i]).ravel()
        out[f"{key}_phase_rad"] = np.angle(Y[..., i]).ravel()
        out[f"{key}_sd_{unit}"] = sd[..., i].ravel()
    return pd.DataFrame(out)


def tyre_nonuniformity(rr_row, cfza_row, orders):
    """The non-uniformity of one batch tyre for the nonlinear car: its measured runout and its split
    stiffness variation per order (the same terms the twin is fed)."""
    from ..models.nonuniformity import Nonuniformity
    effects = []
    for j, k in enumerate(orders):
        for cause, p in (("runout", rr_row[j]), ("radial_stiffness_variation", cfza_row[j])):
            effects += unit_nonuniformity(cause, k, complex(p)).effects
    return Nonuniformity.of(*effects, label="batch tyre")


def twin_check(batch: Batch, rr, cfza, n: int, case: str) -> dict:
    """The nonlinear car at :data:`CHECK_SPEED_KMH` for the ``n`` worst tyres against the twin: the
    hub Fz and Fx per order, relative difference."""
    from ..rigs.full_vehicle import straight_run
    orders = batch.summary["orders"]
    speeds = batch.summary["speeds_kmh"]
    if CHECK_SPEED_KMH not in speeds:
        return {"status": "not run", "reason": f"{CHECK_SPEED_KMH:g} km/h is not a customer speed of this run"}
    si = speeds.index(CHECK_SPEED_KMH)
    worst = np.argsort(-batch.tyres["customer_severity"].to_numpy())[:n]
    stems = list(OUTPUTS)
    rows, t0 = [], time.time()
    for i in worst:
        row = {"tyre_id": batch.tyres["tyre_id"].iloc[i]}
        try:
            nl = straight_run(batch.params, tyre_nonuniformity(rr[i], cfza[i], orders), CHECK_SPEED_KMH, case)
        except Exception as exc:          # noqa: BLE001 - one failed check is a row, not a failed batch
            rows.append({**row, "status": "failed", "error": f"{type(exc).__name__}: {exc}"})
            continue
        dev = []
        for stem in ("Fz", "Fx"):
            # against the output's largest order: a 1 N order differing by 50 % is not the twin failing
            top = float(np.abs(batch.Y[i, si, :, stems.index(stem)]).max())
            for j, k in enumerate(orders):
                twin = float(abs(batch.Y[i, si, j, stems.index(stem)]))
                car = float(nl.get(f"{stem}_h{k}_N", math.nan))
                row[f"{stem}_h{k}_twin_N"], row[f"{stem}_h{k}_nonlinear_N"] = twin, car
                dev.append(abs(twin - car) / top)
        rows.append({**row, "status": "ok", "max_rel_dev": max(dev) if dev else 0.0})
    ok = [r for r in rows if r["status"] == "ok"]
    return {"status": "ok" if ok else "failed", "speed_kmh": CHECK_SPEED_KMH, "tyres": rows,
            "max_rel_dev": max((r["max_rel_dev"] for r in ok), default=None),
            "what": "hub Fz and Fx per order of the nonlinear car against the twin, the worst tyres; max_rel_dev: "
                    "|twin - nonlinear| over the twin's largest order of that output",
            "wall_s": round(time.time() - t0, 1)}
