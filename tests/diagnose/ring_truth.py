"""An independent truth model that knows more than the fitter: the fixed-axle tyre with a ring.

Typed in by hand (nothing from the package): the single-point law of thesis section 4.1 on a ring that
moves vertically and twists against the rim on sidewall springs and dampers, the contact in series
with the sidewall (residual stiffness), a tyre sheet perturbed from the nominal one, runout with higher
harmonics, stiffness/effective-radius/tangential variations of any order, a mass unbalance, and sensor
noise. Integrated by scipy in the rim angle, harmonics of the last revolution by FFT -- what an HSU
machine prints (peak-to-peak per harmonic, phase of the package convention x = |X| sin(n phi + arg X)).
"""
from dataclasses import dataclass, replace
from functools import lru_cache
import csv
import math

import numpy as np
from scipy.integrate import solve_ivp

KMH = 1 / 3.6
# the slowest transient, the ring twist at ~35 Hz with zeta 0.05, is down to 1 % after ~0.45 s
SETTLE_S = 0.6


@dataclass(frozen=True)
class Ring:
    """Ring data typed from vehicle/tyres/bias_ply.toml [rigid_ring] (mass, spin inertia, sidewalls)."""

    m: float = 5.4
    I: float = 0.45
    kz: float = 1.364e6
    krot: float = 2.176e4
    cz: float = 271.4
    crot: float = 9.90
    # the ring moves fore-aft on its sidewall (the contact's residual longitudinal stiffness in series);
    # kx None: a ring that cannot move fore-aft (the contact carries the whole tyre's CFx)
    kx: float | None = 1.364e6
    cx: float = 271.4

    def scaled(self, k: float) -> "Ring":
        """Sidewall stiffness scaled by k (mode frequencies by sqrt k), damping ratio kept."""
        return replace(self, kz=self.kz * k, krot=self.krot * k, cz=self.cz * math.sqrt(k),
                       crot=self.crot * math.sqrt(k))

    def softer_vertical(self, k: float) -> "Ring":
        """Vertical sidewall stiffness scaled by k, damping ratio kept; the twist as on the sheet."""
        return replace(self, kz=self.kz * k, cz=self.cz * math.sqrt(k))

    def twist(self, k: float) -> "Ring":
        """Rotational sidewall stiffness scaled by k (the twist frequency by sqrt k), damping ratio kept."""
        return replace(self, krot=self.krot * k, crot=self.crot * math.sqrt(k))

    def twist_hz(self) -> float:
        """The ring's twist against a fixed rim, sqrt(krot / I)."""
        return math.sqrt(self.krot / self.I) / (2 * math.pi)

    def vertical_hz(self, CFz: float) -> float:
        cres = CFz * self.kz / (self.kz - CFz)
        return math.sqrt((self.kz + cres) / self.m) / (2 * math.pi)


@dataclass(frozen=True)
class Tyre:
    """The tyre as it really is. Terms are (order, amplitude, phase_rad)."""

    runout: tuple = ((1, 0.8e-3, 0.3),)
    cfza: tuple = ()                 # whole-tyre radial stiffness variation [N/m]
    re_var: tuple = ()               # [m]
    ft: tuple = ()                   # tangential tread force [N]
    unbalance: float = 0.0           # [kg m]
    unbalance_phase: float = 0.0
    ring: Ring | None = None
    # the sheet's errors: factors on CFz, CFkappa, CFx, eta, Iw (a real tyre never matches its sheet)
    sheet: tuple = (1.0, 1.0, 1.0, 1.0, 1.0)


NOMINAL = dict(Fz0=3000.0, CFkappa=45000.0, CFx=1.0e6, CFz=190000.0, rf0=0.325, eta=0.4, re0=0.325, Iw=1.1)


def _series(terms, ang):
    return sum(a * math.sin(n * ang + p) for n, a, p in terms)


def _dseries(terms, ang):
    return sum(n * a * math.cos(n * ang + p) for n, a, p in terms)


def _rolling(tyre: Tyre, V: float, n_per_rev: int = 360):
    fCz, fCk, fCx, fEta, fIw = tyre.sheet
    s = dict(NOMINAL)
    CFz, CFk, CFx, eta, Iw = s["CFz"] * fCz, s["CFkappa"] * fCk, s["CFx"] * fCx, s["eta"] * fEta, s["Iw"] * fIw
    Fz0, rf0, re0 = s["Fz0"], s["rf0"], s["re0"]
    sigma = CFk / CFx
    rho0 = Fz0 / CFz
    r = rf0 - rho0                              # the axle is set for Fz0 on the nominal loaded radius
    ring = tyre.ring
    if ring is not None:
        cres = CFz * ring.kz / (ring.kz - CFz)
        scale = (ring.kz / (ring.kz - CFz)) ** 2
        I_rim = Iw - ring.I
        if ring.kx is not None:                 # the tread on the ring: residual CFx, its relaxation length
            CFx = CFx * ring.kx / (ring.kx - CFx)
            sigma = CFk / CFx
    Om0 = V / re0

    def contact(phi_t, Om_t, z, u, xd=0.0):
        rc = _series(tyre.runout, phi_t)
        drc = _dseries(tyre.runout, phi_t)
        cfz_var = _series(tyre.cfza, phi_t)
        if ring is None:
            rho = rho0 + rc
            Fz = max((CFz + cfz_var) * rho, 0.0)
            rho_tot = rho
        else:
            rho_res = Fz0 / cres + rc - z
            Fz = max((cres + cfz_var * scale) * rho_res, 0.0)
            rho_tot = rho_res * cres / CFz
        re = re0 - eta * (rho_tot - rho0) + rc + _series(tyre.re_var, phi_t)
        dudt = -(V + xd - Om_t * re) - V * u / sigma
        Fx = CFx * u
        ft = _series(tyre.ft, phi_t)
        My = -r * (Fx + ft) - Fz * drc
        return Fx + ft, Fz, dudt, My

    if ring is None:
        def rhs(phi, y):
            t, Om, u = y
            _, _, dudt, My = contact(phi, Om, 0.0, u)
            return [1.0 / Om, My / Iw / Om, dudt / Om]
        y0 = [0.0, Om0, 0.0]
    else:
        def rhs(phi, y):
            t, Om, b, bd, z, zd, u, x, xd = y
            Fx, Fz, dudt, My = contact(phi + b, Om + bd, z, u, xd)
            tw = ring.krot * b + ring.crot * bd          # sidewall torque on the rim
            dOm = tw / I_rim
            bdd = (My - tw) / ring.I - dOm
            zdd = (Fz - Fz0 - ring.kz * z - ring.cz * zd) / ring.m
            xdd = 0.0 if ring.kx is None else (Fx - ring.kx * x - ring.cx * xd) / ring.m
            return [1.0 / Om, dOm / Om, bd / Om, bdd / Om, zd / Om, zdd / Om, dudt / Om, xd / Om, xdd / Om]
        y0 = [0.0, Om0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    T = 2 * math.pi / Om0
    settle = max(4, math.ceil(SETTLE_S / T))
    phi_rec = 2 * math.pi * (settle + np.arange(n_per_rev) / n_per_rev)
    # the tread on a fore-aft ring relaxes within ~0.2 ms (its residual relaxation length): stiff
    stiff = ring is not None and ring.kx is not None
    sol = solve_ivp(rhs, (0.0, phi_rec[-1] + 1e-9), y0, t_eval=phi_rec, method="LSODA" if stiff else "DOP853", rtol=1e-7,
                    atol=1e-11, max_step=2 * math.pi / 36)
    if not sol.success:
        raise RuntimeError(sol.message)
    Fx = np.empty(n_per_rev)
    Fz = np.empty(n_per_rev)
    for i, phi in enumerate(phi_rec):
        if ring is None:
            _, Om, u = sol.y[:, i]
            Fx[i], Fz[i], _, _ = contact(phi, Om, 0.0, u)
        else:
            _, Om, b, bd, z, zd, u, x, xd = sol.y[:, i]
            Fx[i], _, _, _ = contact(phi + b, Om + bd, z, u, xd)
            if ring.kx is not None:
                Fx[i] = ring.kx * x + ring.cx * xd            # the sidewall carries the rim
            Fz[i] = Fz0 + ring.kz * z + ring.cz * zd
    Om = sol.y[1]
    f = tyre.unbalance * Om ** 2
    Fx -= f * np.sin(phi_rec - tyre.unbalance_phase)
    Fz -= f * np.cos(phi_rec - tyre.unbalance_phase)
    return Fx, Fz


def harmonics(x, orders):
    """{n: complex X_n} with x = mean + sum Im(X_n e^{i n phi}) over one revolution of uniform samples."""
    c = np.fft.rfft(x) / len(x)
    return {n: 2j * c[n] for n in orders}


@lru_cache(maxsize=None)
def clean_phasors(tyre: Tyre, speeds_kmh: tuple, orders=(1, 2, 3)) -> dict:
    """{speed: {"Fx": {n: X}, "Fz": {n: X}}} noise-free."""
    out = {}
    for v in speeds_kmh:
        fx, fz = _rolling(tyre, v * KMH)
        out[v] = {"Fx": harmonics(fx, orders), "Fz": harmonics(fz, orders)}
    return out


def hsu_rows(clean: dict, noise_N=1.0, seed=0, phases=True, families=("RFV", "TFV"), lfv=None):
    """(header, rows) of an HSU table; complex Gaussian noise of noise_N per harmonic."""
    rng = np.random.default_rng(seed)
    orders = sorted(next(iter(clean.values()))["Fz"])
    header = ["speed_kmh"]
    for fam in families:
        for n in orders:
            header.append(f"H{n}{fam}_N")
            if phases:
                header.append(f"H{n}{fam}_phase_deg")
    if lfv is not None:
        header.append("H1LFV_N")
    rows = []
    for v, ph in clean.items():
        row = [v]
        for fam in families:
            ch = {"RFV": "Fz", "TFV": "Fx"}[fam]
            for n in orders:
                X = ph[ch][n] + noise_N * (rng.standard_normal() + 1j * rng.standard_normal()) / math.sqrt(2)
                row.append(2 * abs(X))
                if phases:
                    row.append(math.degrees(np.angle(X)))
        if lfv is not None:
            row.append(lfv)
        rows.append(row)
    return header, rows


def write(path, header, rows):
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        for r in rows:
            w.writerow([f"{x:.8g}" if isinstance(x, float) else x for x in r])
    return path
