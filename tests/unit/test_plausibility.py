"""Plausibility before simulation (issue 18, item 3): values outside their physical band stop the loaders
with one line naming the file, the key and the likely slip. Each edit below loaded silently before."""
import math

import pytest

from nu_exudyn import InputError, load_tyre
from nu_exudyn.params.plausibility import BANDS, check_band
from nu_exudyn.params.quarter_car import load_quarter_car
from nu_exudyn.params.vehicle import load_vehicle
from thesis_eqs import ROOT

TYRE = (ROOT / "vehicle" / "tyres" / "bias_ply.toml").read_text()
QUARTER_CAR = (ROOT / "vehicle" / "quarter_car.toml").read_text()
VEHICLE = (ROOT / "vehicle" / "bmw_e39.toml").read_text()


def _error(tmp_path, text, load, name="t.toml"):
    path = tmp_path / name
    path.write_text(text)
    with pytest.raises(InputError) as err:
        load(path)
    msg = str(err.value)
    assert "\n" not in msg and str(path) in msg
    return msg


def test_kn_per_m_slipped_for_n_per_m_names_the_deflection(tmp_path):
    msg = _error(tmp_path, TYRE.replace("CFz_N_per_m = 190000.0", "CFz_N_per_m = 190"), load_tyre)
    # 3000 N / 190 N/m = 15.79 m on a 0.325 m tyre, written out independently
    assert "CFz_N_per_m" in msg and f"{3000 / 190:.4g}" in msg and "0.325" in msg and "kN/m" in msg


@pytest.mark.parametrize("old, new, key, hint", [
    ("rf0_m = 0.325 ", "rf0_m = 325.0 ", "rf0_m", "mm"),                    # free radius in mm
    ("Fz0_N = 3000.0", "Fz0_N = 3.0", "Fz0_N", "kN"),                       # load in kN
    ("CFx_N_per_m = 1.0e6", "CFx_N_per_m = 1.0e3", "CFx_N_per_m", "kN/m"),
    ("rc_m = 2.5e-3", "rc_m = 2.5", "rc_m", "mm"),                           # runout in mm
    ("re0_m = 0.325 ", "re0_m = 0.2 ", "re0_m", "free radius"),
    ("eta = 0.4", "eta = 40.0", "eta", "eta"),
    ("Iw_nonuniformity_kgm2 = 1.1", "Iw_nonuniformity_kgm2 = 1100.0", "Iw_nonuniformity_kgm2", "inertia"),
    ("CFza_N_per_m = 30082.0", "CFza_N_per_m = 300820.0", "CFza_N_per_m", "CFz_N_per_m"),
    ("CFkappa_N = 45000.0", "CFkappa_N = 4.5e9", "CFkappa_N", "relaxation length"),
])
def test_tyre_values_outside_their_band(tmp_path, old, new, key, hint):
    assert old in TYRE
    msg = _error(tmp_path, TYRE.replace(old, new), load_tyre)
    assert key in msg and hint in msg


@pytest.mark.parametrize("old, new, key", [
    ("corner_mass_kg = 409.5", "corner_mass_kg = 409500.0", "corner_mass_kg"),   # grams for kg
    ("spring_N_per_m = 28500.0", "spring_N_per_m = 0.0285", "spring_N_per_m"),   # MN/m for N/m
    ("gravity_mps2 = 9.81", "gravity_mps2 = 981.0", "gravity_mps2"),            # cm/s^2
])
def test_quarter_car_values_outside_their_band(tmp_path, old, new, key):
    assert old in QUARTER_CAR
    msg = _error(tmp_path, QUARTER_CAR.replace(old, new), load_quarter_car)
    assert key in msg and "physical band" in msg


@pytest.mark.parametrize("old, new, key", [
    ("body_mass_kg = 1489.5", "body_mass_kg = 1489500.0", "unloaded.body_mass_kg"),
    ("spring_rate_N_per_m = 28500.0", "spring_rate_N_per_m = 2.85e11", "front.springs.spring_rate_N_per_m"),
])
def test_vehicle_values_outside_their_band(tmp_path, old, new, key):
    assert old in VEHICLE
    msg = _error(tmp_path, VEHICLE.replace(old, new, 1), load_vehicle)
    assert key in msg and "physical band" in msg


def test_an_angle_in_a_rad_key_above_two_pi_is_read_as_degrees():
    with pytest.raises(InputError, match="degrees written for radians"):
        check_band("f.toml", "steer_angle_rad", 30.0)
    check_band("f.toml", "steer_angle_rad", 0.5)                      # radians: fine
    check_band("f.toml", "gain_rad_per_m_s", 30.0)                    # a rate per radian is not an angle
    check_band("f.toml", "k_Nms_per_rad", 30.0)
    check_band("f.toml", "max_steering_wheel_rad", 4 * math.pi)       # a steering wheel passes one turn
    with pytest.raises(InputError, match="max_steering_wheel_rad"):
        check_band("f.toml", "max_steering_wheel_rad", 720.0)
    with pytest.raises(InputError, match="m/s"):
        check_band("f.toml", "speed_kmh", 1e6)


def test_bands_are_stated_and_the_shipped_data_sits_inside_them():
    assert BANDS["rad"][1] == pytest.approx(2 * math.pi) and BANDS["kmh"] == (0.0, 400.0)
    for name in ("bias_ply", "radial_pacejka", "radial_vehicle"):
        load_tyre(name)
    load_quarter_car()
    load_vehicle()
    load_vehicle(tuned=False)
