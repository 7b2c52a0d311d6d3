"""HSU tables made by the independent ring truth model (ring_truth.py: ring dynamics, a tyre sheet off by
up to 10 %, higher runout harmonics, noise): the hidden cause named, its parameters within 20 % or
inside the reported 95 % interval, the residual at least halved; no hidden effect gives ``none``;
amplitude-only tables at 2, 3 and 7 speeds; a ring resonance told apart from a speed-squared effect
where the data allows and declared not separable where it does not."""
import cmath
import json
import math

import numpy as np
import pytest

from nu_exudyn.diagnose.cli import main
from nu_exudyn.diagnose.formats import read_data
from nu_exudyn.diagnose.hsu_diagnosis import diagnose_hsu
from ring_truth import Ring, Tyre, clean_phasors, hsu_rows, write

SEVEN = (120.0, 140.0, 160.0, 180.0, 200.0, 220.0, 240.0)
THREE = (120.0, 180.0, 240.0)
SHEET = (1.06, 0.93, 1.08, 1.05, 0.95)        # CFz, CFkappa, CFx, eta, Iw of the real tyre / sheet
# a soft ring (loaded vertical mode ~65 Hz: vertical sidewall 0.45 x the sheet's, twist as on the sheet):
# H3 crosses it inside the range
RING_TYRE = Tyre(runout=((1, 1.2e-3, 0.3), (2, 0.3e-3, 1.0), (3, 0.2e-3, -1.0)), ring=Ring().softer_vertical(0.45), sheet=SHEET)
STIFF_TYRE = Tyre(runout=((1, 0.8e-3, 0.3), (2, 0.2e-3, 2.0)), cfza=((1, 2.0e4, 1.0),), sheet=SHEET)
NONE_TYRE = Tyre(runout=((1, 0.8e-3, 0.3), (2, 0.3e-3, 1.0)), sheet=SHEET)


def _diagnose(tmp_path, clean, name="hsu.csv", **kw):
    header, rows = hsu_rows(clean, **kw)
    table = read_data(write(tmp_path / name, header, rows), "bias_ply")
    return diagnose_hsu(table, "bias_ply", confirm=False)[0]


def _subset(clean, speeds, orders=None):
    return {v: {ch: {n: x for n, x in h.items() if orders is None or n in orders} for ch, h in clean[v].items()}
            for v in speeds}


def _within(d, key, truth, rel=0.2):
    value, (lo, hi) = d["extended"]["params"][key], d["extended"]["ci95"][key]
    return abs(value - truth) <= rel * abs(truth) or lo <= truth <= hi


@pytest.fixture(scope="module")
def ring_clean():
    return clean_phasors(RING_TYRE, SEVEN)


def test_ring_resonance_found_from_amplitudes_at_seven_speeds(tmp_path, ring_clean):
    d = _diagnose(tmp_path, ring_clean, phases=False, noise_N=1.0)
    assert "rigid_ring" in d["cause"].split("+"), d["discrepancy"]
    assert _within(d, "ring_vertical_hz", RING_TYRE.ring.vertical_hz(190000.0 * SHEET[0]))
    assert d["gain"]["residual_reduction"] >= 0.5
    assert not any("mass_unbalance" in r["rival"] for r in d["rivals"] if r["chosen"] == "rigid_ring")


def test_three_speeds_amplitudes_only(tmp_path, ring_clean):
    d = _diagnose(tmp_path, _subset(ring_clean, THREE), phases=False, noise_N=1.0)
    # three speeds still carry H3 through the resonance at 240 km/h: the ring is named or declared a rival
    named = "rigid_ring" in d["cause"].split("+") or any("rigid_ring" in (r["chosen"], r["rival"]) for r in d["rivals"])
    assert named, d["discrepancy"]


def test_two_speeds_first_harmonic_claims_nothing_it_cannot_tell(tmp_path, ring_clean):
    d = _diagnose(tmp_path, _subset(ring_clean, (120.0, 240.0), orders=(1,)), phases=False, noise_N=1.0)
    assert any("two speeds" in n for n in d["identifiability"])
    # TFV tells an unbalance (its Fx is as large as its Fz) from the ring (Fz only) even at two speeds;
    # a named cause must be the true one, unless declared not separable
    assert d["cause"] == "none" or d["verdict"] == "not separable" or d["cause"] == "rigid_ring", d["discrepancy"]


def test_speed_squared_and_resonance_declared_not_separable_on_few_first_harmonics(tmp_path, ring_clean):
    # RFV H1 amplitudes at three speeds: a resonance's 1/(1 - r^2) and an unbalance's Omega^2 look alike
    d = _diagnose(tmp_path, _subset(ring_clean, THREE, orders=(1,)), phases=False, noise_N=1.0, families=("RFV",))
    assert d["verdict"] == "not separable", d["discrepancy"]
    pairs = [{r["chosen"], r["rival"]} for r in d["rivals"]]
    assert {"rigid_ring", "mass_unbalance H1"} in pairs
    sep = next(r["separate_by"] for r in d["rivals"] if {r["chosen"], r["rival"]} == {"rigid_ring", "mass_unbalance H1"})
    assert "H2-H4" in sep and "more speeds" in sep


@pytest.mark.parametrize("speeds", [THREE])
def test_hidden_stiffness_variation_with_phases(tmp_path, speeds):
    d = _diagnose(tmp_path, clean_phasors(STIFF_TYRE, speeds), noise_N=1.0)
    assert d["cause"] == "radial_stiffness_variation", d["discrepancy"]
    assert _within(d, "cfza_N_per_m", 2.0e4)
    assert abs(cmath.phase(cmath.exp(1j * (d["extended"]["params"]["cfza_phase_rad"] - 1.0)))) < 0.2
    assert d["gain"]["residual_reduction"] >= 0.5
    lo, hi = d["extended"]["ci95"]["cfza_N_per_m"]
    assert 0 < lo < hi


def test_no_hidden_effect_is_none(tmp_path):
    clean = clean_phasors(NONE_TYRE, THREE)
    for phases in (True, False):
        d = _diagnose(tmp_path, clean, phases=phases, noise_N=1.0)
        assert d["cause"] == "none", (phases, d["discrepancy"])


def test_confidence_intervals_are_honest(tmp_path):
    """Coverage over 50 noisy draws of one clean table (sheet exact, so that the model is right up to the
    truth's nonlinearity): the 95 % interval of CFza and of the runout holds the truth 85-100 % of the
    time, and the propagated prediction sd matches the scatter of the predictions."""
    from nu_exudyn.diagnose.hsu_diagnosis import observations
    from nu_exudyn.diagnose.causes import plant, fit
    from nu_exudyn.diagnose.predict import predict_fixed_axle
    from nu_exudyn.models.contact import ContactLaw
    from nu_exudyn.params.tyre import load_tyre
    tyre = Tyre(runout=((1, 0.8e-3, 0.3),), cfza=((1, 2.0e4, 1.0),))
    clean = clean_phasors(tyre, THREE, orders=(1,))
    params = load_tyre("bias_ply")
    law = ContactLaw(params)
    hits = {"cfza_N_per_m": 0, "rc_m": 0}
    preds, sds = [], []
    pl = None
    for k in range(50):
        header, rows = hsu_rows(clean, noise_N=3.0, seed=100 + k)
        obs = observations(read_data(write(tmp_path / "c.csv", header, rows), params))
        pl = pl or plant(law, params.Iw_nonuniformity_kgm2, obs.speeds_kmh, obs.orders)
        f = fit(obs, pl, [("runout", 1), ("radial_stiffness_variation", 1)])
        ci = f.intervals()
        for key, truth in (("cfza_N_per_m", 2.0e4), ("rc_m", 0.8e-3)):
            hits[key] += ci[key][0] <= truth <= ci[key][1]
        p = predict_fixed_axle(f, law, params.Iw_nonuniformity_kgm2, (1,), speeds_kmh=(100.0,))
        preds.append(p["Fx"]["amplitude_N"][0][0])
        sds.append(p["Fx"]["sd_N"][0][0])
    for key, n in hits.items():
        assert 0.85 <= n / 50 <= 1.0, (key, n)
    assert np.median(sds) == pytest.approx(np.std(preds, ddof=1), rel=0.35)


def test_cli_reports_lateral_columns_as_not_explained(tmp_path):
    clean = _subset(clean_phasors(STIFF_TYRE, THREE), THREE)
    header, rows = hsu_rows(clean, noise_N=1.0, lfv=15.0)
    path = write(tmp_path / "lfv.csv", header, rows)
    assert main([str(path), "--tyre", "bias_ply", "--out", str(tmp_path / "out")]) == 0
    d = json.loads((tmp_path / "out" / "diagnosis.json").read_text())
    assert d["format"] == "hsu_table" and len(d["not_explained"]["LFV"]) == 3
    assert "LFV" in d["discrepancy"] and "not explained" in d["discrepancy"]
    pred = d["prediction"]
    assert pred["speeds_kmh"] == [80.0, 90.0, 100.0, 110.0, 120.0]
    assert all(lo <= a <= hi for lo, a, hi in zip(pred["Fz"]["low_N"][0], pred["Fz"]["amplitude_N"][0],
                                                  pred["Fz"]["high_N"][0]))
    assert pred["car"]["status"] == "ok"
    assert (tmp_path / "out" / "diagnosis.html").stat().st_size > 10_000
    assert all(math.isfinite(c) for c in pred["Fx"]["amplitude_N"][0])
