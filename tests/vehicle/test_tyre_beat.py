"""Four non-uniform tyres on the full car (issue 17 item 4): a tyre on any corner is the mirror of the
same tyre on the other side, two equal tyres are the sum of each alone (and a tyre mounted half a turn
round is subtracted), and (slow) two front tyres 2 mm apart at 100 km/h beat with the kinematic period of
their effective rolling radii, computed here from the run's spin rates and speed and from the contact law
at the run's loads. The reduced beat check reads the quick report (tests/report/test_tyre_beat_report.py)."""
from dataclasses import replace
import math

import numpy as np
import pytest

from nu_exudyn.models.catalogue import named_nonuniformity
from nu_exudyn.models.contact import ContactConstants, effective_radius_uniform
from nu_exudyn.models.nonuniformity import Nonuniformity
from nu_exudyn.params.tyre import load_tyre
from nu_exudyn.params.vehicle import load_vehicle
from nu_exudyn.rigs.full_vehicle import _preload
from nu_exudyn.rigs.tyre_beat import EDGE_S, SETTLE_S, analyse
from nu_exudyn.vehicle.corner_tyres import CornerTyre
from nu_exudyn.vehicle.rolling_car import RollingCar

TYRE = "radial_vehicle"
SPEED_KMH, T_END_S = 80.0, 0.3
#: superposition of the nonlinear car's runs at the wheel order, 0.3 s after the start at the speed:
#: measured 0.8-2.1 % (the body still settles; the contact law is nonlinear in the deflection)
SUPERPOSITION_TOL = 0.03


def _centred_car():
    """The car with its body CoG on the centre line: mirror-symmetric."""
    car = load_vehicle()
    m = car.unloaded
    return replace(car, unloaded=replace(m, body_cog_m=(m.body_cog_m[0], 0.0, m.body_cog_m[2])))


@pytest.fixture(scope="module")
def runs():
    nu = named_nonuniformity("runout", load_tyre(TYRE), None)
    vehicle, preload = _centred_car(), _preload("unloaded")
    uniform = Nonuniformity()
    # every front tyre named, so that both carry the contact law's longitudinal force in every run
    fronts = {"fl": {"fl": nu, "fr": uniform}, "fr": {"fl": uniform, "fr": CornerTyre(nu)},
              "both": {"fl": nu, "fr": nu}, "none": {"fl": uniform, "fr": uniform},
              "opposed": {"fl": nu, "fr": CornerTyre(nu, mounting_angle_rad=math.pi)}}
    return {k: RollingCar(vehicle=vehicle, tyre=TYRE, corner_tyres=v, preload=preload,
                          nonuniform_corner="fr" if k == "fr" else "fl").run(SPEED_KMH, T_END_S)
            for k, v in fronts.items()}


def _var(x):
    return np.asarray(x) - np.mean(x)


def test_a_tyre_on_the_right_is_the_mirrored_tyre_on_the_left(runs):
    """The same tyre on the front right gives the front left's forces on the right, lateral ones and the
    rack's acceleration reversed (the car is symmetric)."""
    left, right = runs["fl"], runs["fr"]
    assert right.meta["nonuniform_corner"] == "fr"
    for q in ("Fz_N", "Fx_N"):
        scale = np.ptp(left[f"fl_{q}"])
        assert np.max(np.abs(right[f"fr_{q}"] - left[f"fl_{q}"])) < 0.01 * scale, q
        assert np.max(np.abs(right[f"fl_{q}"] - left[f"fr_{q}"])) < 0.01 * scale, q
    for q in ("hub_Fx_N", "hub_Fz_N"):
        assert np.max(np.abs(right[q] - left[q])) < 0.01 * np.ptp(left[q]), q
    for q, scale in (("hub_Fy_N", np.ptp(left["hub_Fz_N"])), ("rack_ay_rel_mps2", np.ptp(left["rack_ay_rel_mps2"])),
                     ("roll_rad", np.ptp(left["roll_rad"]))):
        assert np.max(np.abs(right[q] + left[q])) < 0.02 * scale, q


def _order1(res, key, revolutions=2):
    """Complex first-order amplitude of a channel against the front-left wheel's angle over the last
    whole revolutions, a linear drift removed (the body still settles from the start at the speed)."""
    phi = res["fl_phi_rad"]
    w = phi >= phi[-1] - 2 * math.pi * revolutions
    x = res[key][w]
    x = x - np.polyval(np.polyfit(phi[w], x, 1), phi[w])
    return 2 * np.mean(x * np.exp(-1j * phi[w]))


def _superposed(pair, parts):
    """For each front tyre's Fz and Fx: |order 1 of the pair - the sum of the parts' (sign, run)| over
    the pair's own."""
    out = {}
    for corner in ("fl", "fr"):
        for q in ("Fz_N", "Fx_N"):
            k = f"{corner}_{q}"
            added = sum(sign * _order1(r, k) for sign, r in parts)
            out[k] = abs(_order1(pair, k) - added) / abs(_order1(pair, k))
    return out


def test_two_equal_tyres_are_each_alone_added(runs):
    """Equal tyres at equal angles on both fronts: each tyre's force variation at the wheel order is
    what it was alone plus what the other one brings over the body (the sum of the single-tyre runs less
    the uniform car, to 3 %), and the pair is symmetric (rack acceleration ~ 0)."""
    both, left, right, none = runs["both"], runs["fl"], runs["fr"], runs["none"]
    for k, err in _superposed(both, ((1, left), (1, right), (-1, none))).items():
        assert err < SUPERPOSITION_TOL, (k, err)
    assert np.max(np.abs(both["fl_Fz_N"] - both["fr_Fz_N"])) < 0.01 * np.ptp(both["fl_Fz_N"])
    assert np.max(np.abs(both["rack_ay_rel_mps2"])) < 0.02 * np.ptp(left["rack_ay_rel_mps2"])


def test_a_tyre_mounted_half_a_turn_round_reverses_its_excitation(runs):
    """The front-right tyre mounted at pi (its first-order runout the other way round): at the wheel
    order the pair is the left tyre's run less the right tyre's excitation (superposition, to 3 %; the
    second-order mean forces of a runout keep their sign and are left out by the order), and the rack's
    acceleration adds up where equal tyres cancel it."""
    opp, left, right, none = runs["opposed"], runs["fl"], runs["fr"], runs["none"]
    for k, err in _superposed(opp, ((1, left), (-1, right), (1, none))).items():
        assert err < SUPERPOSITION_TOL, (k, err)
    assert abs(_order1(opp, "rack_ay_rel_mps2")) > 1.5 * abs(_order1(left, "rack_ay_rel_mps2"))


def _beat_check(speed_kmh, dr_m, beats):
    """Fronts with the catalogue's runout, the right one dr larger: the rack's (steering) and the body's
    beat period within 5 % of 2 pi r1 r2 / (V |r1 - r2|) with the effective radii of the run."""
    tyre = load_tyre(TYRE)
    nu = named_nonuniformity("runout", tyre, None)
    car = RollingCar(tyre=TYRE, corner_tyres={"fl": CornerTyre(nu), "fr": CornerTyre(nu, free_radius_offset_m=dr_m)},
                     preload=_preload("unloaded"))
    re_nominal = tyre.rf0_m - tyre.rho0_m
    T_guess = 2 * math.pi * re_nominal ** 2 / (speed_kmh / 3.6 * dr_m)
    res = car.run(speed_kmh, SETTLE_S + EDGE_S + beats * T_guess)
    late = res["time"] > SETTLE_S
    V = np.mean(res["v_wheels_mps"][late])
    r1, r2 = (V / np.mean(res[f"{c}_Omega_radps"][late]) for c in ("fl", "fr"))
    # the same radii from the contact law at the run's mean loads (eq. 4.19 or the set's table, + dr), to
    # 0.05 mm (the runout moves re over a revolution; the window is no whole number of revolutions)
    c = ContactConstants.of(tyre)
    for r, corner, offset in ((r1, "fl", 0.0), (r2, "fr", dr_m)):
        rho = np.mean(res[f"{corner}_Fz_N"][late]) / tyre.CFz_N_per_m
        assert r == pytest.approx(effective_radius_uniform(c, rho) + offset, abs=5e-5)
    T_kin = 2 * math.pi * r1 * r2 / (V * abs(r1 - r2))
    m = analyse(res, dr_m)["metrics"]
    for q in ("rack_acceleration", "chassis_az"):
        assert m[f"beat_period_{q}_s"][0] == pytest.approx(T_kin, rel=0.05), q
        assert m[f"modulation_{q}"][0] > 0.5, q             # it swells and fades: a beat, not a ripple
    return T_kin


@pytest.mark.slow
def test_beat_period_is_the_kinematic_one_at_100kmh_2mm():
    """100 km/h, 2 mm apart: a beat of ~11 s, two periods."""
    assert 8.0 < _beat_check(100.0, 2e-3, 2.0) < 15.0
