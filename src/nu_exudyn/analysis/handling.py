"""Handling metrics of the validation manoeuvres (thesis section 3.4, Appendix B), from time histories.

Pure functions of arrays in SI (angles in rad, rates in rad/s); each returns a dict whose keys carry
the unit of the value (degrees where the standards report degrees). Sign convention ISO 8855 (y and yaw
positive to the left). Definitions are those of the standards as cited beside each function; where our
sources do not hold the standard's text the definition used is stated and marked ASSUMED.
"""
import math

import numpy as np

from ..errors import InputError

DEG = 180.0 / math.pi


def _arrays(owner, **arrays):
    out = {}
    n = None
    for name, a in arrays.items():
        if a is None:
            out[name] = None
            continue
        a = np.asarray(a, float)
        if a.ndim != 1 or a.size < 2:
            raise InputError(owner, name, f"expected a 1-D array of at least 2 values, got shape {a.shape}")
        if not np.all(np.isfinite(a)):
            raise InputError(owner, name, f"not finite at index {int(np.argmin(np.isfinite(a)))}")
        if n is not None and a.size != n:
            raise InputError(owner, name, f"length {a.size} differs from the others ({n})")
        n = a.size
        out[name] = a
    return out


def _line_fit(x, y):
    slope, intercept = np.polyfit(x, y, 1)
    return float(slope), float(intercept)


# --- ISO 4138 steady-state circular driving -------------------------------------------------------

def steady_state_gradients(ay_mps2, steering_wheel_rad, steering_ratio, beta_rad=None, roll_rad=None,
                           ay_fit_range_mps2=(0.0, 4.0), wheelbase_m=None, radius_m=None) -> dict:
    """ISO 4138 (constant-radius method) gradients from steady points (a_y, delta_sw[, beta, roll]).

    Straight-line least-squares fits over the points with a_y inside ``ay_fit_range_mps2`` (the linear
    range; the thesis keeps its random steer below 4 m/s^2 for the same reason, section 3.4):
    steering-wheel angle gradient d delta_sw / d a_y; understeer gradient = that / steering ratio
    (constant radius: the Ackermann angle L/R does not change with a_y); side-slip and roll gradients.
    With ``wheelbase_m`` and ``radius_m`` the Ackermann steering-wheel angle i L / R is returned beside
    the fitted intercept (the low-a_y limit the steering angle should approach).
    """
    own = "steady_state_gradients"
    d = _arrays(own, ay_mps2=ay_mps2, steering_wheel_rad=steering_wheel_rad, beta_rad=beta_rad,
                roll_rad=roll_rad)
    ay = np.abs(d["ay_mps2"])
    lo, hi = ay_fit_range_mps2
    # a step aimed at the range's edge lands a rounding error either side of it: count it in
    edge = 1e-9 * max(abs(lo), abs(hi), 1.0)
    sel = (ay >= lo - edge) & (ay <= hi + edge)
    if np.count_nonzero(sel) < 2:
        raise InputError(own, "ay_fit_range_mps2", f"fewer than two points with |a_y| in [{lo}, {hi}]")
    sign = np.sign(np.mean(d["ay_mps2"][sel]))  # a right-hand circle: report magnitudes
    slope, icpt = _line_fit(ay[sel], sign * d["steering_wheel_rad"][sel])
    out = {"steering_wheel_angle_gradient_deg_per_mps2": slope * DEG,
           "understeer_gradient_deg_per_mps2": slope * DEG / steering_ratio,
           "steering_wheel_angle_at_zero_ay_deg": icpt * DEG,
           "ay_fit_min_mps2": float(ay[sel].min()), "ay_fit_max_mps2": float(ay[sel].max()),
           "points_in_fit": int(np.count_nonzero(sel))}
    for name, key in (("beta_rad", "sideslip"), ("roll_rad", "roll")):
        if d[name] is not None:
            s, c = _line_fit(ay[sel], sign * d[name][sel])
            out[f"{key}_gradient_deg_per_mps2"] = s * DEG
            out[f"{key}_at_zero_ay_deg"] = c * DEG
    if wheelbase_m is not None and radius_m is not None:
        out["ackermann_steering_wheel_angle_deg"] = steering_ratio * wheelbase_m / radius_m * DEG
    return out


def steady_state_point(t_s, window_s, **channels) -> dict:
    """One ISO 4138 point from a run: the mean of each channel over the last ``window_s`` (ISO 4138:
    a condition held steady for at least 3 s) and its drift there (largest minus smallest) as
    ``{name}_drift`` so a study can refuse a point that has not settled."""
    d = _arrays("steady_state_point", t_s=t_s, **channels)
    t = d.pop("t_s")
    late = t >= t[-1] - window_s
    if np.count_nonzero(late) < 2:
        raise InputError("steady_state_point", "window_s", f"fewer than two samples in the last {window_s} s")
    out = {}
    for name, x in d.items():
        if x is not None:
            out[name] = float(np.mean(x[late]))
            out[f"{name}_drift"] = float(np.ptp(x[late]))
    return out


def ackermann_metrics(inner_rad, outer_rad, wheelbase_m, track_m, min_inner_rad=math.radians(2.0)) -> dict:
    """Ackermann share of a steering linkage from its inner and outer road-wheel angles (thesis
    section 3.1 p. 24, Fig. 3.6: "around 50 percent").

    Ideal (100 %) Ackermann: cot(delta_o) = cot(delta_i) + track / wheelbase (both wheels turning about
    a point on the rear-axle line). Per point: percent = (delta_i - delta_o) / (delta_i - delta_o,ideal)
    x 100 (0 % = parallel steer); overall: the least-squares ratio over the points with inner angle
    above ``min_inner_rad`` (near zero both differences vanish). Angles as magnitudes for one turn.
    """
    d = _arrays("ackermann_metrics", inner_rad=inner_rad, outer_rad=outer_rad)
    di, do = np.abs(d["inner_rad"]), np.abs(d["outer_rad"])
    with np.errstate(divide="ignore"):
        ideal = np.where(di > 0.0, np.arctan(1.0 / (1.0 / np.tan(di) + track_m / wheelbase_m)), 0.0)
    actual_gap, ideal_gap = di - do, di - ideal
    sel = di >= min_inner_rad
    if not sel.any():
        raise InputError("ackermann_metrics", "inner_rad", f"no inner angle above {math.degrees(min_inner_rad):g} deg")
    with np.errstate(divide="ignore", invalid="ignore"):
        per_point = np.where(sel, 100.0 * actual_gap / ideal_gap, np.nan)
    overall = 100.0 * float(np.dot(actual_gap[sel], ideal_gap[sel]) / np.dot(ideal_gap[sel], ideal_gap[sel]))
    return {"outer_ideal_rad": ideal, "ackermann_percent_per_point": per_point, "ackermann_percent": overall}


def bicycle_sideslip(a_m, b_m, mass_kg, speed_mps, radius_m, rear_cornering_stiffness_N_per_rad) -> dict:
    """The bicycle-model side-slip angle the thesis quotes (section 3.4, p. 38):

        beta = -b / R + a m V^2 / (C2 l R),   l = a + b, C2 the rear (axle) cornering stiffness,

    printed with the sign of the thesis's plots (positive = velocity pointing outward of the heading,
    growing with a_y). ``beta_rad`` is the same angle in ISO 8855 (v_y / v_x, + left): its negative for
    a left turn. Arrays broadcast (e.g. a speed sweep)."""
    V = np.asarray(speed_mps, float)
    length = a_m + b_m
    beta_thesis = -b_m / radius_m + a_m * mass_kg * V ** 2 / (rear_cornering_stiffness_N_per_rad * length * radius_m)
    return {"beta_thesis_sign_rad": beta_thesis, "beta_rad": -beta_thesis,
            "beta_thesis_sign_deg": beta_thesis * DEG}


# --- ISO 7401 random steer: transfer functions ----------------------------------------------------

def h1_frf(t_s, u, y, nperseg=None, f_max_hz=4.0, overlap=0.5, detrend="constant", window="hann",
           f_min_hz=0.0) -> dict:
    """H1 estimate H = S_uy / S_uu and coherence |S_uy|^2 / (S_uu S_yy), averaged over segments (Welch).

    ``t_s`` must be uniformly sampled. ``nperseg`` defaults to the number of samples in 20 s, the
    frequency resolution of 0.05 Hz being ample below 4 Hz. ``window`` (any of scipy.signal's) and
    ``overlap`` (fraction of a segment): Hann with 50 % overlap for a random input; for a periodic one
    (a multisine, :class:`nu_exudyn.driver.inputs.BandLimitedRandom` with ``period_s``) give
    ``window="boxcar", overlap=0`` and segments of one period over whole periods of the periodic
    response: each segment's DFT then holds the excited lines exactly (no leakage, no window bias), H1
    is exact for a linear system, and the coherence measures what is not periodic (noise, a transient
    not yet died out); there ``f_min_hz`` = the lowest excited line drops the unexcited 0 Hz bin (a
    boxcar leaks nothing into it). Returned over ``f_min_hz``..``f_max_hz``: ``frequency_hz``, ``h1``
    (complex, unit of y per unit of u), ``gain``, ``phase_deg``, ``coherence``.
    """
    own = "h1_frf"
    d = _arrays(own, t_s=t_s, u=u, y=y)
    dt = np.diff(d["t_s"])
    if np.any(dt <= 0.0) or np.ptp(dt) > 1e-6 * dt.mean():
        raise InputError(own, "t_s", "time must be uniformly sampled and increasing")
    if not 0.0 <= overlap < 1.0:
        raise InputError(own, "overlap", f"must be in [0, 1), got {overlap!r}")
    fs = 1.0 / dt.mean()
    if nperseg is None:
        nperseg = min(int(round(20.0 * fs)), d["u"].size)
    kw = dict(fs=fs, window=window, nperseg=nperseg, noverlap=int(overlap * nperseg), detrend=detrend)
    from scipy import signal   # here, not at import: scipy.signal costs 1.5 s in every process
    f, suu = signal.welch(d["u"], **kw)
    _, syy = signal.welch(d["y"], **kw)
    _, suy = signal.csd(d["u"], d["y"], **kw)
    keep = (f >= f_min_hz - 1e-9) & (f <= f_max_hz + 1e-9) & (suu > 0.0)   # a line on an edge is in
    f, suu, syy, suy = f[keep], suu[keep], syy[keep], suy[keep]
    h = suy / suu
    coh = np.abs(suy) ** 2 / (suu * syy)
    return {"frequency_hz": f, "h1": h, "gain": np.abs(h), "phase_deg": np.angle(h, deg=True),
            "coherence": coh}


def random_steer_frfs(t_s, steering_wheel_rad, yaw_rate_radps, ay_mps2, roll_rad=None, f_max_hz=4.0,
                      nperseg=None, **h1_options) -> dict:
    """ISO 7401 section 12 transfer functions over 0..``f_max_hz`` (thesis Figs. 3.19, 3.21): yaw rate /
    steering-wheel angle [1/s = (deg/s)/deg], lateral acceleration / steering-wheel angle
    [(m/s^2)/deg] and roll angle / lateral acceleration [deg/(m/s^2)], each with phase and coherence.
    ``h1_options`` (``window``, ``overlap``, ``detrend``, ``f_min_hz``) go to :func:`h1_frf`."""
    out = {}
    pairs = [("yaw_rate_per_steer", steering_wheel_rad, yaw_rate_radps, 1.0, "1_per_s"),
             ("ay_per_steer", steering_wheel_rad, ay_mps2, 1.0 / DEG, "mps2_per_deg")]
    if roll_rad is not None:
        pairs.append(("roll_per_ay", ay_mps2, roll_rad, DEG, "deg_per_mps2"))
    for name, u, y, scale, unit in pairs:
        r = h1_frf(t_s, u, y, nperseg=nperseg, f_max_hz=f_max_hz, **h1_options)
        out["frequency_hz"] = r["frequency_hz"]
        out[f"{name}_gain_{unit}"] = r["gain"] * scale
        out[f"{name}_phase_deg"] = r["phase_deg"]
        out[f"{name}_coherence"] = r["coherence"]
    return out


def frf_characteristics(frequency_hz, gain, phase_deg, f_phase_hz=1.0) -> dict:
    """ISO 7401 frequency-response characteristic values: the gain at the lowest frequency (the
    steady-state gain estimate), the resonance frequency and peak gain ratio, the phase at 1 Hz."""
    f, g, p = (np.asarray(v, float) for v in (frequency_hz, gain, phase_deg))
    k = int(np.argmax(g))
    return {"low_frequency_gain": float(g[0]), "resonance_frequency_hz": float(f[k]),
            "peak_gain_ratio": float(g[k] / g[0]) if g[0] > 0 else math.nan,
            "phase_at_1hz_deg": float(np.interp(f_phase_hz, f, np.unwrap(np.radians(p)) * DEG))}


# --- ISO 7401 step steer (J-turn) -----------------------------------------------------------------

def _first_crossing(t, x, level, start=0):
    """First time at or after index ``start`` that x reaches ``level`` (x rising), interpolated."""
    idx = np.nonzero(x[start:] >= level)[0]
    if idx.size == 0:
        return math.nan
    k = start + int(idx[0])
    if k == 0 or x[k] == x[k - 1]:
        return float(t[k])
    return float(t[k - 1] + (level - x[k - 1]) * (t[k] - t[k - 1]) / (x[k] - x[k - 1]))


def step_response_metrics(t_s, steer, response, steady_window_s=1.0) -> dict:
    """ISO 7401 section 10 step-input characteristic values of one response channel.

    Time origin: the instant the steering input reaches 50 % of its final change. The response's
    change is taken from its value at the start of the record; the steady-state value is its mean over
    the last ``steady_window_s``. Response time: from the origin to the first time the response reaches
    90 % of the steady-state value; peak response time: to its largest value; overshoot: (peak -
    steady) / steady in percent (0, and a NaN peak time, for a response whose largest value lies in the
    steady window).
    Also the input's 10-90 % rise time. Values keep the unit of ``response`` (``_value`` keys).
    """
    own = "step_response_metrics"
    d = _arrays(own, t_s=t_s, steer=steer, response=response)
    t = d["t_s"]
    late = t >= t[-1] - steady_window_s
    u = d["steer"] - d["steer"][0]
    y = d["response"] - d["response"][0]
    u_ss = float(np.mean(u[late]))
    y_ss = float(np.mean(y[late]))
    if u_ss == 0.0 or y_ss == 0.0:
        raise InputError(own, "steer" if u_ss == 0.0 else "response", "no steady-state change to measure")
    su, sy = math.copysign(1.0, u_ss), math.copysign(1.0, y_ss)
    un, yn = su * u / abs(u_ss), sy * y / abs(y_ss)
    t50 = _first_crossing(t, un, 0.5)
    t10, t90 = _first_crossing(t, un, 0.1), _first_crossing(t, un, 0.9)
    k50 = int(np.searchsorted(t, t50))
    t_resp = _first_crossing(t, yn, 0.9, start=max(k50 - 1, 0))
    k_pk = int(np.argmax(yn))
    # a largest value inside the steady window is no peak: the response is still creeping up to it
    overshoot = 0.0 if late[k_pk] else max(float(yn[k_pk]) - 1.0, 0.0)
    peak_time = float(t[k_pk]) - t50 if overshoot > 0.0 else math.nan
    return {"steady_state_value": y_ss, "peak_value": sy * float(yn[k_pk]) * abs(y_ss),
            "response_time_s": t_resp - t50, "peak_response_time_s": peak_time,
            "overshoot_percent": 100.0 * overshoot, "steer_rise_time_10_90_s": t90 - t10,
            "steer_50_percent_time_s": t50}


# --- straight-line braking -----------------------------------------------------------------------

def _value_at(t, x, t_at):
    return float(np.interp(t_at, t, x))


def braking_metrics(t_s, speed_mps, brake_start_s, y_m=None, stop_speed_mps=0.01) -> dict:
    """Straight-line stop from the brake application at ``brake_start_s`` (thesis Table B.1).

    Stopping time and distance from the brake start to the instant the speed falls to
    ``stop_speed_mps`` (distance = integral of the speed). Mean deceleration: v0 / stopping time (the
    plain mean over time) and v0^2 / (2 s) (over distance). MFDD, mean fully developed deceleration
    (UN ECE R13-H Annex 3): (v_b^2 - v_e^2) / (2 (s_e - s_b)) with v_b = 0.8 v0, v_e = 0.1 v0 and s the
    distances at which they are reached. With ``y_m`` (lateral position in the frame whose x was the
    initial direction of travel): lateral drift at the stop and its largest magnitude.
    """
    own = "braking_metrics"
    d = _arrays(own, t_s=t_s, speed_mps=speed_mps, y_m=y_m)
    t, v = d["t_s"], d["speed_mps"]
    if not t[0] <= brake_start_s < t[-1]:
        raise InputError(own, "brake_start_s", f"{brake_start_s!r} is outside the record")
    s = np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * np.diff(t))])
    v0 = _value_at(t, v, brake_start_s)
    s0 = _value_at(t, s, brake_start_s)
    k0 = int(np.searchsorted(t, brake_start_s))

    def time_at_speed(level):
        return _first_crossing(t, -v, -level, start=k0)

    t_stop = time_at_speed(stop_speed_mps)
    if math.isnan(t_stop):
        raise InputError(own, "speed_mps", f"the car does not slow to {stop_speed_mps} m/s in the record")
    t_b, t_e = time_at_speed(0.8 * v0), time_at_speed(0.1 * v0)
    s_b, s_e = _value_at(t, s, t_b), _value_at(t, s, t_e)
    t_total = t_stop - brake_start_s
    dist = _value_at(t, s, t_stop) - s0
    out = {"initial_speed_mps": v0, "stopping_time_s": t_total, "stopping_distance_m": dist,
           "mean_deceleration_mps2": v0 / t_total,
           "mean_deceleration_over_distance_mps2": v0 * v0 / (2.0 * dist),
           "mfdd_mps2": ((0.8 * v0) ** 2 - (0.1 * v0) ** 2) / (2.0 * (s_e - s_b))}
    if d["y_m"] is not None:
        y = d["y_m"]
        stopped = (t >= brake_start_s) & (t <= t_stop)
        y0 = _value_at(t, y, brake_start_s)
        out["lateral_drift_m"] = _value_at(t, y, t_stop) - y0
        out["max_lateral_drift_m"] = float(np.max(np.abs(y[stopped] - y0))) if stopped.any() else 0.0
    return out


def standstill_metrics(t_s, speed_mps, wheel_speed_mps, ax_mps2, stop_s) -> dict:
    """After a stop at ``stop_s``: the lowest speed of the CoG and of the wheel centres (negative: moving
    back) [m/s], how far the wheel centres travel back [m] (the car rolling back), and the largest
    longitudinal acceleration [m/s^2] (> 0: a jolt forward of the rebound at the stop)."""
    d = _arrays("standstill_metrics", t_s=t_s, speed_mps=speed_mps, wheel_speed_mps=wheel_speed_mps,
                ax_mps2=ax_mps2)
    t = d["t_s"]
    after = t > stop_s
    if np.count_nonzero(after) < 2:
        raise InputError("standstill_metrics", "stop_s", "fewer than two samples after the stop")
    tw, vw = t[after], d["wheel_speed_mps"][after]
    s = np.concatenate([[0.0], np.cumsum(0.5 * (vw[1:] + vw[:-1]) * np.diff(tw))])
    return {"min_speed_mps": float(d["speed_mps"][after].min()), "min_wheel_speed_mps": float(vw.min()),
            "wheel_travel_back_m": float(max(0.0, -s.min())), "max_ax_mps2": float(d["ax_mps2"][after].max())}


# --- ISO 7975 braking in a turn, ISO 9816 power-off in a turn -------------------------------------

def turn_event_metrics(t_s, event_s, yaw_rate_radps, ay_mps2, speed_mps, beta_rad=None,
                       times_after_s=(1.0,), initial_window_s=0.5) -> dict:
    """Course-holding values after a braking (ISO 7975) or throttle-release (ISO 9816) event in steady
    cornering, at each time ``t_n = event_s + dt`` for dt in ``times_after_s`` (1 s in both standards).

    Initial values (index 0): means over ``initial_window_s`` before the event. At t_n: the yaw-rate
    and lateral-acceleration ratios psi'_n / psi'_0 and a_y,n / a_y,0 and the differences from the
    values the car would have if it kept its path radius while slowing: Delta psi' = psi'_n - psi'_0
    v_n / v_0 and Delta a_y = a_y,n - a_y,0 (v_n / v_0)^2 (ASSUMED: our reading of ISO 7975's
    reference-value definition; the standard's text is not among our sources). Also the mean
    deceleration (v_0 - v_n) / dt and, with ``beta_rad``, the side-slip change. Keys end in
    ``_at_{dt}s``, e.g. ``yaw_rate_difference_at_1s_deg_per_s``.
    """
    own = "turn_event_metrics"
    d = _arrays(own, t_s=t_s, yaw_rate_radps=yaw_rate_radps, ay_mps2=ay_mps2, speed_mps=speed_mps,
                beta_rad=beta_rad)
    t = d["t_s"]
    pre = (t >= event_s - initial_window_s) & (t <= event_s)
    if np.count_nonzero(pre) < 1:
        raise InputError(own, "event_s", f"no samples in the {initial_window_s} s before {event_s!r}")
    r0, ay0, v0 = (float(np.mean(d[k][pre])) for k in ("yaw_rate_radps", "ay_mps2", "speed_mps"))
    out = {"yaw_rate_initial_deg_per_s": r0 * DEG, "ay_initial_mps2": ay0, "speed_initial_mps": v0}
    beta0 = float(np.mean(d["beta_rad"][pre])) if d["beta_rad"] is not None else None
    for dt in times_after_s:
        tn = event_s + dt
        if tn > t[-1]:
            raise InputError(own, "times_after_s", f"{dt!r} s after the event is beyond the record")
        tag = f"{dt:g}s"
        rn, ayn, vn = (_value_at(t, d[k], tn) for k in ("yaw_rate_radps", "ay_mps2", "speed_mps"))
        q = vn / v0
        out.update({f"yaw_rate_at_{tag}_deg_per_s": rn * DEG, f"ay_at_{tag}_mps2": ayn,
                    f"speed_at_{tag}_mps": vn,
                    f"yaw_rate_ratio_at_{tag}": rn / r0, f"ay_ratio_at_{tag}": ayn / ay0,
                    f"yaw_rate_difference_at_{tag}_deg_per_s": (rn - r0 * q) * DEG,
                    f"ay_difference_at_{tag}_mps2": ayn - ay0 * q * q,
                    f"mean_deceleration_to_{tag}_mps2": (v0 - vn) / dt})
        if beta0 is not None:
            out[f"sideslip_change_at_{tag}_deg"] = (_value_at(t, d["beta_rad"], tn) - beta0) * DEG
    return out


# --- ISO 12021-1 crosswind ------------------------------------------------------------------------

def crosswind_metrics(t_s, x_m, y_m, yaw_rate_radps, zone_start_m, zone_length_m, ay_mps2=None,
                      distances_after_zone_m=(0.0, 20.0)) -> dict:
    """Crosswind response with the steering wheel held (ISO 12021-1, wind-generator method).

    The car runs along +x (x: its reference point, the same one ``zone_start_m`` is measured to);
    lateral deviation = y minus its value at the zone entry. Reported: the deviation and the yaw rate
    at each distance beyond the zone exit in ``distances_after_zone_m`` (ASSUMED evaluation points:
    the exit and 20 m after it; our sources do not hold the standard's text), and the peak |yaw rate|
    (and |a_y|) from the entry to the last evaluation point.
    """
    own = "crosswind_metrics"
    d = _arrays(own, t_s=t_s, x_m=x_m, y_m=y_m, yaw_rate_radps=yaw_rate_radps, ay_mps2=ay_mps2)
    x = d["x_m"]
    if np.any(np.diff(x) <= 0.0):
        raise InputError(own, "x_m", "the car must move forward (x increasing) through the record")
    end = zone_start_m + zone_length_m
    last = end + max(distances_after_zone_m)
    if not (x[0] <= zone_start_m and last <= x[-1]):
        raise InputError(own, "x_m", f"the record must span x = {zone_start_m} .. {last} m")
    y0 = float(np.interp(zone_start_m, x, d["y_m"]))
    out = {}
    for dist in distances_after_zone_m:
        xe = end + dist
        tag = f"{dist:g}m_after_zone"
        out[f"lateral_deviation_{tag}_m"] = float(np.interp(xe, x, d["y_m"])) - y0
        out[f"yaw_rate_{tag}_deg_per_s"] = float(np.interp(xe, x, d["yaw_rate_radps"])) * DEG
    span = (x >= zone_start_m) & (x <= last)
    out["peak_yaw_rate_deg_per_s"] = float(np.max(np.abs(d["yaw_rate_radps"][span]))) * DEG
    if d["ay_mps2"] is not None:
        out["peak_ay_mps2"] = float(np.max(np.abs(d["ay_mps2"][span])))
    t_in = float(np.interp(zone_start_m, x, d["t_s"]))
    out["zone_entry_time_s"] = t_in
    return out


# --- run validity: a run that leaves its path or spins has no handling value ------------------------

#: ISO 4138 asks for a steady state on the circle; a path radius this far from the target is not one
PATH_RADIUS_TOLERANCE = 0.10
#: ASSUMED side-slip angle beyond which a car on a test path has spun (|beta| of a car at its limit on
#: dry road stays within ~5 deg; 10 deg is far past any handling value)
SPIN_SIDESLIP_RAD = math.radians(10.0)


def circle_departure(path_radius_m, target_radius_m, sideslip_rad=0.0, tolerance=PATH_RADIUS_TOLERANCE,
                     spin_sideslip_rad=SPIN_SIDESLIP_RAD) -> str:
    """Why a steady-circle run is not a steady state on its circle ("" if it is): its path radius
    (V / yaw rate) departs from the target by more than ``tolerance`` (relative), or it spun (|beta|
    above ``spin_sideslip_rad``)."""
    R, R0 = float(path_radius_m), float(target_radius_m)
    if not R0 > 0.0:
        raise InputError("circle_departure", "target_radius_m", f"must be > 0, got {target_radius_m!r}")
    if abs(float(sideslip_rad)) > spin_sideslip_rad:
        return (f"the car spun: side-slip angle {math.degrees(float(sideslip_rad)):.1f} deg "
                f"(beyond {math.degrees(spin_sideslip_rad):.0f} deg)")
    if not math.isfinite(R) or abs(R - R0) > tolerance * R0:
        shown = "infinite (no yaw rate)" if not math.isfinite(R) else f"{R:.0f} m"
        return (f"left the circle: path radius {shown} against {R0:.0f} m "
                f"(more than {100 * tolerance:.0f} % off)")
    return ""


def path_radius_series(speed_mps, yaw_rate_radps) -> np.ndarray:
    """Instantaneous path radius V / yaw rate [m] (inf where the yaw rate is zero)."""
    v, r = np.asarray(speed_mps, float), np.asarray(yaw_rate_radps, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(np.abs(r) > 1e-9, v / np.where(r == 0.0, 1.0, r), np.inf)


def lane_departures(x_m, y_m, lanes, vehicle_width_m) -> list:
    """ISO 3888-1 cone lanes: for each lane ``(x_start, x_end, y_centre, width)`` (lanes 1, 3, 5) the
    largest excess [m] of the car's body edge (half its width either side of the CoG line; ASSUMED: the
    body's yaw in the lanes, a few degrees, is left out) over the lane's half width while the CoG is
    inside the lane's x range. Returns ``[(lane number, excess_m), ...]`` of the lanes the body leaves
    (a cone would be hit)."""
    x, y = np.asarray(x_m, float), np.asarray(y_m, float)
    half = 0.5 * float(vehicle_width_m)
    out = []
    for number, (xs, xe, yc, w) in zip((1, 3, 5), lanes):
        sel = (x >= xs) & (x <= xe)
        if not sel.any():
            continue
        excess = float(np.max(np.abs(y[sel] - yc))) + half - 0.5 * float(w)
        if excess > 0.0:
            out.append((number, excess))
    return out
