"""Handling metrics on signals whose answers are known in closed form (written out in the tests)."""
import math

import numpy as np
import pytest
from scipy import signal
from scipy.optimize import brentq

from nu_exudyn.analysis.handling import (bicycle_sideslip, braking_metrics, crosswind_metrics, h1_frf,
                                         random_steer_frfs, step_response_metrics, steady_state_gradients,
                                         turn_event_metrics)
from nu_exudyn.driver import BandLimitedRandom, CrosswindZone, Step, load_manoeuvre
from nu_exudyn.errors import InputError
from nu_exudyn.models.bicycle import BicycleModel

CAR = BicycleModel(1600.0, 2500.0, 1.2, 1.6, 90000.0, 110000.0, steering_ratio=18.0)


# --- ISO 4138 ------------------------------------------------------------------------------------

def _constant_radius_points(model, R, ays):
    """Steady states on radius R from the state-space equations (not the closed form): the steering
    angle that makes r = V/R, found by linearity from the response to a unit steering-wheel angle."""
    out = []
    for ay in ays:
        V = math.sqrt(ay * R)
        A, B, C, D = model.state_space(V)
        unit = C @ np.linalg.solve(A, -B[:, 0]) + D[:, 0]
        sw = (V / R) / unit[0]
        out.append((unit[1] * sw, sw, unit[2] * sw))
    return np.array(out)


def test_understeer_gradient_from_steady_states_equals_the_formula():
    R = 100.0
    pts = _constant_radius_points(CAR, R, np.arange(0.5, 8.01, 0.5))
    res = steady_state_gradients(pts[:, 0], pts[:, 1], CAR.steering_ratio, beta_rad=pts[:, 2],
                                 ay_fit_range_mps2=(0.0, 8.0), wheelbase_m=CAR.wheelbase_m, radius_m=R)
    m, L, a, b = CAR.mass_kg, CAR.wheelbase_m, CAR.a_m, CAR.b_m
    c1, c2 = CAR.front_cornering_stiffness_N_per_rad, CAR.rear_cornering_stiffness_N_per_rad
    eta_deg = math.degrees(m / L * (b / c1 - a / c2))
    assert res["understeer_gradient_deg_per_mps2"] == pytest.approx(eta_deg, rel=1e-9)
    assert res["steering_wheel_angle_gradient_deg_per_mps2"] == pytest.approx(18.0 * eta_deg, rel=1e-9)
    # the low-a_y limit is the Ackermann angle i L / R
    assert res["steering_wheel_angle_at_zero_ay_deg"] == pytest.approx(res["ackermann_steering_wheel_angle_deg"],
                                                                       rel=1e-9)
    assert res["sideslip_gradient_deg_per_mps2"] == pytest.approx(-math.degrees(m * a / (c2 * L)), rel=1e-9)
    assert res["sideslip_at_zero_ay_deg"] == pytest.approx(math.degrees(b / R), rel=1e-9)
    assert res["points_in_fit"] == 16


def test_thesis_sideslip_expression_is_the_bicycle_steady_state():
    R = 100.0
    V = np.array([8.0, 15.0, 25.0])
    th = bicycle_sideslip(CAR.a_m, CAR.b_m, CAR.mass_kg, V, R, CAR.rear_cornering_stiffness_N_per_rad)
    pts = _constant_radius_points(CAR, R, V ** 2 / R)
    assert th["beta_rad"] == pytest.approx(pts[:, 2], rel=1e-9)
    assert th["beta_thesis_sign_rad"] == pytest.approx(-pts[:, 2], rel=1e-9)


def test_gradients_use_only_the_fit_range_and_mirror_a_right_turn():
    ay = np.array([1.0, 2.0, 3.0, 6.0, 8.0])
    sw = 0.03 + 0.01 * ay + np.where(ay > 4.0, 0.05 * (ay - 4.0) ** 2, 0.0)
    roll = 0.002 * ay
    left = steady_state_gradients(ay, sw, 15.0, roll_rad=roll)
    right = steady_state_gradients(-ay, -sw, 15.0, roll_rad=-roll)
    assert left["steering_wheel_angle_gradient_deg_per_mps2"] == pytest.approx(math.degrees(0.01))
    assert left["roll_gradient_deg_per_mps2"] == pytest.approx(math.degrees(0.002))
    assert right == pytest.approx(left)
    with pytest.raises(InputError):
        steady_state_gradients(ay, sw, 15.0, ay_fit_range_mps2=(7.5, 9.0))


# --- ISO 7401 random steer -----------------------------------------------------------------------

def test_h1_recovers_the_bicycle_frf_with_high_coherence():
    """The manoeuvre file's multisine, analysed as the study does (its last whole periods, one period a
    segment, boxcar, no overlap), against the bicycle model's own frequency response."""
    V = 100.0 / 3.6
    man = load_manoeuvre("iso7401-random-steer")
    steer = man.inputs.steering_wheel_rad
    fs = 100.0
    t = np.arange(0.0, man.duration_s, 1.0 / fs)
    res = CAR.simulate(V, t, steer)
    rng = np.random.default_rng(0)
    noise = 0.01 * np.std(res["ay_mps2"]) * rng.standard_normal(t.size)   # a little sensor noise
    # roll follows a_y through a body-roll 2nd-order system (1.5 Hz, 30 % damping, 0.4 deg/(m/s^2))
    wn, z, k = 2 * math.pi * 1.5, 0.3, math.radians(0.4)
    roll_sys = signal.TransferFunction([k * wn ** 2], [1.0, 2 * z * wn, wn ** 2])
    _, roll, _ = signal.lsim(roll_sys, res["ay_mps2"], t)
    count = int(man.condition("analysed_periods_count"))
    t_from, t_to = steer.steady_window_s(count)
    assert t_to <= t[-1] + 1.0 / fs and t_from >= steer.t_start_s + steer.fade_s
    per = int(round(steer.period() * fs))
    sel = slice(int(round(t_from * fs)), int(round(t_from * fs)) + count * per)
    out = random_steer_frfs(t[sel], steer.sample(t)[sel], res["yaw_rate_radps"][sel], (res["ay_mps2"] + noise)[sel],
                            roll[sel], nperseg=per, window="boxcar", overlap=0.0, f_min_hz=steer.f_low_hz)
    f = out["frequency_hz"]
    assert f == pytest.approx(steer.frequencies_hz())          # the excited lines, and nothing else
    band = (f >= 0.2) & (f <= 3.0)
    truth = CAR.frf(V, f[band])
    assert out["yaw_rate_per_steer_gain_1_per_s"][band] == pytest.approx(np.abs(truth["yaw_rate_per_steer"]), rel=0.03)
    assert out["ay_per_steer_gain_mps2_per_deg"][band] == pytest.approx(
        np.abs(truth["ay_per_steer"]) * math.pi / 180, rel=0.03)
    phase_err = np.angle(np.exp(1j * np.radians(out["yaw_rate_per_steer_phase_deg"][band]))
                         / np.exp(1j * np.angle(truth["yaw_rate_per_steer"])), deg=True)
    assert np.max(np.abs(phase_err)) < 2.0
    _, roll_true = signal.freqresp(roll_sys, 2 * math.pi * f[band])
    assert out["roll_per_ay_gain_deg_per_mps2"][band] == pytest.approx(np.degrees(np.abs(roll_true)), rel=0.03)
    for name in ("yaw_rate_per_steer", "ay_per_steer", "roll_per_ay"):
        assert np.min(out[f"{name}_coherence"][band]) > 0.9


def test_h1_over_whole_periods_is_exact_for_a_linear_system():
    """Periodic input, segments = periods, boxcar: no leakage, so H1 at every line equals the system's
    frequency response to rounding (a Hann window with 50 % overlap over the same record does not)."""
    fs, period = 50.0, 10.0
    u_sig = BandLimitedRandom(0.1, 4.0, 4 * period, seed=5, rms=1.0, period_s=period)
    t = np.arange(0.0, 4 * period, 1.0 / fs)
    u = u_sig.sample(t)
    # y = G u with G(s) = w^2 / (s^2 + 2 z w s + w^2), evaluated line by line on the periodic input
    wn, z = 2 * math.pi * 1.2, 0.2
    spec = np.fft.rfft(u)
    f_all = np.fft.rfftfreq(t.size, 1.0 / fs)
    s_ = 2j * math.pi * f_all
    y = np.fft.irfft(spec * wn ** 2 / (s_ ** 2 + 2 * z * wn * s_ + wn ** 2), t.size)
    per = int(period * fs)
    out = h1_frf(t[per:], u[per:], y[per:], nperseg=per, window="boxcar", overlap=0.0, f_min_hz=0.1)
    s_line = 2j * math.pi * out["frequency_hz"]
    truth = wn ** 2 / (s_line ** 2 + 2 * z * wn * s_line + wn ** 2)
    assert out["frequency_hz"] == pytest.approx(u_sig.frequencies_hz())
    assert np.max(np.abs(out["h1"] / truth - 1.0)) < 1e-9
    assert np.min(out["coherence"]) > 1.0 - 1e-9
    hann = h1_frf(t, u, y, nperseg=per)
    at_lines = np.isin(np.round(hann["frequency_hz"], 6), np.round(out["frequency_hz"], 6))
    s_h = 2j * math.pi * hann["frequency_hz"][at_lines]
    assert np.max(np.abs(hann["h1"][at_lines] / (wn ** 2 / (s_h ** 2 + 2 * z * wn * s_h + wn ** 2)) - 1.0)) > 1e-3
    with pytest.raises(InputError):
        h1_frf(t, u, y, overlap=1.0)


def test_h1_coherence_drops_for_an_unrelated_output():
    rng = np.random.default_rng(1)
    t = np.arange(0.0, 200.0, 0.01)
    u = BandLimitedRandom(0.05, 4.0, 200.0, seed=2, rms=1.0).sample(t)
    res = h1_frf(t, u, rng.standard_normal(t.size))
    assert np.median(res["coherence"][res["frequency_hz"] > 0.2]) < 0.3
    with pytest.raises(InputError):
        h1_frf(np.r_[t[:10], t[11:]], np.r_[u[:10], u[11:]], np.r_[u[:10], u[11:]])


# --- ISO 7401 step ------------------------------------------------------------------------------

def test_step_metrics_of_a_second_order_system():
    wn, z, t0 = 2 * math.pi * 1.2, 0.35, 1.0
    wd = wn * math.sqrt(1 - z * z)
    phi = math.acos(z)

    def y_true(tau):
        tau = np.maximum(tau, 0.0)
        return 1.0 - np.exp(-z * wn * tau) / math.sqrt(1 - z * z) * np.sin(wd * tau + phi)

    t = np.arange(0.0, 8.0, 1e-4)
    steer = Step(0.2, t_start_s=t0).sample(t)
    y = 3.0 * np.where(t >= t0, y_true(t - t0), 0.0)
    res = step_response_metrics(t, steer, y)
    assert res["overshoot_percent"] == pytest.approx(100 * math.exp(-z * math.pi / math.sqrt(1 - z * z)), rel=1e-3)
    assert res["peak_response_time_s"] == pytest.approx(math.pi / wd, abs=3e-4)
    t90 = brentq(lambda s: y_true(s) - 0.9, 1e-6, math.pi / wd)
    assert res["response_time_s"] == pytest.approx(t90, abs=3e-4)
    assert res["steady_state_value"] == pytest.approx(3.0, rel=1e-4)
    # a negative (right-hand) step gives the same times
    neg = step_response_metrics(t, -steer, -y)
    assert neg["response_time_s"] == pytest.approx(res["response_time_s"])
    assert neg["overshoot_percent"] == pytest.approx(res["overshoot_percent"])


def test_step_metrics_time_origin_is_half_the_steering_ramp():
    t = np.arange(0.0, 6.0, 1e-3)
    sig = Step(1.0, t_start_s=1.0, ramp_time_s=0.2)
    tau = 0.3   # first-order response to the ramp input, exact solution written out
    u = sig.sample(t)
    s = t - 1.0
    ramp_resp = np.where(s <= 0, 0.0, np.where(s <= 0.2, (s - tau * (1 - np.exp(-s / tau))) / 0.2, 0.0))
    after = (1.0 - (tau / 0.2) * (np.exp(0.2 / tau) - 1.0) * np.exp(-s / tau))
    y = np.where(s > 0.2, after, ramp_resp)
    res = step_response_metrics(t, u, y)
    assert res["steer_50_percent_time_s"] == pytest.approx(1.1, abs=1e-6)
    assert res["steer_rise_time_10_90_s"] == pytest.approx(0.16, abs=1e-6)
    t90 = brentq(lambda x: np.interp(x, t, y) - 0.9, 1.2, 5.0)
    assert res["response_time_s"] == pytest.approx(t90 - 1.1, abs=2e-3)
    assert res["overshoot_percent"] == 0.0 and math.isnan(res["peak_response_time_s"])


# --- braking -------------------------------------------------------------------------------------

def test_mfdd_and_stopping_of_a_synthetic_stop():
    v0, A, tau, tb = 100 / 3.6, 9.0, 0.2, 1.0
    t = np.arange(0.0, 6.0, 1e-4)
    s = t - tb
    a = np.where(s < 0, 0.0, np.where(s < tau, A * s / tau, A))
    v = np.maximum(v0 - np.concatenate([[0.0], np.cumsum(0.5 * (a[1:] + a[:-1]) * np.diff(t))]), 0.0)
    drift = 0.02 * np.clip(s, 0, None) ** 2
    res = braking_metrics(t, v, tb, y_m=drift, stop_speed_mps=1e-6)
    t_stop = tau + (v0 - A * tau / 2) / A          # ramp, then constant deceleration
    dist = v0 * tau - A * tau ** 2 / 6 + (v0 - A * tau / 2) ** 2 / (2 * A)
    assert res["mfdd_mps2"] == pytest.approx(A, rel=1e-4)
    assert res["stopping_time_s"] == pytest.approx(t_stop, abs=2e-4)
    assert res["stopping_distance_m"] == pytest.approx(dist, rel=1e-4)
    assert res["mean_deceleration_mps2"] == pytest.approx(v0 / t_stop, rel=1e-4)
    assert res["mean_deceleration_over_distance_mps2"] == pytest.approx(v0 ** 2 / (2 * dist), rel=1e-4)
    assert res["lateral_drift_m"] == pytest.approx(0.02 * t_stop ** 2, rel=1e-3)
    with pytest.raises(InputError):
        braking_metrics(t, np.full_like(t, v0), tb)


# --- ISO 7975 / ISO 9816 -------------------------------------------------------------------------

def test_turn_event_metrics_keep_radius_reference():
    R, v0, ax, te = 100.0, 20.0, 3.0, 5.0
    t = np.arange(0.0, 8.0, 1e-3)
    v = np.where(t < te, v0, v0 - ax * (t - te))
    bump = math.radians(2.0) * np.clip(t - te, 0, None)        # extra yaw rate growing 2 deg/s per s
    r = v / R + bump
    ay = v ** 2 / R
    res = turn_event_metrics(t, te, r, ay, v, times_after_s=(1.0, 2.0))
    vn = v0 - ax
    assert res["yaw_rate_ratio_at_1s"] == pytest.approx((vn / R + math.radians(2.0)) / (v0 / R), rel=1e-6)
    assert res["yaw_rate_difference_at_1s_deg_per_s"] == pytest.approx(2.0, rel=1e-6)
    assert res["yaw_rate_difference_at_2s_deg_per_s"] == pytest.approx(4.0, rel=1e-6)
    assert res["ay_difference_at_1s_mps2"] == pytest.approx(0.0, abs=1e-9)
    assert res["ay_ratio_at_1s"] == pytest.approx((vn / v0) ** 2, rel=1e-9)
    assert res["mean_deceleration_to_1s_mps2"] == pytest.approx(ax, rel=1e-6)
    assert res["ay_initial_mps2"] == pytest.approx(4.0)
    with pytest.raises(InputError):
        turn_event_metrics(t, te, r, ay, v, times_after_s=(5.0,))


# --- crosswind -----------------------------------------------------------------------------------

def test_crosswind_metrics_on_a_known_path():
    V, x0, L = 27.0, 40.0, 28.3
    t = np.arange(0.0, 5.0, 1e-3)
    x = V * t
    y = np.where(x > x0, 1e-3 * (x - x0) ** 2, 0.0)
    r = np.where(x > x0, 0.01 * (x - x0), 0.0)
    res = crosswind_metrics(t, x, y, r, x0, L, distances_after_zone_m=(0.0, 20.0))
    assert res["lateral_deviation_0m_after_zone_m"] == pytest.approx(1e-3 * L ** 2, rel=1e-6)
    assert res["lateral_deviation_20m_after_zone_m"] == pytest.approx(1e-3 * (L + 20) ** 2, rel=1e-6)
    assert res["yaw_rate_20m_after_zone_deg_per_s"] == pytest.approx(math.degrees(0.01 * (L + 20)), rel=1e-6)
    assert res["zone_entry_time_s"] == pytest.approx(x0 / V)


def test_crosswind_zone_loads_front_to_rear():
    zone = CrosswindZone(zone_start_m=40.0, zone_length_m=28.3, side_force_N=1000.0, car_length_m=4.775,
                         front_overhang_m=2.4)
    x = np.linspace(30.0, 80.0, 200001)
    fy, mz = zone.load(x)
    dx = x[1] - x[0]
    # every metre of car spends the zone length inside: integral of F over the passage = F_full * zone
    assert np.sum(fy) * dx == pytest.approx(1000.0 * 28.3, rel=1e-3)
    assert np.max(fy) == pytest.approx(1000.0)
    entry = (x + 2.4 > 40.0) & (x + 2.4 < 40.0 + 4.775)
    exit_ = (x + 2.4 - 4.775 > 68.3 - 4.775) & (x + 2.4 - 4.775 < 68.3)
    # nose pushed first (yaw moment to the lee), tail last (moment back) once less than half is inside
    assert np.all(mz[entry] > 0) and np.all(mz[exit_ & (fy > 0) & (fy < 500.0)] < 0)
    # and on the whole the load acted at the car's middle: integral of M = F_full * zone * (overhang - length/2)
    assert np.sum(mz) * dx == pytest.approx(1000.0 * 28.3 * (2.4 - 0.5 * 4.775), rel=1e-3)
    assert zone.load(55.0) == pytest.approx((1000.0, 1000.0 * (2.4 - 0.5 * 4.775)))


def test_ackermann_share_of_ideal_parallel_and_half_linkages():
    from nu_exudyn.analysis.handling import ackermann_metrics
    L, T = 2.83, 1.516
    di = np.radians(np.linspace(0.0, 35.0, 36))
    # ideal geometry written out: the outer wheel's turn centre on the rear-axle line, offset by the track
    ideal = np.array([math.atan(L / (L / math.tan(x) + T)) if x > 0 else 0.0 for x in di])
    assert ackermann_metrics(di, ideal, L, T)["ackermann_percent"] == pytest.approx(100.0)
    assert ackermann_metrics(di, di, L, T)["ackermann_percent"] == pytest.approx(0.0, abs=1e-12)
    half = ackermann_metrics(di, 0.5 * (di + ideal), L, T)
    assert half["ackermann_percent"] == pytest.approx(50.0)
    assert np.nanmax(np.abs(half["ackermann_percent_per_point"] - 50.0)) < 1e-9


def test_steady_state_point_means_and_drift():
    from nu_exudyn.analysis.handling import steady_state_point
    t = np.linspace(0.0, 10.0, 1001)
    p = steady_state_point(t, 3.0, ay_mps2=4.0 + 0.1 * np.sin(2 * math.pi * t), roll_rad=0.01 * t)
    assert p["ay_mps2"] == pytest.approx(4.0, abs=1e-3) and p["ay_mps2_drift"] == pytest.approx(0.2, rel=1e-3)
    assert p["roll_rad"] == pytest.approx(0.085) and p["roll_rad_drift"] == pytest.approx(0.03)


def test_frf_characteristics_of_a_second_order_system():
    from nu_exudyn.analysis.handling import frf_characteristics
    fn, z = 1.3, 0.25
    f = np.linspace(0.0, 4.0, 4001)
    s = 2j * math.pi * f
    wn = 2 * math.pi * fn
    h = wn ** 2 / (s ** 2 + 2 * z * wn * s + wn ** 2)
    res = frf_characteristics(f, np.abs(h), np.angle(h, deg=True))
    assert res["resonance_frequency_hz"] == pytest.approx(fn * math.sqrt(1 - 2 * z * z), abs=1e-3)
    assert res["peak_gain_ratio"] == pytest.approx(1 / (2 * z * math.sqrt(1 - z * z)), rel=1e-4)
    r = 1.0 / fn
    assert res["phase_at_1hz_deg"] == pytest.approx(-math.degrees(math.atan2(2 * z * r, 1 - r * r)), abs=1e-3)
    assert res["low_frequency_gain"] == pytest.approx(1.0)
