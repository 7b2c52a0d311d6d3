"""Mass unbalance m*e at material angle alpha (the mass is at the contact when phi = alpha).

Not a contact input: its centrifugal force acts on the body that carries it (the rim of the single-point
tyre, the ring of the rigid ring),
    m e Omega^2 (-sin(phi - alpha), -cos(phi - alpha))    in (x forward, z up), through the spin axis (My = 0),
whose first-order phasors (x = Im(X e^{i phi})) are Fx = -Omega^2 p, Fz = -i Omega^2 p, p = m e e^{-i alpha};
diagnose fits p. Catalogue kind ``unbalance``: ``unbalance_gm`` (m e in gram metre), ``angle_deg``.
"""
from dataclasses import dataclass
import cmath
import math

import numpy as np

from .base import Effect, FitBasis, wrap_angle, register


@register
@dataclass(frozen=True)
class MassUnbalance(Effect):
    unbalance_kgm: float
    phase_rad: float = 0.0

    catalogue_kinds = ("unbalance",)
    fit_basis = FitBasis("mass_unbalance", ("unbalance_kgm", "unbalance_phase_rad"), ("m e", "kg m", 1.0), 2)

    @property
    def loads_body(self) -> bool:
        return bool(self.unbalance_kgm)

    def body_load(self, phi, Omega, r):
        # the centrifugal force acts through the spin axis: no moment about it
        f = self.unbalance_kgm * Omega * Omega
        a = phi - self.phase_rad
        fx = -f * np.sin(a)
        return fx, -f * np.cos(a), 0.0 * fx

    def body_load_phasors(self, Omega0: float, r0: float) -> dict:
        p = self.unbalance_kgm * cmath.exp(-1j * self.phase_rad)
        return {1: (-Omega0 ** 2 * p, -1j * Omega0 ** 2 * p, 0j)}

    @classmethod
    def from_catalogue(cls, entry, tyre) -> "MassUnbalance":
        return cls(entry.number("unbalance_gm") * 1e-3, math.radians(entry.number("angle_deg", 0.0)))

    @classmethod
    def from_fit(cls, p: complex) -> "MassUnbalance":
        return cls(abs(p), -math.atan2(p.imag, p.real))

    @classmethod
    def fit_values(cls, p: complex) -> dict:
        # the fitted phasor is m e exp(-i alpha), see the module docstring
        return {"unbalance_kgm": float(abs(p)), "unbalance_phase_rad": wrap_angle(-math.atan2(p.imag, p.real))}

    def describe(self) -> str:
        return f"unbalance {self.unbalance_kgm * 1e3:g} g m"
