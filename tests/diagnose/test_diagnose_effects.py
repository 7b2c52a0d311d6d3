"""Hidden effects in synthetic time series from the independent ring truth model (ring_truth.py through
ts_truth.py: ring dynamics on both modes, a tyre sheet off by up to 10 %, a second runout harmonic, the
truth's nonlinearity, sensor noise). The diagnosis -- the time series reduced to order harmonics and put
through the one cause catalogue -- must name the hidden cause (chosen, or declared not separable from the
chosen one), recover its parameters within 20 % or inside the reported 95 % interval, and cut the residual
by at least half; with no hidden effect the answer is ``none``; the 95 % intervals are honest (coverage
over repeated noisy draws)."""
import cmath
import json
import math

import numpy as np
import pytest

from nu_exudyn.diagnose import diagnose
from nu_exudyn.diagnose.cli import main
from ring_truth import Ring, Tyre
import ts_truth

SHEET = (1.06, 0.93, 1.08, 1.05, 0.95)        # CFz, CFkappa, CFx, eta, Iw of the real tyre / its sheet
SPEEDS = (30.0, 70.0, 110.0, 150.0, 190.0, 230.0)
RUNOUT = ((1, 0.8e-3, 0.3), (2, 0.25e-3, 1.0))
PHASE_TOL_RAD = 0.2
# the real tyre has its ring (the sheet's, ~85 Hz vertical, ~35 Hz twist): orders 3-4 cross it in range,
# so "+rigid_ring" beside the hidden effect is the truth too
HIDDEN = {
    "radial_stiffness_variation": (Tyre(runout=RUNOUT, cfza=((1, 2.0e4, 1.0),), sheet=SHEET, ring=Ring()),
                                   {"cfza_N_per_m": 2.0e4, "cfza_phase_rad": 1.0}),
    "mass_unbalance": (Tyre(runout=RUNOUT, unbalance=0.01, unbalance_phase=2.0, sheet=SHEET, ring=Ring()),
                       {"unbalance_kgm": 0.01, "unbalance_phase_rad": 2.0}),
    # Fx causes on the single point here; the ring's twist (~35 Hz, which amplifies H1 Fx up to ~3x near
    # 230 km/h) is fitted since the rotational mode is: test_effective_radius_variation_under_the_ring_twist
    "effective_radius_variation": (Tyre(runout=RUNOUT, re_var=((1, 0.4e-3, -1.0),), sheet=SHEET),
                                   {"re_var_m": 0.4e-3, "re_var_phase_rad": -1.0}),
    # a tread force (with its moment about the axle, as the truth has it) gives on the free axle the TFV of an
    # effective-radius variation at every speed (test_diagnose_tangential.py): named "a|b" with it
    "tangential_force_variation": (Tyre(runout=RUNOUT, ft=((1, 60.0, 0.5),), sheet=SHEET),
                                   {"ft_N": 60.0, "ft_phase_rad": 0.5}),
    # a soft ring (vertical sidewall 0.45 x the sheet's, ~65 Hz loaded): orders 2-4 cross it
    "rigid_ring": (Tyre(runout=((1, 1.2e-3, 0.3), (2, 0.3e-3, 1.0), (3, 0.2e-3, -1.0)),
                        ring=Ring().softer_vertical(0.45), sheet=SHEET),
                   {"ring_vertical_hz": Ring().softer_vertical(0.45).vertical_hz(190000.0 * SHEET[0])}),
}
NONE_TYRE = Tyre(runout=RUNOUT, sheet=SHEET)


def clean(tyre, speeds=SPEEDS):
    return ts_truth.clean_revolutions(tyre, speeds)


def named(d: dict) -> set:
    """Causes the diagnosis names: chosen, or declared not separable from a chosen one."""
    # a step not separable from its rival names both: "a|b"
    return {c for part in d["cause"].split("+") for c in part.split("|")} | {r["rival"].split(" ")[0] for r in d["rivals"]}


def within(d: dict, key: str, truth: float, rel=0.2, fitted=None) -> bool:
    fitted = fitted or d["extended"]
    value, (lo, hi) = fitted["params"][key], fitted["ci95"][key]
    if key.endswith("_phase_rad"):
        return abs(cmath.phase(cmath.exp(1j * (value - truth)))) < PHASE_TOL_RAD or \
            (isinstance(lo, float) and lo <= truth <= hi)
    return abs(value - truth) <= rel * abs(truth) or (isinstance(lo, float) and lo <= truth <= hi)


def assert_found(d: dict, cause: str, expected: dict):
    assert cause in named(d), d["discrepancy"]
    steps = [part.split("|") for part in d["cause"].split("+")]
    if any(alts[0] == cause for alts in steps):          # the chosen fit is the cause's
        for key, value in expected.items():
            assert within(d, key, value), (key, d["extended"]["params"][key], d["extended"]["ci95"][key])
    elif any(cause in alts for alts in steps):
        # named as the alternative the data cannot tell from the chosen step ("a|b"): the rival's own fit
        # carries its parameters, and they must be the truth's
        rival = next(r for r in d["rivals"] if r["rival"].split(" ")[0] == cause and "rival_params" in r)
        fitted = {"params": rival["rival_params"], "ci95": rival["rival_ci95"]}
        for key, value in expected.items():
            assert within(d, key, value, fitted=fitted), (key, fitted["params"][key], fitted["ci95"][key])
    assert d["gain"]["residual_reduction"] >= 0.5, d["discrepancy"]
    assert d["extended"]["rms_residual_N"] <= 0.5 * d["baseline"]["rms_residual_N"]


@pytest.mark.parametrize("cause", [c for c in HIDDEN if c != "radial_stiffness_variation"])
def test_hidden_effect_is_named_fitted_and_gains(tmp_path, cause):
    tyre, expected = HIDDEN[cause]
    d = diagnose(ts_truth.write(tmp_path / "ts.csv", clean(tyre), seed=1), "bias_ply", exudyn=False).summary
    assert d["format"] == "time_series" and d["phases"] and d["orders"] == [1, 2, 3, 4]
    assert_found(d, cause, expected)
    if d["extended"]["body"] == "rigid_ring":
        # the car twin has single-point tyres: the car's prediction says so
        car = d["prediction"]["car"]
        assert car["status"] == "ok" and "single point" in car["body_note"]
        assert "full car's prediction at customer speed takes the single-point tyre" in d["discrepancy"]


def test_effective_radius_variation_under_the_ring_twist(tmp_path):
    """The ring's twist (rotational mode, fitted in 25-60 Hz) near H1: without it the effective-radius
    variation came out ~25 % too large."""
    tyre = Tyre(runout=RUNOUT, re_var=((1, 0.4e-3, -1.0),), sheet=SHEET, ring=Ring())
    d = diagnose(ts_truth.write(tmp_path / "ts.csv", clean(tyre), seed=1), "bias_ply", exudyn=False).summary
    assert_found(d, "effective_radius_variation", {"re_var_m": 0.4e-3, "re_var_phase_rad": -1.0})


def test_cli_names_the_stiffness_variation_and_confirms_the_gain_in_exudyn(tmp_path):
    tyre, expected = HIDDEN["radial_stiffness_variation"]
    out = tmp_path / "out"
    assert main([str(ts_truth.write(tmp_path / "ts.csv", clean(tyre), seed=2)), "--tyre", "bias_ply",
                 "--out", str(out)]) == 0
    d = json.loads((out / "diagnosis.json").read_text())
    assert_found(d, "radial_stiffness_variation", expected)
    assert d["cause"].split("+")[0] == "radial_stiffness_variation"
    # the rings of the truth and of the extended model differ: the rig (single point) checks Fx only when
    # the extended model stays on the single point
    ex = d["gain"]["exudyn"]
    if ex["status"] == "ok":
        assert ex["fx_residual_reduction"] >= 0.5 and ex["converged"]
    assert d["mean"]["Fz_over_Fz0"][0] == pytest.approx(1.0, abs=0.02)
    html = (out / "diagnosis.html").read_text()
    assert len(html) > 10_000 and "Mean forces per speed" in html
    assert d["prediction"]["car"]["status"] == "ok"


def test_no_hidden_effect_is_none(tmp_path):
    d = diagnose(ts_truth.write(tmp_path / "ts.csv", clean(NONE_TYRE), seed=3), "bias_ply", exudyn=False).summary
    assert d["cause"] == "none", d["discrepancy"]
    assert d["gain"]["residual_reduction"] == 0.0
    p = d["baseline"]["params"]
    assert p["rc_m"] == pytest.approx(0.8e-3, rel=0.2) and p["rc_h2_m"] == pytest.approx(0.25e-3, rel=0.2)


def test_confidence_intervals_are_honest(tmp_path):
    """Coverage over 40 noisy time series of one clean run (sheet exact, no ring, so that the model is right
    up to the truth's nonlinearity): the 95 % interval of CFza and of the runout holds the truth in
    85-100 % of the draws."""
    from nu_exudyn.diagnose.causes import fit, plant
    from nu_exudyn.diagnose.data import harmonics_of
    from nu_exudyn.diagnose.diagnosis import observations
    from nu_exudyn.diagnose.formats import read_data
    from nu_exudyn.models.contact import ContactLaw
    from nu_exudyn.params.tyre import load_tyre
    tyre = Tyre(runout=((1, 0.8e-3, 0.3),), cfza=((1, 2.0e4, 1.0),))
    c = clean(tyre, (40.0, 100.0, 160.0))
    params = load_tyre("bias_ply")
    hits = {"cfza_N_per_m": 0, "rc_m": 0}
    pl = None
    n = 40
    for k in range(n):
        path = ts_truth.write(tmp_path / "c.csv", c, n_rev=1, noise_x=30.0, noise_z=30.0, seed=100 + k)
        obs = observations(harmonics_of(read_data(path, params)))
        pl = pl or plant(ContactLaw(params), params.Iw_nonuniformity_kgm2, obs.speeds_kmh, obs.orders)
        f = fit(obs, pl, [("runout", n_) for n_ in obs.orders] + [("radial_stiffness_variation", 1)])
        ci = f.intervals()
        for key, truth in (("cfza_N_per_m", 2.0e4), ("rc_m", 0.8e-3)):
            hits[key] += ci[key][0] <= truth <= ci[key][1]
    for key, h in hits.items():
        assert 0.85 <= h / n <= 1.0, (key, h)


def test_lateral_and_mean_are_reported_not_fitted(tmp_path):
    tyre, _ = HIDDEN["mass_unbalance"]
    rows = ts_truth.rows(clean(tyre, SPEEDS[:3]), seed=4)
    path = tmp_path / "fy.csv"
    from diagnose_truth import write_csv
    write_csv(path, [r + (12.0 * math.sin(math.radians(r[1])),) for r in rows],
              header=("speed_kmh", "angle_deg", "Fx_N", "Fz_N", "Fy_N"))
    d = diagnose(path, "bias_ply", exudyn=False).summary
    fy = [r for r in d["not_explained"]["Fy (LFV)"] if r["order"] == 1]
    assert len(fy) == 3 and all(r["amplitude_N"] == pytest.approx(12.0, rel=0.05) for r in fy)
    assert "Fy (LFV)" in d["discrepancy"] and "not explained" in d["discrepancy"]
    assert len(d["mean"]["Fz_N"]) == 3 and np.allclose(d["mean"]["Fz_over_Fz0"], 1.0, atol=0.02)
