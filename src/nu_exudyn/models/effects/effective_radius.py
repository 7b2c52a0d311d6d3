"""Effective-rolling-radius variation not tied to runout (e.g. tread-thickness variation, left out by
the thesis): re += dre sin(n phi + phase), the dre channel of the contact law (4.19).

Catalogue kind ``re_variation``: ``amplitude_mm``, ``phase_deg`` (default 0), ``order`` (default 1).
"""
from dataclasses import dataclass
import math

from .base import DRE, Effect, FitBasis, Sinusoid, register


@register
@dataclass(frozen=True)
class EffectiveRadiusVariation(Effect):
    re_var_m: float
    phase_rad: float = 0.0
    order: int = 1

    catalogue_kinds = ("re_variation",)
    fit_basis = FitBasis("effective_radius_variation", ("re_var_m", "re_var_phase_rad"), ("re_var", "mm", 1e3), 3)

    def contact_terms(self) -> dict:
        return {DRE: (Sinusoid(self.order, self.re_var_m, self.phase_rad),)} if self.re_var_m else {}

    @classmethod
    def from_catalogue(cls, entry, tyre) -> "EffectiveRadiusVariation":
        return cls(entry.number("amplitude_mm") * 1e-3, math.radians(entry.number("phase_deg", 0.0)),
                   entry.order("order"))

    @classmethod
    def from_fit(cls, p: complex) -> "EffectiveRadiusVariation":
        return cls(abs(p), math.atan2(p.imag, p.real))

    def describe(self) -> str:
        return f"re variation {self.re_var_m * 1e3:g} mm"
