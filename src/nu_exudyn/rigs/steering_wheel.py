"""The steering wheel of the car driving straight with one non-uniform front tyre (issue 17 item 3).

Two models of one operating point (speed, non-uniformity on the front left):

* the nonlinear car (:class:`SteeringWheelRig`: the straight run of :mod:`.full_vehicle` through the one
  periodic steady state, with the steering outputs of :meth:`~nu_exudyn.vehicle.steering.Rack.outputs`
  and the rack force added to the checked outputs). ``steering="free"``: the steering wheel released
  (hands off: eq. 3.1 with no driver torque), so it shakes; ``"held"``: held rigidly (the rack force the
  hands hold, no wheel motion). Every effect, in-plane and lateral, acts (the lateral ones through the
  car's lateral contact law, :mod:`~nu_exudyn.vehicle.rolling`);
* the frequency-domain twin (:mod:`.full_vehicle_twin`), valid for the held wheel and the in-plane
  effects only (it linearises the car with the wheel held and has no lateral input): its rack force
  follows from its rack acceleration relative to the chassis, a_rel, by the compliance the held wheel
  leaves, F = k_rack y + d_rack y' + m_rack a (y = -a_rel / w^2 at order frequency w; the rack's absolute
  acceleration taken as a_rel + the CoG's lateral acceleration, a 2 kg rack: < 1 % of the compliance force).

Hand-arm weighting: the rim's tangential acceleration r_rim * (steering-wheel rotational acceleration),
weighted with ISO 5349-1 Wh (:mod:`~nu_exudyn.analysis.iso5349`) order by order (the periodic state is a
sum of wheel orders), beside the unweighted rms. ``RIM_RADIUS_M`` is ASSUMED (a 380 mm steering wheel;
Table A.7 gives only its inertia).
"""
from dataclasses import replace
from functools import lru_cache
import math

import numpy as np

from ..analysis import iso5349
from ..analysis.periodic import periodicity_error
from .full_vehicle import FORCE_FLOOR_N, SETTLE_S, SETTLE_STEP_S, StraightRunRig, _preload
from .full_vehicle_twin import linear_car, order_phasors
from .steady import ORDERS, steady_point

#: channel of the RollingCar Result -> column stem and unit
STEERING_CHANNELS = {"steering_wheel_acc_radps2": ("sw_acc", "radps2"), "rack_force_N": ("rack_force", "N"),
                     "steering_torque_Nm": ("sw_torque", "Nm")}
STEERING = ("free", "held")
RIM_RADIUS_M = 0.19          # ASSUMED: steering-wheel rim radius (the hands' grip)
SYNTH_POINTS = 512
_RELEASED = {}


def released_equilibrium(speed_kmh: float, case: str, tyre, settle_s: float = SETTLE_S):
    """The uniform car's rolling equilibrium with the steering wheel released: (CarState, front-left spin
    rate [rad/s], simulated s), once per process and speed. The held car's equilibrium (the chapter-5
    start) is not one for the released wheel: the wheel settles to its own angle (the car's lateral CoG
    offset pulls it) in a slow transient that each point would otherwise carry."""
    from ..params.tyre import load_tyre
    from ..vehicle.rolling_car import RollingCar
    params = load_tyre(tyre)
    key = (round(float(speed_kmh), 9), case, params.content_hash, float(settle_s))
    if key not in _RELEASED:
        car = RollingCar(case=case, tyre=params, preload=_preload(case))
        car.fv.axles["front"].rack.release()
        res = car.run(speed_kmh, settle_s, step_s=SETTLE_STEP_S)
        _RELEASED[key] = (car.get_state(), float(res[f"{car.nonuniform_corner}_Omega_radps"][-1]), float(settle_s))
    return _RELEASED[key]


class SteeringWheelRig(StraightRunRig):
    """:class:`~.full_vehicle.StraightRunRig` with the steering wheel free or held and its outputs."""

    output_units = {**StraightRunRig.output_units, **dict(STEERING_CHANNELS.values())}
    state_channels = StraightRunRig.state_channels + tuple(STEERING_CHANNELS)
    recorded_channels = StraightRunRig.recorded_channels + tuple(STEERING_CHANNELS) + ("delta_sw_rad", "yaw_rate_radps")

    def __init__(self, tyre, nonuniformity, speed_kmh: float, steering: str = "free", **kw):
        if steering not in STEERING:
            raise ValueError(f"steering {steering!r}: expected one of {STEERING}")
        super().__init__(tyre, nonuniformity, speed_kmh, **kw)
        self.steering = steering
        if steering == "free":
            self.car.fv.axles["front"].rack.release()
        # the rule tests this study's output, the rack force (and the in-plane hub forces of an in-plane
        # effect): a lateral effect leaves the in-plane hub forces at a few newtons, where the car's own
        # non-periodic ~0.3 N (full_vehicle.FORCE_FLOOR_N) dominates; the hub Fy's own error is reported
        # beside (``Fy_periodicity_error``): with LFV at 100 km/h it stayed at 2 % while the rack force and
        # the steering wheel met 1e-4
        from ..models.lateral_contact import LateralLaw
        lateral = not LateralLaw(nonuniformity).is_zero if nonuniformity is not None else False
        checked = ("rack_force",) if lateral and nonuniformity.is_uniform else ("Fx", "Fz", "rack_force")
        # the released wheel's car has no driver: its heading and steering wheel wander slowly (the car's
        # lateral CoG offset pulls), a drift that is no wheel order; the rule's joint trend removal
        # (steady.Periodicity.detrend) keeps the periodic part and drops it
        self.periodicity = replace(self.periodicity, checked=checked, detrend=steering == "free")

    def start(self):
        if self.steering == "held" or self.method == "settle":
            return super().start()
        state, Omega, self.shared_start_s = released_equilibrium(self.speed_kmh, self.case, self.tyre, self.settle_s)
        return state, 0.0, Omega

    def output_channels(self, states: dict) -> dict:
        out = super().output_channels(states)
        out.update({stem: states[ch] for ch, (stem, _) in STEERING_CHANNELS.items()})
        return out


def hand_arm(sw_acc_orders: dict, wheel_hz: float) -> dict:
    """Unweighted and Wh-weighted rms [m/s^2] of the rim acceleration from {order: amplitude [rad/s^2]}."""
    k = sorted(sw_acc_orders)
    a = np.array([RIM_RADIUS_M * sw_acc_orders[n] for n in k])
    f = np.array([n * wheel_hz for n in k])
    return {"sw_rim_rms_mps2": float(np.sqrt(np.sum(a ** 2) / 2.0)),
            "sw_rim_Wh_rms_mps2": iso5349.weighted_rms_harmonics(a, f)}


def car_point(tyre, nonuniformity, speed_kmh: float, steering: str = "free", case: str = "unloaded") -> dict:
    """One operating point of the nonlinear car: the steady-state scalars of every output
    (``sw_acc_h1_radps2``, ``rack_force_pp_N``, ``Fy_h1_N``, ...) and the hand-arm values."""
    rig = SteeringWheelRig(tyre, nonuniformity, speed_kmh, steering, case=case)
    st = steady_point(rig)
    out = st.scalars(ORDERS)
    out["Fy_periodicity_error"] = periodicity_error(st.blocks["Fy"], FORCE_FLOOR_N)
    # the pull of an offset: released, the wheel turns until the rack force vanishes (a mean steering-
    # wheel angle and a yaw rate, the car drifting); held, it is a mean rack force
    res = st.result
    start, end = st.window_rad
    window = (res["phi"] >= start) & (res["phi"] <= end)
    out["delta_sw_mean_rad"] = float(np.mean(res["delta_sw_rad"][window]))
    out["yaw_rate_mean_radps"] = float(np.mean(res["yaw_rate_radps"][window]))
    wheel_hz = rig.V / rig.law.re0_m / (2 * math.pi)
    out.update(hand_arm({n: out[f"sw_acc_h{n}_radps2"] for n in ORDERS}, wheel_hz))
    out.update({"model": "full_vehicle", "steering": steering, "wheel_frequency_Hz": wheel_hz,
                "step_s": rig.step_s, "sim_per_wall": st.result.meta["sim_per_wall"]})
    return out


@lru_cache(maxsize=2)
def released_twin(tyre, case: str = "unloaded"):
    """The twin of the car with the steering wheel released, built once per process."""
    from ..vehicle.linear_car import LinearCar
    return LinearCar(tyre=tyre, case=case, preload=_preload(case), release_steering=True)


def steering_phasors(steering, a_rel, a_ay, w, released: bool):
    """(steering-wheel acceleration [rad/s^2], rack force [N]) phasors at angular frequency w from the
    rack's acceleration relative to the chassis a_rel and the CoG's lateral acceleration a_ay.

    Rack travel y = -a_rel / w^2 = r_p delta_p. Released wheel: the compliance is its only load (eq. 3.1,
    J_sw theta'' = c (delta_p - theta) + d (delta_p' - theta'), the chassis's own rotation about the
    column neglected), so theta = delta_p (c + i w d) / (c - J w^2 + i w d); held: theta = 0. Rack force
    (tie rods on the rack) = m_rack a + (compliance torque on the pinion's side) / r_p, the rack's
    absolute acceleration taken as a_rel + a_ay (2 kg: < 1 % of the compliance force)."""
    rp = steering.pinion_radius_m
    c = steering.compliance_rate_rack_N_per_m * rp ** 2
    d = steering.compliance_damping_rack_Ns_per_m * rp ** 2
    J = steering.steering_wheel_inertia_kgm2
    delta_p = -a_rel / w ** 2 / rp
    theta = delta_p * (c + 1j * w * d) / (c - J * w ** 2 + 1j * w * d) if released else 0j
    torque_on_pinion = (c + 1j * w * d) * (theta - delta_p)
    return -w ** 2 * theta, steering.rack_mass_kg * (a_rel + a_ay) - torque_on_pinion / rp


def twin_rows(tyre, nonuniformity, speeds_kmh, steering: str = "free", case: str = "unloaded", orders=ORDERS) -> list:
    """The twin per speed (module docstring): ``rack_force_h{k}_N``, ``sw_acc_h{k}_radps2`` and their
    peak-to-peak (synthesised from all orders), the hand-arm values, the front-left hub's ``Fx_h{k}_N``,
    ``Fy_h{k}_N`` and ``Fz_h{k}_N``."""
    from ..vehicle.linear_car import OUTPUTS
    if steering not in STEERING:
        raise ValueError(f"steering {steering!r}: expected one of {STEERING}")
    lc = released_twin(tyre, case) if steering == "free" else linear_car(tyre, case)
    s = lc.car.vehicle.steering
    i_rel, i_ay = list(OUTPUTS).index("rack_ay_rel"), list(OUTPUTS).index("ay")
    i_fx, i_fy, i_fz = (list(OUTPUTS).index(k) for k in ("Fx", "Fy", "Fz"))
    phi = np.arange(SYNTH_POINTS) * 2 * math.pi / SYNTH_POINTS
    rows = []
    for v in speeds_kmh:
        twin = lc.at_speed(float(v))
        wheel_hz = twin.Omega0_radps / (2 * math.pi)
        row = {"model": "full_vehicle_twin", "steering": steering, "speed_kmh": float(v), "status": "ok",
               "error": "", "wheel_frequency_Hz": wheel_hz}
        sig = {"sw_acc": np.zeros(SYNTH_POINTS), "rack_force": np.zeros(SYNTH_POINTS)}
        for n in orders:
            row[f"rack_force_h{n}_N"] = row[f"sw_acc_h{n}_radps2"] = 0.0
            row[f"Fx_h{n}_N"] = row[f"Fy_h{n}_N"] = row[f"Fz_h{n}_N"] = 0.0
        for n, y in order_phasors(twin, nonuniformity).items():
            if n in orders:
                # the front-left hub's lateral force beside its in-plane ones: the lateral leakage of an
                # in-plane effect (the wheel's own out-of-plane motion; tests/vehicle/test_car_lateral.py)
                for stem, i in (("Fx", i_fx), ("Fy", i_fy), ("Fz", i_fz)):
                    row[f"{stem}_h{n}_N"] = float(abs(y[i]))
            acc, force = steering_phasors(s, y[i_rel], y[i_ay], n * twin.Omega0_radps, steering == "free")
            for stem, unit, p in (("sw_acc", "radps2", acc), ("rack_force", "N", force)):
                sig[stem] += np.imag(p * np.exp(1j * n * phi))
                if n in orders:
                    row[f"{stem}_h{n}_{unit}"] = float(abs(p))
        row["rack_force_pp_N"] = float(np.ptp(sig["rack_force"]))
        row["sw_acc_pp_radps2"] = float(np.ptp(sig["sw_acc"]))
        row.update(hand_arm({n: row[f"sw_acc_h{n}_radps2"] for n in orders}, wheel_hz))
        rows.append(row)
    return rows
