"""Rigid-ring tyre: its limits and its modes, against the single-point model and analysis."""
from dataclasses import replace
import math

import numpy as np
import pytest

from nu_exudyn import ContactLaw, Nonuniformity, load_tyre, steady_rolling
from nu_exudyn.rigs.fixed_axle import make_rig

KMH = 1 / 3.6


@pytest.fixture(scope="module")
def radial():
    return load_tyre("radial_vehicle")


def stiff_small_ring(tyre, k_factor=1e3, m_factor=0.1):
    """Sidewalls k_factor stiffer, ring mass and inertia m_factor smaller, damping ratios kept."""
    r = tyre.rigid_ring
    c_factor = math.sqrt(k_factor * m_factor)
    ring = replace(r, ring_mass_kg=r.ring_mass_kg * m_factor, ring_Iyy_kgm2=r.ring_Iyy_kgm2 * m_factor,
                   sidewall_kx_N_per_m=r.sidewall_kx_N_per_m * k_factor,
                   sidewall_kz_N_per_m=r.sidewall_kz_N_per_m * k_factor,
                   sidewall_krot_Nm_per_rad=r.sidewall_krot_Nm_per_rad * k_factor,
                   sidewall_cx_Ns_per_m=r.sidewall_cx_Ns_per_m * c_factor,
                   sidewall_cz_Ns_per_m=r.sidewall_cz_Ns_per_m * c_factor,
                   sidewall_crot_Nms_per_rad=r.sidewall_crot_Nms_per_rad * c_factor)
    return replace(tyre, rigid_ring=ring)


def _compare_stiff_ring(tyre, speeds):
    stiff = stiff_small_ring(tyre)
    law = ContactLaw(stiff, Nonuniformity.first_harmonic_runout(0.9e-3))
    Iw = tyre.Iw_nonuniformity_kgm2
    for v in speeds:
        sp = steady_rolling(law, Iw, v * KMH, tyre_model="single_point")
        rr = steady_rolling(law, Iw, v * KMH, tyre_model="rigid_ring")
        assert rr["Fz_pp_N"] == pytest.approx(sp["Fz_pp_N"], rel=0.02), v
        assert rr["Fx_pp_N"] == pytest.approx(sp["Fx_pp_N"], rel=0.02), v


def test_stiff_light_ring_is_the_single_point_tyre(radial):
    _compare_stiff_ring(radial, (10.0, 80.0, 150.0))


@pytest.mark.slow
def test_stiff_light_ring_is_the_single_point_tyre_full_range(radial):
    _compare_stiff_ring(radial, tuple(range(10, 151, 10)))


def test_ring_modes_on_fixed_rim_equal_sqrt_k_over_m(radial):
    r = radial.rigid_ring
    rig = make_rig(ContactLaw(radial), radial.Iw_nonuniformity_kgm2, 10.0, "rigid_ring")
    got = rig.body_frequencies_fixed_rim_hz()
    expected = sorted([math.sqrt(r.sidewall_kx_N_per_m / r.ring_mass_kg),
                       math.sqrt(r.sidewall_kz_N_per_m / r.ring_mass_kg),
                       math.sqrt(r.sidewall_krot_Nm_per_rad / r.ring_Iyy_kgm2)])
    np.testing.assert_allclose(got, np.array(expected) / (2 * math.pi), rtol=0.02)


@pytest.mark.parametrize("tyre_model", ["single_point", "rigid_ring"])
def test_unbalance_response_grows_with_speed_squared(radial, tyre_model):
    law = ContactLaw(radial, Nonuniformity.mass_unbalance(0.01))
    speeds = np.array([10.0, 20.0, 30.0, 40.0])
    fz = [steady_rolling(law, radial.Iw_nonuniformity_kgm2, v * KMH, tyre_model=tyre_model)["Fz_h1_N"]
          for v in speeds]
    exponent = np.polyfit(np.log(speeds), np.log(fz), 1)[0]
    assert exponent == pytest.approx(2.0, abs=0.05)


def test_ring_static_load_and_residual_stiffness(radial):
    rig = make_rig(ContactLaw(radial), radial.Iw_nonuniformity_kgm2, 20.0, "rigid_ring")
    kz = radial.rigid_ring.sidewall_kz_N_per_m
    # series of sidewall and residual contact stiffness equals the set's CFz
    assert 1 / (1 / kz + 1 / rig.law.constants.CFz0) == pytest.approx(radial.CFz_N_per_m)
    out = steady_rolling(ContactLaw(radial), radial.Iw_nonuniformity_kgm2, 20.0, tyre_model="rigid_ring")
    assert out["Fz_mean_N"] == pytest.approx(radial.Fz0_N, rel=1e-3)
    assert out["Fz_pp_N"] < 1e-3 and out["Fx_pp_N"] < 1e-3


def test_unknown_tyre_model(radial):
    from nu_exudyn import InputError
    with pytest.raises(InputError, match="unknown tyre model"):
        steady_rolling(ContactLaw(radial), 1.5, 10.0, tyre_model="flexible_ring")
