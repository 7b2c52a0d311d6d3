"""Measured force profiles and the named catalogue."""
import numpy as np
import pytest

from nu_exudyn import InputError, load_tyre
from nu_exudyn.models.catalogue import named_nonuniformity
from nu_exudyn.models.effects import runout_from_force_profile
from nu_exudyn.params.nonuniformity_data import load_force_profile
from nu_exudyn.models.nonuniformity import RunoutEvaluator


def _csv(tmp_path, rows, header="angle_deg,Fz_N"):
    p = tmp_path / "p.csv"
    p.write_text("# a comment\n" + header + "\n" + "\n".join(rows) + "\n")
    return p


def _good_rows(n=36):
    return [f"{a},{4000 + 50 * np.sin(np.radians(a)):.3f}" for a in np.arange(0, 360, 360 / n)]


@pytest.mark.parametrize("mutate, where", [
    (lambda r: r[:5] + ["40,abc"] + r[6:], "line 8"),
    (lambda r: r[:5] + ["50,nan"] + r[6:], "line 8"),
    (lambda r: r[:5] + [r[4]] + r[6:], "line 8"),          # duplicate angle
    (lambda r: r[:18], "angle_deg"),                        # covers half a revolution
    (lambda r: r[:5] + ["30,4000"] + r[6:], "line 8"),      # angle goes back
    (lambda r: r + ["365,4000"], "line"),
])
def test_bad_profiles_name_the_line(tmp_path, mutate, where):
    p = _csv(tmp_path, mutate(_good_rows()))
    with pytest.raises(InputError) as err:
        load_force_profile(p)
    assert where in str(err.value) and str(p) in str(err.value)


def test_profile_scaled_to_target_amplitude(tmp_path):
    angle, fz = load_force_profile(_csv(tmp_path, _good_rows(360)))
    tyre = load_tyre("radial_vehicle")
    prof = runout_from_force_profile(angle, fz, tyre.CFz_N_per_m, target_fz_amp_N=180.0)
    ev = RunoutEvaluator(prof)
    phi = np.linspace(0, 2 * np.pi, 3601)
    rc = np.array([ev(p)[0] for p in phi])
    assert tyre.CFz_N_per_m * np.ptp(rc) / 2 == pytest.approx(180.0, rel=2e-3)


def test_catalogue_names_and_targets():
    tyre = load_tyre("radial_vehicle")
    stiff = named_nonuniformity("stiffness", tyre)
    (cfza,) = stiff.terms("cfz")
    assert cfza.amplitude * tyre.rho0_m == pytest.approx(180.0)
    combo = named_nonuniformity("runout+stiffness", tyre, theta_rad=np.pi)
    assert combo.terms("cfz")[0].phase_rad == pytest.approx(np.pi)
    assert combo.terms("rc")[0].amplitude == pytest.approx(0.9e-3) and combo.label == "runout+stiffness"
    unb = named_nonuniformity("unbalance", tyre)
    assert unb.loads_body and unb.body_load(0.0, 10.0, 0.3)[1] == pytest.approx(-6e-3 * 10.0 ** 2)
    for name in ("peak", "harmonic"):
        series = named_nonuniformity(name, tyre).terms("rc")
        assert len(series) > 3
    with pytest.raises(InputError, match="unknown name"):
        named_nonuniformity("wobble", tyre)


def test_peak_profile_is_narrow_and_harmonic_is_first_order():
    tyre = load_tyre("radial_vehicle")
    peak = {h.order: h.amplitude for h in named_nonuniformity("peak", tyre).terms("rc")}
    harm = {h.order: h.amplitude for h in named_nonuniformity("harmonic", tyre).terms("rc")}
    assert harm[1] > 5 * max(harm.get(2, 0), harm.get(3, 0))
    assert peak.get(5, 0) > 0.5 * peak[1]      # a narrow bump spreads over many orders


def _catalogue_with(tmp_path, monkeypatch, text):
    d = tmp_path / "nonuniformity"
    d.mkdir()
    (d / "catalogue.toml").write_text(text)
    monkeypatch.setattr("nu_exudyn.params.nonuniformity_data.catalogue_dir", lambda: d)
    return d / "catalogue.toml"


@pytest.mark.parametrize("text, where", [
    ('[x]\nkind = "wobble"\n', "x.kind"),
    ('[x]\nkind = "runout"\n', "x.amplitude_mm"),
    ('[x]\nkind = "runout"\namplitude_mm = "big"\n', "x.amplitude_mm"),
    ('[x]\nkind = "runout"\namplitude_mm = 1.0\norder = 1.5\n', "x.order"),
    ('[x]\nkind = "stiffness_variation"\n', "x.target_fz_amp_N"),
    ('[x]\nkind = "unbalance"\nunbalance_gm = 1.0\nangle_deg = true\n', "x.angle_deg"),
])
def test_bad_catalogue_entries_name_file_and_key(tmp_path, monkeypatch, text, where):
    src = _catalogue_with(tmp_path, monkeypatch, text)
    with pytest.raises(InputError) as err:
        named_nonuniformity("x", load_tyre("radial_vehicle"))
    assert where in str(err.value) and str(src) in str(err.value)


def test_catalogue_stiffness_of_higher_order(tmp_path, monkeypatch):
    _catalogue_with(tmp_path, monkeypatch, '[s2]\nkind = "stiffness_variation"\ncfza_N_per_m = 5000.0\n'
                                           'theta_deg = 90.0\norder = 2\n')
    (t,) = named_nonuniformity("s2", load_tyre("radial_vehicle")).terms("cfz")
    assert (t.order, t.amplitude) == (2, 5000.0) and t.phase_rad == pytest.approx(np.pi / 2)


def test_re_variation_is_a_catalogue_kind():
    """The catalogue row, read here with tomllib, against the contact law's dre and slip."""
    import math
    import tomllib
    from nu_exudyn import ContactLaw
    from nu_exudyn.params.nonuniformity_data import catalogue_dir
    row = tomllib.loads((catalogue_dir() / "catalogue.toml").read_text())["re_variation"]
    a, ph = row["amplitude_mm"] * 1e-3, math.radians(row.get("phase_deg", 0.0))
    assert a > 0
    tyre = load_tyre("bias_ply")
    law = ContactLaw(tyre, named_nonuniformity("re_variation", tyre))
    Om = 50.0
    for phi in (0.0, 0.8, 2.5, 4.1):
        rc, drc, cfz, dre = law.inputs(phi)
        assert dre == pytest.approx(a * math.sin(phi + ph), rel=1e-12, abs=1e-15)
        assert (rc, drc, cfz) == (0.0, 0.0, tyre.CFz_N_per_m)
        # eq. 4.4-4.5 at u = 0 and the nominal deflection: du/dt = -(V - Omega (re0 + dre))
        V = Om * tyre.re0_m
        assert law(phi, Om, V, tyre.axle_height_m, 0.0)[2] == pytest.approx(Om * a * math.sin(phi + ph), abs=1e-12)
