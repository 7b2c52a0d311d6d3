"""The contact law against the thesis equations written out by hand (no Exudyn)."""
import math
import pickle

import numpy as np
import pytest

from nu_exudyn import ContactLaw, Nonuniformity, RunoutProfile, Harmonic, load_tyre
from nu_exudyn.models.effects import RadialRunout
from nu_exudyn.models.effects.stiffness import StiffnessVariation
from nu_exudyn.models.effects.unbalance import MassUnbalance


def test_nominal_free_rolling_is_an_equilibrium(bias_ply):
    law = ContactLaw(bias_ply)
    V = 20.0
    Fx, Fz, dudt, My = law(0.3, V / bias_ply.re0_m, V, bias_ply.axle_height_m, 0.0)
    assert Fz == pytest.approx(bias_ply.Fz0_N)
    assert Fx == 0.0 and abs(dudt) < 1e-12 and abs(My) < 1e-9


def test_runout_forces_follow_eqs_41_to_411(bias_ply):
    rc = 2.5e-3
    law = ContactLaw(bias_ply, Nonuniformity.first_harmonic_runout(rc))
    phi, Om, V, r, u = 0.7, 60.0, 19.0, bias_ply.axle_height_m, 3e-5
    Fx, Fz, dudt, My = law(phi, Om, V, r, u)
    rho = bias_ply.rf0_m + rc * math.sin(phi) - r
    re = bias_ply.re0_m + rc * math.sin(phi) - bias_ply.eta * (rho - bias_ply.rho0_m)
    sigma = bias_ply.CFkappa_N / bias_ply.CFx_N_per_m
    assert Fz == pytest.approx(bias_ply.CFz_N_per_m * rho)
    assert dudt == pytest.approx(-(V - Om * re) - V / sigma * u)
    assert Fx == pytest.approx(bias_ply.CFkappa_N * u / sigma)
    assert My == pytest.approx(-r * Fx - Fz * rc * math.cos(phi))


def test_stiffness_variation_eq412(bias_ply):
    law = ContactLaw(bias_ply, Nonuniformity.stiffness_variation(30082.0, 0.5))
    phi = 1.1
    _, Fz, _, _ = law(phi, 50.0, 16.0, bias_ply.axle_height_m, 0.0)
    assert Fz == pytest.approx((bias_ply.CFz_N_per_m + 30082.0 * math.sin(phi + 0.5)) * bias_ply.rho0_m)


def test_no_force_off_the_road(bias_ply):
    law = ContactLaw(bias_ply)
    Fx, Fz, dudt, My = law(0.0, 50.0, 16.0, bias_ply.rf0_m + 1e-3, 1e-4)
    assert (Fx, Fz, My) == (0.0, 0.0, 0.0)
    assert dudt < 0   # the tread deflection relaxes


def test_radial_force_alone_is_eqs_43_412(bias_ply):
    """The vertical spring's fast path (Fz alone): runout and stiffness variation by hand, and no force
    off the road."""
    rc, cfza, theta = 1.5e-3, 30082.0, 0.5
    nu = Nonuniformity.first_harmonic_runout(rc) + Nonuniformity.stiffness_variation(cfza, theta)
    law = ContactLaw(bias_ply, nu)
    for phi in (0.0, 0.7, 2.9, 5.1):
        for r in (bias_ply.axle_height_m, bias_ply.axle_height_m - 4e-3):
            rho = bias_ply.rf0_m + rc * math.sin(phi) - r
            assert law.radial_force(phi, r) == pytest.approx((bias_ply.CFz_N_per_m + cfza * math.sin(phi + theta)) * rho)
    assert law.radial_force(0.3, bias_ply.rf0_m + 3e-3) == 0.0


def test_sampled_profile_equals_its_harmonics(bias_ply):
    ang = np.linspace(0, 2 * np.pi, 360, endpoint=False)
    rc = 1e-3 * np.sin(ang) + 0.3e-3 * np.sin(3 * ang + 0.4)
    sampled = ContactLaw(bias_ply, Nonuniformity.of(RadialRunout(RunoutProfile(samples_angle_rad=tuple(ang),
                                                                              samples_rc_m=tuple(rc)))))
    series = ContactLaw(bias_ply, Nonuniformity.of(RadialRunout(RunoutProfile(
        harmonics=(Harmonic(1, 1e-3), Harmonic(3, 0.3e-3, 0.4))))))
    for phi in (0.1, 1.3, 4.0):
        a = sampled(phi, 50.0, 16.0, bias_ply.axle_height_m, 0.0)
        b = series(phi, 50.0, 16.0, bias_ply.axle_height_m, 0.0)
        assert a[1] == pytest.approx(b[1], rel=1e-5)
        assert a[3] == pytest.approx(b[3], rel=2e-3, abs=1e-3)


def test_lookup_table_rolling_radius():
    t = load_tyre("radial_vehicle")
    law = ContactLaw(t)
    # the table's own value at its nominal node, read here from the file's arrays
    i = t.re_table_rho_m.index(0.02)
    assert law.re0_m == pytest.approx(t.re_table_re_m[i])
    assert 0.3 < law.eta_local < 0.5    # stand-in built for eta = 0.4 at the nominal deflection


def test_vectorised_evaluation_matches_scalar(bias_ply):
    law = ContactLaw(bias_ply, Nonuniformity.first_harmonic_runout(1e-3))
    phi = np.array([0.1, 2.0, 5.0])
    out = law.evaluate(phi, 50.0, 16.0, bias_ply.axle_height_m, 1e-5)
    for k, p in enumerate(phi):
        assert out["Fz_N"][k] == law(p, 50.0, 16.0, bias_ply.axle_height_m, 1e-5)[1]


def test_effective_radius_variation_moves_slip_not_load(bias_ply):
    law = ContactLaw(bias_ply, Nonuniformity.effective_radius_variation(0.2e-3, 0.3))
    phi, Om, V = 0.9, 50.0, 50.0 * bias_ply.re0_m
    Fx, Fz, dudt, My = law(phi, Om, V, bias_ply.axle_height_m, 0.0)
    assert Fz == pytest.approx(bias_ply.Fz0_N)
    assert dudt == pytest.approx(Om * 0.2e-3 * math.sin(phi + 0.3))


def test_unbalance_force_is_centrifugal():
    n = Nonuniformity.mass_unbalance(0.01, 0.4)
    assert n.loads_body and not Nonuniformity.first_harmonic_runout(1e-3).loads_body
    for phi in (0.4, 0.4 + math.pi / 2):
        fx, fz, my = n.body_load(phi, 80.0, 0.3)
        assert math.hypot(fx, fz) == pytest.approx(0.01 * 80.0 ** 2) and my == 0.0   # through the axis
    fx, fz, _ = n.body_load(0.4, 80.0, 0.3)       # mass at the contact: pulls the centre down
    assert fz == pytest.approx(-0.01 * 80.0 ** 2) and abs(fx) < 1e-12


def test_nonuniformities_add(bias_ply):
    n = (Nonuniformity.first_harmonic_runout(1e-3) + Nonuniformity.stiffness_variation(1e4, 1.0)
         + Nonuniformity.mass_unbalance(0.02, 0.5))
    assert n.effects == (RadialRunout.first_harmonic(1e-3), StiffnessVariation(1e4, 1.0), MassUnbalance(0.02, 0.5))
    assert n.terms("rc")[0].amplitude == 1e-3 and n.loads_body
    assert n.label == "runout 1 mm + CFza 10000 N/m + unbalance 20 g m"
    # two effects of one kind superpose: CFz0 + sum of both sinusoids, written out by hand
    two = ContactLaw(bias_ply, n + Nonuniformity.stiffness_variation(3e3, -0.4))
    phi = 2.2
    assert two.inputs(phi)[2] == pytest.approx(bias_ply.CFz_N_per_m + 1e4 * math.sin(phi + 1.0)
                                               + 3e3 * math.sin(phi - 0.4))


def test_stiffness_variation_of_any_order(bias_ply):
    law = ContactLaw(bias_ply, Nonuniformity.of(StiffnessVariation(2e4, 0.7, order=3)))
    for phi in (0.2, 1.9, 5.5):
        assert law.inputs(phi)[2] == pytest.approx(bias_ply.CFz_N_per_m + 2e4 * math.sin(3 * phi + 0.7))


def test_compiled_inputs_equal_the_channel_sums(bias_ply):
    """Every combination the law's compiler specialises on, against sums written out here."""
    rc = Nonuniformity.of(RadialRunout(RunoutProfile(harmonics=(Harmonic(1, 1e-3, 0.2), Harmonic(2, 4e-4, 1.0)))))
    cfz = Nonuniformity.stiffness_variation(1.5e4, 0.3)
    dre = Nonuniformity.effective_radius_variation(0.2e-3, -0.5)
    C0 = bias_ply.CFz_N_per_m
    for n in (Nonuniformity(), rc, cfz, dre, rc + cfz, rc + dre, cfz + dre, rc + cfz + dre):
        law = ContactLaw(bias_ply, n)
        has = {type(e).__name__ for e in n.effects}
        for phi in (0.0, 1.1, 4.4):
            r = ("RadialRunout" in has) * (1e-3 * math.sin(phi + 0.2) + 4e-4 * math.sin(2 * phi + 1.0))
            d = ("RadialRunout" in has) * (1e-3 * math.cos(phi + 0.2) + 8e-4 * math.cos(2 * phi + 1.0))
            k = C0 + ("StiffnessVariation" in has) * 1.5e4 * math.sin(phi + 0.3)
            e = ("EffectiveRadiusVariation" in has) * 0.2e-3 * math.sin(phi - 0.5)
            assert law.inputs(phi) == pytest.approx((r, d, k, e), rel=1e-12, abs=1e-15)


def test_law_survives_pickling(bias_ply):
    """Operating points run in worker processes: the compiled evaluator is rebuilt there."""
    law = ContactLaw(bias_ply, Nonuniformity.first_harmonic_runout(1e-3) + Nonuniformity.stiffness_variation(1e4))
    back = pickle.loads(pickle.dumps(law))
    assert back.nonuniformity == law.nonuniformity
    assert back(0.8, 50.0, 16.0, bias_ply.axle_height_m, 1e-5) == law(0.8, 50.0, 16.0, bias_ply.axle_height_m, 1e-5)
