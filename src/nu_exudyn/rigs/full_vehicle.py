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

SETTLE_S = 4.0
MIN_WINDOW_S = 2.0
N_REV = 2
PERIODIC_TOL = 0.03         # the car pulls and yaws slowly (lateral CoG offset): 3 % between half-windows
FORCE_FLOOR_N = 1.0
ORDERS = (1, 2, 3, 4)
#: channel of the RollingCar Result -> column stem and unit of the study
CHANNELS = {"hub_Fx_N": ("Fx", "N"), "hub_Fz_N": ("Fz", "N"), "hub_Fy_N": ("Fy", "N"),
            "ax_mps2": ("ax", "mps2"), "ay_mps2": ("ay", "mps2"), "az_mps2": ("az", "mps2"),
            "rack_ay_rel_mps2": ("rack_ay_rel", "mps2")}


def lane_keeper(car, speed_mps, t_end_s):
    """A driver holding the start line (pure pursuit, 1.5 s preview): the car's own asymmetry (the
    lateral CoG offset its corner weights imply) would otherwise make it drift and yaw slowly, which
    modulates the wheel loads at a frequency that is not a wheel order."""
    from ..driver.controllers import PathFollower, PurePursuit
    from ..driver.paths import Polyline
    g = car.vehicle.global_
    b = g.wheelbase_m + car.vehicle.mass_case(car.case).body_cog_m[0]      # CoG to rear axle (x < 0)
    follower = PathFollower(PurePursuit(wheelbase_m=g.wheelbase_m, steering_ratio=g.steer_ratio,
                                        rear_axle_offset_m=b, lookahead_min_m=5.0, lookahead_time_s=1.5,
                                        offset_integral_gain_rad_per_m_s=0.002))
    h, line = [None], []

    def steer(t, state):
        if not line:        # the line through the start position, along x
            line.append(Polyline((state["x"] - 10.0, state["x"] + speed_mps * t_end_s + 200.0),
                                 (state["y"], state["y"])))
        dt = t - h[0] if h[0] is not None else 1e-3
        h[0] = t
        return follower.step(max(dt, 1e-6), line[0], state["x"], state["y"], state["yaw"], state["v"],
                             state["vy"], state["yaw_rate"])
    return steer


@lru_cache(maxsize=4)
def _preload(case):
    """Strut preloads of the kerb position (K&C rig under the static load): once per process."""
    from ..vehicle.assembly import FullVehicle
    return FullVehicle(case=case).preload_N


def synchronous_average(t, phi, x, window, n_rev):
    """The wheel-periodic part of x over the last ``n_rev`` revolutions (``window``): a quadratic trend in
    time removed, then the revolutions resampled by angle; returns rows (first half mean, second half
    mean) so that the last row is the average of the last half and the change between rows is the
    periodicity error."""
    t0 = t[window][0]
    coef = np.polyfit(t[window] - t0, x[window], 2)
    rev = revolutions(phi, x - np.polyval(coef, t - t0), n_rev)     # the trend continued outside
    half = n_rev // 2
    return np.vstack([rev[:half].mean(axis=0), rev[half:].mean(axis=0)])


def straight_run(tyre: str, nonuniformity, speed_kmh: float, case: str = "unloaded", step_s: float = 1e-3,
                 settle_s: float = SETTLE_S, n_rev: int = N_REV, keep_lane: bool = False,
                 tyre_model: str = "single_point") -> dict:
    """One operating point: scalars with units in their names (see the module docstring).
    ``tyre_model``: the tyre body (models.tyre_body) of the non-uniform front-left tyre."""
    from ..vehicle.rolling_car import RollingCar
    if not (math.isfinite(speed_kmh) and speed_kmh > 0.0):
        raise ValueError(f"speed_kmh must be > 0 for straight running, got {speed_kmh!r}")
    car = RollingCar(case=case, tyre=tyre, nonuniformity=nonuniformity, preload=_preload(case),
                     tyre_models={"fl": tyre_model})
    V = speed_kmh / 3.6
    T = 2 * math.pi * car.tyres["fl"].law.re0_m / V
    n = max(n_rev, int(math.ceil(MIN_WINDOW_S / T)))
    t_end = settle_s + (n + 0.05) * T
    steer = lane_keeper(car, V, t_end) if keep_lane else None
    res = car.run(speed_kmh, t_end, step_s=step_s, steer=steer)
    phi = res["fl_phi_rad"]
    window = phi >= phi[-1] - n * 2 * math.pi
    out = {}
    for ch, (stem, unit) in CHANNELS.items():
        rev = synchronous_average(res["time"], phi, res[ch], window, n)
        out[f"{stem}_pp_{unit}"] = peak_to_peak(rev)
        out[f"{stem}_amp_{unit}"] = out[f"{stem}_pp_{unit}"] / 2
        out[f"{stem}_mean_{unit}"] = float(np.mean(res[ch][window]))
        for k, (amp, ph) in harmonics(rev, ORDERS).items():
            out[f"{stem}_h{k}_{unit}"] = amp
            out[f"{stem}_h{k}_phase_rad"] = ph
        if stem in ("Fx", "Fz"):
            out[f"{stem}_periodicity_error"] = periodicity_error(rev, FORCE_FLOOR_N)
    fz = res["fl_Fz_N"][window]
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
