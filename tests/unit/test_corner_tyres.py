"""A tyre mounted at an angle and a tyre with a free-radius offset (vehicle/corner_tyres,
models/effects/mounted), against values computed here from the unmounted effects."""
import math

import numpy as np
import pytest

from nu_exudyn.errors import InputError
from nu_exudyn.models.contact import ContactLaw
from nu_exudyn.models.effects.lateral_force_variation import LateralForceVariation
from nu_exudyn.models.effects.mounted import Mounted, mounted
from nu_exudyn.models.effects.runout import Harmonic, RadialRunout, RunoutProfile
from nu_exudyn.models.effects.tangential import TangentialForceVariation
from nu_exudyn.models.effects.unbalance import MassUnbalance
from nu_exudyn.models.lateral_contact import LateralLaw
from nu_exudyn.models.nonuniformity import Nonuniformity
from nu_exudyn.params.tyre import load_tyre
from nu_exudyn.vehicle.corner_tyres import CornerTyre, corner_tyre_params

A = 0.7        # mounting angle [rad]
PHI = np.linspace(0.0, 2 * math.pi, 64, endpoint=False)


def test_a_mounted_tyre_is_the_tyre_at_the_shifted_angle():
    """Runout (two orders), an unbalance, a tread force and an LFV mounted at A: every input at rim angle
    phi is the unmounted one's at phi + A (the laws evaluated here at both angles)."""
    runout = RadialRunout(RunoutProfile(harmonics=(Harmonic(1, 1e-3, 0.3), Harmonic(2, 4e-4, -1.0))))
    ub = MassUnbalance(0.02, 0.4)
    lfv = LateralForceVariation.of_pp({1: 60.0, 3: 20.0}, {1: 0.2})
    tread = TangentialForceVariation(40.0, -0.6)       # a body load with a moment about the axle
    plain = Nonuniformity((runout, ub, lfv, tread))
    turned = mounted(plain, A)
    tyre = load_tyre("radial_vehicle")
    law0, law1 = ContactLaw(tyre, plain), ContactLaw(tyre, turned)
    for phi in PHI:
        assert law1.inputs(phi) == pytest.approx(law0.inputs(phi + A), abs=1e-12)
    assert np.allclose(turned.body_load(PHI, 90.0, 0.3), plain.body_load(PHI + A, 90.0, 0.3))
    fy0, mz0 = LateralLaw(plain).evaluate(PHI + A)
    fy1, mz1 = LateralLaw(turned).evaluate(PHI)
    assert np.allclose(fy1, fy0) and np.allclose(mz1, mz0)
    # the body load's order-1 phasor (x = Im(X e^{i phi})) from its samples
    for p, f in zip(turned.body_load_phasors(90.0, 0.3)[1], turned.body_load(PHI, 90.0, 0.3)):
        assert p == pytest.approx(2j * np.mean(f * np.exp(-1j * PHI)), abs=1e-9)
    assert mounted(plain, 0.0) is plain
    assert isinstance(turned.effects[0], Mounted) and turned.loads_body


def test_free_radius_offset_moves_free_and_rolling_radius():
    """At the same load the offset tyre's axle sits dr higher and rolls dr larger (eqs. 4.1, 4.19: a
    zero-order runout), read from the law's Fz and du/dt here."""
    tyre = load_tyre("radial_vehicle")
    dr = 0.4e-3
    big = corner_tyre_params(tyre, dr)
    assert corner_tyre_params(tyre, 0.0) is tyre and big.content_hash != tyre.content_hash
    law0, law1 = ContactLaw(tyre), ContactLaw(big)
    r = tyre.rf0_m - tyre.rho0_m
    assert law1(0.0, 0.0, 0.0, r + dr, 0.0)[1] == pytest.approx(law0(0.0, 0.0, 0.0, r, 0.0)[1], rel=1e-12)

    def re(law, r):          # du/dt = -(V - Omega re) at u = 0
        return law(0.0, 1.0, 0.0, r, 0.0)[2]
    assert re(law1, r + dr) - re(law0, r) == pytest.approx(dr, abs=1e-12)


def test_corner_tyre_rejects_bad_input():
    with pytest.raises(InputError):
        CornerTyre(Nonuniformity(), free_radius_offset_m=float("nan"))
    with pytest.raises(InputError):
        CornerTyre(Nonuniformity(), free_radius_offset_m=0.5)
    with pytest.raises(InputError):
        CornerTyre("runout")
