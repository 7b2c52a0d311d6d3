"""Tangential (tread/belt) force variation: a longitudinal force Ft sin(n phi + phase) that the belt
exerts whatever the speed (a tread-thickness or splice variation that pushes along the road).

Not a contact input of the law (runout, stiffness and effective radius already say how those change
the slip): like the mass unbalance it is a load on the body that carries the tread (the rim of the
single-point tyre, the ring of the rigid ring). The force acts at the road, a lever arm r (the body's
centre to the road) below the spin axis, so on the body it is the force at the centre and a moment about
the spin axis, with the contact law's sign (eq. 4.11, My = -r Fx):
    (Fx, Fz, My) = (Ft sin(n phi + phase), 0, -r Ft sin(n phi + phase)),
whose order-n phasors (x = Im(X e^{i n phi})) are Fx = Ft e^{i phase}, Fz = 0, My = -r0 Ft e^{i phase};
diagnose fits p = Ft e^{i phase}. The moment matters: it turns the wheel, whose slip against the road
takes part of the force back (on a free-spinning fixed axle at low order the axle sees only a fraction of
Ft at low speed, where the spin follows quasi-statically, and nearly all of it where the spin's inertia
holds it). In the contact law the force is then a tread deflection Ft / CFx, which relaxes like the slip of
an effective-radius variation Ft (re / CFkappa + i n / CFx): on a fixed axle the two give the same forces at
every speed (tests/diagnose/test_diagnose_tangential.py), and diagnose names them together.
Catalogue kind ``tangential_force_variation``: ``amplitude_N``, ``phase_deg`` (default 0), ``order``.
"""
from dataclasses import dataclass
import cmath
import math

import numpy as np

from .base import Effect, FitBasis, register


@register
@dataclass(frozen=True)
class TangentialForceVariation(Effect):
    ft_N: float
    phase_rad: float = 0.0
    order: int = 1

    catalogue_kinds = ("tangential_force_variation",)
    fit_basis = FitBasis("tangential_force_variation", ("ft_N", "ft_phase_rad"), ("Ft", "N", 1.0), 4)

    @property
    def loads_body(self) -> bool:
        return bool(self.ft_N)

    def body_load(self, phi, Omega, r):
        f = self.ft_N * np.sin(self.order * np.asarray(phi, float) + self.phase_rad)
        return f, 0.0 * f, -r * f

    def body_load_phasors(self, Omega0: float, r0: float) -> dict:
        p = self.ft_N * cmath.exp(1j * self.phase_rad)
        return {self.order: (p, 0j, -r0 * p)} if self.ft_N else {}

    @classmethod
    def from_catalogue(cls, entry, tyre) -> "TangentialForceVariation":
        return cls(entry.number("amplitude_N"), math.radians(entry.number("phase_deg", 0.0)), entry.order("order"))

    @classmethod
    def from_fit(cls, p: complex) -> "TangentialForceVariation":
        return cls(abs(p), math.atan2(p.imag, p.real))

    def describe(self) -> str:
        return f"tangential force variation {self.ft_N:g} N (order {self.order})"
