"""The fixed axle's and the quarter car's integration settings (rigs.fixed_axle.SolverSettings, used by
both) against a tight integration computed here: the same rig and periodicity rule, DOPRI5 at rtol 1e-9
with steps of at most 0.25 ms, 1/100 of a period of the highest significant order and 1/720 of a
revolution. The amplitudes of Fx, Fz (and the quarter car's body acceleration) must agree to 2e-4 of
themselves (pp) or of the output's peak-to-peak (order 1: a narrow 'peak' profile's order-1 Fx is ~1 %
of its pp), well inside the fixed axle's 1e-3 periodicity tolerance."""
import pytest

from nu_exudyn import ContactLaw, load_tyre
from nu_exudyn.models.catalogue import named_nonuniformity
from nu_exudyn.rigs.fixed_axle import SolverSettings, make_rig, steady_state
from nu_exudyn.rigs.quarter_car import QuarterCarRig

KMH = 1 / 3.6
TIGHT = SolverSettings(relative_tolerance=1e-9, max_step_s=2.5e-4, steps_per_period_max=100.0,
                       steps_per_revolution_min=720.0)
REL = 2e-4

# the default run: one point of each rig and body at high speed, where the records are fewest a
# revolution (the former settings, linearly resampled: Fx_pp 4.4e-4 and 2.3e-4 off at the first and the
# third); the whole grid is slow (the tight runs at 2 km/h: 6-16 s each)
DEFAULT = [("fixed_axle", "single_point", "runout", 150.0), ("fixed_axle", "rigid_ring", "runout", 150.0),
           ("quarter_car", "single_point", "peak", 150.0), ("quarter_car", "rigid_ring", "runout", 80.0)]
GRID = [(m, tm, name, v) for m in ("fixed_axle", "quarter_car") for tm in ("single_point", "rigid_ring")
        for name in ("runout", "peak") for v in (2.0, 10.0, 80.0, 150.0)]
CASES = [pytest.param(*c, id="-".join(map(str, c))) for c in DEFAULT] + [
    pytest.param(*c, id="-".join(map(str, c)), marks=pytest.mark.slow) for c in GRID if c not in DEFAULT]


@pytest.fixture(scope="module")
def tyre():
    return load_tyre("radial_vehicle")


def point(tyre, model, tyre_model, name, speed_kmh, solver):
    nonuni = named_nonuniformity(name, tyre, None)
    if model == "fixed_axle":
        rig = make_rig(ContactLaw(tyre, nonuni), tyre.Iw_nonuniformity_kgm2, speed_kmh * KMH, tyre_model, solver)
    else:
        rig = QuarterCarRig(tyre, nonuni, speed_kmh * KMH, tyre_model, solver=solver)
    return steady_state(rig)


@pytest.mark.parametrize("model, tyre_model, name, speed_kmh", CASES)
def test_amplitudes_equal_a_tight_integration(tyre, model, tyre_model, name, speed_kmh):
    ours = point(tyre, model, tyre_model, name, speed_kmh, SolverSettings())
    ref = point(tyre, model, tyre_model, name, speed_kmh, TIGHT)
    assert ours["converged"] and ref["converged"]
    assert ours["steps"] < ref["steps"]
    outputs = ("Fx_{}_N", "Fz_{}_N") + (("az_body_{}_mps2",) if model == "quarter_car" else ())
    for ch in outputs:
        pp = ref[ch.format("pp")]
        assert ours[ch.format("pp")] == pytest.approx(pp, rel=REL), ch
        h1 = ref[ch.format("h1")]
        assert abs(ours[ch.format("h1")] - h1) <= REL * max(h1, pp), ch


def test_the_step_cap_keeps_the_step_controller_off_its_stability_edge():
    """The bias-ply tyre's stiffness variation at 3 km/h (study fixed-axle-stiffness, Fig. 4.10): with the
    step capped at 8-10 ms DOPRI5's controller sat at its stability edge and the point missed the 1e-3
    rule after every extension (Fz blocks 2 N apart); at the cap it is periodic to round-off, and its
    Fx stays the zero that an in-phase stiffness variation gives at theta = 0 (no runout, no drc/dphi)."""
    from nu_exudyn.models.nonuniformity import Nonuniformity
    from nu_exudyn.rigs.fixed_axle import steady_rolling
    tyre = load_tyre("bias_ply")
    law = ContactLaw(tyre, Nonuniformity.stiffness_variation(30082.0, 0.0))
    out = steady_rolling(law, tyre.Iw_nonuniformity_kgm2, 3.0 * (1 / 3.6))
    assert out["converged"] and out["periodicity_error"] < 1e-9
    assert out["Fx_pp_N"] < 1e-6
