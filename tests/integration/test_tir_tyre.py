"""A Magic Formula property file as the base of the non-uniform tyre, rolled on the fixed-axle rig."""
import pytest

import nu_exudyn as nu
from thesis_eqs import ROOT

MF61 = ROOT / "tests" / "unit" / "data" / "synthetic_mf61.tir"


def test_mf61_based_tyre_rolls_with_its_nominal_load_and_stiffness():
    tyre = nu.load_tyre(MF61)
    rc = 1e-3
    law = nu.ContactLaw(tyre, nu.Nonuniformity.first_harmonic_runout(rc))
    out = nu.steady_rolling(law, tyre.Iw_nonuniformity_kgm2, 40 / 3.6)
    # the axle sits at rf0 - FNOMIN*LFZO/VERTICAL_STIFFNESS: the mean load is the file's scaled nominal load,
    # and on a fixed axle the runout's first harmonic loads the linear radial spring: CFz * rc
    assert out["Fz_mean_N"] == pytest.approx(4850 * 0.81, rel=1e-9)
    assert out["Fz_h1_N"] == pytest.approx(280835.2941 * rc, rel=1e-6)
    assert 0.0 < out["Fx_h1_N"] < out["Fz_h1_N"]
