import pytest

from nu_exudyn import InputError
from nu_exudyn.params.damper import load_damper


def test_stand_in_curves_load_and_are_asymmetric():
    for name in ("front_mcpherson", "rear_multilink"):
        d = load_damper(name)
        assert d.force(0.1) > -d.force(-0.1) > 0      # rebound stiffer than bump
        assert d.force(0.0) == 0.0
        assert d.linear_damping_Ns_per_m() > 0


def test_interpolation_between_rows():
    d = load_damper("front_mcpherson")
    assert d.force(0.075) == pytest.approx(0.5 * (d.force(0.05) + d.force(0.1)))


@pytest.mark.parametrize("body, field", [
    ("velocity_mps,force_N\n0,0\n0.1,x\n0.2,5\n", "line 3"),
    ("velocity_mps,force_N\n-0.1,-5\n0,0\n0.1,-5\n", "force_N"),
    ("speed,force\n0,0\n", "header"),
    ("velocity_mps,force_N\n0.1,5\n0,0\n0.2,6\n", "velocity_mps"),
])
def test_bad_curves(tmp_path, body, field):
    p = tmp_path / "d.csv"
    p.write_text(body)
    with pytest.raises(InputError) as err:
        load_damper(p)
    assert field in str(err.value) and str(p) in str(err.value)
