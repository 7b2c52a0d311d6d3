"""Radial-stiffness variation: CFz = CFz0 + CFza sin(n phi + theta) (eq. 4.12 for n = 1).

theta is measured in the same angle as the runout's phase. Catalogue kind ``stiffness_variation``:
``cfza_N_per_m`` or ``target_fz_amp_N`` (CFza = target / rho0, the thesis's section 5.2 rule),
``theta_deg``, ``order`` (default 1); a study's phase sweep overrides theta (``theta_rad``).
"""
from dataclasses import dataclass
import math

from .base import CFZ, Effect, FitBasis, Sinusoid, register


@register
@dataclass(frozen=True)
class StiffnessVariation(Effect):
    cfza_N_per_m: float
    theta_rad: float = 0.0
    order: int = 1

    catalogue_kinds = ("stiffness_variation",)
    fit_basis = FitBasis("radial_stiffness_variation", ("cfza_N_per_m", "cfza_phase_rad"), ("CFza", "kN/m", 1e-3), 1)

    def contact_terms(self) -> dict:
        return {CFZ: (Sinusoid(self.order, self.cfza_N_per_m, self.theta_rad),)} if self.cfza_N_per_m else {}

    @classmethod
    def from_catalogue(cls, entry, tyre) -> "StiffnessVariation":
        cfza = (entry.number("cfza_N_per_m") if entry.has("cfza_N_per_m")
                else entry.number("target_fz_amp_N") / tyre.rho0_m)
        theta = entry.overrides.get("theta_rad")
        if theta is None:
            theta = math.radians(entry.number("theta_deg", 0.0))
        return cls(cfza, theta, entry.order("order"))

    @classmethod
    def from_fit(cls, p: complex) -> "StiffnessVariation":
        return cls(abs(p), math.atan2(p.imag, p.real))

    def describe(self) -> str:
        return f"CFza {self.cfza_N_per_m:g} N/m"
