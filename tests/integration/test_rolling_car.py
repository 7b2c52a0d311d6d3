"""The full car on rolling tyres: limit cases and conservation checks (no thesis numbers here)."""
from dataclasses import replace

import numpy as np
import pytest

from nu_exudyn.params.vehicle import load_vehicle
from nu_exudyn.models.catalogue import named_nonuniformity
from nu_exudyn.params.tyre import load_tyre
from nu_exudyn.rigs.full_vehicle import straight_run
from nu_exudyn.vehicle.assembly import G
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
    assert runout_80["periodic"]
    assert abs(runout_80["speed_mean_kmh"] - 80.0) < 0.05
    assert not runout_80["lift_off"]


def _centred_car():
    """The car with its body CoG moved onto the centre line: mirror-symmetric (the data's lateral
    CoG offset, implied by the tabled corner weights, makes the real one pull)."""
    car = load_vehicle()
    m = car.unloaded
    return replace(car, unloaded=replace(m, body_cog_m=(m.body_cog_m[0], 0.0, m.body_cog_m[2])))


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


def test_halving_the_step_changes_the_amplitudes_little(runout_80):
    """The tyre's horizontal forces are staggered (first order in the step): at 80 km/h halving the
    1 ms step moves the hub force amplitudes by < 2 %."""
    fine = straight_run(TYRE, named_nonuniformity("runout", load_tyre(TYRE), None), 80.0, step_s=5e-4)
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
