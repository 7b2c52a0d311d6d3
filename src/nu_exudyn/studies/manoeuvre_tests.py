"""One operating point of each validation manoeuvre (thesis section 3.4, Appendix B) on the rolling car.

Every ``point_*`` function builds a :class:`~nu_exudyn.vehicle.rolling_car.RollingCar` for the point's
load state, drives the manoeuvre (:func:`nu_exudyn.vehicle.manoeuvre.drive`) and returns
``{"rows": [(quantity, x, y, unit, x_name, x_unit), ...], "metrics": [(name, value, unit), ...]}``:
curves for data.csv and the scalar values the standard defines (nu_exudyn.analysis.handling).
Angles are reported in degrees, as the standards and the thesis's figures give them.

Choices the thesis does not fix are named ASSUMED here or in the manoeuvre files (vehicle/manoeuvres).
"""
import math
from dataclasses import dataclass, replace

import numpy as np

from ..analysis import handling
from ..driver.crosswind import CrosswindZone, side_force_N
from ..driver.inputs import Step
from ..driver.manoeuvres import load_manoeuvre
from ..driver.paths import iso3888_1_gates
from ..errors import InputError

DEG = 180.0 / math.pi
#: measured: the 1.7 Hz roll/yaw response is the same at 1 and 2 ms (see report); and the random steer at
#: 100 km/h (6 s quick input): 1 against 2 ms moves its gains, phase and coherences by < 0.7 %, while 4 ms
#: breaks it (a_y coherence 0.87 -> 0.62, yaw phase at 1 Hz -19.6 -> -28.5 deg) and a 5 ms steering step
#: oscillates: the tyres' slip states are stepped outside the implicit solve (staggered), which needs a
#: step well below their time constant sigma / V, 10-20 ms at 100 km/h. 2 ms is the largest safe step
STEP_S = 2e-3
RECORD_S = 0.01            # histories at 100 Hz: 25 samples per period of 4 Hz
#: ASSUMED driver's feed-forward understeer [rad/(m/s^2)] (road wheel, all path-following tests): about
#: what the car needs (measured at 4 m/s^2 on the circle: (49 - 29.7) deg / 18.3 / 4 m/s^2 unloaded,
#: slightly less loaded), so that the path follower's integral has little left to do and the car
#: settles in a few seconds; a steady state on the circle does not depend on it, the lane change's path
#: error does (a driver who knows the car)
DRIVER_UNDERSTEER_RAD_PER_MPS2 = 0.0045
#: ASSUMED driver on the closed-loop tests, replacing the manoeuvre files' preview (0.8 / 0.5 s) and
#: integral gain (0.004): with those the driver and the car's 1.1-1.4 Hz yaw/roll mode oscillate. A
#: preview of 1.2 s, half the integral gain and a 0.1 s lag on the command (a driver's neuromuscular lag)
#: hold the car steady in the ISO 4138 window (steering-wheel spread, measured: 0.25 / 0.26 deg at
#: 4 m/s^2 unloaded / loaded, 0.41 / 3.1 deg at 6 m/s^2); a 0.2 s lag left 4 and 10 deg loaded
DRIVER_PREVIEW_S = 1.2
#: ASSUMED preview of the lane-change driver: 1.2 s cuts the ISO 3888-1 lanes (the centre line leaves
#: all three at 80 km/h), 0.8 s overshoots the loaded car's exit; 1.0 s keeps the unloaded car's centre
#: line inside every lane (measured; path deviation 0.54 m)
LANE_CHANGE_PREVIEW_S = 1.0
DRIVER_OFFSET_INTEGRAL_GAIN = 0.002
DRIVER_LAG_S = 0.1
#: ASSUMED entry of an ISO 4138 step: the car starts straight at the entry speed and the driver turns
#: onto the circle at a_y <= 3 m/s^2; the cruise control then raises a_y at 1 m/s^2 per second to the
#: step's. Entering at the step's speed directly (a step of curvature) made the driver overshoot past
#: the tyres' limit at 7 m/s^2 (the car spun); ISO 4138 allows any way of reaching the steady state
ENTRY_AY_MPS2 = 3.0
ENTRY_AY_RATE_MPS3 = 1.0
#: ASSUMED: an ISO 4138 run whose side slip passes this has spun for good (the loaded car at 7 m/s^2
#: reached 15.5 deg and weaved back, the unloaded one at 8 m/s^2 went on past 90 deg until the solver gave
#: up on the tumbling car, 4.5 s later); the run ends there, failed at its grip limit (grip_limit), instead
#: of integrating a car that no longer tests anything
SPUN_STOP_DEG = 30.0
#: J-turn (ISO 7401 step): the steering-wheel step is sized as a test driver does, by a pre-run: the
#: manoeuvre file's first guess, then scaled by the a_y asked for over the a_y it gave (two iterations;
#: the study reports the a_y reached and the step used)
J_TURN_SIZING_RUNS = 3


@dataclass(frozen=True)
class Timing:
    """Simulated durations of one point [s]: full, or quick (a smoke test of the pipeline)."""
    settle_s: float
    duration_s: float


def _car(load_state, **kw):
    """The handling car: four uniform Magic Formula tyres. (The rolling car's default front-left tyre
    has the thesis's in-plane contact law, whose longitudinal force is linear in the slip: right for
    the vibration studies, but it never saturates, so a full stop would brake that wheel harder.)"""
    from ..vehicle.rolling_car import RollingCar
    kw.setdefault("nonuniform_longitudinal", "magic_formula")
    return RollingCar(case=load_state, **kw)


def _drive(car, man, **kw):
    from ..vehicle.manoeuvre import drive
    if "follower" in kw:
        kw.setdefault("steer_lag_s", DRIVER_LAG_S)
    return drive(car, man, step_s=STEP_S, record_every=int(round(RECORD_S / STEP_S)), **kw)


def _series(rows, quantity, x, y, unit, x_name, x_unit, every=1):
    for xi, yi in zip(np.asarray(x)[::every], np.asarray(y)[::every]):
        rows.append((quantity, float(xi), float(yi), unit, x_name, x_unit))


def _histories(rows, res, t0=0.0, every=5, channels=None):
    """Time histories from ``t0`` (angles in deg), every ``every``-th recorded sample."""
    t = res["time"]
    keep = t >= t0
    for ch, q, unit, scale in channels or (
            ("delta_sw_rad", "steering_wheel_angle", "deg", DEG), ("yaw_rate_radps", "yaw_rate", "deg/s", DEG),
            ("ay_body_mps2", "lateral_acceleration", "m/s^2", 1.0), ("beta_rad", "sideslip_angle", "deg", DEG),
            ("roll_rad", "roll_angle", "deg", DEG), ("v_body_mps", "speed", "m/s", 1.0)):
        _series(rows, q, t[keep] - t0, res[ch][keep] * scale, unit, "time", "s", every)


def _window_mean(res, key, t_from):
    t = res["time"]
    return float(np.mean(res[key][t >= t_from]))


# --- ISO 4138 --------------------------------------------------------------------------------------

def _entry_profile(V_mps, R_m, ay_entry=ENTRY_AY_MPS2, rate=ENTRY_AY_RATE_MPS3):
    """Set speed over time for one step: enter the circle at ``ay_entry`` at most, then raise a_y at
    ``rate`` to the step's V^2/R. Returns (profile(t), ramp duration [s])."""
    V0 = min(V_mps, math.sqrt(ay_entry * R_m))
    ramp = (V_mps ** 2 - V0 ** 2) / R_m / rate

    def profile(t):
        if t >= ramp:
            return V_mps
        return math.sqrt(V0 ** 2 + rate * R_m * t)
    return profile, ramp


def point_steady_circular(load_state, ay_mps2, timing: Timing):
    """One lateral-acceleration step on R = 100 m: the car enters the circle at no more than
    ``ENTRY_AY_MPS2``, the cruise control raises the speed to the step's, then the last
    ``steady_window_s`` of ``timing`` (counted from the end of the ramp) are averaged."""
    man = load_manoeuvre("iso4138-steady-circular")
    R = man.condition("radius_m")
    V = math.sqrt(ay_mps2 * R)
    profile, ramp = _entry_profile(V, R)
    timing = Timing(timing.settle_s + ramp, timing.duration_s + ramp)
    from ..vehicle.rolling_car import RunFailed
    car = _car(load_state)
    try:
        res = _drive(car, man, t_end_s=timing.duration_s, follower=_driver(car, man), speed_profile=profile,
                     stop=_spun)
    except RunFailed as exc:
        # a car that spun first reached its grip limit, and the solver gave up on the spinning car (wheels
        # lifting, slip angles past 90 deg); a car still on its circle failed numerically, which says
        # nothing of where it would leave the circle
        limit = grip_limit(exc.partial, ay_mps2)
        if limit:
            return {"status": "failed", "error": f"{limit}; the solver gave up on the spinning car at "
                                                 f"t = {exc.time_s:.1f} s"}
        return {"status": "failed", "error": f"solver failure, not a handling limit: {exc}"}
    if res.meta.get("stopped_s") is not None:
        return {"status": "failed", "error": f"{grip_limit(res, ay_mps2)}; the run ended at t = "
                                             f"{res.meta['stopped_s']:.1f} s, side slip past {SPUN_STOP_DEG:g} deg"}
    t_from = timing.duration_s - min(man.condition("steady_window_s"), timing.duration_s - timing.settle_s)
    return steady_circle_point(res, t_from, R, ay_mps2)


def _spun(t, state) -> bool:
    """The circle run's outcome is decided: the car has spun (:data:`SPUN_STOP_DEG`)."""
    return state["v"] > 1.0 and abs(math.atan2(state["vy"], state["v"])) > math.radians(SPUN_STOP_DEG)


def grip_limit(res, ay_mps2) -> str:
    """The handling limit a circle run ``res`` (histories, or None) met on its way to ``ay_mps2`` ("" if
    none): the car spun (side slip past :data:`~nu_exudyn.analysis.handling.SPIN_SIDESLIP_RAD`), having
    held at most the a_y before it, so the car cannot hold ``ay_mps2`` on its circle."""
    if res is None or not len(res["time"]):
        return ""
    beta = np.abs(res["beta_rad"])
    over = np.flatnonzero(beta > handling.SPIN_SIDESLIP_RAD)
    if not over.size:
        return ""
    i = int(over[0])
    held = float(np.max(res["ay_body_mps2"][:i + 1]))
    return (f"grip limit: the car spun at t = {res['time'][i]:.1f} s (side slip past "
            f"{math.degrees(handling.SPIN_SIDESLIP_RAD):.0f} deg) after a_y {held:.2f} m/s^2 at most, so it cannot hold "
            f"{ay_mps2:g} m/s^2 on this circle")


def steady_circle_point(res, t_from, R, ay_mps2):
    """The point's rows and metrics from the histories ``res`` (time, ay_body, delta_sw, beta, roll,
    yaw rate, v_body) averaged from ``t_from``, on a circle of radius ``R`` [m]; ``failed`` with the
    reason if the run left its circle or spun (:func:`nu_exudyn.analysis.handling.circle_departure`)."""
    m = {k: _window_mean(res, k, t_from) for k in ("ay_body_mps2", "delta_sw_rad", "beta_rad", "roll_rad",
                                                     "yaw_rate_radps", "v_body_mps")}
    radius = m["v_body_mps"] / m["yaw_rate_radps"] if m["yaw_rate_radps"] > 1e-6 else math.inf
    t = res["time"]
    late = t >= t_from
    sw_spread = float(np.ptp(res["delta_sw_rad"][late])) * DEG
    ay = m["ay_body_mps2"]
    rows = [(q, ay, y, u, "lateral_acceleration", "m/s^2") for q, y, u in (
        ("steering_wheel_angle", m["delta_sw_rad"] * DEG, "deg"), ("sideslip_angle", m["beta_rad"] * DEG, "deg"),
        ("roll_angle", m["roll_rad"] * DEG, "deg"), ("path_radius", radius, "m"),
        ("steering_wheel_spread_in_window", sw_spread, "deg"), ("speed", m["v_body_mps"], "m/s"))]
    # the car holds the circle when its path radius is within 5 % of R (ISO 4138 asks for a steady
    # condition on the circle; beyond that the steering limit or the tyres have been reached)
    holds = abs(radius - R) <= 0.05 * R
    rows.append(("holds_circle", ay, float(holds), "-", "lateral_acceleration", "m/s^2"))
    out = {"rows": rows, "metrics": [("target_ay", ay_mps2, "m/s^2")]}
    # a run off its circle (or spun) has no steady state to report: failed, with what it did
    beta_max = float(np.max(np.abs(res["beta_rad"][late])))
    why = handling.circle_departure(radius, R, sideslip_rad=beta_max)
    if why:
        limit = grip_limit(res, ay_mps2)
        out.update(status="failed", error=f"{why}; steering-wheel angle {m['delta_sw_rad'] * DEG:.0f} deg, "
                                          f"a_y {ay:.2f} m/s^2 (target {ay_mps2:g})" + (f"; {limit}" if limit else ""))
    return out


def _driver(car, man, preview_s=DRIVER_PREVIEW_S):
    from ..vehicle.manoeuvre import path_follower
    f = path_follower(car, man)
    return replace(f, pursuit=replace(f.pursuit, understeer_gradient_rad_per_mps2=DRIVER_UNDERSTEER_RAD_PER_MPS2,
                                      lookahead_time_s=preview_s,
                                      offset_integral_gain_rad_per_m_s=DRIVER_OFFSET_INTEGRAL_GAIN))


# --- ISO 7401 random steer -------------------------------------------------------------------------

def point_random_steer(load_state, timing: Timing):
    """H1 over the last ``conditions.analysed_periods_count`` whole periods of the file's multisine, one
    period a segment, boxcar window, no overlap (vehicle/manoeuvres/iso7401-random-steer.toml): exact
    at the excited lines for a linear car once its response is periodic, the averages over periods
    carrying what is not periodic into the coherence. A run shorter than the file's (quick) drives a
    multisine of the same band, peak and count of analysed periods, its period, lead-in and fade-in
    scaled down to fit (lines from 1 / period)."""
    man = load_manoeuvre("iso7401-random-steer")
    sig = man.inputs.steering_wheel_rad
    key = "conditions.analysed_periods_count"
    count = man.condition("analysed_periods_count")
    if count != int(count) or count < 1:
        raise InputError(man.file or man.name, key, f"must be a whole number >= 1, got {count!r}")
    count = int(count)
    duration = timing.duration_s - timing.settle_s
    if duration < sig.duration_s - 1e-9:
        scale = duration / sig.duration_s
        period = round(sig.period() * scale / RECORD_S) * RECORD_S    # whole records per segment
        sig = replace(sig, f_low_hz=max(sig.f_low_hz, 1.0 / period), duration_s=duration, period_s=period,
                      t_start_s=timing.settle_s, fade_s=sig.fade_s * scale)
    try:
        t_from, _ = sig.steady_window_s(count)
    except InputError as exc:
        raise InputError(man.file or man.name, key, exc.message) from None
    man = man.with_inputs(steering_wheel_rad=sig)
    car = _car(load_state)
    res = _drive(car, man, t_end_s=timing.duration_s)
    t = res["time"]
    per_segment = int(round(sig.period() / RECORD_S))
    i0 = int(np.searchsorted(t, t_from - 0.5 * RECORD_S))
    keep = slice(i0, i0 + count * per_segment)
    if i0 + count * per_segment > t.size:
        raise InputError("point_random_steer", "timing", f"the run ends at {t[-1]:g} s, before the "
                         f"last analysed period ({t_from:g} s + {count} x {sig.period():g} s)")
    ts = t[i0] + RECORD_S * np.arange(count * per_segment)     # the recorded times, rounded onto their grid
    f_max = man.condition("frequency_max_hz")
    fr = handling.random_steer_frfs(ts, res["delta_sw_rad"][keep], res["yaw_rate_radps"][keep],
                                    res["ay_body_mps2"][keep], res["roll_rad"][keep], f_max_hz=f_max,
                                    nperseg=per_segment, window="boxcar", overlap=0.0, f_min_hz=sig.f_low_hz)
    f = fr["frequency_hz"]
    rows = []
    for q, unit in (("yaw_rate_per_steer_gain_1_per_s", "1/s"), ("yaw_rate_per_steer_phase_deg", "deg"),
                    ("yaw_rate_per_steer_coherence", "-"), ("ay_per_steer_gain_mps2_per_deg", "(m/s^2)/deg"),
                    ("ay_per_steer_phase_deg", "deg"), ("ay_per_steer_coherence", "-"),
                    ("roll_per_ay_gain_deg_per_mps2", "deg/(m/s^2)"), ("roll_per_ay_phase_deg", "deg"),
                    ("roll_per_ay_coherence", "-")):
        _series(rows, q.rsplit("_", 1)[0] if q.endswith("_deg") and "phase" in q else q, f, fr[q], unit,
                "frequency", "Hz")
    lo, hi = man.condition("coherence_band_low_hz"), man.condition("coherence_band_high_hz")
    band = (f >= lo) & (f <= hi)
    metrics = [("max_abs_ay", float(np.max(np.abs(res["ay_body_mps2"][t >= sig.t_start_s]))), "m/s^2"),
               ("speed_mean", float(np.mean(res["v_body_mps"][keep])) * 3.6, "km/h")]
    for name in ("yaw_rate_per_steer", "ay_per_steer", "roll_per_ay"):
        metrics.append((f"{name}_min_coherence_{lo:g}_{hi:g}hz", float(np.min(fr[f"{name}_coherence"][band]))
                        if band.any() else math.nan, "-"))
    ch = handling.frf_characteristics(f, fr["yaw_rate_per_steer_gain_1_per_s"], fr["yaw_rate_per_steer_phase_deg"])
    metrics += [("yaw_rate_gain_low_frequency", ch["low_frequency_gain"], "1/s"),
                ("yaw_rate_resonance_frequency", ch["resonance_frequency_hz"], "Hz"),
                ("yaw_rate_peak_gain_ratio", ch["peak_gain_ratio"], "-"),
                ("yaw_rate_phase_at_1hz", ch["phase_at_1hz_deg"], "deg")]
    return {"rows": rows, "metrics": metrics}


# --- ISO 3888 lane change --------------------------------------------------------------------------

def point_lane_change(load_state, timing: Timing):
    from ..vehicle.manoeuvre import path_through_start
    man = load_manoeuvre("iso3888-lane-change")
    car = _car(load_state)
    run_in = timing.settle_s * man.speed_mps        # the straight before the entry gate
    placed = path_through_start(man.path, car, run_in_m=run_in)
    res = _drive(car, man, t_end_s=timing.duration_s, path=placed,
                 follower=_driver(car, man, preview_s=LANE_CHANGE_PREVIEW_S))
    x0 = placed.x_m[0] + (-man.path.x_m[0])          # the entry gate (x = 0 of the track)
    x = res["x_m"] - x0
    rows = []
    every = 5
    for ch, q, unit, scale in (("y_m", "lateral_position", "m", 1.0), ("delta_sw_rad", "steering_wheel_angle", "deg", DEG),
                               ("yaw_rate_radps", "yaw_rate", "deg/s", DEG), ("ay_body_mps2", "lateral_acceleration", "m/s^2", 1.0),
                               ("beta_rad", "sideslip_angle", "deg", DEG), ("roll_rad", "roll_angle", "deg", DEG)):
        _series(rows, q, x, res[ch] * scale, unit, "distance_from_entry_gate", "m", every)
    path_y = np.interp(x, np.asarray(placed.x_m) - x0, placed.y_m)
    _series(rows, "path_lateral_position", x, path_y, "m", "distance_from_entry_gate", "m", every)
    width = car.vehicle.global_.width_m
    left = handling.lane_departures(x, res["y_m"] - placed.y_m[0], iso3888_1_gates(width), width)
    hits = len(left)
    on_track = (x >= 0.0) & (x <= 125.0)
    metrics = [("max_abs_steering_wheel_angle", float(np.max(np.abs(res["delta_sw_rad"][on_track]))) * DEG, "deg"),
               ("max_abs_yaw_rate", float(np.max(np.abs(res["yaw_rate_radps"][on_track]))) * DEG, "deg/s"),
               ("max_abs_ay", float(np.max(np.abs(res["ay_body_mps2"][on_track]))), "m/s^2"),
               ("max_abs_path_deviation", float(np.max(np.abs(res["y_m"][on_track] - path_y[on_track]))), "m"),
               ("lanes_left_by_body", float(hits), "-"),
               ("largest_lane_excess", max((e for _, e in left), default=0.0), "m"),
               ("track_end_reached", float(x[-1] >= 125.0), "-")]
    out = {"rows": rows, "metrics": metrics}
    # ISO 3888-1: a run that hits a cone (the body leaves a lane) is not a valid run
    why = [f"lane {n} by {e:.2f} m" for n, e in left]
    if x[-1] < 125.0:
        why.append(f"the track's end (125 m) not reached ({x[-1]:.0f} m)")
    if why:
        out.update(status="failed", error="the car's body leaves " + "; ".join(why) + " (a cone hit, ISO 3888-1)"
                   if left else "; ".join(why))
    return out


# --- ISO 7401 step steer (J-turn) and the steering step of Fig. 3.5 ---------------------------------

def _step_point(man, load_state, timing, stiff=False):
    from ..vehicle.manoeuvre import stiff_steering
    sig = man.inputs.steering_wheel_rad
    sig = replace(sig, t_start_s=timing.settle_s)
    man = man.with_inputs(steering_wheel_rad=sig)
    car = _car(load_state)
    if stiff:
        stiff_steering(car)
    res = _drive(car, man, t_end_s=timing.duration_s)
    rows = []
    _histories(rows, res, every=2, channels=(
        ("delta_sw_rad", "steering_wheel_angle", "deg", DEG), ("yaw_rate_radps", "yaw_rate", "deg/s", DEG),
        ("ay_body_mps2", "lateral_acceleration", "m/s^2", 1.0), ("beta_rad", "sideslip_angle", "deg", DEG),
        ("roll_rad", "roll_angle", "deg", DEG), ("fl_steer_rad", "front_left_wheel_steer", "deg", DEG)))
    t = res["time"]
    window = man.condition("steady_window_s", 1.0)
    metrics = []
    for ch, name, scale, unit in (("yaw_rate_radps", "yaw_rate", DEG, "deg/s"), ("ay_body_mps2", "ay", 1.0, "m/s^2")):
        m = handling.step_response_metrics(t, res["delta_sw_rad"], res[ch], steady_window_s=window)
        metrics += [(f"{name}_steady_state", m["steady_state_value"] * scale, unit),
                    (f"{name}_response_time", m["response_time_s"], "s"),
                    (f"{name}_peak_response_time", m["peak_response_time_s"], "s"),
                    (f"{name}_overshoot", m["overshoot_percent"], "%")]
    late = t >= t[-1] - window
    # what is left of the roll/yaw oscillation in the "steady" window (0 for a settled car)
    metrics.append(("yaw_rate_swing_in_steady_window", float(np.ptp(res["yaw_rate_radps"][late])) * DEG, "deg/s"))
    metrics.append(("yaw_rate_gain_steady", float(np.mean(res["yaw_rate_radps"][late]) / np.mean(res["delta_sw_rad"][late])), "1/s"))
    metrics.append(("wheel_steer_per_steering_wheel", float(np.mean(res["fl_steer_rad"][late] + res["fr_steer_rad"][late])
                                                             / 2 / np.mean(res["delta_sw_rad"][late])), "-"))
    return {"rows": rows, "metrics": metrics}


def point_j_turn(load_state, timing: Timing):
    man = load_manoeuvre("iso7401-j-turn")
    target = man.condition("steady_lateral_acceleration_mps2")
    sig = man.inputs.steering_wheel_rad
    for _ in range(J_TURN_SIZING_RUNS):
        step = sig
        out = _step_point(man.with_inputs(steering_wheel_rad=step), load_state, timing)
        ay = next(v for q, v, _ in out["metrics"] if q == "ay_steady_state")
        if not (math.isfinite(ay) and abs(ay) > 0.1):
            break
        sig = replace(step, amplitude=step.amplitude * target / abs(ay))
    out["metrics"].append(("steering_wheel_step", math.degrees(step.amplitude), "deg"))
    return out


def point_steering_step(load_state, compliance, timing: Timing):
    return _step_point(load_manoeuvre("fig3-5-steering-step"), load_state, timing, stiff=compliance == "rigid")


# --- straight braking ----------------------------------------------------------------------------

def braking_run(load_state, speed_kmh, timing: Timing, vehicle=None):
    """(manoeuvre, brake demand signal, ABS, Result) of a full stop from ``speed_kmh``."""
    from ..vehicle.anti_lock import slip_control_for
    man = load_manoeuvre("braking-straight")
    demand = man.inputs.brake_torque_Nm
    man = man.with_inputs(brake_torque_Nm=Step(demand.amplitude, t_start_s=timing.settle_s,
                                               ramp_time_s=demand.ramp_time_s))
    car = _car(load_state, vehicle=vehicle)
    V = speed_kmh / 3.6 if speed_kmh else man.speed_mps
    anti_lock = slip_control_for(car)
    res = _drive(car, man, speed_mps=V, t_end_s=timing.duration_s, event_s=timing.settle_s, anti_lock=anti_lock)
    return man, demand, anti_lock, res


def point_braking(load_state, speed_kmh, timing: Timing, vehicle=None):
    """A full stop (the manoeuvre file's brake demand) with the idealised ABS of
    :mod:`nu_exudyn.vehicle.anti_lock` holding each wheel at its tyre's peak-force slip. ``vehicle``:
    VehicleParams other than the data file's (tests)."""
    man, demand, anti_lock, res = braking_run(load_state, speed_kmh, timing, vehicle)
    t = res["time"]
    # "the line": the direction of travel at the brake onset (the straight run's start transient
    # leaves the car yawed by ~1e-3 rad, 5 cm over a 50 m stop)
    tb = timing.settle_s
    xb, yb, psi = (float(np.interp(tb, t, res[k])) for k in ("x_m", "y_m", "yaw_rad"))
    y_line = -(res["x_m"] - xb) * math.sin(psi) + (res["y_m"] - yb) * math.cos(psi)
    m = handling.braking_metrics(t, res["v_body_mps"], tb, y_m=y_line, stop_speed_mps=man.condition("stop_speed_mps"))
    # the record ends at standstill: Table B.1 is distance and time to the stop; what follows (the
    # body's pitch rebound on its springs, the wheels held by the brakes, see vehicle.rolling) is
    # summarised by the metrics below, not drawn as part of the stop
    t_stop = tb + m["stopping_time_s"]
    end = t <= t_stop
    rows = []
    cut = {k: res[k][end] for k in ("v_body_mps", "ax_body_mps2", "yaw_rate_radps", "pitch_rad", "fl_kappa",
                                     "rl_kappa", "fl_Fx_N", "rl_Fx_N")}
    cut["time"] = t[end]
    _histories(rows, cut, t0=timing.settle_s - 0.2, every=2, channels=(
        ("v_body_mps", "speed", "m/s", 1.0), ("ax_body_mps2", "longitudinal_acceleration", "m/s^2", 1.0),
        ("yaw_rate_radps", "yaw_rate", "deg/s", DEG),
        ("pitch_rad", "pitch_angle", "deg", DEG), ("fl_kappa", "front_left_slip_ratio", "-", 1.0),
        ("rl_kappa", "rear_left_slip_ratio", "-", 1.0), ("fl_Fx_N", "front_left_Fx", "N", 1.0),
        ("rl_Fx_N", "rear_left_Fx", "N", 1.0)))
    keep = (t >= tb - 0.2) & end
    _series(rows, "lateral_position", t[keep] - (tb - 0.2), y_line[keep], "m", "time", "s", 2)
    after = t > t_stop
    rest = handling.standstill_metrics(t, res["v_body_mps"], res["v_wheels_mps"], res["ax_body_mps2"], t_stop) \
        if after.sum() > 1 else {}
    if rest:
        # the body's pitch rebound over the held wheels moves the CoG back by about h dpitch
        x_cog = np.concatenate([[0.0], np.cumsum(0.5 * (res["v_body_mps"][1:] + res["v_body_mps"][:-1]) * np.diff(t))])
        rest["cog_travel_back_m"] = float(np.max(x_cog[after]) - np.min(x_cog[after])) if after.any() else 0.0
        rest["pitch_change_deg"] = float(np.ptp(res["pitch_rad"][after])) * DEG
    metrics = [("initial_speed", m["initial_speed_mps"] * 3.6, "km/h"), ("stopping_distance", m["stopping_distance_m"], "m"),
               ("stopping_time", m["stopping_time_s"], "s"), ("mean_deceleration", m["mean_deceleration_mps2"], "m/s^2"),
               ("mean_deceleration_over_distance", m["mean_deceleration_over_distance_mps2"], "m/s^2"),
               ("mfdd", m["mfdd_mps2"], "m/s^2"), ("lateral_drift", m["lateral_drift_m"], "m"),
               ("max_lateral_drift", m["max_lateral_drift_m"], "m"),
               ("brake_torque_demand", demand.amplitude, "N m"),
               ("abs_target_slip_front", anti_lock.target["fl"], "-"),
               ("abs_target_slip_rear", anti_lock.target["rl"], "-"),
               # the drift's cause: the body CoG off the centre line (Table A.2's corner weights)
               ("cog_lateral_offset", float(car_cog_y(load_state, vehicle)), "m")]
    metrics += [(name, rest.get(key, math.nan), unit) for name, key, unit in (
        ("min_speed_after_stop", "min_speed_mps", "m/s"),
        ("min_wheel_centre_speed_after_stop", "min_wheel_speed_mps", "m/s"),
        ("wheel_centre_travel_back_after_stop", "wheel_travel_back_m", "m"),
        ("max_ax_after_stop", "max_ax_mps2", "m/s^2"), ("cog_travel_back_after_stop", "cog_travel_back_m", "m"),
        ("pitch_change_after_stop", "pitch_change_deg", "deg"))]
    return {"rows": rows, "metrics": metrics}


def car_cog_y(load_state, vehicle=None) -> float:
    """Lateral offset [m] of the body CoG from the centre line (+ left) in the load state."""
    from ..params.vehicle import load_vehicle
    car = vehicle if vehicle is not None else load_vehicle()
    return float(car.mass_case(load_state).body_cog_m[1])


# --- ISO 7975 brake in a turn, power-off ---------------------------------------------------------

def _turn_point(man, load_state, timing, brake_signal=None):
    R = man.condition("radius_m")
    V = math.sqrt(man.condition("lateral_acceleration_mps2") * R)
    car = _car(load_state)
    if brake_signal is not None:
        man = man.with_inputs(brake_torque_Nm=brake_signal(car))
    event = timing.settle_s
    # the driver on the circle with the feed-forward of the steady-state test, then the wheel held
    res = _drive(car, man, speed_mps=V, t_end_s=timing.duration_s, event_s=event, follower=_driver(car, man))
    after = man.condition("evaluation_after_event_s")
    m = handling.turn_event_metrics(res["time"], event, res["yaw_rate_radps"], res["ay_body_mps2"], res["v_body_mps"],
                                    res["beta_rad"], times_after_s=(after,), initial_window_s=0.5)
    rows = []
    _histories(rows, res, t0=event - 1.0, every=2, channels=(
        ("yaw_rate_radps", "yaw_rate", "deg/s", DEG), ("ay_body_mps2", "lateral_acceleration", "m/s^2", 1.0),
        ("v_body_mps", "speed", "m/s", 1.0), ("ax_body_mps2", "longitudinal_acceleration", "m/s^2", 1.0),
        ("beta_rad", "sideslip_angle", "deg", DEG), ("delta_sw_rad", "steering_wheel_angle", "deg", DEG)))
    tag = f"{after:g}s"
    metrics = [("ay_initial", m["ay_initial_mps2"], "m/s^2"), ("yaw_rate_initial", m["yaw_rate_initial_deg_per_s"], "deg/s"),
               (f"yaw_rate_ratio_at_{tag}", m[f"yaw_rate_ratio_at_{tag}"], "-"),
               (f"ay_ratio_at_{tag}", m[f"ay_ratio_at_{tag}"], "-"),
               (f"yaw_rate_difference_at_{tag}", m[f"yaw_rate_difference_at_{tag}_deg_per_s"], "deg/s"),
               (f"ay_difference_at_{tag}", m[f"ay_difference_at_{tag}_mps2"], "m/s^2"),
               (f"mean_deceleration_to_{tag}", m[f"mean_deceleration_to_{tag}_mps2"], "m/s^2"),
               (f"sideslip_change_at_{tag}", m[f"sideslip_change_at_{tag}_deg"], "deg")]
    return {"rows": rows, "metrics": metrics}


def point_brake_in_turn(load_state, deceleration_mps2, timing: Timing):
    man = load_manoeuvre("iso7975-brake-in-turn")
    ramp = man.inputs.brake_torque_Nm.ramp_time_s

    def brake(car):
        # total brake torque for the wanted deceleration: m a r with the tyre's loaded radius
        mass = car.vehicle.mass_case(car.case).total_mass_kg
        return Step(mass * deceleration_mps2 * car.tyre.axle_height_m, t_start_s=timing.settle_s, ramp_time_s=ramp)
    out = _turn_point(man, load_state, timing, brake)
    out["metrics"].append(("deceleration_step", deceleration_mps2, "m/s^2"))
    return out


def point_power_off(load_state, timing: Timing):
    return _turn_point(load_manoeuvre("iso7975-power-off"), load_state, timing)


# --- ISO 12021-1 crosswind -----------------------------------------------------------------------

def point_crosswind(load_state, application, timing: Timing):
    """``application``: ``front_to_rear`` (the wind zone loads the part of the car inside it, as the
    real test does) or ``at_cog`` (the thesis's simulation: the whole force at the CoG while the CoG is
    in the zone)."""
    man = load_manoeuvre("iso12021-crosswind")
    car = _car(load_state)
    g = car.vehicle.global_
    x_cog0 = float(car.vehicle.mass_case(load_state).body_cog_m[0])
    start = x_cog0 + timing.settle_s * man.speed_mps     # zone entry: the settling run ahead of the CoG
    length = man.condition("wind_zone_length_m")
    force = side_force_N(man.condition("wind_speed_mps"), man.condition("side_area_m2"),
                         man.condition("side_force_coefficient_ratio"))
    front = -x_cog0 + man.condition("car_front_ahead_of_front_axle_m")
    if application == "front_to_rear":
        zone = CrosswindZone(start, length, force, g.length_m, front)

        def load(t, st):
            return zone.load(st["x"])
    else:
        def load(t, st):
            return (force if start <= st["x"] <= start + length else 0.0), 0.0
    res = _drive(car, man, t_end_s=timing.duration_s, chassis_load=load)
    rows = []
    x = res["x_m"] - start
    for ch, q, unit, scale in (("y_m", "lateral_position", "m", 1.0), ("yaw_rate_radps", "yaw_rate", "deg/s", DEG),
                               ("ay_body_mps2", "lateral_acceleration", "m/s^2", 1.0)):
        _series(rows, q, x, res[ch] * scale, unit, "distance_from_zone_entry", "m", 3)
    after = tuple(d for d in man.condition("distances_after_zone_m") if start + length + d <= res["x_m"][-1])
    m = handling.crosswind_metrics(res["time"], res["x_m"], res["y_m"], res["yaw_rate_radps"], start, length,
                                   ay_mps2=res["ay_body_mps2"], distances_after_zone_m=after or (0.0,))
    metrics = [("side_force", force, "N"), ("peak_yaw_rate", m["peak_yaw_rate_deg_per_s"], "deg/s"),
               ("peak_ay", m["peak_ay_mps2"], "m/s^2")]
    for d in after:
        metrics.append((f"lateral_deviation_{d:g}m_after_zone", m[f"lateral_deviation_{d:g}m_after_zone_m"], "m"))
    return {"rows": rows, "metrics": metrics}
