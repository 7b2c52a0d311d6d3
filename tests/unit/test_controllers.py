"""Cruise PID and pure-pursuit path follower on truth models written in the test."""
import math

import numpy as np
import pytest

from nu_exudyn.driver import (Circle, CruisePID, PathFollower, PurePursuit, iso3888_1_gates, iso3888_1_path,
                              load_manoeuvre)
from nu_exudyn.driver.controllers import with_setpoint
from nu_exudyn.errors import InputError

MASS, RADIUS_W = 1660.0, 0.3
F0, CAIR = 250.0, 0.45           # rolling resistance [N], aero drag coefficient [N/(m/s)^2]


def _point_mass(pid, v0, t_end, dt=0.01, grade_N=0.0):
    """Explicit Euler of m dv/dt = T/r - F0 - c v^2 - grade, the PID sampled at dt."""
    v, vs, us = v0, [], []
    for _ in range(int(round(t_end / dt))):
        u = pid.step(dt, v)
        v += dt * (u / RADIUS_W - F0 - CAIR * v * v - grade_N) / MASS
        vs.append(v)
        us.append(u)
    return np.array(vs), np.array(us)


def test_pid_holds_speed_against_resistance():
    vset = 100.0 / 3.6
    pid = CruisePID(kp=800.0, ki=300.0, kd=20.0, setpoint_mps=vset, u_min_Nm=-3000.0, u_max_Nm=2000.0)
    v, u = _point_mass(pid, 25.0, 40.0)
    assert abs(v[-1] - vset) < 1e-3
    # the torque it settles on is the resistance at the set speed, times the wheel radius
    assert u[-1] == pytest.approx((F0 + CAIR * vset ** 2) * RADIUS_W, rel=1e-3)
    assert np.all(u <= 2000.0) and np.all(u >= -3000.0)


def test_pid_anti_windup_limits_overshoot():
    vset = 30.0
    kw = dict(kp=400.0, ki=200.0, setpoint_mps=vset, u_min_Nm=-500.0, u_max_Nm=600.0)
    pid = CruisePID(**kw)
    v, u = _point_mass(pid, 20.0, 120.0)
    sat = np.nonzero(u >= 600.0 - 1e-9)[0]
    assert sat.size > 100                      # a long saturated climb ...
    assert np.max(v) - vset < 0.3              # ... and no wind-up overshoot after it
    assert abs(v[-1] - vset) < 1e-3
    # without clamping (the same PID, limits removed for the integral) the overshoot is far larger
    free = CruisePID(kp=400.0, ki=200.0, setpoint_mps=vset)
    vw, ui = 20.0, []
    peak = vw
    for _ in range(12000):
        uu = min(max(free.step(0.01, vw), -500.0), 600.0)
        vw += 0.01 * (uu / RADIUS_W - F0 - CAIR * vw * vw) / MASS
        peak = max(peak, vw)
    assert peak - vset > 3.0 * (np.max(v) - vset) + 0.3


def test_pid_bumpless_start_and_reset():
    vset = 25.0
    hold = (F0 + CAIR * vset ** 2) * RADIUS_W
    pid = CruisePID(kp=500.0, ki=100.0, setpoint_mps=vset, initial_output_Nm=hold)
    v, u = _point_mass(pid, vset, 5.0)
    assert np.max(np.abs(v - vset)) < 1e-6 and u[0] == pytest.approx(hold)
    state = pid.state
    pid.reset()
    assert pid.state.integral == pytest.approx(hold / 100.0) and state.last_measurement is not None
    other = with_setpoint(pid, 20.0)
    assert other.setpoint_mps == 20.0 and pid.setpoint_mps == vset


@pytest.mark.parametrize("kw, field", [(dict(kp=-1.0), "kp"), (dict(kp=1.0, u_min_Nm=5.0, u_max_Nm=1.0), "u_max_Nm"),
                                       (dict(kp=float("nan")), "kp")])
def test_pid_rejects(kw, field):
    with pytest.raises(InputError) as err:
        CruisePID(**kw)
    assert err.value.field == field


WHEELBASE, B_REAR, RATIO = 2.83, 1.41, 18.3


def _kinematic_drive(ctrl, path, x, y, yaw, v, t_end, dt=0.01):
    """Kinematic bicycle (rear axle follows its heading) with the CoG given to the driver; RK4 with the
    steering sampled and held every dt like a discrete driver."""
    def rhs(state, delta):
        xr, yr, psi = state
        return np.array([v * math.cos(psi), v * math.sin(psi), v * math.tan(delta) / WHEELBASE])
    st = np.array([x - B_REAR * math.cos(yaw), y - B_REAR * math.sin(yaw), yaw])
    hint, out = None, []
    for _ in range(int(round(t_end / dt))):
        xc, yc = st[0] + B_REAR * math.cos(st[2]), st[1] + B_REAR * math.sin(st[2])
        cmd = ctrl(path, xc, yc, st[2], v, hint)
        hint = cmd.s_m
        delta = cmd.steering_wheel_rad / RATIO
        k1 = rhs(st, delta)
        k2 = rhs(st + 0.5 * dt * k1, delta)
        k3 = rhs(st + 0.5 * dt * k2, delta)
        k4 = rhs(st + dt * k3, delta)
        st = st + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        out.append((st[0], st[1], st[2], cmd.steering_wheel_rad))
    return np.array(out)


def test_pure_pursuit_holds_a_kinematic_car_on_a_100m_circle():
    R, v = 100.0, 20.0
    path = Circle.through_origin(R)
    ctrl = PurePursuit(WHEELBASE, RATIO, rear_axle_offset_m=B_REAR, lookahead_min_m=5.0, lookahead_time_s=0.5)
    # start with the rear axle 0.5 m outside the circle, tangent to it
    run = _kinematic_drive(ctrl, path, 0.0, -0.5, 0.0, v, 60.0)
    rho = np.hypot(run[:, 0] - 0.0, run[:, 1] - R)
    settled = rho[len(rho) // 2:]
    assert np.max(np.abs(settled - R)) < 0.03
    # the steady steering-wheel angle is the kinematic one, ratio * atan(L / R)
    assert run[-1, 3] == pytest.approx(RATIO * math.atan(WHEELBASE / R), rel=2e-3)
    on_line = _kinematic_drive(ctrl, path, B_REAR, 0.0, 0.0, v, 30.0)
    assert np.max(np.abs(np.hypot(on_line[:, 0], on_line[:, 1] - R) - R)) < 0.03


def test_pure_pursuit_right_hand_circle_is_the_mirror_image():
    path_l, path_r = Circle.through_origin(100.0, 1), Circle.through_origin(100.0, -1)
    ctrl = PurePursuit(WHEELBASE, RATIO, rear_axle_offset_m=B_REAR)
    left = ctrl(path_l, 3.0, 0.2, 0.05, 20.0)
    right = ctrl(path_r, 3.0, -0.2, -0.05, 20.0)
    assert right.steering_wheel_rad == pytest.approx(-left.steering_wheel_rad)
    assert right.lateral_offset_m == pytest.approx(-left.lateral_offset_m)


def test_path_follower_drives_the_iso3888_track_through_its_gates():
    """With the preview of the manoeuvre file, a kinematic car keeps inside the cones."""
    m = load_manoeuvre("iso3888-lane-change")
    width = 1.8
    path = m.path
    assert path == iso3888_1_path(width)
    ctrl = PurePursuit(WHEELBASE, RATIO, rear_axle_offset_m=B_REAR, lookahead_min_m=m.condition("preview_min_m"),
                       lookahead_time_s=m.condition("preview_time_s"))
    v = m.speed_mps
    run = _kinematic_drive(ctrl, path, -40.0, 0.0, 0.0, v, 9.0, dt=0.005)
    xc = run[:, 0] + B_REAR * np.cos(run[:, 2])
    yc = run[:, 1] + B_REAR * np.sin(run[:, 2])
    for x0, x1, yc_gate, w in iso3888_1_gates(width):
        inside = (xc >= x0) & (xc <= x1)
        assert inside.any()
        # the car body (half width 0.9 m) stays between the cones: CoG within (w - b)/2 of the lane centre
        assert np.max(np.abs(yc[inside] - yc_gate)) < 0.5 * (w - width)
    assert np.max(np.abs(run[:, 3])) < math.radians(360.0)


def test_path_follower_puts_a_tyre_slip_car_on_the_iso4138_circle():
    """Linear bicycle (side slip on both axles) driven by the ISO 4138 file's driver with no
    understeer feed-forward: the integral action puts the rear axle on R = 100 m, and the understeer
    gradient from the closed-loop steady points is the model's (m/L)(b/C1 - a/C2)."""
    from nu_exudyn.analysis.handling import steady_state_gradients
    from nu_exudyn.models.bicycle import BicycleModel
    car = BicycleModel(1600.0, 2500.0, 1.2, 1.6, 90000.0, 110000.0, steering_ratio=18.0)
    m = load_manoeuvre("iso4138-steady-circular")
    R = m.condition("radius_m")
    pursuit = PurePursuit(car.wheelbase_m, car.steering_ratio, rear_axle_offset_m=car.b_m,
                          lookahead_min_m=m.condition("preview_min_m"), lookahead_time_s=m.condition("preview_time_s"),
                          offset_integral_gain_rad_per_m_s=m.condition("path_offset_integral_gain_rad_per_m_s"))
    pts = []
    for V in (m.speeds_mps()[1], m.speeds_mps()[7], m.speeds_mps()[-1]):
        follower = PathFollower(pursuit)
        res = car.simulate_closed_loop(V, m.duration_s + 10.0, lambda t, p: follower.step(
            0.005, m.path, p["x_m"], p["y_m"], p["yaw_rad"], V, p["vy_mps"], p["yaw_rate_radps"]), dt_s=0.005)
        late = res["time_s"] > res["time_s"][-1] - m.condition("steady_window_s")
        xr = res["x_m"] - car.b_m * np.cos(res["yaw_rad"])
        yr = res["y_m"] - car.b_m * np.sin(res["yaw_rad"])
        assert np.max(np.abs(np.hypot(xr[late], yr[late] - R) - R)) < 0.02
        pts.append([np.mean(res[k][late]) for k in ("ay_mps2", "steering_wheel_rad")])
    pts = np.array(pts)
    g = steady_state_gradients(pts[:, 0], pts[:, 1], car.steering_ratio, ay_fit_range_mps2=(0.0, 8.5))
    assert g["understeer_gradient_deg_per_mps2"] == pytest.approx(car.understeer_gradient_deg_per_mps2, rel=0.01)


def test_polyline_runs_on_straight_beyond_its_ends():
    from nu_exudyn.driver import Polyline
    p = Polyline((0.0, 1.0, 2.0), (0.0, 0.0, 1.0))
    assert p.nearest(-3.0, 0.5) == pytest.approx((-3.0, 0.5))
    s, off = p.nearest(5.0, 4.2, s_hint=2.0)
    assert s == pytest.approx(1.0 + 4.1 * math.sqrt(2.0)) and off == pytest.approx(0.1 * math.sqrt(2.0))
    assert p.point(s) == pytest.approx((5.0 + 0.1, 4.2 - 0.1))   # the foot of the perpendicular
    assert p.nearest(1.0, -0.2) == pytest.approx((1.0, -0.2))
