"""Tyre bodies without Exudyn: the registry, the ring's block matrices and the force it puts on the rim."""
import numpy as np
import pytest

from nu_exudyn import load_tyre
from nu_exudyn.errors import InputError
from nu_exudyn.models.nonuniformity import Nonuniformity
from nu_exudyn.models.tyre_body import TYRE_MODELS, RigidRing, SinglePoint, tyre_body


@pytest.fixture(scope="module")
def radial():
    return load_tyre("radial_vehicle")


def test_registry_names_and_unknown_body(radial):
    assert TYRE_MODELS == ("single_point", "rigid_ring")
    assert isinstance(tyre_body("rigid_ring", radial), RigidRing)
    assert isinstance(tyre_body("single_point", radial), SinglePoint)
    with pytest.raises(InputError, match="unknown tyre model"):
        tyre_body("flexible_ring", radial)


def test_single_point_puts_the_contact_on_the_rim(radial):
    body = tyre_body("single_point", radial, Nonuniformity.mass_unbalance(0.01))
    M, K, D = body.matrices()
    assert not (M.any() or K.any() or D.any()) and body.mass_kg == 0.0
    phi, Om = np.array([0.3, 1.2]), np.array([70.0, 70.0])
    Fx, Fz = body.contact_arrays(phi, Om, 20.0, radial.axle_height_m, 1e-4)
    rim = body.rim_force(np.zeros((3, 2)), np.zeros((3, 2)), Fx, Fz)
    np.testing.assert_allclose(rim, (Fx, Fz))
    # the unbalance is in it: m e Omega^2 in magnitude beyond the law's forces
    law = body.law.evaluate(phi, Om, 20.0, radial.axle_height_m, 1e-4)
    np.testing.assert_allclose(np.hypot(Fx - law["Fx_N"], Fz - law["Fz_N"]), 0.01 * Om ** 2, rtol=1e-9)


def test_ring_block_and_rim_force_are_the_sidewall_springs(radial):
    body = tyre_body("rigid_ring", radial)
    r = radial.rigid_ring
    M, K, D = body.matrices()
    for mat in (M, K, D):
        np.testing.assert_array_equal(mat, mat.T)
    # a rigid motion of rim and ring together strains nothing
    assert np.allclose(K @ np.array([1.0, 2.0, 3.0, 1.0, 2.0, 3.0]), 0.0)
    q = np.array([[0.0], [0.001], [0.0], [0.0005], [0.003], [0.0]])
    v = np.array([[0.0], [0.0], [0.0], [0.01], [0.0], [0.0]])
    Fx, Fz = body.rim_force(q, v, np.array([123.0]), np.array([456.0]))    # contact on the ring: not on the rim
    assert Fx[0] == pytest.approx(r.sidewall_kx_N_per_m * 0.0005 + r.sidewall_cx_Ns_per_m * 0.01)
    assert Fz[0] == pytest.approx(r.sidewall_kz_N_per_m * (0.003 - 0.001))
    # sidewall and residual contact in series: the set's radial stiffness; statically the ring lifts Fz/kz
    kz = r.sidewall_kz_N_per_m
    assert 1 / (1 / kz + 1 / body.law.constants.CFz0) == pytest.approx(radial.CFz_N_per_m)
    assert body.static_lift(radial.Fz0_N) == pytest.approx(radial.Fz0_N / kz)
