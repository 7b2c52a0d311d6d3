"""The Exudyn fixed-axle rig: integrates the law as an independent integrator does, and settles."""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from nu_exudyn import ContactLaw, FixedAxleRig, Nonuniformity, steady_rolling


def test_exudyn_integration_matches_scipy_radau(bias_ply):
    """Same law, an independent implicit integrator at tight tolerance: states agree."""
    law = ContactLaw(bias_ply, Nonuniformity.first_harmonic_runout(2.5e-3))
    Iw, V = bias_ply.Iw_nonuniformity_kgm2, 70 / 3.6
    r = bias_ply.axle_height_m
    x0 = [0.0, V / bias_ply.re0_m, 0.0]
    T = 2 * math.pi * bias_ply.re0_m / V
    res = FixedAxleRig(law, Iw, V).run(3 * T, x0, T)

    def rhs(t, y):
        Fx, Fz, dudt, My = law(y[0], y[1], V, r, y[2])
        return [y[1], My / Iw, dudt]
    ref = solve_ivp(rhs, [0, 3 * T], x0, method="Radau", rtol=1e-10, atol=1e-13, dense_output=True)
    y = ref.sol(res["time"])
    assert np.max(np.abs(res["u"] - y[2])) < 1e-3 * np.ptp(y[2])
    assert np.max(np.abs(res["Omega"] - y[1])) < 1e-3 * np.ptp(y[1])


def test_steady_rolling_is_periodic_and_carries_fz0(bias_ply):
    law = ContactLaw(bias_ply, Nonuniformity.first_harmonic_runout(2.5e-3))
    out = steady_rolling(law, bias_ply.Iw_nonuniformity_kgm2, 30 / 3.6)
    assert out["converged"] and out["periodic"] and out["periodicity_error"] < 1e-3
    assert out["Fz_mean_N"] == pytest.approx(bias_ply.Fz0_N, rel=1e-3)
    assert abs(out["Fx_mean_N"]) < 0.02 * out["Fx_pp_N"]


def test_uniform_tyre_gives_no_variation(bias_ply):
    out = steady_rolling(ContactLaw(bias_ply), bias_ply.Iw_nonuniformity_kgm2, 100 / 3.6)
    assert out["Fx_pp_N"] < 1e-6 and out["Fz_pp_N"] < 1e-6


def test_zero_speed_is_rejected(bias_ply):
    with pytest.raises(ValueError):
        steady_rolling(ContactLaw(bias_ply), 1.1, 0.0)


def test_a_point_short_of_its_tolerance_is_reported_not_converged(bias_ply):
    """The one steady state on the Exudyn rig: a tolerance it cannot reach without extensions leaves the
    point ``converged = False`` with the error it reached, which a recomputation from the record gives."""
    from nu_exudyn.analysis.periodic import periodicity_error, revolutions
    from nu_exudyn.rigs.steady import steady_point, with_rule
    rig = FixedAxleRig(ContactLaw(bias_ply, Nonuniformity.first_harmonic_runout(2.5e-3)),
                       bias_ply.Iw_nonuniformity_kgm2, 30 / 3.6)
    st = steady_point(rig, with_rule(rig, tolerance=1e-9, max_extensions=0))
    assert not st.converged and not st.scalars()["converged"]
    res = st.result
    kind = rig.periodicity.resampling
    own = max(periodicity_error(revolutions(res["phi"], res[k], 2, kind=kind), 1.0) for k in ("Fx", "Fz"))
    assert st.periodicity_error == pytest.approx(own, rel=0.05)
    assert st.periodicity_error > 1e-9 and st.extensions == 0
