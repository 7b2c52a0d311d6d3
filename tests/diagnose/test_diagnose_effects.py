"""Hidden effects in synthetic measurements from the independent truth model (diagnose_truth.py):
the diagnosis must name the cause, recover its parameters within 20 % and cut the held-out Fx residual
by at least half, confirmed in Exudyn. With no hidden effect the answer must be ``none``."""
import cmath
import json
import math

import pytest

from nu_exudyn.diagnose.cli import main
from diagnose_truth import Truth, clean_run, measured_rows, write_csv

# a real tyre never matches its data sheet: loaded radius 0.3 mm off, eta 0.02 off (the fits must cope)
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
PHASE_TOL_RAD = 0.2


def diagnose_file(tmp_path, rows, name="data.csv"):
    out = tmp_path / "out"
    assert main([str(write_csv(tmp_path / name, rows)), "--tyre", "bias_ply", "--out", str(out)]) == 0
    assert (out / "diagnosis.html").stat().st_size > 10_000
    return json.loads((out / "diagnosis.json").read_text())


def assert_params(found: dict, expected: dict):
    for key, value in expected.items():
        if key.endswith("_phase_rad"):
            assert abs(cmath.phase(cmath.exp(1j * (found[key] - value)))) < PHASE_TOL_RAD, (key, found[key])
        else:
            assert found[key] == pytest.approx(value, rel=0.2), key


def assert_found(d: dict, cause: str, expected: dict):
    assert d["cause"] == cause, d["discrepancy"]
    assert_params(d["extended"]["params"], {**expected, "rc_m": RUNOUT[0][1], "rc_phase_rad": RUNOUT[0][2]})
    assert d["gain"]["verified_by"] == "exudyn"
    assert d["gain"]["fx_residual_reduction"] >= 0.5
    assert d["extended"]["rms_residual_N"]["Fx"] <= 0.5 * d["baseline"]["rms_residual_N"]["Fx"]


@pytest.mark.parametrize("cause", list(HIDDEN))
def test_hidden_effect_is_named_fitted_and_gains(tmp_path, cause):
    truth, expected = HIDDEN[cause]
    d = diagnose_file(tmp_path, measured_rows(clean_run(truth)))
    assert_found(d, cause, expected)
    names = [c["name"] for c in d["candidates"]]
    assert {"radial_stiffness_variation", "mass_unbalance", "effective_radius_variation"} <= set(names)
    assert all(math.isfinite(c["criterion"]) for c in d["candidates"])
    assert cause in d["discrepancy"]


def test_two_hidden_effects_are_named_together(tmp_path):
    truth = Truth(runout=RUNOUT, cfza=2.0e4, cfza_phase=1.0, unbalance=0.008, unbalance_phase=-2.0, **FORM)
    d = diagnose_file(tmp_path, measured_rows(clean_run(truth)))
    assert_found(d, "radial_stiffness_variation+mass_unbalance",
                 {"cfza_N_per_m": 2.0e4, "cfza_phase_rad": 1.0, "unbalance_kgm": 0.008, "unbalance_phase_rad": -2.0})


def test_pure_runout_with_a_higher_harmonic_is_none(tmp_path):
    # stronger model-form error than above: the extensions soak it up on the training speeds, but none
    # of them generalises at practical size
    truth = Truth(runout=((1, 1.0e-3, 0.3), (2, 0.4e-3, 1.2)), axle_offset_m=5e-4, eta_offset=0.05)
    d = diagnose_file(tmp_path, measured_rows(clean_run(truth), noise_x=5.0, noise_z=10.0))
    assert d["cause"] == "none", d["discrepancy"]
    assert d["gain"]["fx_residual_reduction"] == 0.0
    assert_params(d["baseline"]["params"], {"rc_m": 1.0e-3, "rc_phase_rad": 0.3, "rc_h2_m": 0.4e-3,
                                            "rc_h2_phase_rad": 1.2})
    assert d["extended"]["params"] == d["baseline"]["params"]
    # the extensions did fit better on the training speeds: they were refused on the other rules
    ref = d["candidates"][0]
    assert ref["name"] == "runout_refit"
    assert any(c["criterion"] < ref["criterion"] for c in d["candidates"][1:])
    assert not any(c["admissible"] for c in d["candidates"])
