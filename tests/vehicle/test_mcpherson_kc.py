"""McPherson front on the K&C rig: no redundant constraints, physical limit cases, mirror symmetry."""
import dataclasses

import pytest

from nu_exudyn.params.vehicle import load_vehicle
from nu_exudyn.rigs.kc import KCRig, KCLoads
from nu_exudyn.vehicle.strut import LEFT, RIGHT


def _with(car, **front_springs):
    springs = dataclasses.replace(car.front.springs, **front_springs)
    return dataclasses.replace(car, front=dataclasses.replace(car.front, springs=springs))


def _with_rack_rate(car, factor):
    st = car.steering
    return dataclasses.replace(car, steering=dataclasses.replace(
        st, compliance_rate_rack_N_per_m=st.compliance_rate_rack_N_per_m * factor))


@pytest.fixture(scope="module")
def car():
    return load_vehicle()


@pytest.fixture(scope="module")
def rig(car):
    return KCRig(car, axle="front")


def _rates(rig):
    return {q: v for _, q, v, _ in rig.rates()}


def test_no_redundant_constraints(rig):
    dof = rig.degrees_of_freedom()
    assert dof["redundantConstraints"] == 0
    # per side: arm swing (travel) and arm yaw (held by the bushing); the rack; wheels braked
    assert dof["degreeOfFreedom"] == 5


def test_design_state_is_the_tabled_position(rig):
    for s in (LEFT, RIGHT):
        assert abs(rig.design[s]["z_m"]) < 1e-5


def test_mirror_symmetry(rig):
    p = rig.solve({LEFT: (300.0, -500.0, 400.0), RIGHT: (300.0, 500.0, 400.0)}, {LEFT: 50.0, RIGHT: -50.0})
    l, r = p[LEFT], p[RIGHT]
    assert r["x_m"] == pytest.approx(l["x_m"], abs=1e-9)
    assert r["y_m"] == pytest.approx(-l["y_m"], abs=1e-9)
    assert r["z_m"] == pytest.approx(l["z_m"], abs=1e-9)
    assert r["toe_in_rad"] == pytest.approx(l["toe_in_rad"], abs=1e-9)
    assert r["camber_rad"] == pytest.approx(l["camber_rad"], abs=1e-9)


def test_anti_roll_bar_adds_its_rate_through_the_motion_ratio(car, rig):
    """Without anti-roll bar roll and bounce rates coincide; with it, each wheel in roll sees k_arb on the
    strut (the data file's reading), i.e. k_arb * MR^2 at the wheel, MR = strut travel / wheel travel
    measured in the bounce test (virtual work)."""
    no_arb_rig = KCRig(_with(car, arb_rate_N_per_m=0.0), axle="front")
    no_arb = _rates(no_arb_rig)
    # the rack couples the sides a little (tie rods), hence not exactly equal
    assert no_arb["roll stiffness"] == pytest.approx(no_arb["bounce stiffness"], rel=1e-3)
    (fp, _), (fm, _) = rig.pair("bounce", 100.0)
    p, m = rig.solve(fp), rig.solve(fm)
    mr = -(p[LEFT]["strut_extension_m"] - m[LEFT]["strut_extension_m"]) / (p[LEFT]["z_m"] - m[LEFT]["z_m"])
    added = (_rates(rig)["roll stiffness"] - no_arb["roll stiffness"]) * 1e3
    assert added == pytest.approx(car.front.springs.arb_rate_N_per_m * mr ** 2, rel=0.02)


def test_steering_compliance_is_a_series_spring(car):
    """Rack compliance adds 1/k in series: the excess over a rigid rack halves when k doubles."""
    c = {f: _rates(KCRig(_with_rack_rate(car, f), axle="front"))["steering compliance under Mz"]
         for f in (1.0, 2.0, 1e4)}
    assert (c[1.0] - c[1e4]) / (c[2.0] - c[1e4]) == pytest.approx(2.0, rel=0.02)


def test_rates_do_not_depend_on_the_step(rig):
    a = _rates(rig)
    b = {q: v for _, q, v, _ in rig.rates(KCLoads(vertical_N=50.0, lateral_N=250.0, longitudinal_N=250.0,
                                                  moment_Nm=125.0))}
    for q in a:
        # the lateral test is the least linear: the force at the patch also jacks the wheel (~9 mm/kN)
        assert b[q] == pytest.approx(a[q], rel=0.07 if q.startswith("lateral") else 0.03), q
