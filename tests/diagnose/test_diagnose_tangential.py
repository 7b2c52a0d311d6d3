"""The tangential force variation effect: its body load, its phasors and its place among the fitted
effects, checked against an FFT of the load itself and against the catalogue."""
import cmath
import math

import numpy as np
import pytest

from nu_exudyn.models.effects import fitted_effects
from nu_exudyn.models.effects.tangential import TangentialForceVariation


@pytest.mark.parametrize("order", [1, 3])
def test_phasor_is_the_fft_of_the_load(order):
    """The load is the tread force at the road, r below the axle: Fx = Ft sin(n phi + phase) at the centre
    and the moment -r Fx about the spin axis (the contact law's sign, My = -r Fx, eq. 4.11)."""
    e = TangentialForceVariation(42.0, 0.7, order)
    phi = np.arange(512) * 2 * np.pi / 512
    r = 0.31
    fx, fz, my = e.body_load(phi, 100.0, r)
    assert fx == pytest.approx(42.0 * np.sin(order * phi + 0.7)) and np.all(fz == 0.0) and e.loads_body
    assert my == pytest.approx(-r * fx)
    for got, f in zip(e.body_load_phasors(100.0, r)[order], (fx, fz, my)):
        assert got == pytest.approx(2j * np.mean(f * np.exp(-1j * order * phi)), abs=1e-9)   # x = Im(X e^{i n phi})


def test_fit_round_trip_and_registration():
    assert "tangential_force_variation" in [c.fit_basis.name for c in fitted_effects()]
    p = 30.0 * cmath.exp(-2.1j)
    e = TangentialForceVariation.from_fit(p)
    assert e.ft_N == pytest.approx(30.0) and e.phase_rad == pytest.approx(-2.1)
    vals = TangentialForceVariation.fit_values(p)
    assert vals["ft_N"] == pytest.approx(30.0) and math.isclose(vals["ft_phase_rad"], -2.1)


def test_lateral_force_of_a_time_series_is_reported_not_fitted(tmp_path):
    from formats_files import time_series_lines
    from nu_exudyn.diagnose.data import harmonics_of
    from nu_exudyn.diagnose.diagnosis import _lateral
    from nu_exudyn.diagnose.formats import read_data
    path = tmp_path / "fy.csv"
    path.write_text("\n".join(time_series_lines(fy={1: (30.0, 0.2)})) + "\n")
    out = _lateral(harmonics_of(read_data(path, "bias_ply")))
    first = [r for r in out["Fy (LFV)"] if r["order"] == 1]
    assert len(first) == 3 and all(r["amplitude_N"] == pytest.approx(15.0, rel=1e-6) for r in first)
    assert "no lateral force" in out["why"]


# ---- the tread force's moment about the spin axis ---------------------------------------------------

def _unit(order=1, ft=1.0, phase=0.0):
    from nu_exudyn.models.nonuniformity import Nonuniformity
    return Nonuniformity.of(TangentialForceVariation(ft, phase, order))


def _wheel_written_out(tyre, V, n):
    """Axle Fx / Ft of a tread force on the free-spinning fixed axle, the single point written out:
    Iw dOmega/dt = -r0 (CFx u + Ft), du/dt = re Omega~ - (V / sigma) u (eqs. 4.4-4.6, 4.11 with the
    force at the road), axle Fx = CFx u + Ft; at omega = n Omega0
        Fx / Ft = Iw (i omega V / sigma - omega^2) / (r0 re CFx - Iw omega^2 + i omega Iw V / sigma)."""
    Iw, r0, re, CFx, sig = (tyre.Iw_nonuniformity_kgm2, tyre.axle_height_m, tyre.re0_m, tyre.CFx_N_per_m,
                            tyre.sigma_kappa_m)
    w = n * V / re
    return Iw * (1j * w * V / sig - w * w) / (r0 * re * CFx - Iw * w * w + 1j * w * Iw * V / sig)


@pytest.mark.parametrize("order", [1, 2])
def test_linear_tread_force_is_the_wheel_written_out_and_its_limits(bias_ply, order):
    """The linear fixed axle against the closed form above; at low speed the spin follows the moment
    quasi-statically (Iw dOmega/dt ~ 0, so the contact takes the tread force back: Fx / Ft -> 0 like
    V^2), at high speed the spin's inertia holds it (Fx / Ft -> 1)."""
    from nu_exudyn.models.contact import ContactLaw
    from nu_exudyn.models.linear import linearise_fixed_axle, order_phasors
    law = ContactLaw(bias_ply)
    Iw = bias_ply.Iw_nonuniformity_kgm2
    ratio = {}
    for v_kmh in (2.0, 4.0, 30.0, 90.0, 150.0, 230.0, 600.0):
        V = v_kmh / 3.6
        X = order_phasors(linearise_fixed_axle(law, V, Iw), _unit(order, 50.0, 0.4), (order,))[0]
        ratio[v_kmh] = X[0] / (50.0 * cmath.exp(0.4j))
        assert ratio[v_kmh] == pytest.approx(_wheel_written_out(bias_ply, V, order), rel=1e-5, abs=1e-7)
        assert X[1] == 0.0
    assert abs(ratio[2.0]) < 0.001 and abs(ratio[4.0]) / abs(ratio[2.0]) == pytest.approx(4.0, rel=0.01)
    assert abs(ratio[600.0]) == pytest.approx(1.0, abs=0.05)


@pytest.mark.parametrize("order", [1, 3])
def test_tread_force_acts_as_an_effective_radius_variation(bias_ply, order):
    """Why diagnose names the two together: in the contact law a tread force Ft is a tread deflection
    Ft / CFx, whose rate is the slip velocity Omega0 dre of dre = Ft (re / CFkappa + i n / CFx) (eqs. 4.5,
    4.6), so on the free axle the two give the same Fx, in shape and phase, at every speed."""
    from nu_exudyn.models.contact import ContactLaw
    from nu_exudyn.models.effects.effective_radius import EffectiveRadiusVariation
    from nu_exudyn.models.linear import linearise_fixed_axle, order_phasors
    from nu_exudyn.models.nonuniformity import Nonuniformity
    law = ContactLaw(bias_ply)
    dre = 1.0 * (bias_ply.re0_m / bias_ply.CFkappa_N + 1j * order / bias_ply.CFx_N_per_m)
    re_var = Nonuniformity.of(EffectiveRadiusVariation(abs(dre), cmath.phase(dre), order))
    for v_kmh in (10.0, 60.0, 140.0, 240.0):
        lin = linearise_fixed_axle(law, v_kmh / 3.6, bias_ply.Iw_nonuniformity_kgm2)
        a, b = (order_phasors(lin, nu, (order,))[0, 0] for nu in (_unit(order), re_var))
        assert a == pytest.approx(b, rel=1e-5)


@pytest.mark.parametrize("tyre_model, speeds_kmh", [("single_point", (30.0, 90.0, 150.0)),
                                                    ("rigid_ring", (60.0, 150.0))])
def test_linear_tread_force_is_the_exudyn_fixed_axle(bias_ply, tyre_model, speeds_kmh):
    """The linearisations (models.linear, models.linear_body) against the nonlinear Exudyn fixed axle
    (rigs.fixed_axle, the body load through TyreBody.contact): Fx and its phase within 1 % of Ft."""
    from nu_exudyn.models.contact import ContactLaw
    from nu_exudyn.models.linear import linearise_fixed_axle, order_phasors
    from nu_exudyn.models.linear_body import body_order_phasors, linearise_body_fixed_axle
    from nu_exudyn.models.tyre_body import tyre_body
    from nu_exudyn.rigs.fixed_axle import make_rig
    from nu_exudyn.rigs.steady import steady_point, with_rule
    ft = 50.0
    nu = _unit(1, ft, 0.4)
    law = ContactLaw(bias_ply, nu)
    Iw = bias_ply.Iw_nonuniformity_kgm2
    for v_kmh in speeds_kmh:
        V = v_kmh / 3.6
        rig = make_rig(law, Iw, V, tyre_model)
        st = steady_point(rig, with_rule(rig))
        assert st.converged
        # phases from the analysed revolutions' start to the wheel angle's zero (x = Im(X e^{i phi}))
        got, fz = (st.phasors(ch, (1,))[0] * cmath.exp(-1j * st.window_rad[0]) for ch in ("Fx", "Fz"))
        if tyre_model == "single_point":
            X = order_phasors(linearise_fixed_axle(ContactLaw(bias_ply), V, Iw), nu, (1,))[0]
        else:
            body = tyre_body(tyre_model, bias_ply, nu)
            X = body_order_phasors(linearise_body_fixed_axle(body, V, Iw), nu, (1,))[0]
        assert abs(got - X[0]) < 0.01 * ft, (v_kmh, got, X[0])
        assert abs(fz) < 0.03 * ft
