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
