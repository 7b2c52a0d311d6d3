"""The idealised ABS (nu_exudyn.vehicle.anti_lock) against a wheel written out here, whose tyre force
peaks at a slip known in closed form."""
import math

import pytest

from nu_exudyn.models.magic_formula import MagicFormulaTyre
from nu_exudyn.vehicle.anti_lock import SlipControl, peak_braking_slip

# the truth model: a quarter of a car on one wheel, the tyre's force D sin(C atan(B kappa))
B, C, MU = 12.0, 1.6, 1.0
MASS, FZ, INERTIA, RADIUS = 400.0, 3924.0, 1.0, 0.31
KAPPA_PEAK = -math.tan(math.pi / (2 * C)) / B          # where C atan(B kappa) = -pi/2


def _stop(control, torque_Nm, h=1e-4, v0=27.0):
    V, omega, t, log = v0, v0 / RADIUS, 0.0, []
    while V > 3.0 and t < 10.0:
        kappa = (omega * RADIUS - V) / V
        fx = MU * FZ * math.sin(C * math.atan(B * kappa))
        f = control.update("w", h, kappa, V) if control is not None else 1.0
        omega = max(omega + h * (-fx * RADIUS - f * torque_Nm) / INERTIA, 0.0)   # the road spins it up
        V += h * fx / MASS
        t += h
        log.append((t, kappa, fx))
    return log


def test_slip_is_held_at_the_force_peak_and_the_stop_is_friction_limited():
    log = _stop(SlipControl({"w": KAPPA_PEAK}), torque_Nm=2.0 * MU * FZ * RADIUS)
    held = [k for t, k, _ in log if t > 0.3]
    assert held and all(abs(k / KAPPA_PEAK - 1.0) < 0.1 for k in held)
    mean_fx = sum(fx for t, _, fx in log if t > 0.3) / len(held)
    assert -mean_fx == pytest.approx(MU * FZ, rel=0.02)           # the peak force: sin = 1


def test_without_the_controller_the_wheel_locks():
    log = _stop(None, torque_Nm=2.0 * MU * FZ * RADIUS)
    assert log[-1][1] == pytest.approx(-1.0, abs=1e-6)


def test_peak_slip_of_the_magic_formula_is_a_maximum_of_the_braking_force():
    mf = MagicFormulaTyre.from_file()
    for fz in (2500.0, 4000.0, 6000.0):
        k = peak_braking_slip(mf, fz)
        assert -0.4 < k < -0.02
        fx = lambda kk: mf.forces(kk, 0.0, 0.0, fz)[0]
        assert fx(k) <= fx(k - 0.01) and fx(k) <= fx(k + 0.01)


@pytest.mark.parametrize("bad", [0.0, 0.1, float("nan")])
def test_a_target_slip_that_is_not_braking_is_refused(bad):
    with pytest.raises(ValueError, match="target slip"):
        SlipControl({"fl": bad})


def test_below_the_off_speed_the_brake_is_left_alone():
    c = SlipControl({"fl": -0.1})
    assert c.update("fl", 1e-3, -1.0, 0.5) == 1.0
