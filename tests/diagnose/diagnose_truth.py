"""An independent truth model for the diagnosis tests: the fixed-axle tyre written out by hand.

Nothing here imports the package's contact law, linearisation or rigs: the equations of thesis
section 4.1 (with the extensions the diagnosis looks for) are typed in again and integrated by scipy,
with the rotation angle as the independent variable, so that samples fall exactly on the angles a
uniformity machine would record. Measurement noise is added afterwards.
"""
from dataclasses import dataclass
from functools import lru_cache
import csv
import math

import numpy as np
from scipy.integrate import solve_ivp

KMH = 1 / 3.6


@dataclass(frozen=True)
class Truth:
    """The tyre as it 'really' is. Harmonic runout terms are (order, amplitude_m, phase_rad)."""

    runout: tuple = ((1, 1.0e-3, 0.0),)
    cfza: float = 0.0
    cfza_phase: float = 0.0
    re_var: float = 0.0
    re_var_phase: float = 0.0
    unbalance: float = 0.0
    unbalance_phase: float = 0.0
    # model-form differences from the nominal tyre set (a real tyre never matches its data sheet)
    axle_offset_m: float = 0.0
    eta_offset: float = 0.0


@dataclass(frozen=True)
class Sheet:
    """The tyre parameters the truth model needs, read from the tyre's TOML by hand (bias-ply, Table C.1)."""

    Fz0: float = 3000.0
    CFkappa: float = 45000.0
    CFx: float = 1.0e6
    CFz: float = 190000.0
    rf0: float = 0.325
    eta: float = 0.4
    re0: float = 0.325
    Iw: float = 1.1


BIAS_PLY = Sheet()


def _rolling(truth: Truth, sheet: Sheet, V: float, n_rev: int, n_per_rev: int):
    sigma = sheet.CFkappa / sheet.CFx
    rho0 = sheet.Fz0 / sheet.CFz
    r = sheet.rf0 - rho0 - truth.axle_offset_m
    eta = sheet.eta + truth.eta_offset
    runout = truth.runout

    def forces(phi, Om, u):
        rc = sum(a * math.sin(n * phi + p) for n, a, p in runout)
        drc = sum(n * a * math.cos(n * phi + p) for n, a, p in runout)
        rho = sheet.rf0 + rc - r
        cfz = sheet.CFz + truth.cfza * math.sin(phi + truth.cfza_phase)
        Fz = cfz * rho if rho > 0 else 0.0
        re = sheet.re0 - eta * (rho - rho0) + rc + truth.re_var * math.sin(phi + truth.re_var_phase)
        dudt = -(V - Om * re) - V * u / sigma
        Fx = sheet.CFx * u
        dOm = (-r * Fx - Fz * drc) / sheet.Iw
        return Fx, Fz, dudt, dOm

    def rhs(phi, y):
        t, Om, u = y
        _, _, dudt, dOm = forces(phi, Om, u)
        return [1.0 / Om, dOm / Om, dudt / Om]

    Om0 = V / sheet.re0
    T = 2 * math.pi / Om0
    settle = max(3, math.ceil(0.8 / T))          # ~0.8 s: transients of this tyre die in ~0.2 s
    phi_rec = 2 * math.pi * (settle + np.arange(n_rev * n_per_rev) / n_per_rev)
    sol = solve_ivp(rhs, (0.0, phi_rec[-1] + 1e-9), [0.0, Om0, 0.0], t_eval=phi_rec, method="DOP853",
                    rtol=1e-9, atol=[1e-12, 1e-9, 1e-12], max_step=2 * math.pi / 90)
    if not sol.success:
        raise RuntimeError(sol.message)
    _, Om, u = sol.y
    Fx = np.empty_like(Om)
    Fz = np.empty_like(Om)
    for i, (phi, om, uu) in enumerate(zip(phi_rec, Om, u)):
        Fx[i], Fz[i], _, _ = forces(phi, om, uu)
    # the axle carries the unbalance's centrifugal force too (x forward, z up); mass at contact at phi = alpha
    f = truth.unbalance * Om ** 2
    Fx -= f * np.sin(phi_rec - truth.unbalance_phase)
    Fz -= f * np.cos(phi_rec - truth.unbalance_phase)
    angle_deg = np.tile(np.arange(n_per_rev) * 360.0 / n_per_rev, n_rev)
    return angle_deg, Fx, Fz


SPEEDS_KMH = (10.0, 30.0, 50.0, 70.0, 90.0, 110.0, 130.0, 150.0)


@lru_cache(maxsize=None)
def clean_run(truth: Truth, speeds_kmh=SPEEDS_KMH, n_rev=2, n_per_rev=360, sheet: Sheet = BIAS_PLY):
    """Noise-free samples: dict speed_kmh -> (angle_deg, Fx_N, Fz_N), each covering n_rev revolutions."""
    return {v: _rolling(truth, sheet, v * KMH, n_rev, n_per_rev) for v in speeds_kmh}


def measured_rows(clean: dict, noise_x=2.0, noise_z=4.0, seed=1, n_rev=None, speeds=None):
    """Rows (speed_kmh, angle_deg, Fx_N, Fz_N) with Gaussian sensor noise, speed blocks in file order."""
    rng = np.random.default_rng(seed)
    rows = []
    for v, (ang, fx, fz) in clean.items():
        if speeds is not None and v not in speeds:
            continue
        n = len(ang) if n_rev is None else n_rev * (len(ang) // int(np.sum(ang == 0.0)))
        fxn = fx[:n] + noise_x * rng.standard_normal(n)
        fzn = fz[:n] + noise_z * rng.standard_normal(n)
        rows.extend(zip([v] * n, ang[:n], fxn, fzn))
    return rows


def write_csv(path, rows, header=("speed_kmh", "angle_deg", "Fx_N", "Fz_N")):
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        for row in rows:
            w.writerow([f"{x:.6g}" if isinstance(x, float) else x for x in row])
    return path
