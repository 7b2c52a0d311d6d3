"""The diagnosis's parts against independent references: conventions, the unbalance phasor, a fitted
model's non-uniformity on the nonlinear law, the Exudyn confirmation's absolute phases, the outputs."""
import cmath
import json
import subprocess
import sys

import numpy as np
import pytest

from nu_exudyn import ContactLaw, Nonuniformity
from nu_exudyn.analysis.periodic import harmonics
from nu_exudyn.diagnose import report
from nu_exudyn.diagnose.causes import RUNOUT, Fit, plant
from nu_exudyn.diagnose.confirm import product_corrected_nonuniformity as fit_nonuniformity, rig_phasors
from nu_exudyn.diagnose.data import Measurement, SpeedRecord, harmonics_of
from thesis_eqs import eq427_inline


def _record(phi, fx, fz, v=10.0):
    return SpeedRecord(v, phi, fx, fz, 1)


def test_harmonic_convention_matches_analysis_periodic():
    phi = np.arange(360) * 2 * np.pi / 360
    x = 5.0 + 3.0 * np.sin(phi + 0.4) + 1.5 * np.sin(2 * phi - 2.0) + 0.2 * np.cos(4 * phi)
    h = harmonics_of(Measurement("m", (_record(phi, x, x),)))
    ref = harmonics(x[None, :], (1, 2, 3, 4))
    for j, n in enumerate((1, 2, 3, 4)):
        amp, ph = ref[n]
        assert abs(h.Fx[0, j]) == pytest.approx(amp, abs=1e-9)
        if amp > 1e-6:
            assert cmath.phase(h.Fx[0, j] / cmath.exp(1j * ph)) == pytest.approx(0.0, abs=1e-9)
    assert h.mean_Fx_N[0] == pytest.approx(5.0)


def _fit(terms, p):
    return Fit(tuple(terms), "single_point", np.array(p, complex), None, np.zeros((0, 0)), (), 0.0, 0, 0)


def test_unbalance_phasor_agrees_with_the_models_centrifugal_force(bias_ply):
    me, alpha, v = 0.012, 2.4, 90.0
    pl = plant(ContactLaw(bias_ply), bias_ply.Iw_nonuniformity_kgm2, [v], (1,))
    p = me * cmath.exp(-1j * alpha)          # the fit basis of the unbalance: p = m e e^{-i alpha}
    f = _fit([("mass_unbalance", 1)], [p])
    assert f.params()["unbalance_kgm"] == pytest.approx(me)
    assert f.params()["unbalance_phase_rad"] == pytest.approx(alpha)
    Om = v / 3.6 / bias_ply.re0_m
    phi = np.arange(720) * 2 * np.pi / 720
    fx, fz, _ = Nonuniformity.mass_unbalance(me, alpha).body_load(phi, Om, bias_ply.axle_height_m)
    ph = pl.unit[("mass_unbalance", 1)][0] * p
    for c, force in enumerate((fx, fz)):
        amp, ph_ = harmonics(force[None, :], (1,))[1]
        assert ph[c] == pytest.approx(amp * cmath.exp(1j * ph_), rel=1e-9)


def test_fitted_model_on_the_nonlinear_law(bias_ply):
    # low-speed Fz of the law with the fit's Nonuniformity = linear Fz phasor (CFz rc + rho0 CFza);
    # the product CFza rc falls on orders 0 and 2 only, so order 1 is exact
    rc, cfza = 0.5e-3 * cmath.exp(0.7j), 3e3 * cmath.exp(2.0j)
    f = _fit([(RUNOUT, 1), ("radial_stiffness_variation", 1)], [rc, cfza])
    law = ContactLaw(bias_ply, fit_nonuniformity(f))
    phi = np.arange(720) * 2 * np.pi / 720
    fz = law.evaluate(phi, 10.0, 3.0, bias_ply.axle_height_m, 0.0)["Fz_N"]
    h = harmonics(fz[None, :], (1, 2))
    X1 = bias_ply.CFz_N_per_m * rc + bias_ply.rho0_m * cfza
    assert h[1][0] * cmath.exp(1j * h[1][1]) == pytest.approx(X1, rel=1e-9)


def test_product_of_stiffness_variation_and_runout_is_not_counted_twice(bias_ply):
    # the linear fit books CFza rc / 2 of order 2 as runout H2; the law adds the product itself: the rig's
    # non-uniformity must give the fitted order-2 Fz (CFz rc2) on the nonlinear law, not CFz rc2 + CFza rc / 2
    rc1, rc2, cfza = 1.2e-3 * cmath.exp(0.3j), 30.0 / bias_ply.CFz_N_per_m * cmath.exp(1.0j), 2e4 * cmath.exp(1.0j)
    f = _fit([(RUNOUT, 1), (RUNOUT, 2), ("radial_stiffness_variation", 1)], [rc1, rc2, cfza])
    phi = np.arange(720) * 2 * np.pi / 720

    def fz2(nu):
        fz = ContactLaw(bias_ply, nu).evaluate(phi, 8.5, 2.8, bias_ply.axle_height_m, 0.0)["Fz_N"]
        amp, ph = harmonics(fz[None, :], (2,))[2]
        return amp * cmath.exp(1j * ph)
    target = bias_ply.CFz_N_per_m * rc2
    assert abs(fz2(fit_nonuniformity(f)) - target) == pytest.approx(2e4 * 1.2e-3 / 2, rel=0.05)
    assert abs(fz2(fit_nonuniformity(f, bias_ply.CFz_N_per_m)) - target) < 0.05       # N


def test_exudyn_confirmation_is_on_the_absolute_angle(bias_ply):
    rc, psi, v = 0.5e-3, 0.7, 60.0
    law = ContactLaw(bias_ply, Nonuniformity.first_harmonic_runout(rc, psi))
    out = rig_phasors(law, bias_ply.Iw_nonuniformity_kgm2, v, (1, 2))
    assert out["converged"] and out["periodicity_error"] < 1e-3
    assert out["Fz"][0] == pytest.approx(bias_ply.CFz_N_per_m * rc * cmath.exp(1j * psi), rel=1e-3)
    fx = eq427_inline(bias_ply, v / 3.6, bias_ply.Iw_nonuniformity_kgm2) * rc * cmath.exp(1j * psi)
    assert out["Fx"][0] == pytest.approx(fx, rel=0.03)


def test_core_imports_neither_matplotlib_nor_jinja2():
    code = ("import sys, nu_exudyn.diagnose, nu_exudyn.diagnose.cli; "
            "print(sorted(m for m in ('matplotlib', 'jinja2') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def _fake_diagnosis(tmp_path, name):
    from nu_exudyn.diagnose import diagnose
    from diagnose_truth import Truth, clean_run, measured_rows, write_csv
    rows = measured_rows(clean_run(Truth(runout=((1, 1e-3, 0.0),)), speeds_kmh=(10.0, 60.0, 120.0)))
    return diagnose(write_csv(tmp_path / name, rows), "bias_ply", exudyn=False)


def test_outputs_are_escaped_and_nothing_is_written_when_rendering_fails(tmp_path, monkeypatch):
    d = _fake_diagnosis(tmp_path, "a<b>.csv")
    paths = report.write_outputs(d, tmp_path / "out")
    html = paths["diagnosis.html"].read_text()
    assert "a&lt;b&gt;.csv" in html and "a<b>.csv" not in html
    assert json.loads(paths["diagnosis.json"].read_text())["cause"] == "none"

    def boom(*_):
        raise RuntimeError("render failed")
    monkeypatch.setattr(report, "render_orders_html", boom)
    with pytest.raises(RuntimeError):
        report.write_outputs(d, tmp_path / "out2")
    assert not (tmp_path / "out2").exists()
