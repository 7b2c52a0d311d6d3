"""Tyre parameter files: the shipped sets load, bad files give one-line errors naming file and key."""
import pytest

from nu_exudyn import InputError, load_tyre, tyre_names
from thesis_eqs import ROOT

GOOD = (ROOT / "vehicle" / "tyres" / "bias_ply.toml").read_text()


def test_shipped_sets_load_and_cite_their_table():
    assert set(tyre_names()) >= {"bias_ply", "radial_pacejka", "radial_vehicle"}
    for name, table in [("bias_ply", "C.1"), ("radial_pacejka", "C.2"), ("radial_vehicle", "C.3")]:
        t = load_tyre(name)
        assert table in (ROOT / "vehicle" / "tyres" / f"{name}.toml").read_text()
        assert t.CFz_N_per_m > 0 and t.Fz0_N > 0


def test_derived_quantities_follow_table_c1(bias_ply):
    assert bias_ply.sigma_kappa_m == pytest.approx(45000 / 1e6)
    assert bias_ply.rho0_m == pytest.approx(3000 / 190000)
    assert bias_ply.axle_height_m == pytest.approx(0.325 - 3000 / 190000)


def _write(tmp_path, text):
    p = tmp_path / "t.toml"
    p.write_text(text)
    return p


@pytest.mark.parametrize("edit, key", [
    (lambda s: s.replace("[values]", "[values]\nbogus_key = 1.0"), "bogus_key"),
    (lambda s: s.replace("CFx_N_per_m = 1.0e6", ""), "CFx_N_per_m"),
    (lambda s: s.replace("CFz_N_per_m = 190000.0", 'CFz_N_per_m = "stiff"'), "CFz_N_per_m"),
    (lambda s: s.replace("CFz_N_per_m = 190000.0", "CFz_N_per_m = -5.0"), "CFz_N_per_m"),
    (lambda s: s.replace("CFkappa_N = 45000.0", "CFkappa_N = 0"), "CFkappa_N"),
    (lambda s: s.replace("CFkappa_N = 45000.0", "CFkappa_N = nan"), "CFkappa_N"),
])
def test_bad_files_name_file_and_key(tmp_path, edit, key):
    path = _write(tmp_path, edit(GOOD))
    with pytest.raises(InputError) as err:
        load_tyre(path)
    msg = str(err.value)
    assert "\n" not in msg and str(path) in msg and key in msg


def test_malformed_toml_names_the_file(tmp_path):
    path = _write(tmp_path, "[values\nFz0_N = ")
    with pytest.raises(InputError, match="malformed"):
        load_tyre(path)


def test_unknown_tyre_name():
    with pytest.raises(InputError, match="unknown tyre set"):
        load_tyre("no_such_tyre")


# --- a Magic Formula property file as the base of the non-uniform tyre --------------------------------
MF61 = ROOT / "tests" / "unit" / "data" / "synthetic_mf61.tir"
SEDAN_TIR = ROOT / "vehicle" / "tyres" / "Sedan_Pac02Tire.tir"


def _tir_numbers(path):
    from nu_exudyn.params.tir import load_tir
    return dict(load_tir(path).numbers)


def test_a_tir_maps_onto_the_thesis_parameters():
    import math
    from nu_exudyn.models.magic_formula import MagicFormulaTyre
    t = load_tyre(MF61)
    p = _tir_numbers(MF61)
    fz0 = p["FNOMIN"] * p["LFZO"]
    dpi = (p["INFLPRES"] - p["NOMPRES"]) / p["NOMPRES"]
    assert t.Fz0_N == pytest.approx(fz0) and t.rf0_m == p["UNLOADED_RADIUS"]
    assert t.CFz_N_per_m == p["VERTICAL_STIFFNESS"]
    assert t.r0_m == pytest.approx(p["UNLOADED_RADIUS"] - fz0 / p["VERTICAL_STIFFNESS"])
    # slip stiffness at Fz0 (dfz = 0), written out; the carcass stiffness is the file's at Fz0
    assert t.CFkappa_N == pytest.approx(fz0 * p["PKX1"] * (1 + p["PPX1"] * dpi + p["PPX2"] * dpi ** 2))
    assert t.CFx_N_per_m == pytest.approx(p["LONGITUDINAL_STIFFNESS"] * (1 + p["PCFX3"] * dpi))
    assert t.sigma_kappa_m == pytest.approx(MagicFormulaTyre.from_file(MF61).relaxation_lengths(fz0)[0])
    # MF effective rolling radius re = R0 - rho_Fz0 (D atan(B rho_d) + F rho_d), value and slope at rho_d = 1
    rho = fz0 / p["VERTICAL_STIFFNESS"]
    B, D, F = p["BREFF"], p["DREFF"], p["FREFF"]

    def re(rho_d):
        return p["UNLOADED_RADIUS"] - rho * (D * math.atan(B * rho_d) + F * rho_d)
    assert t.re0_m == pytest.approx(re(1.0))
    assert t.eta == pytest.approx(-(re(1.0 + 1e-6) - re(1.0 - 1e-6)) / (2e-6 * rho), rel=1e-6)
    assert t.Iw_nonuniformity_kgm2 == t.Iw_axle_height_kgm2 == p["IYY"]
    assert t.Ar == p["QSY1"] and t.Fr0_N == pytest.approx(p["QSY1"] * fz0)
    assert t.rc_m == 0.0 and t.CFza_N_per_m == 0.0


def test_a_toml_based_on_a_tir_adds_the_wheel_and_may_override(tmp_path):
    from nu_exudyn.params.tyre import tyre_files
    text = (f'description = "d"\nbase_tir = "{SEDAN_TIR}"\n[values]\n'
            "Iw_nonuniformity_kgm2 = 1.1\nIw_axle_height_kgm2 = 0.8\nrc_m = 2.5e-3\nCFz_N_per_m = 250000.0\n")
    path = _write(tmp_path, text)
    t = load_tyre(path)
    p = _tir_numbers(SEDAN_TIR)
    assert t.CFz_N_per_m == 250000.0 and t.rc_m == 2.5e-3 and t.Iw_axle_height_kgm2 == 0.8
    assert t.rf0_m == p["UNLOADED_RADIUS"] and t.Fz0_N == pytest.approx(p["FNOMIN"] * p["LFZO"])
    # PAC2002: sigma_kappa at Fz0 = PTX1 R0 LFZO (PTX2, PTX3 multiply dfz = 0), so CFx = Kx / that
    assert t.sigma_kappa_m == pytest.approx(p["PTX1"] * p["UNLOADED_RADIUS"] * p["LFZO"])
    assert tyre_files(path) == (path, path.parent / str(SEDAN_TIR))
    edited = load_tyre(_write(tmp_path, text.replace("rc_m = 2.5e-3", "rc_m = 1.0e-3")))
    assert edited.content_hash != t.content_hash


@pytest.mark.parametrize("text, key", [
    ('base_tir = "{tir}"\n[values]\nrc_m = 1e-3\n', "Iw_axle_height_kgm2"),
    ('base_tir = 3\n[values]\n', "base_tir"),
    ('base_tir = "no_such.tir"\n[values]\n', "no_such.tir"),
])
def test_bad_tir_based_sets(tmp_path, text, key):
    path = _write(tmp_path, text.format(tir=SEDAN_TIR))
    with pytest.raises(InputError) as err:
        load_tyre(path)
    assert key in str(err.value) and "\n" not in str(err.value)


def test_a_tir_without_wheel_inertia_cannot_be_a_tyre_set_alone():
    with pytest.raises(InputError, match="IYY.*base_tir"):
        load_tyre(SEDAN_TIR)


def test_a_tir_with_a_slipped_vertical_stiffness_is_refused(tmp_path):
    text = MF61.read_text().replace("VERTICAL_STIFFNESS       = 280835.2941", "VERTICAL_STIFFNESS       = 280.8352941")
    path = tmp_path / "slipped.tir"
    path.write_text(text)
    with pytest.raises(InputError) as err:
        load_tyre(path)
    assert str(path) in str(err.value) and "CFz_N_per_m" in str(err.value) and "kN/m" in str(err.value)
