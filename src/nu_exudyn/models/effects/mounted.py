"""A tyre turned on its rim: any effect, its material angle shifted by the mounting angle.

Convention (the choice of this module): a tyre mounted at angle ``a`` has at rim angle phi the material
angle phi + a at the contact, so every order-n term sin(n phi_m + p) becomes sin(n phi + p + n a), a body
load is the effect's at phi + a, and an order-n phasor turns by e^{i n a} (x = Im(X e^{i n phi})). The
lateral terms are functions of the material angle already (lateral_base): their phases turn the same way.
Not a catalogue kind: the car's corner set-up wraps the effects of a tyre it mounts at an angle.
"""
from dataclasses import dataclass
import cmath

from .base import Effect, Sinusoid
from .lateral_base import LateralEffect, LateralTerms


def _turned(terms, angle):
    return tuple(Sinusoid(t.order, t.amplitude, t.phase_rad + t.order * angle) for t in terms)


@dataclass(frozen=True)
class Mounted(Effect, LateralEffect):
    effect: Effect
    angle_rad: float = 0.0

    @property
    def loads_body(self) -> bool:
        return bool(self.effect.loads_body)

    def contact_terms(self) -> dict:
        return {ch: _turned(ts, self.angle_rad) for ch, ts in self.effect.contact_terms().items()}

    def body_load(self, phi, Omega, r):
        return self.effect.body_load(phi + self.angle_rad, Omega, r)

    def body_load_phasors(self, Omega0: float, r0: float) -> dict:
        return {n: tuple(p * cmath.exp(1j * n * self.angle_rad) for p in ps)
                for n, ps in self.effect.body_load_phasors(Omega0, r0).items()}

    def lateral(self, direction: int) -> LateralTerms:
        if not isinstance(self.effect, LateralEffect):
            return LateralTerms()
        t = self.effect.lateral(direction)
        return LateralTerms(t.fy_N, _turned(t.fy_terms, self.angle_rad), t.mz_Nm, _turned(t.mz_terms, self.angle_rad))

    def describe(self) -> str:
        return f"{self.effect.describe()} mounted at {self.angle_rad:g} rad"


def mounted(nonuniformity, angle_rad: float):
    """The non-uniformity of a tyre mounted at ``angle_rad`` (the same object at angle 0)."""
    from ..nonuniformity import Nonuniformity
    if not angle_rad:
        return nonuniformity
    return Nonuniformity(tuple(Mounted(e, float(angle_rad)) for e in nonuniformity.effects), nonuniformity.label)
