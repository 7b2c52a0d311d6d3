"""The full car's frequency-domain twin over speed: the order-k steady response of every output to every
effect of a non-uniformity, solved directly (issue 15 item 4; the model is :mod:`~nu_exudyn.vehicle.linear_car`).

At each speed the rolling car is linearised once (~0.05 s), then each order k of each effect is one
complex linear solve at omega = k Omega0 (Omega0 = V / re, the rolling wheel's spin rate). The columns
are those of the nonlinear :func:`~.full_vehicle.straight_run` rows: harmonics ``{out}_h{k}_{unit}``
with phases (x = amp sin(k phi + phase), phi the non-uniform wheel's angle), ``{out}_pp_{unit}`` and
``{out}_amp_{unit}`` (half the peak-to-peak of the periodic signal synthesised from all orders the
non-uniformity has), plus the twin's own modal frequencies and the lift-off flag: ``lift_off`` when the
contact force's dynamic part would take it below zero (its amplitude exceeds the static load), where a
linear model stops describing the car.
"""
import math
import time

import numpy as np
import pandas as pd

from ..vehicle.linear_car import OUTPUTS, effect_inputs
from .full_vehicle_start import linear_car    # built once per process, shared with the twin start
from .steady import ORDERS

MODEL = "full_vehicle_twin"
SYNTH_POINTS = 1024          # per revolution: resolves the catalogue's sampled profiles (<= order 64)


def order_phasors(twin, nonuniformity) -> dict:
    """{order: output phasors (OUTPUTS order)} of the twin at one speed: each effect through its own
    interfaces (contact phasors, body-load phasors), summed (the twin is linear)."""
    out = {}
    for effect in nonuniformity.effects:
        for k, w in effect_inputs(effect, twin.Omega0_radps, twin.r0_m).items():
            y = twin.response(k * twin.Omega0_radps, w)
            out[k] = out.get(k, 0j) + y
    return out


def _row(lc, twin, nonuniformity, orders) -> dict:
    phasors = order_phasors(twin, nonuniformity)
    phi = np.arange(SYNTH_POINTS) * 2 * math.pi / SYNTH_POINTS
    signal = np.zeros((len(OUTPUTS), SYNTH_POINTS))
    for k, y in phasors.items():
        signal += np.imag(np.outer(y, np.exp(1j * k * phi)))
    row = {}
    for i, (stem, unit) in enumerate(OUTPUTS.items()):
        pp = float(np.ptp(signal[i]))
        row[f"{stem}_pp_{unit}"] = pp
        row[f"{stem}_amp_{unit}"] = pp / 2
        for k in orders:
            y = phasors.get(k, np.zeros(len(OUTPUTS), complex))[i]
            row[f"{stem}_h{k}_{unit}"] = float(abs(y))
            row[f"{stem}_h{k}_phase_rad"] = float(np.angle(y))
    m_w = sum(m for _, m in lc.tyre.masses)
    contact = list(OUTPUTS).index("contact_Fz")
    row["contact_Fz_min_N"] = twin.static_Fz_N + float(signal[contact].min())
    row.update({"static_Fz_N": twin.static_Fz_N, "Fz_mean_N": twin.static_Fz_N - m_w * 9.81, "Fx_mean_N": 0.0,
                "lift_off": row["contact_Fz_amp_N"] >= twin.static_Fz_N,
                "az_body_amp_mps2": row["az_amp_mps2"],
                "wheel_frequency_Hz": twin.Omega0_radps / (2 * math.pi),
                "periodicity_error": 0.0, "converged": True, "periodic": True})
    for name, f in lc.named_modes(twin).items():
        row[f"twin_{name.replace(' ', '_')}_Hz"] = f
    return row


def car_order_response(tyre, nonuniformity, speeds_kmh, case: str = "unloaded", orders=ORDERS) -> pd.DataFrame:
    """One row per speed: the twin's order response (see the module docstring); ``wall_s`` is the time
    of that speed (linearisation and all orders and outputs), not the one-off build of the car."""
    lc = linear_car(tyre, case)
    rows = []
    for v in speeds_kmh:
        wall = time.perf_counter()
        twin = lc.at_speed(float(v))
        row = _row(lc, twin, nonuniformity, orders)
        row.update(model=MODEL, tyre_model="single_point", speed_kmh=float(v), wall_s=time.perf_counter() - wall)
        rows.append(row)
    return pd.DataFrame(rows)
