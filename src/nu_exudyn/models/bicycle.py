"""Linear single-track (bicycle) model: the independent reference for the full car and the metrics.

Frame ISO 8855 (x forward, y left, z up; yaw rate r and side-slip beta = v_y / V positive to the left).
Constant forward speed V, small angles, linear tyres with axle cornering stiffnesses C1 (front, both
tyres) and C2 (rear) [N/rad, positive]; delta = delta_sw / steering_ratio:

    m (dv_y/dt + V r) = C1 alpha1 + C2 alpha2 + F_ext,   Iz dr/dt = a C1 alpha1 - b C2 alpha2 + M_ext,
    alpha1 = delta - (v_y + a r) / V,                     alpha2 = -(v_y - b r) / V.

Steady state (e.g. Pacejka, Tyre and Vehicle Dynamics, ch. 1): delta = L / R + eta a_y with the
understeer gradient eta = (m / L) (b / C1 - a / C2) [rad/(m/s^2)], and beta = b / R - (m a / (C2 L)) a_y.
"""
import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..params._toml import take_number

#: state [v_y, r]; inputs [delta_sw, F_ext, M_ext]; outputs below, in this order
OUTPUTS = ("yaw_rate_radps", "ay_mps2", "beta_rad", "vy_mps")


@dataclass(frozen=True)
class BicycleModel:
    mass_kg: float
    yaw_inertia_kgm2: float
    a_m: float                          # CoG behind the front axle
    b_m: float                          # CoG ahead of the rear axle
    front_cornering_stiffness_N_per_rad: float
    rear_cornering_stiffness_N_per_rad: float
    steering_ratio: float = 1.0

    def __post_init__(self):
        for name in ("mass_kg", "yaw_inertia_kgm2", "a_m", "b_m", "front_cornering_stiffness_N_per_rad",
                     "rear_cornering_stiffness_N_per_rad", "steering_ratio"):
            take_number("BicycleModel", name, getattr(self, name), positive=True)

    @property
    def wheelbase_m(self) -> float:
        return self.a_m + self.b_m

    @property
    def understeer_gradient_rad_per_mps2(self) -> float:
        """Road-wheel angle per lateral acceleration beyond Ackermann, eta = (m/L)(b/C1 - a/C2)."""
        m, L = self.mass_kg, self.wheelbase_m
        return m / L * (self.b_m / self.front_cornering_stiffness_N_per_rad
                        - self.a_m / self.rear_cornering_stiffness_N_per_rad)

    @property
    def understeer_gradient_deg_per_mps2(self) -> float:
        return math.degrees(self.understeer_gradient_rad_per_mps2)

    def characteristic_speed_mps(self) -> float:
        """sqrt(L / eta): the speed of the largest yaw-rate gain (understeer); NaN if eta <= 0."""
        eta = self.understeer_gradient_rad_per_mps2
        return math.sqrt(self.wheelbase_m / eta) if eta > 0.0 else math.nan

    def critical_speed_mps(self) -> float:
        """sqrt(-L / eta): the speed above which straight running is unstable (oversteer); NaN if eta >= 0."""
        eta = self.understeer_gradient_rad_per_mps2
        return math.sqrt(-self.wheelbase_m / eta) if eta < 0.0 else math.nan

    def yaw_rate_gain_1_per_s(self, speed_mps: float) -> float:
        """Steady-state yaw rate per steering-wheel angle [(rad/s)/rad]."""
        V, L = speed_mps, self.wheelbase_m
        return V / (L + self.understeer_gradient_rad_per_mps2 * V * V) / self.steering_ratio

    def ay_gain_mps2_per_rad(self, speed_mps: float) -> float:
        """Steady-state lateral acceleration per steering-wheel angle [(m/s^2)/rad]."""
        return speed_mps * self.yaw_rate_gain_1_per_s(speed_mps)

    def steady_circle(self, speed_mps: float, radius_m: float) -> dict:
        """Steady cornering on radius R at speed V (left turn for R > 0), closed form."""
        V, R = speed_mps, radius_m
        ay = V * V / R
        m, L = self.mass_kg, self.wheelbase_m
        delta = L / R + self.understeer_gradient_rad_per_mps2 * ay
        beta = self.b_m / R - m * self.a_m / (self.rear_cornering_stiffness_N_per_rad * L) * ay
        return {"speed_mps": V, "ay_mps2": ay, "yaw_rate_radps": V / R,
                "steering_wheel_rad": delta * self.steering_ratio, "beta_rad": beta}

    def state_space(self, speed_mps: float):
        """(A, B, C, D): state [v_y, r], inputs [delta_sw, F_ext, M_ext], outputs :data:`OUTPUTS`."""
        V = float(speed_mps)
        if not V > 0.0:
            raise InputError("BicycleModel.state_space", "speed_mps", f"must be > 0, got {speed_mps!r}")
        m, Iz, a, b = self.mass_kg, self.yaw_inertia_kgm2, self.a_m, self.b_m
        C1, C2, i = self.front_cornering_stiffness_N_per_rad, self.rear_cornering_stiffness_N_per_rad, \
            self.steering_ratio
        # lateral force and yaw moment as linear functions of [v_y, r, delta_sw, F, M]
        fy = np.array([-(C1 + C2) / V, -(a * C1 - b * C2) / V, C1 / i, 1.0, 0.0])
        mz = np.array([-(a * C1 - b * C2) / V, -(a * a * C1 + b * b * C2) / V, a * C1 / i, 0.0, 1.0])
        A = np.array([[fy[0] / m, fy[1] / m - V], [mz[0] / Iz, mz[1] / Iz]])
        B = np.array([fy[2:] / m, mz[2:] / Iz])
        C = np.array([[0.0, 1.0], fy[:2] / m, [1.0 / V, 0.0], [1.0, 0.0]])
        D = np.array([[0.0, 0.0, 0.0], fy[2:] / m, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
        return A, B, C, D

    def frf(self, speed_mps: float, frequency_hz) -> dict:
        """Complex responses per steering-wheel angle [rad]: yaw rate, a_y, beta at ``frequency_hz``."""
        A, B, C, D = self.state_space(speed_mps)
        f = np.atleast_1d(np.asarray(frequency_hz, float))
        out = np.empty((len(OUTPUTS), f.size), complex)
        for k, w in enumerate(2.0 * np.pi * f):
            out[:, k] = C @ np.linalg.solve(1j * w * np.eye(2) - A, B[:, 0]) + D[:, 0]
        return {"frequency_hz": f, "yaw_rate_per_steer": out[0], "ay_per_steer": out[1],
                "beta_per_steer": out[2]}

    def simulate(self, speed_mps: float, time_s, steering_wheel_rad, lateral_force_N=None,
                 yaw_moment_Nm=None) -> dict:
        """Response to input histories on the grid ``time_s`` (linear between samples), from rest in
        straight running at the origin heading +x. Inputs are arrays on the grid or signals (callables
        with ``.sample``). Returns :data:`OUTPUTS` plus ``yaw_rad``, ``x_m``, ``y_m`` (the path,
        integrated with the full kinematics so a 100 m circle closes)."""
        t = np.asarray(time_s, float)
        cols = [_on_grid(u, t) for u in (steering_wheel_rad, lateral_force_N, yaw_moment_Nm)]
        A, B, C, D = self.state_space(speed_mps)
        from scipy import signal   # here, not at import: scipy.signal costs 1.5 s in every process
        _, y, _ = signal.lsim(signal.StateSpace(A, B, C, D), np.column_stack(cols), t)
        res = {"time_s": t, **{name: y[:, k] for k, name in enumerate(OUTPUTS)}}
        yaw = _cumtrapz(res["yaw_rate_radps"], t)
        vx = speed_mps * np.cos(yaw) - res["vy_mps"] * np.sin(yaw)
        vy = speed_mps * np.sin(yaw) + res["vy_mps"] * np.cos(yaw)
        res.update(yaw_rad=yaw, x_m=_cumtrapz(vx, t), y_m=_cumtrapz(vy, t))
        return res

    def simulate_closed_loop(self, speed_mps: float, t_end_s: float, steer, dt_s=0.005, lateral_load=None,
                             x0_m=0.0, y0_m=0.0, yaw0_rad=0.0) -> dict:
        """Fixed-step RK4 with a driver in the loop: every ``dt_s`` ``steer(t, pose)`` gives the
        steering-wheel angle, held over the step (a discrete driver); ``pose`` = dict(x_m, y_m, yaw_rad,
        speed_mps, vy_mps, yaw_rate_radps) of the CoG. ``lateral_load(t, x_m) -> (F_y, M_z)`` adds an
        external load (e.g. :meth:`nu_exudyn.driver.CrosswindZone.load`). The path is integrated with
        the full kinematics; the lateral dynamics stay linear at constant forward speed."""
        A, B, C, D = self.state_space(speed_mps)
        V = float(speed_mps)
        n = int(round(t_end_s / dt_s))
        st = np.array([0.0, 0.0, x0_m, y0_m, yaw0_rad])
        rows = np.empty((n + 1, 9))

        def rhs(t, s, u):
            fy, mz = lateral_load(t, s[2]) if lateral_load is not None else (0.0, 0.0)
            lat = A @ s[:2] + B @ np.array([u, fy, mz])
            c, si = math.cos(s[4]), math.sin(s[4])
            return np.array([lat[0], lat[1], V * c - s[0] * si, V * si + s[0] * c, s[1]])

        t = 0.0
        for k in range(n + 1):
            pose = {"x_m": st[2], "y_m": st[3], "yaw_rad": st[4], "speed_mps": V, "vy_mps": st[0],
                    "yaw_rate_radps": st[1]}
            u = float(steer(t, pose))
            fy, mz = lateral_load(t, st[2]) if lateral_load is not None else (0.0, 0.0)
            out = C @ st[:2] + D @ np.array([u, fy, mz])
            rows[k] = (t, u, *out[:3], st[2], st[3], st[4], st[0])
            if k == n:
                break
            k1 = rhs(t, st, u)
            k2 = rhs(t + dt_s / 2, st + dt_s / 2 * k1, u)
            k3 = rhs(t + dt_s / 2, st + dt_s / 2 * k2, u)
            k4 = rhs(t + dt_s, st + dt_s * k3, u)
            st = st + dt_s / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
            t = (k + 1) * dt_s
        names = ("time_s", "steering_wheel_rad", "yaw_rate_radps", "ay_mps2", "beta_rad", "x_m", "y_m",
                 "yaw_rad", "vy_mps")
        return {name: rows[:, j] for j, name in enumerate(names)}


def _on_grid(u, t):
    if u is None:
        return np.zeros_like(t)
    if hasattr(u, "sample"):
        return np.asarray(u.sample(t), float)
    arr = np.asarray(u, float)
    if arr.shape == ():
        return np.full_like(t, float(arr))
    if arr.shape != t.shape:
        raise InputError("BicycleModel.simulate", "input", f"shape {arr.shape} differs from time {t.shape}")
    return arr


def _cumtrapz(y, t):
    out = np.zeros_like(y)
    out[1:] = np.cumsum(0.5 * (y[1:] + y[:-1]) * np.diff(t))
    return out


GRAVITY_MPS2 = 9.81


def bicycle_from_vehicle(case="unloaded", vehicle=None, tyre=None) -> BicycleModel:
    """The single-track equivalent of a load case of the vehicle data (Tables A.2/A.4).

    Mass and axle loads from the corner masses; a, b from the front/rear split on the tabled wheelbase;
    yaw inertia = body Izz about its CoG, moved to the whole car's CoG, plus the unsprung masses as
    points on the axles; axle cornering stiffness = 2 |Ky| of the Magic Formula tyre at the axle's mean
    corner load (no camber). No compliance steer, roll steer or load transfer: the full car should be
    more understeered than this reference, by the amount its suspension adds.
    """
    from ..params.vehicle import load_vehicle
    from .magic_formula import MagicFormulaTyre

    car = vehicle if vehicle is not None else load_vehicle()
    tyre = tyre if tyre is not None else MagicFormulaTyre.from_file()
    mc = car.mass_case(case)
    L = car.global_.wheelbase_m
    front = mc.corner_mass_fl_kg + mc.corner_mass_fr_kg
    rear = mc.corner_mass_rl_kg + mc.corner_mass_rr_kg
    m = front + rear
    b = L * front / m
    a = L - b
    x_cg = -a                       # origin under the front axle, x forward
    iz = (mc.body_inertia_kgm2[2] + mc.body_mass_kg * (mc.body_cog_m[0] - x_cg) ** 2
          + 2.0 * mc.unsprung_mass_front_kg * a ** 2 + 2.0 * mc.unsprung_mass_rear_kg * b ** 2)
    c1 = 2.0 * abs(tyre.cornering_stiffness(0.5 * front * GRAVITY_MPS2))
    c2 = 2.0 * abs(tyre.cornering_stiffness(0.5 * rear * GRAVITY_MPS2))
    return BicycleModel(m, iz, a, b, c1, c2, car.global_.steer_ratio)
