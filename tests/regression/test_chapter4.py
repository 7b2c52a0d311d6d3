"""Chapter-4 acceptance: the nonlinear Exudyn rig against the linearised model (computed in the test)."""
import math

import numpy as np
import pytest

from nu_exudyn import ContactLaw, Nonuniformity, get_study, run_study, steady_rolling, axle_excitation
from thesis_eqs import eq426_inline, eq427_inline

KMH = 1 / 3.6


@pytest.fixture(scope="module")
def runout_table():
    return run_study(get_study("fixed-axle-runout"), quick=True, jobs=1)


def _vmin_kmh(t, Iw):
    Om = math.sqrt(t.re0_m * t.Fz0_N / ((1 - t.eta) * Iw))
    return Om * t.re0_m * 3.6


def test_runout_fx_follows_eq427_away_from_the_minimum(runout_table, bias_ply):
    rc, Iw = 2.5e-3, bias_ply.Iw_nonuniformity_kgm2
    vmin = _vmin_kmh(bias_ply, Iw)
    checked = 0
    for _, row in runout_table.iterrows():
        v = row["speed_kmh"]
        if v < 10 or abs(v - vmin) < 10:
            continue
        expected = abs(eq427_inline(bias_ply, v * KMH, Iw)) * rc
        assert row["Fx_h1_N"] == pytest.approx(expected, rel=0.05), v
        checked += 1
    assert checked >= 6


def test_runout_fz_pp_is_2_cfz_rc_at_every_speed(runout_table, bias_ply):
    expected = 2 * bias_ply.CFz_N_per_m * 2.5e-3
    assert (runout_table["status"] == "ok").all()
    np.testing.assert_allclose(runout_table["Fz_pp_N"], expected, rtol=0.01)


def test_stiffness_variation_barely_moves_fx(bias_ply):
    df = run_study(get_study("fixed-axle-stiffness"), quick=True, jobs=1)
    assert (df["Fx_pp_N"] < 0.01 * df["Fz_pp_N"]).all()
    np.testing.assert_allclose(df["Fz_pp_N"], 2 * 30082.0 * bias_ply.rho0_m, rtol=0.01)


def test_runout_fx_minimum_at_eq429_speed(bias_ply):
    Iw = bias_ply.Iw_nonuniformity_kgm2
    vmin = _vmin_kmh(bias_ply, Iw)
    law = ContactLaw(bias_ply, Nonuniformity.first_harmonic_runout(2.5e-3))
    speeds = np.arange(round(vmin) - 12, round(vmin) + 13, 2.0)
    fx = [steady_rolling(law, Iw, v * KMH)["Fx_pp_N"] for v in speeds]
    assert abs(speeds[int(np.argmin(fx))] - vmin) <= 5.0


@pytest.mark.parametrize("V", [10.0, 40.0])
def test_axle_height_frf_peak_matches_linear(bias_ply, V):
    Iw = bias_ply.Iw_axle_height_kgm2
    law = ContactLaw(bias_ply)
    freqs = np.arange(46.0, 67.0, 1.0)
    lin = np.abs([eq426_inline(bias_ply, V, 2 * math.pi * f, Iw) for f in freqs])
    nonlin = np.array([axle_excitation(law, Iw, V, 1e-4, f)["gain_N_per_m"] for f in freqs])
    f_lin = freqs[np.argmax(lin)]
    f_non = freqs[np.argmax(nonlin)]
    assert 46 < f_non < 66, "peak must lie inside the searched band"
    assert abs(f_non - f_lin) <= 2.0
    np.testing.assert_allclose(nonlin, lin, rtol=0.02)
