"""Rack-and-pinion steering (eq. 3.1) on its own: gear ratio, compliance, a steering input, a free wheel."""
import math

import exudyn as exu
import numpy as np
import pytest

from nu_exudyn.params.vehicle import load_vehicle
from nu_exudyn.vehicle.solver import static_settings
from nu_exudyn.vehicle.build import Builder
from nu_exudyn.vehicle.steering import build_rack, PINION_INERTIA_KGM2


@pytest.fixture(scope="module")
def steering():
    return load_vehicle().steering


def _rack_on_ground(steering, rack_force_N=0.0):
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    b = Builder(mbs)
    rack = build_rack(b, b.ground, steering, 0.2, (1e-3, 1e-3, 1e-3))
    b.force(rack.rack, rack.centre, (0.0, rack_force_N, 0.0))
    mbs.Assemble()
    return SC, mbs, b, rack


def _dynamic(mbs, t_end, steps):
    ss = exu.SimulationSettings()
    ss.timeIntegration.endTime = t_end
    ss.timeIntegration.numberOfSteps = steps
    ss.timeIntegration.verboseMode = 0
    ss.solution.file.write = False
    mbs.SolveDynamic(ss)


def test_dof_with_the_wheel_held_and_free(steering):
    _, mbs, _, rack = _rack_on_ground(steering)
    # rack, steering wheel, pinion: 3 motions, less the gear and the hold
    assert exu.solver.ComputeSystemDegreeOfFreedom(mbs)["degreeOfFreedom"] == 1
    rack.release()
    assert exu.solver.ComputeSystemDegreeOfFreedom(mbs)["degreeOfFreedom"] == 2


def test_held_wheel_gear_ratio_and_compliance(steering):
    """Static eq. 3.1: c (delta_sw - delta_p) = F_rack r_p, rack travel = r_p delta_p."""
    F, angle = 300.0, 0.7
    _, mbs, b, rack = _rack_on_ground(steering, rack_force_N=F)
    rack.hold_at(angle)
    assert mbs.SolveStatic(static_settings())
    rp = steering.pinion_radius_m
    c = steering.compliance_rate_rack_N_per_m * rp ** 2          # N m / rad at the pinion
    delta_p = angle + F * rp / c
    assert rack.steering_wheel_angle_rad() == pytest.approx(angle, abs=1e-9)
    assert rack.pinion_angle_rad() == pytest.approx(delta_p, rel=1e-7)
    assert b.position(rack.rack, rack.centre)[1] == pytest.approx(rp * delta_p, rel=1e-7)


def test_steering_input_through_the_hold_beyond_half_a_turn(steering):
    """delta_sw(t) from a callable: a slow ramp to 1.5 turns; the rack follows r_p delta_sw (no load)."""
    _, mbs, b, rack = _rack_on_ground(steering)
    rate = 3 * math.pi            # rad/s: 1.5 turns in 1 s
    rack.steer(lambda t: rate * t)
    _dynamic(mbs, 1.0, 500)
    assert rack.steering_wheel_angle_rad() == pytest.approx(rate, rel=1e-6)
    assert b.position(rack.rack, rack.centre)[1] == pytest.approx(steering.pinion_radius_m * rate, rel=1e-3)


def test_free_wheel_accelerates_with_the_inertia_seen_at_the_rack(steering):
    """Released, a constant rack force accelerates rack + steering wheel together: the steering wheel's
    J_sw appears at the rack as J_sw / r_p^2 (eq. 3.1 divided by r_p), the pinion's likewise."""
    F, T = 50.0, 0.3
    _, mbs, b, rack = _rack_on_ground(steering, rack_force_N=F)
    rack.release()
    _dynamic(mbs, T, 600)
    rp = steering.pinion_radius_m
    m = steering.rack_mass_kg + (steering.steering_wheel_inertia_kgm2 + PINION_INERTIA_KGM2) / rp ** 2
    # the compliance rings at ~ sqrt(c/J) (~10 Hz) about the rigid motion; its static share F r_p^2 / c
    rigid = 0.5 * F / m * T ** 2
    assert b.position(rack.rack, rack.centre)[1] == pytest.approx(rigid, rel=0.05)
    assert rack.steering_wheel_angle_rad() == pytest.approx(rigid / rp, rel=0.05)
