"""The full car driving straight at constant speed with a non-uniform tyre (chapter 5, full-vehicle rows).

:func:`straight_run` runs :class:`~nu_exudyn.vehicle.rolling_car.RollingCar` with the non-uniform tyre
on the front-left wheel (uniform tyres elsewhere, cruise control holding the speed, steering wheel held)
for a settling time, then measures the last whole revolutions of the front-left wheel: the force the
wheel puts on its hub (x forward, z up, world axes; the thesis's "force at the wheel-hub revolute
joint"), the chassis CoG accelerations and the steering rack's lateral acceleration relative to the
chassis. Amplitudes are half the peak-to-peak over the last revolution (as the chapter-5 rows of the
other models), with harmonics 1-4 of wheel rotation beside them.

There is no continuation of a run: the settling time is fixed (3 s: the body bounce, damping ratio
~0.2 at 1.2 Hz, decays to ~1 %), and the change between the last two revolutions is reported
(``periodicity_error``) instead of extending the run until it is small.
"""
from functools import lru_cache
import math

import numpy as np

from ..analysis.periodic import revolutions, peak_to_peak, harmonics, periodicity_error

SETTLE_S = 3.0
MIN_WINDOW_S = 1.0
N_REV = 2
PERIODIC_TOL = 0.02
FORCE_FLOOR_N = 1.0
ORDERS = (1, 2, 3, 4)
#: channel of the RollingCar Result -> column stem and unit of the study
CHANNELS = {"hub_Fx_N": ("Fx", "N"), "hub_Fz_N": ("Fz", "N"), "hub_Fy_N": ("Fy", "N"),
            "ax_mps2": ("ax", "mps2"), "ay_mps2": ("ay", "mps2"), "az_mps2": ("az", "mps2"),
            "rack_ay_rel_mps2": ("rack_ay_rel", "mps2")}


@lru_cache(maxsize=4)
def _preload(case):
    """Strut preloads of the kerb position (K&C rig under the static load): once per process."""
    from ..vehicle.assembly import FullVehicle
    return FullVehicle(case=case).preload_N


def straight_run(tyre: str, nonuniformity, speed_kmh: float, case: str = "unloaded", step_s: float = 1e-3,
                 settle_s: float = SETTLE_S, n_rev: int = N_REV) -> dict:
    """One operating point: scalars with units in their names (see the module docstring)."""
    from ..vehicle.rolling_car import RollingCar
    if not (math.isfinite(speed_kmh) and speed_kmh > 0.0):
        raise ValueError(f"speed_kmh must be > 0 for straight running, got {speed_kmh!r}")
    car = RollingCar(case=case, tyre=tyre, nonuniformity=nonuniformity, preload=_preload(case))
    V = speed_kmh / 3.6
    T = 2 * math.pi * car.tyres["fl"].law.re0_m / V
    window = max(n_rev * T, MIN_WINDOW_S)
    window = math.ceil(window / T) * T
    res = car.run(speed_kmh, settle_s + window + 0.05 * T, step_s=step_s)
    phi = res["fl_phi_rad"]
    n = max(n_rev, int(round(window / T)))
    out = {}
    for ch, (stem, unit) in CHANNELS.items():
        rev = revolutions(phi, res[ch], n)
        out[f"{stem}_pp_{unit}"] = peak_to_peak(rev)
        out[f"{stem}_amp_{unit}"] = out[f"{stem}_pp_{unit}"] / 2
        out[f"{stem}_mean_{unit}"] = float(rev[-1].mean())
        for k, (amp, ph) in harmonics(rev, ORDERS).items():
            out[f"{stem}_h{k}_{unit}"] = amp
            out[f"{stem}_h{k}_phase_rad"] = ph
        if stem in ("Fx", "Fz"):
            out[f"{stem}_periodicity_error"] = periodicity_error(rev, FORCE_FLOOR_N)
    fz = revolutions(phi, res["fl_Fz_N"], n)[-1]
    err = max(out["Fx_periodicity_error"], out["Fz_periodicity_error"])
    out.update({"az_body_amp_mps2": out["az_amp_mps2"], "wheel_frequency_Hz": 1.0 / T,
                "periodicity_error": err, "periodic": err <= PERIODIC_TOL,
                "contact_Fz_min_N": float(fz.min()), "lift_off": bool(fz.min() <= 0.0),
                "speed_mean_kmh": float(np.mean(res["vx_mps"][res["time"] > settle_s]) * 3.6),
                "lateral_drift_m": float(res["y_m"][-1] - res["y_m"][0]),
                "simulated_s": float(res["time"][-1]), "steps": int(len(res["time"])),
                "sim_per_wall": res.meta["sim_per_wall"]})
    return out


def full_vehicle_resonances(tyre: str, case: str = "unloaded") -> dict:
    """The rolling car's named eigenfrequencies and the speeds where wheel order 1 meets them."""
    from ..models.contact import ContactLaw
    from ..params.tyre import load_tyre
    from ..vehicle.assembly import FullVehicle
    from ..vehicle.eigen import modes
    fv = FullVehicle(case=case, tyre=tyre, rolling=True, preload=_preload(case))
    fv.static_equilibrium()
    re = ContactLaw(load_tyre(tyre)).re0_m
    out = {}
    for name, f in modes(fv).items():
        key = name.replace(" ", "_")
        out[f"full_vehicle_{key}_hz"] = f
        out[f"full_vehicle_{key}_speed_kmh"] = 2 * math.pi * f * re * 3.6
    return out
