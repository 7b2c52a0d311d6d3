"""Linear single-track model: closed forms against its own state-space equations solved numerically."""
import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from nu_exudyn.errors import InputError
from nu_exudyn.models.bicycle import BicycleModel, bicycle_from_vehicle

UNDER = BicycleModel(1600.0, 2500.0, 1.2, 1.6, 90000.0, 110000.0, steering_ratio=18.0)
OVER = BicycleModel(1600.0, 2500.0, 1.6, 1.2, 110000.0, 90000.0, steering_ratio=18.0)


def _steady_numeric(model, V, delta_sw):
    """Steady state of the state-space model for a constant steering-wheel angle: 0 = A x + B u."""
    A, B, C, D = model.state_space(V)
    u = np.array([delta_sw, 0.0, 0.0])
    x = np.linalg.solve(A, -B @ u)
    return C @ x + D @ u


def test_steady_circle_matches_the_state_space_steady_state():
    for V in (5.0, 15.0, 30.0):
        R = 100.0
        ss = UNDER.steady_circle(V, R)
        r, ay, beta, _ = _steady_numeric(UNDER, V, ss["steering_wheel_rad"])
        assert r == pytest.approx(V / R, rel=1e-10)
        assert ay == pytest.approx(V * V / R, rel=1e-10)
        assert beta == pytest.approx(ss["beta_rad"], rel=1e-9, abs=1e-12)


def test_gains_and_characteristic_speed():
    m = UNDER
    # understeer gradient from the axle slip angles written out: delta - L/R = alpha1 - alpha2
    ay = 3.0
    fy1 = m.mass_kg * ay * m.b_m / m.wheelbase_m
    fy2 = m.mass_kg * ay * m.a_m / m.wheelbase_m
    eta = (fy1 / m.front_cornering_stiffness_N_per_rad - fy2 / m.rear_cornering_stiffness_N_per_rad) / ay
    assert m.understeer_gradient_rad_per_mps2 == pytest.approx(eta, rel=1e-12)
    V = 25.0
    assert m.yaw_rate_gain_1_per_s(V) == pytest.approx(_steady_numeric(m, V, 1.0)[0], rel=1e-10)
    assert abs(m.frf(V, 1e-5)["yaw_rate_per_steer"][0]) == pytest.approx(m.yaw_rate_gain_1_per_s(V), rel=1e-6)
    best = minimize_scalar(lambda v: -m.yaw_rate_gain_1_per_s(v), bounds=(1.0, 100.0), method="bounded")
    assert best.x == pytest.approx(m.characteristic_speed_mps(), rel=1e-4)
    assert math.isnan(m.critical_speed_mps()) and math.isnan(OVER.characteristic_speed_mps())


def test_oversteer_loses_stability_at_the_critical_speed():
    vc = OVER.critical_speed_mps()
    below = np.linalg.eigvals(OVER.state_space(0.97 * vc)[0])
    above = np.linalg.eigvals(OVER.state_space(1.03 * vc)[0])
    assert np.all(below.real < 0) and np.any(above.real > 0)
    assert abs(np.linalg.det(OVER.state_space(vc)[0])) < 1e-9 * abs(np.linalg.det(OVER.state_space(0.5 * vc)[0]))


def test_simulated_constant_steer_drives_the_steady_circle():
    V, R = 20.0, 100.0
    ss = UNDER.steady_circle(V, R)
    t = np.linspace(0.0, 2 * math.pi * R / V + 5.0, 20001)
    res = UNDER.simulate(V, t, np.full_like(t, ss["steering_wheel_rad"]))
    late = t > 5.0
    assert res["yaw_rate_radps"][-1] == pytest.approx(V / R, rel=1e-4)
    assert res["beta_rad"][-1] == pytest.approx(ss["beta_rad"], rel=1e-4)
    # the path is a circle of radius R once steady: fit its centre from three late points
    xs, ys = res["x_m"][late], res["y_m"][late]
    pts = [(xs[k], ys[k]) for k in (0, len(xs) // 3, 2 * len(xs) // 3)]
    (x1, y1), (x2, y2), (x3, y3) = pts
    a = np.array([[x2 - x1, y2 - y1], [x3 - x1, y3 - y1]])
    c = 0.5 * np.array([x2 ** 2 - x1 ** 2 + y2 ** 2 - y1 ** 2, x3 ** 2 - x1 ** 2 + y3 ** 2 - y1 ** 2])
    centre = np.linalg.solve(a, c)
    assert np.hypot(xs - centre[0], ys - centre[1]) == pytest.approx(np.full(xs.shape, R), rel=1e-3)


def test_lateral_force_input_matches_its_steady_state():
    V = 25.0
    t = np.linspace(0.0, 20.0, 4001)
    res = UNDER.simulate(V, t, None, lateral_force_N=np.full_like(t, 1000.0))
    A, B, C, D = UNDER.state_space(V)
    x = np.linalg.solve(A, -B @ np.array([0.0, 1000.0, 0.0]))
    assert res["yaw_rate_radps"][-1] == pytest.approx((C @ x)[0], rel=1e-4)


def test_vehicle_reference_models():
    un, lo = bicycle_from_vehicle("unloaded"), bicycle_from_vehicle("loaded")
    assert un.wheelbase_m == pytest.approx(2.83) and lo.wheelbase_m == pytest.approx(2.83)
    # Table A.4: the load goes to the rear, so the CoG moves back and the mass and yaw inertia grow
    assert lo.a_m > un.a_m and lo.mass_kg > un.mass_kg and lo.yaw_inertia_kgm2 > un.yaw_inertia_kgm2
    assert un.steering_ratio == 18.3


def test_bad_parameters():
    with pytest.raises(InputError) as err:
        BicycleModel(1600.0, 2500.0, -1.2, 1.6, 9e4, 1.1e5)
    assert err.value.field == "a_m"
    with pytest.raises(InputError):
        UNDER.state_space(0.0)


def test_closed_loop_integrator_matches_lsim_for_an_open_loop_input():
    from nu_exudyn.driver import Sine
    V = 22.0
    steer = Sine(math.radians(20.0), 0.7, t_start_s=0.5, periods=2)
    cl = UNDER.simulate_closed_loop(V, 6.0, lambda t, pose: steer(t), dt_s=0.001,
                                    lateral_load=lambda t, x: (300.0 if t > 4.0 else 0.0, 0.0))
    t = cl["time_s"]
    ol = UNDER.simulate(V, t, steer, lateral_force_N=np.where(t > 4.0, 300.0, 0.0))
    # sample-and-hold against linear interpolation of the input: agreement to the step size
    for k in ("yaw_rate_radps", "ay_mps2", "y_m"):
        scale = np.max(np.abs(ol[k]))
        assert np.max(np.abs(cl[k] - ol[k])) < 5e-3 * scale


def test_random_steer_file_keeps_the_reference_car_below_4mps2():
    """Thesis p. 36: the random steer stays below 4 m/s^2; checked on both load cases' references."""
    from nu_exudyn.driver import load_manoeuvre
    m = load_manoeuvre("iso7401-random-steer")
    t = np.arange(0.0, m.duration_s, 0.01)
    for case in ("unloaded", "loaded"):
        res = bicycle_from_vehicle(case).simulate(m.speed_mps, t, m.inputs.steering_wheel_rad)
        assert 2.0 < np.max(np.abs(res["ay_mps2"])) < m.condition("max_lateral_acceleration_mps2")


def test_manoeuvre_runner_open_loop_and_crosswind_match_lsim():
    """run_on_bicycle wires the file's inputs as the model's own lsim solution does (J-turn), and the
    crosswind file's front-to-rear load as the same load written as a function of time (x = V t)."""
    from nu_exudyn.analysis.handling import crosswind_metrics
    from nu_exudyn.driver import crosswind_zone_for, load_manoeuvre, run_on_bicycle
    jt = load_manoeuvre("iso7401-j-turn")
    cl = run_on_bicycle(jt, UNDER, dt_s=0.001)
    ol = UNDER.simulate(jt.speed_mps, cl["time_s"], jt.inputs.steering_wheel_rad)
    assert np.max(np.abs(cl["yaw_rate_radps"] - ol["yaw_rate_radps"])) < 5e-3 * np.max(ol["yaw_rate_radps"])
    cw = load_manoeuvre("iso12021-crosswind")
    cl = run_on_bicycle(cw, UNDER, dt_s=0.001)
    t = cl["time_s"]
    zone = crosswind_zone_for(cw, 4.775, UNDER.a_m)
    fy, mz = zone.load(cw.speed_mps * t)
    assert np.max(fy) == pytest.approx(0.5 * 1.2 * 18.0 ** 2 * cw.condition("side_area_m2")
                                       * cw.condition("side_force_coefficient_ratio"), rel=1e-6)
    ol = UNDER.simulate(cw.speed_mps, t, None, lateral_force_N=fy, yaw_moment_Nm=mz)
    args = (cw.condition("wind_zone_start_m"), cw.condition("wind_zone_length_m"))
    m_cl = crosswind_metrics(t, cl["x_m"], cl["y_m"], cl["yaw_rate_radps"], *args)
    m_ol = crosswind_metrics(t, ol["x_m"], ol["y_m"], ol["yaw_rate_radps"], *args)
    assert m_cl["lateral_deviation_20m_after_zone_m"] > 0.0      # pushed downwind
    assert m_cl["lateral_deviation_20m_after_zone_m"] == pytest.approx(m_ol["lateral_deviation_20m_after_zone_m"],
                                                                       rel=2e-2)
    assert m_cl["peak_yaw_rate_deg_per_s"] == pytest.approx(m_ol["peak_yaw_rate_deg_per_s"], rel=2e-2)
