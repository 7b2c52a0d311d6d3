"""The ring's two modes and the speed-dependent causes on HSU amplitude tables (issue 16), on the
independent ring truth (ring_truth.py: ring dynamics with fore-aft, vertical and twist freedom, a tyre
sheet off by up to 10 %, higher runout harmonics, noise):
* the linearised ring (models.linear_body) is the truth's ring linearised;
* a shifted rotational (twist) mode is found through TFV, and both ring frequencies' intervals are
  honest (coverage over repeated noisy draws);
* a speed-squared effect (mass unbalance) and a ring resonance told apart where the data allows (several
  orders over 3 or 7 speeds, with TFV) and declared not separable where it does not (H1 RFV at 2 speeds);
* a radial stiffness variation from amplitudes only: not separable from an effective-radius variation at
  120-240 km/h (both named, neither picked), picked when the speeds reach down to 30 km/h."""
import cmath
import math

import numpy as np
import pytest

from nu_exudyn.diagnose.formats import read_data
from nu_exudyn.diagnose.hsu_diagnosis import diagnose_hsu
from nu_exudyn.models.linear_body import body_order_phasors, linearise_body_fixed_axle
from nu_exudyn.models.effects import RadialRunout
from nu_exudyn.models.nonuniformity import Nonuniformity
from nu_exudyn.models.tyre_body import RigidRing
from nu_exudyn.params.tyre import load_tyre
from ring_truth import Ring, Tyre, clean_phasors, hsu_rows, write

SEVEN = (120.0, 140.0, 160.0, 180.0, 200.0, 220.0, 240.0)
THREE = (120.0, 180.0, 240.0)
WIDE = (30.0, 80.0, 130.0, 180.0, 240.0)
SHEET = (1.06, 0.93, 1.08, 1.05, 0.95)        # CFz, CFkappa, CFx, eta, Iw of the real tyre / sheet
RUNOUT = ((1, 1.0e-3, 0.3), (2, 0.4e-3, 1.0), (3, 0.3e-3, -1.0))
# the twist stiffer than the sheet's by 1.7: 45.6 Hz against the sheet's 35.0 Hz, so that H2 crosses it
# at ~165 km/h and H3 at ~110 km/h
ROT_TYRE = Tyre(runout=RUNOUT, ring=Ring().twist(1.7), sheet=SHEET)
UNBALANCE_TYRE = Tyre(runout=RUNOUT, unbalance=0.012, unbalance_phase=0.8, sheet=SHEET)
STIFF_TYRE = Tyre(runout=((1, 0.8e-3, 0.3), (2, 0.2e-3, 2.0)), cfza=((1, 2.0e4, 1.0),), sheet=SHEET)


def _diagnose(tmp_path, tyre, speeds, orders=(1, 2, 3), confirm=False, both=False, **kw):
    header, rows = hsu_rows(clean_phasors(tyre, speeds, orders), **kw)
    table = read_data(write(tmp_path / "hsu.csv", header, rows), "bias_ply")
    out = diagnose_hsu(table, "bias_ply", car=False, confirm=confirm)
    return out if both else out[0]


def _within(d, key, truth, rel=0.2):
    value, (lo, hi) = d["extended"]["params"][key], d["extended"]["ci95"][key]
    return abs(value - truth) <= rel * abs(truth) or lo <= truth <= hi


def _parts(d) -> list:
    return [set(p.split("|")) for p in d["cause"].split("+")] if d["cause"] != "none" else []


def test_linear_ring_is_the_ring_truth_linearised():
    """Small runout (linear regime) on the sheet's own ring: the linearised ring on the fixed axle gives
    the truth's harmonics of Fx and Fz, phases included, at speeds around its modes."""
    small = ((1, 0.05e-3, 0.3), (2, 0.05e-3, 1.0), (3, 0.05e-3, -1.0))
    speeds = (150.0, 240.0)
    truth = clean_phasors(Tyre(runout=small, ring=Ring()), speeds)
    tyre = load_tyre("bias_ply")
    unit = [0j] * 3
    for n, a, p in small:
        unit[n - 1] = a * cmath.exp(1j * p)
    body = RigidRing(tyre, Nonuniformity.of(RadialRunout.of_orders(unit)))
    for v in speeds:
        lin = linearise_body_fixed_axle(body, v / 3.6, tyre.Iw_nonuniformity_kgm2)
        X = body_order_phasors(lin, body.nonuniformity, (1, 2, 3))
        for c, ch in enumerate(("Fx", "Fz")):
            scale = max(abs(truth[v][ch][n]) for n in (1, 2, 3))
            for n in (1, 2, 3):
                assert abs(X[n - 1, c] - truth[v][ch][n]) < 0.03 * scale, (v, ch, n, X[n - 1, c], truth[v][ch][n])


@pytest.fixture(scope="module")
def rot_clean():
    return clean_phasors(ROT_TYRE, SEVEN)


def test_shifted_rotational_mode_found_through_tfv(tmp_path, rot_clean):
    truth_hz = ROT_TYRE.ring.twist_hz()
    sheet_hz = Ring().twist_hz()
    assert abs(sheet_hz - truth_hz) > 0.2 * truth_hz          # the sheet's value would fail the check
    d = _diagnose(tmp_path, ROT_TYRE, SEVEN, phases=False, noise_N=1.0, confirm=True)
    assert any("rigid_ring" in p for p in _parts(d)), d["discrepancy"]
    # the fitted ring re-run on the nonlinear Exudyn fixed axle at 240 km/h gives the linear model's harmonics
    c = d["confirmation"]
    assert c["status"] == "confirmed" and "rigid_ring" in c["rig"], c
    assert c["max_relative_difference"] < 0.05 and "nonlinear fixed axle" in d["gain"]["verified_by"]
    assert _within(d, "ring_rotational_hz", truth_hz), (d["extended"]["params"], d["extended"]["ci95"])
    lo, hi = d["extended"]["ci95"]["ring_rotational_hz"]
    assert 25.0 <= lo < hi <= 60.0 + 1e-9 or lo <= truth_hz <= hi
    assert d["gain"]["residual_reduction"] >= 0.5


def test_rotational_mode_held_without_tfv(tmp_path, rot_clean):
    """RFV alone does not see the twist (Fz does not depend on it to first order): if the ring is fitted,
    its twist is held at the sheet's value and said so."""
    d = _diagnose(tmp_path, ROT_TYRE, SEVEN, phases=False, noise_N=1.0, families=("RFV",))
    if d["extended"]["body"] == "rigid_ring":
        assert d["extended"]["ci95"]["ring_rotational_hz"] == ["held at the sheet", "held at the sheet"]
        assert d["extended"]["params"]["ring_rotational_hz"] == pytest.approx(Ring().twist_hz(), rel=1e-3)


@pytest.mark.parametrize("speeds", [pytest.param(SEVEN, marks=pytest.mark.slow), THREE], ids=["7 speeds", "3 speeds"])
def test_speed_squared_told_from_a_resonance(tmp_path, speeds):
    """A mass unbalance (Fz and Fx both growing with Omega^2) with H1-H3 of RFV and TFV: named, the ring
    not a candidate."""
    d = _diagnose(tmp_path, UNBALANCE_TYRE, speeds, phases=False, noise_N=1.0)
    assert d["cause"] == "mass_unbalance", d["discrepancy"]
    assert _within(d, "unbalance_kgm", 0.012)
    assert d["gain"]["residual_reduction"] >= 0.5


def test_speed_squared_and_resonance_not_separable_at_two_speeds(tmp_path):
    """H1 RFV amplitudes at two speeds: an Omega^2 growth and a resonance's 1 / (1 - r^2) both pass
    through two points; nothing speed-dependent may be picked alone."""
    d = _diagnose(tmp_path, UNBALANCE_TYRE, (120.0, 240.0), orders=(1,), phases=False, noise_N=1.0,
                  families=("RFV",))
    assert any("two speeds" in n for n in d["identifiability"])
    assert d["cause"] == "none" or d["verdict"] == "not separable", d["discrepancy"]
    if d["verdict"] == "not separable":
        assert any({"mass_unbalance", "rigid_ring"} <= p for p in _parts(d)), d["cause"]


@pytest.mark.parametrize("speeds", [(120.0, 240.0), THREE, SEVEN], ids=["2 speeds", "3 speeds", "7 speeds"])
def test_stiffness_from_high_speed_amplitudes_is_not_separable(tmp_path, speeds):
    """At 120-240 km/h the TFV of a runout and of an effective-radius variation scale alike, and without
    phases RFV cannot say how much is runout: runout + stiffness variation and runout + effective-radius
    variation explain the amplitudes alike. Both named, neither picked, the separating measurement said."""
    d = _diagnose(tmp_path, STIFF_TYRE, speeds, orders=(1, 2), phases=False, noise_N=1.0)
    assert d["verdict"] == "not separable", d["discrepancy"]
    assert any({"radial_stiffness_variation", "effective_radius_variation"} <= p for p in _parts(d)), d["cause"]
    assert d["cause"] not in ("radial_stiffness_variation", "effective_radius_variation")
    sep = [r["separate_by"] for r in d["rivals"]
           if {r["chosen"].split(" ")[0], r["rival"].split(" ")[0]} == {"radial_stiffness_variation",
                                                                     "effective_radius_variation"}]
    assert sep and "geometric radial runout" in sep[0] and "low speed" in sep[0]
    assert "not separable" in d["discrepancy"].lower()


def test_stiffness_picked_when_the_speeds_reach_low(tmp_path):
    """Down to 30 km/h the effective-radius variation's TFV changes shape against the runout's: the
    amplitudes separate them and the stiffness variation is the cause."""
    d = _diagnose(tmp_path, STIFF_TYRE, WIDE, orders=(1, 2), phases=False, noise_N=1.0)
    assert d["cause"] == "radial_stiffness_variation" and d["verdict"] == "identified", d["discrepancy"]
    assert _within(d, "cfza_N_per_m", 2.0e4)
    assert d["gain"]["residual_reduction"] >= 0.5


def test_nonlinear_confirmation_can_fail(tmp_path):
    """The check compares the rig with the linear model: a linear prediction off by 20 % is failed, with
    the difference reached."""
    from dataclasses import replace
    from nu_exudyn.diagnose.hsu_diagnosis import confirm_nonlinear, observations
    d, arrays = _diagnose(tmp_path, STIFF_TYRE, THREE, phases=True, noise_N=1.0, confirm=True, both=True)
    assert d["confirmation"]["status"] == "confirmed", d["confirmation"]
    ext = arrays["fits"][1]
    wrong = replace(ext, predicted=1.2 * ext.predicted)
    table = read_data(tmp_path / "hsu.csv", "bias_ply")
    c = confirm_nonlinear(wrong, observations(table), load_tyre("bias_ply"))
    assert c["status"] == "failed" and 0.1 < c["max_relative_difference"] < 0.3, c


def test_ring_frequency_intervals_are_honest(tmp_path):
    """Coverage over 30 noisy draws of one clean amplitude table (sheet exact, so that the model is right
    up to the truth's nonlinearity): the 95 % intervals of both ring frequencies hold the truth 85-100 %
    of the time."""
    from nu_exudyn.diagnose.causes import RING, fit, plant
    from nu_exudyn.diagnose.hsu_diagnosis import observations
    from nu_exudyn.models.contact import ContactLaw
    tyre = Tyre(runout=RUNOUT, ring=Ring().twist(1.7))
    clean = clean_phasors(tyre, SEVEN)
    params = load_tyre("bias_ply")
    truth = {"ring_rotational_hz": tyre.ring.twist_hz(), "ring_vertical_hz": tyre.ring.vertical_hz(190000.0)}
    hits = dict.fromkeys(truth, 0)
    pl = None
    for k in range(30):
        header, rows = hsu_rows(clean, noise_N=2.0, seed=300 + k, phases=False)
        obs = observations(read_data(write(tmp_path / "c.csv", header, rows), params))
        pl = pl or plant(ContactLaw(params), params.Iw_nonuniformity_kgm2, obs.speeds_kmh, obs.orders)
        ci = fit(obs, pl, [("runout", n) for n in (1, 2, 3)], RING).intervals()
        for key, value in truth.items():
            hits[key] += ci[key][0] <= value <= ci[key][1]
    for key, n in hits.items():
        assert 0.85 <= n / 30 <= 1.0, (key, n)
