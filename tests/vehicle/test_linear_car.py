"""The full car's frequency-domain twin (vehicle/linear_car.py, rigs/full_vehicle_twin.py) against
computations it does not share: the nonlinear car in the time domain, the car's eigen-analysis on
point springs, the fixed-axle linearisation of the contact law (models/linear.py) and eq. 4.28."""
import math

import numpy as np
import pytest

from nu_exudyn.models.catalogue import named_nonuniformity
from nu_exudyn.models.contact import ContactLaw, effective_radius_uniform
from nu_exudyn.models.linear import linearise_fixed_axle
from nu_exudyn.models.nonuniformity import Nonuniformity
from nu_exudyn.params.tyre import load_tyre
from nu_exudyn.rigs.full_vehicle_twin import car_order_response, linear_car

TYRE = "radial_vehicle"
#: one speed among the body modes (order 1 at 1.4 Hz: bounce 1.2, pitch 1.7, roll 1.9 Hz), where the
#: constrained tangent's reaction stiffness matters most (without it the twin's Fz was 8 % low here), and
#: one above the front wheel hop (~79 km/h); the slow test runs the whole grid
DEFAULT_SPEEDS = (10.0, 120.0)
FULL_GRID = (10.0, 20.0, 40.0, 60.0, 80.0, 100.0, 120.0, 150.0)


@pytest.fixture(scope="module")
def tyre():
    return load_tyre(TYRE)


def _agree(tyre, speeds, nu=None, cols=("Fz_amp_N", "Fx_amp_N")):
    """Twin against the nonlinear car (0.9 mm runout unless ``nu``) on ``cols``; a nonlinear point that
    missed its own periodicity tolerance is no reference: if only such points disagree the test is an
    expected failure that names them."""
    from nu_exudyn.rigs.full_vehicle import straight_run
    nu = named_nonuniformity("runout", tyre) if nu is None else nu
    twin = car_order_response(tyre, nu, speeds).set_index("speed_kmh")
    bad, unsettled = [], []
    for v in speeds:
        nl = straight_run(tyre, nu, v)
        for col in cols:
            dev = abs(twin.loc[v, col] - nl[col]) / nl[col]
            if dev > 0.05:
                text = (f"{v:g} km/h {col}: twin {twin.loc[v, col]:.2f}, nonlinear {nl[col]:.2f} "
                        f"({100 * dev:.1f} %, nonlinear periodicity error {100 * nl['periodicity_error']:.1f} %)")
                (bad if nl["converged"] else unsettled).append(text)
    assert not bad, "; ".join(bad)
    if unsettled:
        pytest.xfail("the nonlinear car is not periodic at: " + "; ".join(unsettled))


def test_twin_agrees_with_the_nonlinear_car_runout(tyre):
    """(a), reduced: 0.9 mm runout at two speeds (among the body modes, above the front wheel hop)."""
    _agree(tyre, DEFAULT_SPEEDS)


@pytest.mark.slow
def test_twin_agrees_with_the_nonlinear_car_runout_full_grid(tyre):
    """(a): 0.9 mm runout over 10-150 km/h."""
    _agree(tyre, FULL_GRID)


@pytest.mark.slow
def test_twin_agrees_with_the_nonlinear_car_tread_force(tyre):
    """A 50 N tread force with its moment about the axle (the car's tyre applies it to the spin): the
    twin, linearised through the same tyre code, against the nonlinear car at 30 and 120 km/h on hub Fx
    (measured: within 0.1 % and 1.8 %; the hub sees ~5 % and ~69 % of the force). Its hub Fz, < 1 % of
    the force (0.34 N twin, 0.37 N nonlinear at 120 km/h), is below the periodicity rule's 1 N floor, where
    the nonlinear car is no reference: not compared."""
    from nu_exudyn.models.effects.tangential import TangentialForceVariation
    _agree(tyre, (30.0, 120.0), Nonuniformity.of(TangentialForceVariation(50.0, 0.4)), cols=("Fx_amp_N",))


def test_twin_modes_are_the_eigen_analysis(tyre):
    """(b): the crossings of order 1 with the twin's modes (v = 2 pi re f) are the eigen-analysis's
    (point-spring car, rolling=True) within 2 %, every mode. Body roll is the closest (-1.8 %): it rests
    on the lateral tyre constraint, which the eigen-analysis takes as a weak stand-in spring (1e4 N/m,
    not derived: without it pitch and roll come out 3 % below the twin's) and the twin as slip forces
    (velocity-like: no stiffness) plus the Magic Formula's position terms."""
    from nu_exudyn.rigs.full_vehicle import full_vehicle_resonances
    eigen = {r.mode: r.speed_kmh(1) for r in full_vehicle_resonances(TYRE)}
    row = car_order_response(tyre, Nonuniformity.first_harmonic_runout(1e-3), [80.0]).iloc[0]
    re = ContactLaw(tyre).re0_m
    for mode, v_eigen in eigen.items():
        v_twin = 2 * math.pi * re * row[f"twin_{mode.replace(' ', '_')}_Hz"] * 3.6
        assert v_twin == pytest.approx(v_eigen, rel=0.02), mode


def test_constrained_tangent_is_the_static_solution():
    """The constrained tangent that the twin and the eigen-analysis share (K of Exudyn's linearisation
    plus the constraint reactions' stiffness, vehicle.eigen.reaction_stiffness) predicts the car's
    static sag under a chassis load as Exudyn's nonlinear static solver finds it (+-200 N: the secant,
    1 %). Without the reactions' part the car is > 10 % too soft (the twin's low-speed Fz gap)."""
    import exudyn as exu
    from nu_exudyn.rigs.full_vehicle import _preload
    from nu_exudyn.vehicle.assembly import FullVehicle
    from nu_exudyn.vehicle.eigen import reaction_stiffness
    from nu_exudyn.vehicle.solver import static_settings
    cur = exu.ConfigurationType.Current
    fv = FullVehicle(case="unloaded", preload=_preload("unloaded"), rolling=True)
    mbs, sd, ss = fv.mbs, fv.mbs.systemData, static_settings()
    load = mbs.CreateForce(itemNumber=fv.chassis, loadVector=[0.0, 0.0, 0.0], show=False)
    mbs.Assemble()
    fv.static_equilibrium()
    z = mbs.GetNodeODE2Index(fv.builder.node(fv.chassis)) + 2
    q0 = np.array(sd.GetODE2Coordinates(cur))
    M, K, _, _, N = exu.solver.ComputeLinearizedSystem(mbs, ss, returnConstraintNullspace=True)
    K, N = np.asarray(K), np.asarray(N)
    solver = exu.MainSolverStatic()
    solver.InitializeSolver(mbs, ss)
    lam = np.array(sd.GetAECoordinates(cur))
    sd.SetODE2Coordinates(q0, cur)
    solver.ComputeODE2RHS(mbs)
    r0 = np.array(solver.GetSystemResidual())[:len(q0)]
    mbs.SetLoadParameter(load, "loadVector", [0.0, 0.0, -1.0])
    solver.ComputeODE2RHS(mbs)
    F = np.array(solver.GetSystemResidual())[:len(q0)] - r0          # generalized force of 1 N down
    mbs.SetLoadParameter(load, "loadVector", [0.0, 0.0, 0.0])
    sd.SetAECoordinates(lam, cur)
    Kr = reaction_stiffness(mbs, ss, solver)
    sag = {}
    for name, Kt in (("tangent", K + Kr), ("no reactions", K)):
        sag[name] = float((N.T @ np.linalg.solve(N @ Kt @ N.T, N @ F))[z])
    heights = []
    for P in (200.0, -200.0):
        mbs.SetLoadParameter(load, "loadVector", [0.0, 0.0, -P])
        sd.SetODE2Coordinates(q0, exu.ConfigurationType.Initial)
        assert mbs.SolveStatic(ss)
        heights.append(float(sd.GetODE2Coordinates(cur)[z]))
    secant = (heights[0] - heights[1]) / 400.0
    assert sag["tangent"] == pytest.approx(secant, rel=0.01)
    assert abs(sag["no reactions"] / secant - 1) > 0.10


def test_twin_tyre_is_the_fixed_axle_linearisation(tyre):
    """(c): the twin's longitudinal tyre, linearised through the rolling car's own tyre code, has the
    coefficients of the fixed-axle linearisation of the contact law (models/linear.py, eq. 4.5):
    du/dt per u (-V/sigma), per spin rate (re), per effective-radius variation (Omega0) at the same
    loaded radius; per runout Omega0 (1 - eta) with eta the table's secant slope."""
    V = 60 / 3.6
    lc = linear_car(tyre, "unloaded")
    twin = lc.at_speed(60.0)
    r = lc.tyre.last["r_m"]                  # the front-left's loaded radius in the car
    lin_law = ContactLaw(tyre)
    lin = linearise_fixed_axle(lin_law, V, tyre.Iw_nonuniformity_kgm2, r_nom=r)
    k = 2 * list(lc.car.tyres).index(lc.corner)
    assert twin.Ss[k, k] == pytest.approx(lin.A[1, 1], rel=1e-3)
    # runout: rc adds to re and to the deflection, re = re(rho) + rc; the table's secant over the
    # twin's +-0.5 mm stroke (the table has a node at the static deflection: see linear_car._EPS_RHO)
    c, rho, d = lin_law.constants, lin_law.constants.rf0 - r, 5e-4
    secant = (effective_radius_uniform(c, rho + d) - effective_radius_uniform(c, rho - d)) / (2 * d)
    assert twin.Sw[k, 0] == pytest.approx(twin.Omega0_radps * (1 + secant), rel=1e-3)
    assert twin.Sw[k, 3] == pytest.approx(lin.B[1, 4] * twin.Omega0_radps / lin.Omega0, rel=1e-3)
    spin = lc.tyre_columns[lc.corner][1]        # unconstrained: N^T N keeps its column
    assert (twin.Sv @ lc.N)[k, spin] == pytest.approx(lin.A[1, 0], rel=1e-3)


def test_twin_low_speed_fx_is_eq_4_28(tyre):
    """(c): at walking speed the wheel's spin balance leaves Fx = -Fz drc/dphi / r (eq. 4.28, the
    fixed axle's limit) with the car's static load and loaded radius; the car adds compliance steer of
    the static lateral force (~3 %), so 5 %."""
    rc = 0.9e-3
    row = car_order_response(tyre, Nonuniformity.first_harmonic_runout(rc), [0.5]).iloc[0]
    r = linear_car(tyre, "unloaded").car.tyres["fl"].last["r_m"]
    expected = row["static_Fz_N"] * rc / r
    assert row["Fx_h1_N"] == pytest.approx(expected, rel=0.05)


def test_twin_tread_force_turns_the_wheel_at_walking_speed(tyre):
    """(c): a tread force's moment about the axle (models/effects/tangential, applied by the car's tyre
    on the wheel's spin) at walking speed: the spin follows it quasi-statically, Iw dOmega/dt ~ 0, so the
    contact takes the tread force back and the hub sees almost none of it (the fixed axle's limit,
    Fx / Ft -> 0 like V^2); a force without its moment would reach the hub whole."""
    from nu_exudyn.models.effects.tangential import TangentialForceVariation
    ft = 50.0
    rows = car_order_response(tyre, Nonuniformity.of(TangentialForceVariation(ft, 0.4)), [0.5, 1.0]).set_index("speed_kmh")
    assert rows.loc[0.5, "Fx_h1_N"] < 1e-3 * ft
    assert rows.loc[1.0, "Fx_h1_N"] / rows.loc[0.5, "Fx_h1_N"] == pytest.approx(4.0, rel=0.05)


def test_twin_is_linear_and_flags_lift_off(tyre):
    """Doubling an effect doubles every amplitude; a runout large enough to unload the tyre is flagged."""
    small = car_order_response(tyre, Nonuniformity.first_harmonic_runout(0.5e-3), [80.0]).iloc[0]
    big = car_order_response(tyre, Nonuniformity.first_harmonic_runout(1e-3), [80.0]).iloc[0]
    for col in ("Fx_amp_N", "Fz_amp_N", "az_amp_mps2", "rack_ay_rel_amp_mps2"):
        assert big[col] == pytest.approx(2 * small[col], rel=1e-6)
    assert not big["lift_off"]
    huge = car_order_response(tyre, Nonuniformity.first_harmonic_runout(12e-3), [80.0]).iloc[0]
    assert huge["lift_off"] and huge["contact_Fz_min_N"] < 0


def test_twin_sums_effects(tyre):
    """Each effect of a sum goes through its own interface; the twin adds their phasors."""
    a = Nonuniformity.first_harmonic_runout(0.5e-3)
    b = Nonuniformity.mass_unbalance(0.02, 0.3)
    cols = ["Fx_h1_N", "Fz_h1_N", "Fx_h1_phase_rad"]
    ra, rb, rab = (car_order_response(tyre, n, [60.0]).iloc[0] for n in (a, b, a + b))
    pa = ra["Fz_h1_N"] * np.exp(1j * ra["Fz_h1_phase_rad"])
    pb = rb["Fz_h1_N"] * np.exp(1j * rb["Fz_h1_phase_rad"])
    assert rab["Fz_h1_N"] == pytest.approx(abs(pa + pb), rel=1e-6)
    assert all(np.isfinite(rab[c]) for c in cols)


def test_caption_says_where_twin_and_car_part():
    """The chapter-5 caption names the speeds where twin and nonlinear car differ by more than 5 % and
    the twin's lift-off speeds (synthetic rows: the caption reads the table, not a model)."""
    import pandas as pd
    from nu_exudyn.report.captions import twin_parts
    rows = []
    for model, fz, fx, lift in (("full_vehicle", [100.0, 200.0], [10.0, 20.0], [False, False]),
                                ("full_vehicle_twin", [101.0, 260.0], [10.2, 20.1], [False, True])):
        for v, a, b, lo in zip((40.0, 80.0), fz, fx, lift):
            rows.append({"model": model, "status": "ok", "nonuniformity": "runout", "phase_rad": None,
                         "speed_kmh": v, "Fz_amp_N": a, "Fx_amp_N": b, "lift_off": lo})
    text = " ".join(twin_parts(pd.DataFrame(rows)))
    assert "part (> 5 %) at 80 km/h" in text and "lift-off" in text and "at 80 km/h" in text.split("lift-off")[1]
    assert text.count("part (") == 1           # Fx stays within 5 %


def test_the_twin_at_a_speed_is_linearised_once(tyre):
    """at_speed keeps its twin per speed (the chapter-5 studies, phases and the steering wheel ask for the
    same speeds); forget_speeds (benchmarks) makes the next call linearise again, to the same matrices."""
    lc = linear_car(tyre, "unloaded")
    first = lc.at_speed(60.0)
    assert lc.at_speed(60.0) is first
    modes = lc.named_modes(first)
    modes["changed by a caller"] = 0.0
    assert "changed by a caller" not in lc.named_modes(first)
    lc.forget_speeds()
    again = lc.at_speed(60.0)
    assert again is not first
    assert np.allclose(again.Kn, first.Kn, rtol=1e-12, atol=0.0) and np.allclose(again.Dn, first.Dn, rtol=1e-12, atol=0.0)
