"""Campbell study: the eigenfrequencies of the quarter car and of the full car against the wheel orders.

A tyre non-uniformity of order n excites at n times the wheel's rotation frequency,
f = n V / (2 pi re); each order line meets a mode of frequency f_m at V = 2 pi f_m re / n. Those speeds
are where the chapter-5 force and acceleration curves peak (bounce ~ a few km/h, wheel hop ~ 70-80 km/h
for order 1, half that for order 2, ...).

The full car's modes are those of the rolling car (weak horizontal tyre springs) about its static
equilibrium (``vehicle.eigen.modes``); the quarter car's are its bounce and wheel-hop modes for each
tyre body.
"""
import math

import pandas as pd

from ..models.contact import ContactLaw
from ..models.nonuniformity import Nonuniformity
from ..params.tyre import TyreParams

ORDERS = (1, 2, 3, 4)
KMH = 3.6
#: the quarter car's named modes (summary keys of ``run.quarter_car_resonances``) and their names here
QUARTER_CAR_MODES = {"bounce": "bounce", "wheel_hop": "wheel hop"}
FULL_CAR_TYRE = "point_spring"      # the tyre of the full car's eigen-analysis (vehicle.assembly)


def order_frequency_hz(speed_kmh, order: int, re_m: float):
    """Frequency [Hz] of wheel order ``order`` at forward speed ``speed_kmh``: n V / (2 pi re)."""
    return order * (speed_kmh / KMH) / (2 * math.pi * re_m)


def crossing_speed_kmh(freq_hz: float, order: int, re_m: float) -> float:
    """Speed [km/h] at which wheel order ``order`` meets a mode of frequency ``freq_hz``."""
    return 2 * math.pi * freq_hz * re_m / order * KMH


def crossings(modes, re_m: float, v_max_kmh: float, orders=ORDERS) -> list[dict]:
    """One row per (mode, order): modes are dicts with model, tyre_model, mode, freq_hz."""
    rows = []
    for m in modes:
        for n in orders:
            v = crossing_speed_kmh(m["freq_hz"], n, re_m)
            rows.append({**m, "order": n, "speed_kmh": v, "re_m": re_m, "in_range": bool(v <= v_max_kmh)})
    return rows


def quarter_car_modes(params: TyreParams, tyre_models) -> list[dict]:
    from .run import quarter_car_resonances
    res = quarter_car_resonances(params, tyre_models)
    return [{"model": "quarter_car", "tyre_model": tm, "mode": name, "freq_hz": res[f"quarter_car_{tm}_{key}_hz"]}
            for tm in tyre_models for key, name in QUARTER_CAR_MODES.items()]


def full_car_modes(tyre) -> list[dict]:
    from ..vehicle.assembly import FullVehicle
    from ..vehicle.eigen import modes
    car = FullVehicle(tyre=tyre, rolling=True)
    car.static_equilibrium()
    return [{"model": "full_vehicle", "tyre_model": FULL_CAR_TYRE, "mode": name, "freq_hz": float(f)}
            for name, f in modes(car).items()]


def run_campbell(study, params: TyreParams, tyre=None) -> pd.DataFrame:
    """The study's table: model, tyre_model, mode, order | status, error | freq_hz, speed_kmh, re_m.

    A model whose eigen-analysis fails gives one failed row with the reason (the other still runs)."""
    re_m = ContactLaw(params, Nonuniformity()).re0_m
    builders = {"quarter_car": lambda: quarter_car_modes(params, study.tyre_models),
                "full_vehicle": lambda: full_car_modes(tyre or study.tyre)}
    rows = []
    for model in study.models:
        try:
            found = builders[model]()
        except Exception as exc:  # noqa: BLE001 - one model's failed eigen-analysis is reported, not fatal
            rows.append({"model": model, "tyre_model": "", "mode": "", "order": 0, "status": "failed",
                         "error": f"{type(exc).__name__}: {exc}"[:300]})
            continue
        rows += [{**r, "status": "ok", "error": ""} for r in crossings(found, re_m, max(study.speeds_kmh))]
    cols = ["model", "tyre_model", "mode", "order", "status", "error", "freq_hz", "speed_kmh", "re_m", "in_range"]
    return pd.DataFrame(rows).reindex(columns=cols)


def campbell_summary(df: pd.DataFrame) -> dict:
    """Modes for the figure; each mode's frequency and order-1 speed as scalars."""
    ok = df[df["status"] == "ok"]
    first = ok[ok["order"] == 1]
    out = {"campbell_modes": [{"model": r.model, "tyre_model": r.tyre_model, "mode": r.mode, "freq_hz": float(r.freq_hz)}
                              for r in first.itertuples()],
           "re_m": float(ok["re_m"].iloc[0]) if len(ok) else float("nan"), "orders": list(ORDERS)}
    for r in first.itertuples():
        name = f"{r.model}_{r.tyre_model}_{r.mode.replace(' ', '_')}"
        out[f"{name}_hz"] = float(r.freq_hz)
        out[f"{name}_order1_speed_kmh"] = float(r.speed_kmh)
    return out
