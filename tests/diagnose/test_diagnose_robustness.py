"""The time-series diagnosis copes with what real files look like: more noise, fewer speeds, one
revolution, speeds in any order (blocks shuffled, rows interleaved), mean removed, a different tyre set.
Truth: the hand-written single-point model of diagnose_truth.py with model-form errors (loaded radius,
eta off), a second runout harmonic where stated, sensor noise."""
import numpy as np
import pytest

from nu_exudyn.diagnose import diagnose
from diagnose_truth import Sheet, Truth, clean_run, measured_rows, write_csv
from test_diagnose_effects import within

FORM = dict(axle_offset_m=3e-4, eta_offset=0.02)
RUNOUT = ((1, 0.8e-3, 0.3),)
HIDDEN = {
    "radial_stiffness_variation": (Truth(runout=RUNOUT, cfza=2.0e4, cfza_phase=1.0, **FORM),
                                   {"cfza_N_per_m": 2.0e4, "cfza_phase_rad": 1.0}),
    "mass_unbalance": (Truth(runout=RUNOUT, unbalance=0.01, unbalance_phase=2.0, **FORM),
                       {"unbalance_kgm": 0.01, "unbalance_phase_rad": 2.0}),
    "effective_radius_variation": (Truth(runout=RUNOUT, re_var=0.3e-3, re_var_phase=-1.0, **FORM),
                                   {"re_var_m": 0.3e-3, "re_var_phase_rad": -1.0}),
}


def _diagnose(tmp_path, rows, tyre="bias_ply"):
    return diagnose(write_csv(tmp_path / "data.csv", rows), tyre, exudyn=False).summary


#: causes the data cannot tell apart by nature: on the free axle a tread force gives the TFV of an
#: effective-radius variation at every speed (test_diagnose_tangential.py), so "a|b" is the right answer
ALIKE = {"effective_radius_variation": {"tangential_force_variation"}}


def assert_found(d, cause, expected):
    named = set(d["cause"].split("|"))
    assert cause in named and named <= {cause} | ALIKE.get(cause, set()), d["discrepancy"]
    for key, value in {**expected, "rc_m": RUNOUT[0][1], "rc_phase_rad": RUNOUT[0][2]}.items():
        assert within(d, key, value), (key, d["extended"]["params"][key])
    assert d["gain"]["residual_reduction"] >= 0.5


@pytest.mark.parametrize("cause, variant", [
    ("effective_radius_variation", dict(noise_x=20.0, noise_z=40.0, seed=7)),    # 10x the sensor noise
    ("radial_stiffness_variation", dict(speeds=(10.0, 50.0, 110.0, 150.0))),    # four speeds
    ("mass_unbalance", dict(speeds=(10.0, 90.0, 150.0))),                        # the minimum, three
    ("mass_unbalance", dict(n_rev=1)),                                           # one revolution
    ("effective_radius_variation", dict(n_rev=1, noise_x=8.0, noise_z=16.0)),
])
def test_variants_still_find_the_cause(tmp_path, cause, variant):
    truth, expected = HIDDEN[cause]
    assert_found(_diagnose(tmp_path, measured_rows(clean_run(truth), **variant)), cause, expected)


def test_noisy_single_revolution_without_effect_is_none(tmp_path):
    truth = Truth(runout=((1, 1.0e-3, 0.3), (2, 0.4e-3, 1.2)), axle_offset_m=5e-4, eta_offset=0.05)
    d = _diagnose(tmp_path, measured_rows(clean_run(truth), n_rev=1, noise_x=15.0, noise_z=30.0))
    assert d["cause"] == "none", d["discrepancy"]


def test_unsorted_file(tmp_path):
    truth, expected = HIDDEN["radial_stiffness_variation"]
    rows = measured_rows(clean_run(truth))
    blocks = {}
    for r in rows:
        blocks.setdefault(r[0], []).append(r)
    order = [150.0, 10.0, 90.0, 30.0, 130.0, 50.0, 110.0, 70.0]
    d = _diagnose(tmp_path, [r for v in order for r in blocks[v]])
    assert_found(d, "radial_stiffness_variation", expected)
    # rows of different speeds interleaved (time order kept within each speed): same answer
    interleaved = [r for group in zip(*(blocks[v] for v in order)) for r in group]
    d2 = _diagnose(tmp_path, interleaved)
    assert d2["cause"] == d["cause"]
    assert d2["extended"]["params"]["cfza_N_per_m"] == pytest.approx(d["extended"]["params"]["cfza_N_per_m"], rel=1e-9)


def test_file_with_its_mean_removed(tmp_path):
    truth, expected = HIDDEN["mass_unbalance"]
    rows = measured_rows(clean_run(truth))
    means = {v: (np.mean([r[2] for r in rows if r[0] == v]), np.mean([r[3] for r in rows if r[0] == v]))
             for v in {r[0] for r in rows}}
    zero_mean = [(v, a, fx - means[v][0], fz - means[v][1]) for v, a, fx, fz in rows]
    d = _diagnose(tmp_path, zero_mean)
    assert_found(d, "mass_unbalance", expected)
    assert d["mean"]["mean_removed"] and "mean removed" in d["discrepancy"]


def test_another_tyre_set(tmp_path):
    # Table C.2 radial tyre: a softer radial stiffness and re0 below rf0, typed in here from the TOML
    sheet = Sheet(Fz0=3000.0, CFkappa=80000.0, CFx=565000.0, CFz=133000.0, rf0=0.325, eta=0.6, re0=0.31147, Iw=1.1)
    truth = Truth(runout=RUNOUT, cfza=1.5e4, cfza_phase=-2.0, **FORM)
    d = _diagnose(tmp_path, measured_rows(clean_run(truth, sheet=sheet)), tyre="radial_pacejka")
    assert_found(d, "radial_stiffness_variation", {"cfza_N_per_m": 1.5e4, "cfza_phase_rad": -2.0})
