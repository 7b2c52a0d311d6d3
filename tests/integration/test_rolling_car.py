"""The full car on rolling tyres: limit cases and conservation checks (no thesis numbers here)."""
from dataclasses import replace
import math

import numpy as np
import pytest

from nu_exudyn.params.vehicle import load_vehicle
from nu_exudyn.models.catalogue import named_nonuniformity
from nu_exudyn.params.tyre import load_tyre
from nu_exudyn.rigs.full_vehicle import _preload, straight_run
from nu_exudyn.vehicle.assembly import G
from nu_exudyn.vehicle.rolling import contact_frame
from nu_exudyn.vehicle.rolling_car import RollingCar

TYRE = "radial_vehicle"


@pytest.fixture(scope="module")
def runout_80():
    return straight_run(TYRE, named_nonuniformity("runout", load_tyre(TYRE), None), 80.0)


def test_no_nonuniformity_no_signal(runout_80):
    """Issue 6: with the non-uniformity off, hub force variations and body accelerations at a steady
    speed are below 1 % of those with 0.9 mm runout (numerical noise is not mistaken for signal)."""
    off = straight_run(TYRE, None, 80.0)
    for k in ("Fx_amp_N", "Fz_amp_N", "ax_amp_mps2", "az_amp_mps2", "rack_ay_rel_amp_mps2"):
        assert runout_80[k] > 0
        assert off[k] < 0.01 * runout_80[k], k


def test_runout_run_is_periodic_and_holds_speed(runout_80):
    assert runout_80["periodic"] and runout_80["periodicity_error"] <= runout_80["periodicity_tolerance"] == 0.01
    assert abs(runout_80["speed_mean_kmh"] - 80.0) < 0.05
    assert not runout_80["lift_off"]


def test_a_continued_run_is_the_uninterrupted_run():
    """Issue 15 item 1: a run continued from :meth:`RollingCar.get_state` (Exudyn's state, the tyres'
    slip states, the cruise integrator) goes on as the run that was not interrupted."""
    nonuni = named_nonuniformity("runout", load_tyre(TYRE), None)
    whole = RollingCar(tyre=TYRE, nonuniformity=nonuni, preload=_preload("unloaded")).run(80.0, 0.3)
    car = RollingCar(tyre=TYRE, nonuniformity=nonuni, preload=_preload("unloaded"))
    first = car.run(80.0, 0.15)
    then = car.run(80.0, 0.15, initial_state=car.get_state())
    n = len(first["time"])           # the records hold the start (t = 0) of each run
    for k in ("hub_Fz_N", "hub_Fx_N", "fl_kappa", "drive_torque_Nm"):
        ref, got = whole[k][n - 1:], then[k]
        scale = max(float(np.ptp(whole[k])), 1e-9)
        # within 0.2 %: the start's accelerations are recomputed (generalized-alpha's algorithmic ones
        # are not part of the state), which the hub force (m a of the wheel) sees
        assert float(abs(got - ref).max()) < 2e-3 * scale, k


def test_what_a_step_keeps_of_its_converged_state_does_not_outlive_the_run():
    """The tyres keep the node outputs read after a step for the next one (the same state); after the
    run the state is the caller's: set from outside, the tyres read it (Exudyn's own outputs)."""
    import exudyn as exu
    nonuni = named_nonuniformity("runout", load_tyre(TYRE), None)
    car = RollingCar(tyre=TYRE, nonuniformity=nonuni, preload=_preload("unloaded"))
    car.run(80.0, 0.02)
    earlier = car.get_state()
    car.run(80.0, 0.02, initial_state=earlier)
    sysd = car.mbs.systemData
    sysd.SetSystemState([list(map(float, v)) for v in earlier.system], configuration=exu.ConfigurationType.Current)
    coord, rate = exu.OutputVariableType.Coordinates, exu.OutputVariableType.Coordinates_t
    for t in car.tyres.values():
        assert t.spin_rate(car.mbs) == float(car.mbs.GetNodeOutput(t.spin_node, rate))
        assert t.rim_spin_rate(car.mbs) == float(car.mbs.GetNodeOutput(t.rim.spin_node, rate))
        assert t.spin_angle(car.mbs) == float(car.mbs.GetNodeOutput(t.spin_node, coord))
    fl, out = car.tyres["fl"], car.mbs.GetNodeOutput
    r = contact_frame(out(fl.wheel_node, exu.OutputVariableType.Position).tolist(),
                      out(fl.wheel_node, exu.OutputVariableType.RotationMatrix).tolist())[4]
    assert fl.vertical(car.mbs) == fl.law.radial_force(float(out(fl.spin_node, coord)), r)


def test_a_record_of_some_channels_is_those_of_the_whole_record():
    """``record``: the channels asked for (with at most their group) are recorded, equal to a whole
    record's, and the groups not asked for are left out (they cost output calls every step)."""
    nonuni = named_nonuniformity("runout", load_tyre(TYRE), None)
    whole = RollingCar(tyre=TYRE, nonuniformity=nonuni, preload=_preload("unloaded")).run(80.0, 0.03)
    asked = ("hub_Fz_N", "fl_phi_rad", "y_m", "rack_ay_rel_mps2")
    part = RollingCar(tyre=TYRE, nonuniformity=nonuni, preload=_preload("unloaded")).run(80.0, 0.03, record=asked)
    assert set(asked) <= set(part.channels) < set(whole.channels)
    for k in part.channels:
        assert np.array_equal(part[k], whole[k]), k
    for k in ("rr_Fz_N", "fr_phi_rad", "steering_torque_Nm", "v_wheels_mps", "fl_steer_rad", "delta_sw_rad"):
        assert k in whole.channels and k not in part.channels, k


def _centred_car():
    """The car with its body CoG moved onto the centre line: mirror-symmetric (the data's lateral
    CoG offset, implied by the tabled corner weights, makes the real one pull)."""
    car = load_vehicle()
    m = car.unloaded
    return replace(car, unloaded=replace(m, body_cog_m=(m.body_cog_m[0], 0.0, m.body_cog_m[2])))


def test_cars_of_the_same_sets_share_their_standing_car_a_changed_set_does_not():
    """The standing car (static equilibrium on point springs) is built once per process for the same
    vehicle, case and tyre set whatever the non-uniformity; a vehicle changed with dataclasses.replace
    (same content_hash) gets its own, with its own corner loads."""
    pre = _preload("unloaded")
    a = RollingCar(tyre=TYRE, preload=pre)
    b = RollingCar(tyre=TYRE, preload=pre, nonuniformity=named_nonuniformity("runout", load_tyre(TYRE), None))
    c = RollingCar(vehicle=_centred_car(), tyre=TYRE, preload=pre)
    assert a._standing is b._standing and a.settled == b.settled
    assert c._standing is not a._standing
    assert c.settled["fl_load_N"] - c.settled["fr_load_N"] != pytest.approx(a.settled["fl_load_N"] - a.settled["fr_load_N"])


def test_free_rolling_car_keeps_weight_speed_and_line():
    """No drive, no brake, no drag or rolling resistance in the model: the symmetric car rolls on at its
    speed (momentum), the tyres carry its weight, and it stays on its line."""
    car = RollingCar(vehicle=_centred_car())
    res = car.run(60.0, 1.5, drive=False)
    late = res["time"] > 0.5
    fz = sum(res[f"{c}_Fz_N"] for c in ("fl", "fr", "rl", "rr"))
    mass = car.fv.builder.total_mass_kg
    assert np.mean(fz[late]) == pytest.approx(mass * G, rel=5e-3)
    assert abs(res["vx_mps"][-1] - 60 / 3.6) < 0.01
    assert abs(res["y_m"][-1] - res["y_m"][0]) < 0.01 and abs(res["yaw_rad"][-1]) < 1e-3


def test_step_halving_runout_80kmh(runout_80):
    """The tyre's horizontal forces are staggered (first order in the step): at 80 km/h halving the
    step from the physics (the tyre's lag time for runout) moves the hub force amplitudes by < 2 % (the
    reduced form of tests/integration/test_car_step_halving.py)."""
    fine = straight_run(TYRE, named_nonuniformity("runout", load_tyre(TYRE), None), 80.0,
                        step_s=runout_80["step_s"] / 2)
    for k in ("Fx_amp_N", "Fz_amp_N"):
        assert fine[k] == pytest.approx(runout_80[k], rel=0.02), k


def test_car_is_stable_at_150_kmh():
    """A production car is directionally stable at 150 km/h: after a 0.2 s side-force pulse on the body
    the yaw-rate oscillation dies out (no weave). A failure here points at the suspension data
    (rear compliance or roll steer from the K&C tuning), not at this test."""
    car = RollingCar(vehicle=_centred_car())

    def gust(t, state):
        return (1500.0 if 0.3 <= t < 0.5 else 0.0), 0.0

    res = car.run(150.0, 4.0, chassis_load=gust, record_every=5)
    t, r = res["time"], res["yaw_rate_radps"]
    early = np.ptp(r[(t > 0.5) & (t < 1.5)])
    late = np.ptp(r[t > 3.0])
    assert early > 1e-3
    assert late < 0.2 * early, f"yaw-rate swing {late:.4f} rad/s 2.5 s after the pulse vs {early:.4f} just after"


def test_ring_car_carries_its_weight():
    """The rigid ring on the front left takes its mass from the wheel: the four contact forces still
    carry the car's weight (static load balance), and the ring's contact the front-left corner load."""
    car = RollingCar(vehicle=_centred_car(), tyre_models={"fl": "rigid_ring"})
    res = car.run(60.0, 1.0, drive=False)
    late = res["time"] > 0.5
    fz = sum(res[f"{c}_Fz_N"] for c in ("fl", "fr", "rl", "rr"))
    assert np.mean(fz[late]) == pytest.approx(car.fv.builder.total_mass_kg * G, rel=5e-3)
    assert np.mean(res["fl_Fz_N"][late]) == pytest.approx(car.settled["fl_load_N"], rel=5e-3)


def test_ring_car_over_single_point_car_as_on_the_fixed_axle(runout_80):
    """Rigid ring on the front left against the single-point tyre, 0.9 mm runout at 80 km/h: the hub
    force amplitudes change by the ratio the fixed-axle rig gives for the same tyre (an independent
    model: ring/single point 1.31 in Fx, 1.02 in Fz there), and Fz by less than 15 %."""
    from nu_exudyn import ContactLaw, steady_rolling
    tyre = load_tyre(TYRE)
    nonuni = named_nonuniformity("runout", tyre, None)
    ring = straight_run(TYRE, nonuni, 80.0, tyre_model="rigid_ring")
    assert ring["periodic"] and not ring["lift_off"]
    assert ring["Fz_amp_N"] == pytest.approx(runout_80["Fz_amp_N"], rel=0.15)
    law = ContactLaw(tyre, nonuni)
    axle = {tm: steady_rolling(law, tyre.Iw_nonuniformity_kgm2, 80.0 / 3.6, tyre_model=tm)
            for tm in ("single_point", "rigid_ring")}
    for k in ("Fx", "Fz"):
        axle_ratio = axle["rigid_ring"][f"{k}_pp_N"] / axle["single_point"][f"{k}_pp_N"]
        assert ring[f"{k}_amp_N"] / runout_80[f"{k}_amp_N"] == pytest.approx(axle_ratio, rel=0.05), k


def test_unknown_corner_for_a_tyre_body():
    from nu_exudyn.errors import InputError
    with pytest.raises(InputError, match="unknown corner"):
        RollingCar(tyre_models={"front": "rigid_ring"})


def _fast_spin(res, a, b):
    """rms of the front-left spin rate's content above 50 Hz (the ring's ~117 Hz spin / slip mode) over [a, b) s"""
    t, om = res["time"], res["fl_Omega_radps"]
    x = om[(t >= a) & (t < b)]
    X = np.fft.rfft(x - x.mean())
    X[np.fft.rfftfreq(x.size, t[1] - t[0]) < 50.0] = 0.0
    return float(np.sqrt(np.mean(np.fft.irfft(X, x.size) ** 2)))


def _ring_car_run(speed_kmh, t_end_s, step_s, spin=True, speed=True):
    car = RollingCar(tyre=TYRE, preload=_preload("unloaded"), tyre_models={"fl": "rigid_ring"})
    for tyre in car.tyres.values():
        tyre.implicit_spin, tyre.implicit_speed = spin, speed
    rolling = speed_kmh / 3.6 / car.tyres["fl"].law.re0_m
    return car.run(speed_kmh, t_end_s, step_s=step_s, record=("fl_Omega_radps",)), rolling


@pytest.mark.parametrize("speed_kmh, t_end_s, partial", [(5.0, 0.5, "fully staggered"), (1.0, 1.0, "spin only")])
def test_ring_car_rolls_at_the_step_of_its_staggering_limit(speed_kmh, t_end_s, partial):
    """Issue 15: the ring's spin / slip mode (~117 Hz) under the car's slip update, whose longitudinal
    force depends implicitly on the end-of-step spin rate and wheel-centre speed. At the ring car's step
    (rigs.full_vehicle.car_step: the cap, 2 ms, at 5 km/h, where nothing excites the ring's modes; the
    cap at 1 km/h) and at the mode rule's 0.625 ms (where the excitation reaches the modes) the car
    rolling from its start keeps the ring spinning at V / re (the rolling kinematics, not the
    implementation's output) with its fast content decaying. At 0.625 ms the fully staggered update (Fx
    behind the spin rate by a step: it needed 0.16 ms at 5 km/h) grows it, and so does the update with
    only the spin rate implicit at 1 km/h (the ring's x velocity matters too). (At 2 ms the integrator's
    own dissipation at the ~117 Hz mode, omega h = 1.5, hides the growth: 1.7x, not a test of the update.)"""
    from nu_exudyn.rigs.full_vehicle import MAX_STEP_S, STEPS_PER_MODE, body_step, car_step, highest_mode_hz
    from nu_exudyn.models.tyre_body import tyre_body
    sigma = tyre_body("rigid_ring", load_tyre(TYRE)).law.constants.sigma
    V = speed_kmh / 3.6
    mode_hz = highest_mode_hz(TYRE, "rigid_ring")
    h = car_step(math.inf, 1, mode_hz, sigma / V, body_step(TYRE, "rigid_ring", speed_kmh)) \
        if speed_kmh > 1.0 else MAX_STEP_S
    assert h == MAX_STEP_S
    h_mode = 1.0 / mode_hz / STEPS_PER_MODE
    assert h_mode >= 0.6e-3
    early, late = (0.1 * t_end_s, 0.3 * t_end_s), (0.8 * t_end_s, t_end_s)
    for step in (h, h_mode):
        new, rolling = _ring_car_run(speed_kmh, t_end_s, step)
        # within the slow start transient of the spin-slip loop (its decay V / sigma is 3.4 1/s at 1 km/h)
        assert abs(new["fl_Omega_radps"][-1] / rolling - 1.0) < 5e-3, step
        assert _fast_spin(new, *late) < 0.5 * _fast_spin(new, *early), step
    other, _ = _ring_car_run(speed_kmh, t_end_s, h_mode, spin=partial == "spin only", speed=False)
    assert _fast_spin(other, *late) > 5 * _fast_spin(other, *early), partial


def test_step_bound_of_a_tyre_body():
    """Neither tyre body adds a bound of its own to the car's step any more (the implicit Fx, see
    models.tyre_body.TyreBody.stagger_limit_s); the rig's accuracy rules remain."""
    from nu_exudyn.rigs.full_vehicle import MAX_STEP_S, body_step
    for model in ("single_point", "rigid_ring"):
        assert [body_step(TYRE, model, v) for v in (1.0, 5.0, 20.0)] == [MAX_STEP_S] * 3, model


@pytest.mark.slow
def test_ring_car_rolls_at_20_kmh():
    """Issue 15 item 5: the ring car's 20 km/h point reaches the periodicity tolerance, and far below the
    ring's modes (80-110 Hz against a 2.8 Hz wheel) its hub Fz amplitude is the single-point car's."""
    tyre = load_tyre("radial_vehicle")
    nonuni = named_nonuniformity("runout", tyre)
    out = straight_run(tyre, nonuni, 20.0, tyre_model="rigid_ring")
    assert out["converged"] and out["Fz_periodicity_error"] <= 0.01
    assert abs(out["speed_mean_kmh"] - 20.0) < 0.05
    single = straight_run(tyre, nonuni, 20.0)
    assert out["Fz_amp_N"] == pytest.approx(single["Fz_amp_N"], rel=0.03)


def test_a_car_that_does_not_roll_is_a_failed_point_naming_its_spin(monkeypatch):
    """The guard on the shared equilibrium: a spin rate far from V / re0 (here a reversed one, as the ring car
    reached at 20 km/h when settled beyond its staggering limit) stops the point with a message naming it, not a confusing period error later."""
    import nu_exudyn.rigs.full_vehicle as fv
    tyre = load_tyre("radial_vehicle")
    real = fv.rolling_equilibrium

    def reversed_spin(*args, **kwargs):
        state, Omega, sim, wall = real(*args, **kwargs)
        return state, -Omega, sim, wall
    monkeypatch.setattr(fv, "rolling_equilibrium", reversed_spin)
    with pytest.raises(RuntimeError, match=r"did not settle to rolling at 80 km/h: front-left spin rate -"):
        straight_run(tyre, named_nonuniformity("runout", tyre), 80.0)


@pytest.mark.parametrize("decay", (0.0, 3.0, 300.0, 3000.0))
def test_lag_weights_are_the_exact_update_of_an_input_linear_over_the_step(decay):
    """The slip lag's update over h (vehicle.rolling): the start input's weight and the end input's
    (first-order hold, the implicit share of Fx) against a quadrature of the convolution
    int_0^h e^(-decay (h - s)) in(s) ds with in(s) linear from in_0 to in_1."""
    from nu_exudyn.vehicle.rolling import _end_weight, _lag_gain
    h, n = 1e-3, 20000
    s = (np.arange(n) + 0.5) * h / n
    kernel = np.exp(-decay * (h - s)) * h / n
    w1 = float(np.sum(kernel * s / h))
    w0 = float(np.sum(kernel * (1.0 - s / h)))
    assert _end_weight(decay, h) == pytest.approx(w1, rel=1e-6)
    assert _lag_gain(decay, h) - _end_weight(decay, h) == pytest.approx(w0, rel=1e-6)
