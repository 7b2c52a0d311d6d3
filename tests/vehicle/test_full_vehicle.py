"""The full car: no redundant constraints, static corner loads (Tables A.2, A.4), eigenfrequencies."""
import math

import numpy as np
import pytest
import exudyn as exu

from nu_exudyn.params.vehicle import load_vehicle
from nu_exudyn.rigs.kc import KCRig
from nu_exudyn.vehicle.assembly import FullVehicle, G
from nu_exudyn.vehicle.eigen import modes


@pytest.fixture(scope="module")
def car():
    return load_vehicle()


@pytest.fixture(scope="module")
def unloaded(car):
    fv = FullVehicle(car)
    return fv, fv.static_equilibrium()


def test_no_redundant_constraints(unloaded):
    fv, _ = unloaded
    dof = fv.degrees_of_freedom()
    assert dof["redundantConstraints"] == 0
    # chassis 6; front per side arm swing + arm yaw, rack; rear per side arm swing + arm yaw + hub toe
    assert dof["degreeOfFreedom"] == 6 + 5 + 6


def test_lateral_moment_balance_of_the_corner_loads(car, unloaded):
    """Independent of stiffness: the tyre loads' moment about the x axis balances the body weight at its
    CoG's y (the wheels at y = +-track/2, unsprung masses symmetric). The body rolls a little towards the
    heavy side, so its CoG is read where it settled."""
    fv, _ = unloaded
    st = fv.static_equilibrium()     # again: the DOF count in another test resets the state
    tf, tr = car.global_.track_front_m / 2, car.global_.track_rear_m / 2
    moment = tf * (st["fl_load_N"] - st["fr_load_N"]) + tr * (st["rl_load_N"] - st["rr_load_N"])
    cog = np.array(car.unloaded.body_cog_m)
    y_now = fv.builder.position(fv.chassis, cog)[1]
    assert y_now == pytest.approx(cog[1], abs=3e-3)
    assert moment / G == pytest.approx(car.unloaded.body_mass_kg * y_now, rel=0.02)


def test_tyres_carry_the_whole_weight(unloaded):
    fv, st = unloaded
    total = sum(st[f"{c}_load_N"] for c in ("fl", "fr", "rl", "rr"))
    assert total == pytest.approx(fv.builder.total_mass_kg * G, rel=1e-6)
    # the model's mass is Table A.2's total plus the small numerical masses of the massless links
    assert fv.builder.total_mass_kg == pytest.approx(fv.vehicle.unloaded.total_mass_kg, rel=0.005)


def test_unloaded_car_sits_at_the_kerb_position_with_the_table_a2_axle_loads(car, unloaded):
    _, st = unloaded
    cm = car.unloaded.corner_masses_kg
    assert (st["fl_load_N"] + st["fr_load_N"]) / G == pytest.approx(cm["fl"] + cm["fr"], rel=0.02)
    assert (st["rl_load_N"] + st["rr_load_N"]) / G == pytest.approx(cm["rl"] + cm["rr"], rel=0.02)
    # the body CoG's lateral offset is the one Table A.2's left/right split implies (moment balance, see
    # the data file); how the roll moment splits front/rear is the model's: every corner within 2 %
    for c in ("fl", "fr", "rl", "rr"):
        assert st[f"{c}_load_N"] / G == pytest.approx(cm[c], rel=0.02), c
        assert abs(st[f"{c}_wheel_centre_dz_m"]) < 1e-3


def test_loaded_car_settles_to_the_table_a4_loads(car):
    """Set up at kerb (unloaded), loaded with Table A.4's body: the axle loads are a result."""
    st = FullVehicle(car, case="loaded").static_equilibrium()
    cm = car.loaded.corner_masses_kg
    assert (st["fl_load_N"] + st["fr_load_N"]) / G == pytest.approx(cm["fl"] + cm["fr"], rel=0.01)
    assert (st["rl_load_N"] + st["rr_load_N"]) / G == pytest.approx(cm["rl"] + cm["rr"], rel=0.01)
    # Table A.4's CoG offset implied as for Table A.2 (data file): every corner within 2 %
    for c, m in cm.items():
        assert st[f"{c}_load_N"] / G == pytest.approx(m, rel=0.02), c
    # Table A.4 adds 1 kg to the front axle and 294 kg to the rear one: the rear sinks, the front stays
    assert st["rear_body_dz_m"] < -0.01 and abs(st["front_body_dz_m"]) < 0.002


def test_eigenfrequencies_match_ride_and_wheel_hop_estimates(car):
    """Independent estimates: bounce from the ride rate (wheel rate in series with the tyre) over the
    body mass, wheel hop from (wheel rate + tyre rate) over the unsprung mass (quarter-car formulas)."""
    fv = FullVehicle(car, rolling=True)
    fv.static_equilibrium()
    f = modes(fv)
    kt = fv.tyre.CFz_N_per_m
    kw = {a: {q: v for _, q, v, _ in KCRig(car, axle=a).rates()}["bounce stiffness"] * 1e3 for a in ("front", "rear")}
    ride = sum(2 * k * kt / (k + kt) for k in kw.values())
    assert f["body bounce"] == pytest.approx(math.sqrt(ride / car.unloaded.body_mass_kg) / (2 * math.pi), rel=0.1)
    for a, mu in (("front", car.unloaded.unsprung_mass_front_kg), ("rear", car.unloaded.unsprung_mass_rear_kg)):
        est = math.sqrt((kw[a] + kt) / mu) / (2 * math.pi)
        assert f[f"{a} wheel hop"] == pytest.approx(est, rel=0.15), a
    assert 0.8 < f["body pitch"] < 2.5 and 0.8 < f["body roll"] < 2.5


def test_free_body_vibration_dies_out_at_the_static_equilibrium(car):
    """Released with a vertical velocity from equilibrium, the body swings (amplitude ~ v / omega_bounce)
    and the dampers bring it back to the same equilibrium."""
    fv = FullVehicle(car, rolling=True)
    fv.static_equilibrium()
    f_bounce = modes(fv)["body bounce"]
    v0 = 0.1
    r = FullVehicle(car, rolling=True).free_vibration(t_end_s=4.0, step_s=2e-3, body_velocity_mps=(0.0, 0.0, v0))
    t, z = r["time"], r["body_position_z"]
    swing = z.max() - z[0]
    assert 0.3 * v0 / (2 * np.pi * f_bounce) < swing < 1.2 * v0 / (2 * np.pi * f_bounce)
    assert abs(z[-1] - z[0]) < 0.05 * swing
    assert np.abs(r["body_acceleration_z"][t > 3.5]).max() < 0.05
