"""Validation manoeuvres on the rolling car (issue 7): physical checks against independent references.

The references are written here: the Ackermann steering-wheel angle i L / R, a straight stop's zero
drift (symmetry), the coherence of a linear response, and the steady-state yaw-rate gain of a linear
bicycle model built from the car's own axle cornering stiffnesses (measured in the same run as the
lateral force per slip angle of each axle) and its own wheel steer angles.
"""
import math

import numpy as np
import pytest

from nu_exudyn.driver.manoeuvres import load_manoeuvre
from nu_exudyn.params.vehicle import load_vehicle
from nu_exudyn.studies import manoeuvre_tests as mt
from nu_exudyn.studies.manoeuvres import loaded_vs_unloaded, tidy

CAR = load_vehicle()
G = CAR.global_


def _metric(out, name):
    return next(v for q, v, _ in out["metrics"] if q == name)


def _row(out, quantity):
    return next(y for q, x, y, *_ in out["rows"] if q == quantity)


@pytest.fixture(scope="module")
def low_ay_intercept():
    """ISO 4138 on R = 100 m, unloaded: the steering-wheel angle [deg] extrapolated from the two lowest
    steps (0.5 and 1 m/s^2) to a_y = 0."""
    pts = [mt.point_steady_circular("unloaded", ay, mt.Timing(4.5, 7.5)) for ay in (0.5, 1.0)]
    assert all(_row(p, "holds_circle") == 1.0 for p in pts)
    ay = [next(x for q, x, *_ in p["rows"] if q == "steering_wheel_angle") for p in pts]
    sw = [_row(p, "steering_wheel_angle") for p in pts]
    return sw[0] - ay[0] * (sw[1] - sw[0]) / (ay[1] - ay[0])


@pytest.mark.slow
def test_low_lateral_acceleration_steering_angle_approaches_ackermann(low_ay_intercept):
    """Issue 7 acceptance: the low-a_y limit is L / R x the steering ratio of Table A.2 (18.3), within 5 %."""
    assert low_ay_intercept == pytest.approx(math.degrees(G.steer_ratio * G.wheelbase_m / 100.0), rel=0.05)


def _centred(load_state):
    """The car with its body CoG on the centre line: mirror-symmetric. (The data's lateral CoG offset,
    implied by the tabled corner weights, loads one side more; under ABS each wheel brakes at its own
    friction limit, so the real car pulls a little: the study reports its drift.)"""
    from dataclasses import replace
    m = getattr(CAR, load_state)
    return replace(CAR, **{load_state: replace(m, body_cog_m=(m.body_cog_m[0], 0.0, m.body_cog_m[2]))})


@pytest.mark.slow
@pytest.mark.parametrize("load_state", ["unloaded", "loaded"])
def test_straight_braking_stops_on_the_line(load_state):
    """From 100 km/h, full brake with ABS, steering wheel held straight: the symmetric car stops within
    0.1 m of its line (the direction of travel at the brake onset), and no wheel locks: the ABS holds
    the slip, so the deceleration stays below the friction limit of the tyres' peak (mu_peak g)."""
    from nu_exudyn.models.magic_formula import MagicFormulaTyre
    out = mt.point_braking(load_state, 100.0, mt.Timing(1.5, 6.0), vehicle=_centred(load_state))
    assert _metric(out, "initial_speed") == pytest.approx(100.0, abs=0.5)
    assert abs(_metric(out, "lateral_drift")) < 0.1
    assert _metric(out, "max_lateral_drift") < 0.1
    slips = [(x, y) for q, x, y, *_ in out["rows"] if q == "front_left_slip_ratio"]
    speeds = dict((x, y) for q, x, y, *_ in out["rows"] if q == "speed")
    assert min(y for x, y in slips if speeds.get(x, 0.0) > 3.0) > -0.3          # no lock-up above 11 km/h
    mf = MagicFormulaTyre.from_file()
    mu_peak = max(-mf.forces(k / 100.0, 0.0, 0.0, 4000.0)[0] / 4000.0 for k in range(-40, 0))
    assert 0.7 * mu_peak * 9.81 < _metric(out, "mean_deceleration") < mu_peak * 9.81


@pytest.mark.slow
@pytest.mark.parametrize("load_state", ["unloaded", "loaded"])
def test_random_steer_coherence_in_the_linear_band(load_state):
    """ISO 7401 random steer at 100 km/h below 4 m/s^2: yaw rate and a_y are linear responses of the
    steering, coherence > 0.9 over 0.2-3 Hz: the study's own run (the file's multisine, H1 over its last
    whole periods)."""
    man = load_manoeuvre("iso7401-random-steer")
    out = mt.point_random_steer(load_state, mt.Timing(man.inputs.steering_wheel_rad.t_start_s, man.duration_s))
    assert _metric(out, "max_abs_ay") < 4.0
    for name in ("yaw_rate_per_steer", "ay_per_steer", "roll_per_ay"):
        assert _metric(out, f"{name}_min_coherence_0.2_3hz") > 0.9, name


def test_yaw_rate_gain_matches_a_bicycle_model_of_the_cars_own_axles():
    """Linear range (steering step at 50 km/h, a_y ~ 1 m/s^2): the steady yaw rate equals the bicycle
    model's V (delta_f - delta_r) / (L + K V^2), K = (m/L)(b/C1 - a/C2), with C1, C2 the axle
    cornering stiffnesses (sum of lateral forces / mean lagged slip angle of the axle) and delta_f,
    delta_r the road-wheel angles, all read from the car in the same window; within 5 %."""
    from nu_exudyn.models.bicycle import bicycle_from_vehicle
    from nu_exudyn.vehicle.manoeuvre import drive
    from nu_exudyn.vehicle.rolling_car import RollingCar
    man = load_manoeuvre("fig3-5-steering-step")
    car = RollingCar()
    res = drive(car, man, t_end_s=3.0, step_s=mt.STEP_S, record_every=5)
    t = res["time"]
    late = t >= t[-1] - 1.25           # two periods of the 1.6 Hz roll/yaw mode

    def mean(*keys):
        return float(np.mean(sum(res[k][late] for k in keys) / len(keys)))
    C1 = -(mean("fl_Fy_N") + mean("fr_Fy_N")) / mean("fl_alpha_rad", "fr_alpha_rad")
    C2 = -(mean("rl_Fy_N") + mean("rr_Fy_N")) / mean("rl_alpha_rad", "rr_alpha_rad")
    ref = bicycle_from_vehicle("unloaded", CAR)
    L, V = G.wheelbase_m, mean("v_body_mps")
    K = ref.mass_kg / L * (ref.b_m / C1 - ref.a_m / C2)
    delta = mean("fl_steer_rad", "fr_steer_rad") - mean("rl_steer_rad", "rr_steer_rad")
    r_bicycle = V * delta / (L + K * V * V)
    assert mean("ay_body_mps2") < 2.0                       # linear range
    assert mean("yaw_rate_radps") == pytest.approx(r_bicycle, rel=0.05)


def test_loaded_versus_unloaded_sentence_follows_the_numbers():
    """The sentence of the report says what the gradients say, either way round."""
    base = {"understeer_gradient_deg_per_mps2@unloaded": 0.3, "sideslip_gradient_deg_per_mps2@unloaded": -0.3}
    more = loaded_vs_unloaded({**base, "understeer_gradient_deg_per_mps2@loaded": 0.5,
                               "sideslip_gradient_deg_per_mps2@loaded": -0.4})
    less = loaded_vs_unloaded({**base, "understeer_gradient_deg_per_mps2@loaded": 0.1,
                               "sideslip_gradient_deg_per_mps2@loaded": -0.2})
    assert "is more understeered" in more and "grows larger" in more
    assert "is less understeered" in less and "grows smaller" in less
    assert "rear cornering stiffness" in more
    assert loaded_vs_unloaded(base) == ""


def test_tidy_variant_survives_a_csv_round_trip():
    import pandas as pd
    df = pd.DataFrame({"variant": [float("nan"), 100.0, "rigid"]})
    assert list(tidy(df)["variant"]) == ["", "100", "rigid"]


# --- issue 20: manoeuvres without artefacts -------------------------------------------------------

def _stop_from_100(load_state, duration_s=3.6):
    return mt.point_braking(load_state, 100.0, mt.Timing(0.3, duration_s))


def _check_stop(out, load_state):
    """No roll-back after the stop: the study's speed record (to standstill) never negative; the wheels,
    held by the brakes and the standstill friction, neither move back (< 1 cm/s, < 5 mm) nor the CoG
    more than the body's pitch rebound over them puts it (h_cog x the pitch change, an independent
    geometric bound); no acceleration after the stop above the braking level (the reader saw +11 m/s^2)."""
    speeds = [y for q, x, y, *_ in out["rows"] if q == "speed"]
    assert min(speeds) >= 0.0
    assert _metric(out, "min_wheel_centre_speed_after_stop") > -0.01
    assert _metric(out, "wheel_centre_travel_back_after_stop") < 0.005
    h = float(CAR.mass_case(load_state).body_cog_m[2])
    bound = h * math.radians(_metric(out, "pitch_change_after_stop"))
    assert _metric(out, "cog_travel_back_after_stop") < 1.2 * bound + 0.002
    assert _metric(out, "max_ax_after_stop") < _metric(out, "mean_deceleration")


def test_no_roll_back_after_a_stop_from_100_kmh():
    """Acceptance (issue 20): before, the speed went to -0.95 m/s after the stop and the car kept
    rolling back (-0.10 m/s at the end), with a +7.9 m/s^2 jolt."""
    out = _stop_from_100("unloaded")
    _check_stop(out, "unloaded")
    assert _metric(out, "initial_speed") == pytest.approx(100.0, abs=0.5)


@pytest.mark.slow
def test_no_roll_back_after_a_stop_loaded():
    _check_stop(_stop_from_100("loaded", 4.4), "loaded")


def _power_off_check(out, release_s):
    """Body-frame a_x (ISO 8855) against d(speed)/dt over the 0.5 s before the throttle release."""
    t = np.array([x for q, x, *_ in out["rows"] if q == "speed"])
    v = np.array([y for q, x, y, *_ in out["rows"] if q == "speed"])
    ax = np.array([y for q, x, y, *_ in out["rows"] if q == "longitudinal_acceleration"])
    dv = np.gradient(v, t)
    before = (t >= release_s - 0.5) & (t < release_s - 0.02)
    assert before.sum() > 10
    assert np.max(np.abs(ax[before] - dv[before])) < 0.3


def test_power_off_longitudinal_acceleration_is_the_speeds_derivative_before_release():
    """Acceptance (issue 20), reduced: 1 s on the circle before the release (the histories start 1 s
    before it). The ground-frame a_x of before read -0.89 m/s^2 here (-3.4 to -4 after the full 6 s, as
    the heading turns) against a speed trace flat within 0.1 m/s^2."""
    _power_off_check(mt.point_power_off("unloaded", mt.Timing(1.0, 2.2)), 1.0)


@pytest.mark.slow
@pytest.mark.parametrize("load_state", ["unloaded", "loaded"])
def test_power_off_longitudinal_acceleration_full(load_state):
    _power_off_check(mt.point_power_off(load_state, mt.Timing(6.0, 8.0)), 1.0)


@pytest.mark.slow
def test_loaded_steady_circle_at_7_is_ok_only_on_its_circle():
    """The point the reader found (loaded, 7 m/s^2: path radius 1055 m, marked ok): ok only if its
    path radius is within 10 % of the 100 m circle."""
    out = mt.point_steady_circular("loaded", 7.0, mt.Timing(4.5, 7.5))
    radius = next(y for q, x, y, *_ in out["rows"] if q == "path_radius")
    assert (out.get("status", "ok") == "failed") == (abs(radius - 100.0) > 10.0)


@pytest.mark.slow
@pytest.mark.parametrize("load_state", ["unloaded", "loaded"])
def test_lane_change_leaving_a_lane_is_failed(load_state):
    out = mt.point_lane_change(load_state, mt.Timing(1.0, 7.8))
    left = _metric(out, "lanes_left_by_body")
    assert (out.get("status", "ok") == "failed") == (left > 0 or _metric(out, "track_end_reached") < 1.0)
    if left:
        assert "lane" in out["error"] and "cone" in out["error"]
