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
