"""Campbell study: the eigenfrequencies of the quarter car and of the full car against the wheel orders.

A tyre non-uniformity of order n excites at n times the wheel's rotation frequency,
f = n V / (2 pi re); each order line meets a mode of frequency f_m at V = 2 pi f_m re / n. Those speeds
are where the chapter-5 force and acceleration curves peak (bounce ~ a few km/h, wheel hop ~ 70-80 km/h
for order 1, half that for order 2, ...).

The full car's modes are those of the rolling car (weak horizontal tyre springs) about its static
equilibrium (``vehicle.eigen.modes``); the quarter car's are its bounce and wheel-hop modes for each
tyre body.
"""
import pandas as pd

from ..analysis.wheel_orders import ORDERS, Resonance, crossing_speed_kmh
from ..models.contact import ContactLaw
from ..models.nonuniformity import Nonuniformity
from ..params.tyre import TyreParams
from .resonances import quarter_car_resonances, summary_of

FULL_CAR_TYRE = "point_spring"      # the tyre of the full car's eigen-analysis (vehicle.assembly)


def crossings(modes, re_m: float, v_max_kmh: float, orders=ORDERS) -> list[dict]:
    """One row per (mode, order): modes are dicts with model, tyre_model, mode, freq_hz."""
    rows = []
    for m in modes:
        for n in orders:
            v = crossing_speed_kmh(m["freq_hz"], n, re_m)
            rows.append({**m, "order": n, "speed_kmh": v, "re_m": re_m, "in_range": bool(v <= v_max_kmh)})
    return rows


def _row(r: Resonance) -> dict:
    return {"model": r.model, "tyre_model": r.tyre_model, "mode": r.mode, "freq_hz": r.freq_hz}


def quarter_car_modes(params: TyreParams, tyre_models) -> list[dict]:
    return [_row(r) for r in quarter_car_resonances(params, tyre_models)]


def full_car_modes(tyre) -> list[dict]:
    from ..vehicle.assembly import FullVehicle
    from ..vehicle.eigen import modes
    from ..vehicle.steering import steering_wheel_mode_hz
    car = FullVehicle(tyre=tyre, rolling=True)
    car.static_equilibrium()
    # issue 17: the released steering wheel's own mode (eq. 3.1; the eigen-analysis holds the wheel)
    return [{"model": "full_vehicle", "tyre_model": FULL_CAR_TYRE, "mode": name, "freq_hz": float(f)}
            for name, f in modes(car).items()] + [
        {"model": "full_vehicle", "tyre_model": FULL_CAR_TYRE, "mode": "steering wheel",
         "freq_hz": steering_wheel_mode_hz(car.vehicle.steering)}]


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
    """The modes (typed records, the table's order-1 rows) for the figure, with their scalar view."""
    ok = df[df["status"] == "ok"]
    first = ok[ok["order"] == 1]
    records = [Resonance(r.model, r.tyre_model, r.mode, float(r.freq_hz), float(r.re_m)) for r in first.itertuples()]
    return {**summary_of(records), "re_m": float(ok["re_m"].iloc[0]) if len(ok) else float("nan"),
            "orders": list(ORDERS)}
