"""The law's finite-difference linearisation against eqs. 4.26-4.29 written out in the test."""
import math

import numpy as np
import pytest

from nu_exudyn import ContactLaw
from nu_exudyn.models import linear
from thesis_eqs import eq426_inline, eq427_inline


@pytest.mark.parametrize("V", [10.0, 40.0])
def test_axle_height_frf_equals_eq426(bias_ply, V):
    law = ContactLaw(bias_ply)
    Iw = bias_ply.Iw_axle_height_kgm2
    lin = linear.linearise_fixed_axle(law, V, Iw)
    for f in (2.0, 30.0, 56.0, 140.0):
        w = 2 * math.pi * f
        assert abs(lin.frf(w, linear.AXLE_INPUT)[0]) == pytest.approx(abs(eq426_inline(bias_ply, V, w, Iw)), rel=1e-5)
        assert abs(linear.fx_per_z_eq426(law, V, w, Iw)) == pytest.approx(abs(eq426_inline(bias_ply, V, w, Iw)), rel=1e-8)


def test_runout_frf_equals_eq427_and_its_limits(bias_ply):
    law = ContactLaw(bias_ply)
    Iw = bias_ply.Iw_nonuniformity_kgm2
    for V in (0.5, 5.0, 20.0, 41.0):
        lin = linear.linearise_fixed_axle(law, V, Iw)
        H = lin.frf(lin.Omega0, linear.runout_input(1))[0]
        assert abs(H) == pytest.approx(abs(eq427_inline(bias_ply, V, Iw)), rel=1e-5)
    # eq. 4.28: low-speed limit -Fz0/r0
    r0 = bias_ply.rf0_m - bias_ply.rho0_m
    assert abs(eq427_inline(bias_ply, 1e-4, Iw)) == pytest.approx(bias_ply.Fz0_N / r0, rel=1e-3)
    assert linear.fx_per_rc_low_speed_eq428(law) == pytest.approx(-bias_ply.Fz0_N / r0)
    # eq. 4.29: |H| vanishes at the speed where the numerator's two terms cancel
    Vmin = linear.runout_minimum_speed_eq429(law, Iw)
    assert abs(eq427_inline(bias_ply, Vmin, Iw)) < 1e-6 * bias_ply.Fz0_N / r0
    Om = math.sqrt(bias_ply.re0_m * bias_ply.Fz0_N / ((1 - bias_ply.eta) * Iw))
    assert Vmin == pytest.approx(Om * bias_ply.re0_m)


def test_wheel_mode_frequency(bias_ply):
    law = ContactLaw(bias_ply)
    Iw = bias_ply.Iw_axle_height_kgm2
    lin = linear.linearise_fixed_axle(law, 10.0, Iw)
    sigma = bias_ply.sigma_kappa_m
    f = math.sqrt(bias_ply.re0_m * bias_ply.axle_height_m * bias_ply.CFkappa_N / (sigma * Iw)) / (2 * math.pi)
    assert lin.natural_frequency_hz == pytest.approx(f, rel=1e-6)


def test_effect_phasors_through_the_state_space(bias_ply):
    """order_phasors of a mixed non-uniformity = the sum of its parts, each written out as its input."""
    from nu_exudyn import Nonuniformity
    law = ContactLaw(bias_ply)
    Iw = bias_ply.Iw_nonuniformity_kgm2
    lin = linear.linearise_fixed_axle(law, 20.0, Iw)
    W = lin.Omega0
    rc, psi, cfza, th, me, al, dre, ph = 1e-3, 0.4, 2e4, -0.7, 0.01, 1.3, 0.2e-3, 2.0
    n = (Nonuniformity.first_harmonic_runout(rc, psi) + Nonuniformity.stiffness_variation(cfza, th)
         + Nonuniformity.mass_unbalance(me, al) + Nonuniformity.effective_radius_variation(dre, ph))
    got = linear.order_phasors(lin, n, (1, 2))
    w = np.array([0.0, rc * np.exp(1j * psi), 1j * rc * np.exp(1j * psi), cfza * np.exp(1j * th), dre * np.exp(1j * ph),
                  0.0, 0.0, 0.0])
    # unbalance m e W^2 (-sin(phi - al), -cos(phi - al)) as phasors of Im(X e^{i phi}): on the held axle
    unb = me * W ** 2 * np.exp(-1j * al) * np.array([-1.0, -1j])
    assert got[0] == pytest.approx(lin.frf(W, w) + unb, rel=1e-9)
    assert np.all(got[1] == 0)
    # low speed Fz: CFz rc + rho0 CFza, the thesis's fixed-axle rule, plus the (tiny) unbalance
    contact_only = Nonuniformity.first_harmonic_runout(rc, psi) + Nonuniformity.stiffness_variation(cfza, th)
    z = linear.order_phasors(linear.linearise_fixed_axle(law, 0.5, Iw), contact_only, (1,))[0, 1]
    expected = bias_ply.CFz_N_per_m * rc * np.exp(1j * psi) + bias_ply.rho0_m * cfza * np.exp(1j * th)
    assert z == pytest.approx(expected, rel=1e-6)


def test_linear_periodic_state_is_periodic(bias_ply):
    """The start the rigs use: x(0) of the phasor sum, checked against the ODE of the linear model."""
    from nu_exudyn import Nonuniformity
    law = ContactLaw(bias_ply, Nonuniformity())
    lin = linear.linearise_fixed_axle(law, 15.0, bias_ply.Iw_nonuniformity_kgm2)
    n = Nonuniformity.first_harmonic_runout(1e-3, 0.3) + Nonuniformity.effective_radius_variation(0.1e-3, 1.0)
    phi0, Om, u = linear.linear_periodic_state(lin, n)
    W = lin.Omega0
    X = sum(lin.state(k * W, w) for k, w in linear.nonuniformity_inputs(n, W, lin.r0_m).items())
    assert phi0 == 0.0 and Om == pytest.approx(W + X[0].imag) and u == pytest.approx(X[1].imag)
    # x(t) = Im(X e^{i W t}) solves x' = A x + B Im(w e^{i W t}) at t = 0
    w = linear.input_vector(1, {"rc": 1e-3 * np.exp(0.3j), "dre": 0.1e-3 * np.exp(1j)})
    lhs = (1j * W * X).imag
    rhs = (lin.A @ X + lin.B @ w).imag
    assert lhs == pytest.approx(rhs, rel=1e-9, abs=1e-12)
