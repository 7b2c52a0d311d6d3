"""Two non-uniform front tyres of slightly different size on the full car, straight ahead: the beat.

:func:`beat_run` puts the same non-uniformity on both front tyres (same mounting angle), the front-right
one ``dr`` larger in free radius (:class:`~nu_exudyn.vehicle.corner_tyres.CornerTyre`), drives the
nonlinear car (:class:`~nu_exudyn.vehicle.rolling_car.RollingCar`, cruise control at the speed, steering
wheel held) for about ``beats`` beat periods, and reports:

* each front tyre's effective rolling radius measured in the run (mean wheel-centre speed over mean spin
  rate, both from the recorded channels: what the tyre model made of its load and its free radius), and
  the kinematic beat period from them (:func:`~nu_exudyn.analysis.beat.kinematic_beat_period`);
* the envelope (:func:`~nu_exudyn.analysis.beat.band_envelope`, around the wheel order) of the rack's
  lateral acceleration relative to the chassis (the steering-wheel acceleration's stand-in until the car
  records that one), of the front-left hub force (x, z) and of the chassis CoG vertical acceleration, and
  the beat period fitted to each (:func:`~nu_exudyn.analysis.beat.beat_fit`, its bounds from the record's
  length only, not from the prediction).

Why the nonlinear car and not the frequency-domain twin: the beat period is set by the two spin rates,
and those come out of the rolling contact (its re under each tyre's load after the load transfer a
larger tyre brings); the twin is linearised about spin rates it is given, so its beat would be the
kinematic one by construction. The run length is chosen from a nominal estimate (free radius minus the
nominal deflection), which only sizes the record.
"""
import math

import numpy as np

from ..analysis.beat import band_envelope, beat_fit, effective_radius, kinematic_beat_period
from ..params.tyre import load_tyre
from .full_vehicle import _preload

#: skipped at the start: the car set to the speed settles its body and its cruise control
SETTLE_S = 0.6
#: trimmed at the end: the zero-phase filter's and the Hilbert transform's edge (the envelope of a record
#: cut 0.7 s earlier differs from the full one's by 6 % 0.2 s before its end, 0.5 % at 0.5 s)
EDGE_S = 0.5
#: samples of the histories the table keeps [s]
RECORD_EVERY_S = 0.01
#: what the envelopes are taken of: result channel -> (quantity, unit)
SIGNALS = {"rack_ay_rel_mps2": ("rack_acceleration", "m/s^2"), "hub_Fx_N": ("hub_Fx", "N"),
           "hub_Fz_N": ("hub_Fz", "N"), "az_mps2": ("chassis_az", "m/s^2")}
#: the unit's suffix of a key
SUFFIX = {"m/s^2": "mps2", "N": "N"}


def nominal_beat_period(tyre, dr_m: float, speed_kmh: float) -> float:
    """The run's sizing estimate: both tyres at the nominal loaded radius, the radii dr apart."""
    r = tyre.rf0_m - tyre.rho0_m
    return kinematic_beat_period(r, r + dr_m, speed_kmh / 3.6)


def beat_run(tyre, nonuniformity, dr_m: float, speed_kmh: float, beats: float = 1.2, case: str = "unloaded",
             step_s: float = 1e-3, vehicle=None, t_end_s: float | None = None) -> dict:
    """One straight run (see the module docstring): {"metrics": {name: (value, unit)}, "histories":
    {quantity: (t_s, values, unit)}}."""
    from ..vehicle.corner_tyres import CornerTyre
    from ..vehicle.rolling_car import RollingCar
    params = load_tyre(tyre)
    if t_end_s is None:
        t_end_s = SETTLE_S + EDGE_S + beats * nominal_beat_period(params, dr_m, speed_kmh)
    car = RollingCar(vehicle=vehicle, case=case, tyre=params, preload=_preload(case),
                     corner_tyres={"fl": CornerTyre(nonuniformity), "fr": CornerTyre(nonuniformity, dr_m)})
    res = car.run(speed_kmh, t_end_s, step_s=step_s)
    return analyse(res, dr_m)


def analyse(res, dr_m: float) -> dict:
    """The metrics and histories of :func:`beat_run` from a RollingCar result with non-uniform fronts."""
    t = res["time"]
    late = t > SETTLE_S
    V = res["v_wheels_mps"][late]
    re_fl, re_fr = (effective_radius(V, res[f"{c}_Omega_radps"][late]) for c in ("fl", "fr"))
    V_mean = float(np.mean(V))
    T_kin = kinematic_beat_period(re_fl, re_fr, V_mean)
    f_wheel = V_mean / (0.5 * (re_fl + re_fr)) / (2 * math.pi)
    window = late & (t < t[-1] - EDGE_S)
    span = float(t[window][-1] - t[window][0])
    metrics = {"speed_mean_kmh": (3.6 * V_mean, "km/h"), "free_radius_offset_mm": (dr_m * 1e3, "mm"),
               "re_fl_m": (re_fl, "m"), "re_fr_m": (re_fr, "m"), "re_difference_mm": ((re_fr - re_fl) * 1e3, "mm"),
               "beat_period_kinematic_s": (T_kin, "s"), "record_s": (span, "s"),
               "Fz_fl_mean_N": (float(np.mean(res["fl_Fz_N"][late])), "N"),
               "Fz_fr_mean_N": (float(np.mean(res["fr_Fz_N"][late])), "N")}
    histories = {}
    keep = np.arange(0, int(window.sum()), max(1, int(round(RECORD_EVERY_S / float(res.meta["step_s"])))))
    tw = t[window]
    for channel, (q, unit) in SIGNALS.items():
        env = band_envelope(t, res[channel], f_wheel)[window]
        fit = beat_fit(tw, env, 0.2 * span, 5.0 * span)
        metrics[f"beat_period_{q}_s"] = (fit["period_s"], "s")
        metrics[f"beat_period_{q}_error_pct"] = (100.0 * (fit["period_s"] / T_kin - 1.0), "%")
        metrics[f"envelope_{q}_max_{SUFFIX[unit]}"] = (fit["envelope_max"], unit)
        metrics[f"envelope_{q}_min_{SUFFIX[unit]}"] = (fit["envelope_min"], unit)
        metrics[f"modulation_{q}"] = (fit["modulation"], "-")
        histories[f"envelope_{q}"] = (tw[keep], env[keep], unit)
    return {"metrics": metrics, "histories": histories}
