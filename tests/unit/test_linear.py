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
