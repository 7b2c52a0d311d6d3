"""Quarter car: eigen-analysis against a 2-DOF model written here, resonance speeds, phases, skipped points."""
import math

import numpy as np
import pytest

from nu_exudyn import ContactLaw, Nonuniformity, load_tyre, steady_rolling
from nu_exudyn.params.quarter_car import load_quarter_car
from nu_exudyn.rigs.fixed_axle import steady_state
from nu_exudyn.rigs.quarter_car import QuarterCarRig
from nu_exudyn import run_study          # the front door: the executor records a failed point as a row
from nu_exudyn.studies import Study
from nu_exudyn.studies.kinds import chapter5 as study_run

KMH = 1 / 3.6


@pytest.fixture(scope="module")
def tyre():
    return load_tyre("radial_vehicle")


def two_dof_modes(ms, mu, k, c, kt):
    """Eigenvalues of m_s z_s'' = -k(z_s-z_h) - c(z_s'-z_h'), m_u z_h'' = k(..) + c(..) - kt z_h."""
    M = np.diag([ms, mu])
    K = np.array([[k, -k], [-k, k + kt]])
    C = np.array([[c, -c], [-c, c]])
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    lam = np.linalg.eigvals(A)
    lam = sorted((l for l in lam if l.imag > 0), key=abs)
    return [(abs(l) / (2 * math.pi), -l.real / abs(l)) for l in lam]


def test_eigenfrequencies_equal_the_2dof_model(tyre):
    car = load_quarter_car()
    modes = QuarterCarRig(tyre, None, 10.0, "single_point").eigenmodes()
    ref = two_dof_modes(car.sprung_mass_kg, car.unsprung_mass_kg, car.spring_N_per_m,
                        car.damper.linear_damping_Ns_per_m(), tyre.CFz_N_per_m)
    got = {m["dominant"]: m for m in modes}
    for (f, zeta), name in zip(ref, ("body_z", "hub_z")):
        assert got[name]["freq_hz"] == pytest.approx(f, rel=0.01)
        assert got[name]["damping_ratio"] == pytest.approx(zeta, rel=0.01)
    assert 0.8 < got["body_z"]["freq_hz"] < 2.0 and 8 < got["hub_z"]["freq_hz"] < 15


def _peak_speed(tyre, tyre_model, speeds):
    n = Nonuniformity.first_harmonic_runout(0.9e-3)
    amp = [steady_state(QuarterCarRig(tyre, n, v * KMH, tyre_model))["Fz_pp_N"] for v in speeds]
    i = int(np.argmax(amp))
    assert 0 < i < len(speeds) - 1, "the peak must lie inside the searched band"
    a, b, c = amp[i - 1:i + 2]                       # parabola through the top three points
    h = speeds[1] - speeds[0]
    return speeds[i] + 0.5 * h * (a - c) / (a - 2 * b + c)


def _check_resonance_speeds(tyre, tyre_model):
    rig = QuarterCarRig(tyre, None, 10.0, tyre_model)
    re = rig.V / rig.Omega0
    modes = {m["dominant"]: m for m in rig.eigenmodes()}
    for name, band in (("body_z", np.arange(5.0, 15.1, 1.0)), ("hub_z", np.arange(60.0, 100.1, 5.0))):
        predicted = 2 * math.pi * modes[name]["freq_hz"] * re * 3.6
        assert _peak_speed(tyre, tyre_model, band) == pytest.approx(predicted, rel=0.10), name


def test_quarter_car_peaks_at_bounce_and_wheel_hop_speeds(tyre):
    _check_resonance_speeds(tyre, "single_point")


@pytest.mark.slow
def test_quarter_car_ring_peaks_at_bounce_and_wheel_hop_speeds(tyre):
    _check_resonance_speeds(tyre, "rigid_ring")


def test_fixed_axle_fz_amplitude_180N_and_flat(tyre):
    law = ContactLaw(tyre, Nonuniformity.first_harmonic_runout(0.9e-3))
    amps = [steady_rolling(law, tyre.Iw_nonuniformity_kgm2, v * KMH)["Fz_pp_N"] / 2 for v in (5, 40, 90, 150)]
    np.testing.assert_allclose(amps, 180.0, rtol=0.01)
    assert 2 * tyre.CFz_N_per_m * 0.9e-3 / 2 == pytest.approx(180.0)   # the thesis's rule, by hand


def test_phase_combinations_follow_the_phasor_sum(tyre):
    rc, cfza = 0.9e-3, 180.0 / tyre.rho0_m
    amps, h1 = {}, {}
    for theta in (0.0, math.pi / 2, math.pi, 3 * math.pi / 2):
        n = Nonuniformity.first_harmonic_runout(rc) + Nonuniformity.stiffness_variation(cfza, theta)
        out = steady_rolling(ContactLaw(tyre, n), tyre.Iw_nonuniformity_kgm2, 60 * KMH)
        expected = abs(tyre.CFz_N_per_m * rc + cfza * tyre.rho0_m * np.exp(1j * theta))
        assert out["Fz_h1_N"] == pytest.approx(expected, rel=0.02, abs=0.02 * tyre.CFz_N_per_m * rc)
        amps[theta] = out["Fz_pp_N"] / 2
    assert min(amps, key=amps.get) == pytest.approx(math.pi)


def test_skipped_and_failed_points_are_recorded(tyre, monkeypatch):
    study = Study(name="t", figure="-", title="-", kind="chapter5", tyre="radial_vehicle",
                  models=("fixed_axle",), tyre_models=("single_point",), nonuniformity_names=("runout",),
                  speeds_kmh=(30.0, 60.0, 90.0))
    real = study_run.chapter5_point

    def point(tyre_, p):
        if p[-1] == 60.0:
            raise RuntimeError("solver diverged")
        return real(tyre_, p)
    monkeypatch.setattr(study_run, "chapter5_point", point)
    big = Nonuniformity.first_harmonic_runout(30e-3)       # more runout than the static deflection
    monkeypatch.setattr("nu_exudyn.models.catalogue.named_nonuniformity",
                        lambda name, t, theta=None: big)
    df = run_study(study, jobs=1)
    by_speed = df.set_index("speed_kmh")
    assert by_speed.loc[60.0, "status"] == "failed" and "solver diverged" in by_speed.loc[60.0, "error"]
    for v in (30.0, 90.0):
        assert by_speed.loc[v, "status"] == "skipped" and "lift-off" in by_speed.loc[v, "error"]


@pytest.mark.parametrize("tm, speed_kmh", [("single_point", 40.0), ("rigid_ring", 120.0)])
def test_solved_periodic_state_is_the_one_waiting_reaches(tyre, tm, speed_kmh):
    """The solve mode (revolution map + extrapolation, the rig's default) against the limit it replaces:
    the transient waited out from static equilibrium over the slowest mode's time to 1/1000 and then
    checked at a tenfold tighter tolerance."""
    from dataclasses import replace
    from nu_exudyn.models.catalogue import named_nonuniformity
    from nu_exudyn.rigs import quarter_car as qc
    from nu_exudyn.rigs.steady import steady_point
    nu = named_nonuniformity("runout+stiffness", tyre, 0.0)
    solved_rig = QuarterCarRig(tyre, nu, speed_kmh * KMH, tm)
    solved = steady_point(solved_rig)
    waited_rig = QuarterCarRig(tyre, nu, speed_kmh * KMH, tm)
    x0, _, Om = waited_rig.start()
    modes = waited_rig.eigenmodes()
    slowest = min(m["damping_ratio"] * 2 * math.pi * m["freq_hz"] for m in modes if m["freq_hz"] > 0.1)
    waited_rig.start = lambda: (x0, qc.SETTLE_FACTOR / slowest, Om)
    waited = steady_point(waited_rig, replace(waited_rig.periodicity, solve_every=0, tolerance=1e-3))
    assert solved.converged and waited.converged
    assert solved.simulated_s < 0.5 * waited.simulated_s
    a, b = solved.scalars(), waited.scalars()
    for k in ("Fz_pp_N", "Fx_pp_N", "Fz_h1_N", "az_body_pp_mps2"):
        assert a[k] == pytest.approx(b[k], rel=5e-3), k


def test_revolution_map_vector_round_trip():
    """The angles enter as differences to the contact angle; setting a vector back keeps the state's own
    contact angle (the map's iterate has no cyclic part)."""
    from nu_exudyn.rigs._inplane import CyclicState
    cs = CyclicState(4, (1, 3), 3)                   # q = [z, theta_w, x, theta_r], ref theta_r
    state = [0.1, 10.0, 0.2, 10.5, 1.0, 2.0, 3.0, 4.0, 0.01]
    z = cs.vector(state)
    assert list(z) == pytest.approx([0.1, 0.2, -0.5, 1.0, 2.0, 3.0, 4.0, 0.01])
    moved = [0.1, 10.0 + 2 * math.pi, 0.2, 10.5 + 2 * math.pi, 1.0, 2.0, 3.0, 4.0, 0.01]
    assert cs.vector(moved) == pytest.approx(z)
    back = cs.with_vector(moved, z + 1.0)
    assert back[3] == moved[3] and back[1] == pytest.approx(moved[3] - 0.5 + 1.0)
    assert back[0] == pytest.approx(1.1) and back[-1] == pytest.approx(1.01)


def test_linear_start_is_already_periodic(tyre):
    """The start on the linearised car's harmonic-balance response: its first revolution already carries
    the steady state's force variation (a start from static equilibrium carries the whole transient)."""
    from nu_exudyn.models.catalogue import named_nonuniformity
    from nu_exudyn.rigs.steady import steady_point
    nu = named_nonuniformity("runout+stiffness", tyre, 0.0)
    rig = QuarterCarRig(tyre, nu, 40.0 * KMH, "single_point")
    steady = steady_point(rig).scalars()
    first = {}
    for linear in (True, False):
        r = QuarterCarRig(tyre, nu, 40.0 * KMH, "single_point")
        r.linear_start = linear
        x0, settle, Om = r.start()
        assert settle == 0.0 or not linear
        res = r.run(2 * math.pi / Om, x0, 2 * math.pi / Om)
        first[linear] = np.ptp(r.output_channels({k: np.asarray(res[k]) for k in r.state_channels})["Fz"])
    assert first[True] == pytest.approx(steady["Fz_pp_N"], rel=0.02)
    assert abs(first[False] / steady["Fz_pp_N"] - 1) > 0.05


def test_solved_point_at_walking_speed(tyre):
    """1 km/h (a 7 s revolution): whole stroboscopic runs end within float rounding of their period,
    and that is a whole revolution (it failed as 'covers 2.00 revolutions, need 2')."""
    from nu_exudyn.models.catalogue import named_nonuniformity
    out = steady_state(QuarterCarRig(tyre, named_nonuniformity("runout", tyre, None), 1.0 * KMH, "single_point"))
    assert out["converged"] and out["Fz_pp_N"] > 0
