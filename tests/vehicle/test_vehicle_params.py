"""Vehicle data (Appendix A): the shipped set loads and is self-consistent; bad files give one-line errors."""
import dataclasses
import math

import numpy as np
import pytest

from nu_exudyn.errors import InputError
from nu_exudyn.params.vehicle import load_vehicle, vehicle_file, FRONT_HARDPOINTS, REAR_HARDPOINTS
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

GOOD = (ROOT / "vehicle" / "bmw_e39.toml").read_text()


@pytest.fixture(scope="module")
def car():
    return load_vehicle()


def test_corner_masses_add_up_to_the_tabled_totals(car):
    for case in (car.unloaded, car.loaded):
        assert sum(case.corner_masses_kg.values()) == pytest.approx(case.total_mass_kg)
        unsprung = 2 * case.unsprung_mass_front_kg + 2 * case.unsprung_mass_rear_kg
        assert case.body_mass_kg + unsprung == pytest.approx(case.total_mass_kg)


def test_body_cog_reproduces_the_front_rear_split(car):
    # Table A.2: the rear share of the corner masses follows from the body CoG and the unsprung masses
    u = car.unloaded
    L = car.global_.wheelbase_m
    rear = u.body_mass_kg * (-u.body_cog_m[0]) / L + 2 * u.unsprung_mass_rear_kg
    assert rear == pytest.approx(u.corner_mass_rl_kg + u.corner_mass_rr_kg, rel=2e-3)


def test_strut_axis_matches_table_a3_alignment(car):
    """The reconstructed strut axis (top mount -> ball joint) gives Table A.3's kingpin, caster and trail."""
    hp, al = car.front.hardpoints, car.front.alignment
    top, bj = hp.left("strut_top"), hp.left("ball_joint")
    a = top - bj
    assert math.degrees(math.atan2(-a[1], a[2])) == pytest.approx(al.kingpin_inclination_deg, abs=0.01)
    assert math.degrees(math.atan2(-a[0], a[2])) == pytest.approx(al.caster_deg, abs=0.01)
    x_ground = bj[0] - bj[2] * a[0] / a[2]          # where the axis meets the road, ahead of the patch
    assert x_ground == pytest.approx(al.mechanical_trail_m, abs=1e-4)
    wc = hp.left("wheel_centre")
    assert wc[1] - bj[1] == pytest.approx(al.wheel_centre_offset_m)
    assert 2 * wc[1] == pytest.approx(car.global_.track_front_m)
    assert 2 * car.rear.hardpoints.left("wheel_centre")[1] == pytest.approx(car.global_.track_rear_m)


def test_right_side_is_the_mirror_image(car):
    for hp, names in ((car.front.hardpoints, FRONT_HARDPOINTS), (car.rear.hardpoints, REAR_HARDPOINTS)):
        for n in names:
            l, r = hp.left(n), hp.right(n)
            assert r[1] == -l[1] and r[0] == l[0] and r[2] == l[2]


def test_link_mounts_and_steering(car):
    c = load_vehicle(tuned=False).rear.leading_link_mount.compliance_matrix()      # Table A.7
    assert c[1, 1] == pytest.approx(1 / 1.1e6) and c[0, 0] == 0 and c[2, 2] == 0
    s = load_vehicle(tuned=False).steering                     # Table A.7 inertia and "Sr.ratio"
    assert s.steering_wheel_mass_at_rack_kg == pytest.approx(0.0344 / 0.0068 ** 2)
    tuned = car.steering                                       # the pinion set for Table A.2's ratio
    assert tuned.steering_wheel_mass_at_rack_kg == pytest.approx(0.0344 / tuned.pinion_radius_m ** 2)
    assert tuned.pinion_radius_m != s.pinion_radius_m


def _write(tmp_path, text):
    p = tmp_path / "car.toml"
    p.write_text(text)
    return p


BAD_MATRIX = GOOD.replace("[0.0, 576000.0, 0.0, 0.0, 0.0, 0.0],", "[0.0, -576000.0, 0.0, 0.0, 0.0, 0.0],", 1)
ASYMMETRIC = GOOD.replace("[0.0, 576000.0, 0.0, 0.0, 0.0, 0.0],", "[1.0, 576000.0, 0.0, 0.0, 0.0, 0.0],", 1)


@pytest.mark.parametrize("text, key, what", [
    (GOOD.replace("tierod_outer = [0.13, 0.7228, 0.2965]", ""), "front.hardpoints_m.tierod_outer", "missing hardpoint"),
    (GOOD.replace("damper_top = [-2.89, 0.615, 0.8]", "damper_top = [-2.89, 0.615]"), "rear.hardpoints_m.damper_top", "3"),
    (BAD_MATRIX, "front.bushing_lca_front.stiffness", "positive semi-definite"),
    (ASYMMETRIC, "front.bushing_lca_front.stiffness", "symmetric"),
    (GOOD.replace("body_mass_kg = 1489.5", "body_mass_kg = -1489.5"), "unloaded.body_mass_kg", "> 0"),
    (GOOD.replace("hub_mass_kg = 15.7", "hub_mass_kg = nan"), "front.bodies.hub_mass_kg", "finite"),
    (GOOD.replace("spring_rate_N_per_m = 28500.0", "spring_rate_N_per_m = \"stiff\""), "front.springs.spring_rate_N_per_m", "number"),
    (GOOD.replace("[steering]", "[steering]\nbogus_N = 1.0"), "steering.bogus_N", "unknown key"),
    (GOOD.replace("brake_front_share = 0.75", "brake_front_share = 75"), "global.brake_front_share", "share"),
    (GOOD.replace('axes = ["y"]', 'axes = ["w"]'), "rear.leading_link_mount.axes", "axes"),
    (GOOD.replace("strut_top = [-0.0566, 0.5675, 0.8]", "strut_top = [-0.0566, -0.5675, 0.8]"), "front.hardpoints_m.strut_top", "left-side"),
])
def test_bad_vehicle_files_name_the_key(tmp_path, text, key, what):
    path = _write(tmp_path, text)
    with pytest.raises(InputError) as err:
        load_vehicle(path)
    msg = str(err.value)
    assert "\n" not in msg and str(path) in msg and key in msg and what in msg


def test_unknown_vehicle_name():
    with pytest.raises(InputError, match="unknown vehicle set"):
        load_vehicle("no_such_car")
    with pytest.raises(InputError, match="unknown vehicle set"):
        vehicle_file("no_such_car")


def test_the_vehicle_file_unread_is_the_loaded_sets_file():
    assert str(vehicle_file()) == load_vehicle().source_file
    assert vehicle_file("bmw_e39") == vehicle_file(vehicle_file())


def test_tuned_values_are_marked_and_only_applied_when_asked():
    tabled, tuned = load_vehicle(tuned=False), load_vehicle()
    assert tuple(tabled.front.hardpoints.left("lca_front")) == (0.09, 0.358, 0.305)    # Table A.5
    assert tabled.front.springs.arb_rate_N_per_m == 28500.0                              # Table A.7
    t = tuned.front.tuned
    assert tuned.front.springs.arb_rate_N_per_m == t.arb_rate_N_per_m
    assert tuple(tuned.front.hardpoints.left("lca_front")) == t.hardpoints.coords[t.hardpoints.names.index("lca_front")]
    assert all(r.startswith(("tab3_1_", "fig3_6_")) or "section 3.2" in r or "Table A.2" in r for r in t.targets)
    r = tuned.rear.tuned
    assert all(x.startswith("tab3_2_") or "section 3.2" in x for x in r.targets)
    assert sum(x.startswith("tab3_2_") for x in r.targets) == 7
    assert tuned.rear.springs.spring_rate_N_per_m == r.spring_rate_N_per_m != tabled.rear.springs.spring_rate_N_per_m
    assert tuned.rear.leading_link_mount.stiffness_N_per_m == r.leading_link_stiffness_N_per_m
    assert "# TUNED" in GOOD
    # what the tuning does not name keeps its tabled value
    assert tuple(tuned.front.hardpoints.left("strut_top")) == tuple(tabled.front.hardpoints.left("strut_top"))


@pytest.mark.parametrize("axle", ["front", "rear"])
def test_tuned_values_are_a_point_of_the_tuning_space(axle):
    """The data file's tuned values lie inside the documented bounds of the free set and are reached from
    the tabled values by it: nothing outside nu_exudyn.vehicle.tuning.FREE was changed."""
    from nu_exudyn.vehicle.tuning import FREE, HARDPOINT_BOUND_M, RATE_BOUND, apply, u_of
    tabled, tuned = load_vehicle(tuned=False), load_vehicle()
    u = u_of(tabled, tuned, axle)
    for f, x in zip(FREE[axle], u):
        bound = math.log(RATE_BOUND[axle]) if f.kind == "rate" else HARDPOINT_BOUND_M[axle]
        assert abs(x) <= bound + 1e-9, f.name
    back = apply(tabled, FREE[axle], u, axle)
    if axle == "front":
        # the pinion radius is set after the least squares, from the linkage the tuning left
        # (nu_exudyn.rigs.kc.pinion_radius_for_steer_ratio; its result is tested in test_ackermann.py)
        assert tuned.steering.pinion_radius_m != tabled.steering.pinion_radius_m
        back = dataclasses.replace(back, steering=dataclasses.replace(
            back.steering, pinion_radius_m=tuned.steering.pinion_radius_m))
    parts = [axle] + (["steering"] if axle == "front" else [])
    for part in parts:
        a, b = _numbers(dataclasses.astuple(getattr(back, part))), _numbers(dataclasses.astuple(getattr(tuned, part)))
        assert np.allclose(a, b, rtol=1e-12, atol=1e-12), part


def _numbers(tree):
    if isinstance(tree, (tuple, list)):
        return [x for t in tree for x in _numbers(t)]
    return [float(tree)] if isinstance(tree, (int, float)) else []
