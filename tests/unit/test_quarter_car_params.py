import pytest

from nu_exudyn import InputError
from nu_exudyn.params.quarter_car import load_quarter_car
from thesis_eqs import ROOT

GOOD = (ROOT / "vehicle" / "quarter_car.toml").read_text()


def test_loads_table_a2_masses():
    car = load_quarter_car()
    assert car.sprung_mass_kg == pytest.approx(409.5 - 45.0)
    assert car.hub_mass_kg == pytest.approx(45.0 - 29.3)


@pytest.mark.parametrize("edit, key", [
    (lambda s: s.replace("spring_N_per_m = 28500.0", "spring_N_per_m = -1.0"), "spring_N_per_m"),
    (lambda s: s.replace("unsprung_mass_kg = 45.0", "unsprung_mass_kg = 20.0"), "unsprung_mass_kg"),
    (lambda s: s.replace('damper = "front_mcpherson"', 'damper = "nope"'), "nope"),
    (lambda s: s.replace("[values]", "[values]\nextra_kg = 1.0"), "extra_kg"),
])
def test_bad_quarter_car_files(tmp_path, edit, key):
    p = tmp_path / "qc.toml"
    p.write_text(edit(GOOD))
    with pytest.raises(InputError) as err:
        load_quarter_car(p)
    assert key in str(err.value)
