"""Reference formulas written out for the tests, independent of the package (thesis eqs. 4.26, 4.27).

Imported by test modules as ``thesis_eqs`` (tests/ is on sys.path through its conftest); a uniquely
named module, because ``conftest`` names clash between test folders.
"""
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def eq427_inline(t, V, Iw):
    """Eq. 4.27 written out here from the tyre parameters, independent of nu_exudyn.models.linear."""
    sigma = t.CFkappa_N / t.CFx_N_per_m
    r0 = t.rf0_m - t.Fz0_N / t.CFz_N_per_m
    Om = V / t.re0_m
    num = -t.re0_m * t.Fz0_N * 1j + (1 - t.eta) * Om * Iw * 1j * Om
    den = -sigma * Iw * Om ** 2 + V * Iw * 1j * Om + t.re0_m * r0 * t.CFkappa_N
    return t.CFkappa_N * num / den


def eq426_inline(t, V, omega, Iw):
    sigma = t.CFkappa_N / t.CFx_N_per_m
    r0 = t.rf0_m - t.Fz0_N / t.CFz_N_per_m
    Om = V / t.re0_m
    return t.CFkappa_N * (-t.eta * Om * Iw * 1j * omega) / (
        -sigma * Iw * omega ** 2 + V * Iw * 1j * omega + t.re0_m * r0 * t.CFkappa_N)


def linkage_steering_ratio(car) -> float:
    """Small-angle overall steering ratio of the front linkage, written out from the hardpoints
    (independent of the rigs): the hub turns about the steering axis k (ball joint -> strut top); a tie
    rod of constant length (direction u, outer point at arm r from the axis) turns it by
    omega = u_y / (u . (k x r)) per metre of rack; the road-wheel angle is omega k_z; the steering wheel
    moves the rack by the pinion radius per radian. Left wheel, rack moving +y."""
    import numpy as np
    hp = car.front.hardpoints
    bj, top = hp.left("ball_joint"), hp.left("strut_top")
    k = (top - bj) / np.linalg.norm(top - bj)
    outer, inner = hp.left("tierod_outer"), hp.left("tierod_inner")
    u = (outer - inner) / np.linalg.norm(outer - inner)
    omega_per_m = u[1] / (u @ np.cross(k, outer - bj))
    return 1.0 / (car.steering.pinion_radius_m * omega_per_m * k[2])
