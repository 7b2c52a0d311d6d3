"""A tyre non-uniformity: a sum of effects (models/effects) plus a label, as hashable data.

Nothing here knows which effects exist: the contact law, the linear model, the rigs and diagnose ask
the sum for its contact terms per channel (rc, cfz, dre), its body load and its phasors.
The runout channel is read by interpolation in a fine table when it has many harmonics, so that the
contact law costs O(1) per call (:class:`RunoutEvaluator`).
"""
from dataclasses import dataclass, field
import math

import numpy as np

from ..errors import InputError
from .effects import CHANNELS, RC, Effect, Harmonic, RunoutProfile, Sinusoid
from .effects.effective_radius import EffectiveRadiusVariation
from .effects.runout import RadialRunout
from .effects.stiffness import StiffnessVariation
from .effects.unbalance import MassUnbalance

TABLE_POINTS = 4096

__all__ = ["Nonuniformity", "RunoutEvaluator", "Harmonic", "RunoutProfile", "Sinusoid", "TABLE_POINTS"]


@dataclass(frozen=True)
class Nonuniformity:
    """A sum of effects: ``Nonuniformity((RadialRunout.first_harmonic(1e-3), StiffnessVariation(1e4)))``.

    Effects of the same kind add (two stiffness variations are their sum: each is a term of a series).
    """

    effects: tuple = ()
    label: str = ""
    loads_body: bool = field(init=False, repr=False, compare=False, default=False)

    def __post_init__(self):
        if isinstance(self.effects, Effect):
            object.__setattr__(self, "effects", (self.effects,))
        for e in self.effects:
            if not isinstance(e, Effect):
                raise InputError("nonuniformity", "effects", f"not an effect: {e!r}")
        object.__setattr__(self, "effects", tuple(self.effects))
        # read in every call of the rigs' user functions: computed once
        object.__setattr__(self, "loads_body", any(e.loads_body for e in self.effects))

    @staticmethod
    def of(*effects, label: str = "") -> "Nonuniformity":
        return Nonuniformity(tuple(effects), label)

    # convenience spellings of the public API (rig scripts, tests); the machinery never uses them
    @staticmethod
    def first_harmonic_runout(rc_m: float, phase_rad: float = 0.0) -> "Nonuniformity":
        return Nonuniformity.of(RadialRunout.first_harmonic(rc_m, phase_rad), label=f"runout {rc_m * 1e3:g} mm")

    @staticmethod
    def stiffness_variation(cfza_N_per_m: float, theta_rad: float = 0.0) -> "Nonuniformity":
        e = StiffnessVariation(cfza_N_per_m, theta_rad)
        return Nonuniformity.of(e, label=e.describe())

    @staticmethod
    def mass_unbalance(unbalance_kgm: float, phase_rad: float = 0.0) -> "Nonuniformity":
        e = MassUnbalance(unbalance_kgm, phase_rad)
        return Nonuniformity.of(e, label=e.describe())

    @staticmethod
    def effective_radius_variation(re_var_m: float, phase_rad: float = 0.0) -> "Nonuniformity":
        e = EffectiveRadiusVariation(re_var_m, phase_rad)
        return Nonuniformity.of(e, label=e.describe())

    @property
    def is_uniform(self) -> bool:
        return not self.loads_body and not any(self.terms(ch) for ch in CHANNELS)

    def terms(self, channel: str) -> tuple:
        """All Sinusoid terms the effects add to one contact channel (rc, cfz or dre)."""
        return tuple(t for e in self.effects for t in e.contact_terms().get(channel, ()))

    def contact_phasor(self, channel: str, order: int) -> complex:
        """Sum of the order-``order`` phasors of one channel (x = Im(X e^{i n phi}))."""
        return sum((t.phasor for t in self.terms(channel) if t.order == order), 0j)

    def contact_phasors(self) -> dict:
        """{order: {channel: complex}} of all effects: the linearised model's inputs."""
        out = {}
        for e in self.effects:
            for n, chans in e.contact_phasors().items():
                d = out.setdefault(n, {})
                for ch, p in chans.items():
                    d[ch] = d.get(ch, 0j) + p
        return out

    def body_load(self, phi, Omega, r):
        """(Fx [N], Fz [N], My [N m]) of all effects on the body that carries the tread, its centre r [m]
        above the road (see :meth:`Effect.body_load`); arrays or scalars."""
        total = (0.0 * phi,) * 3
        for e in self.effects:
            if e.loads_body:
                total = tuple(a + b for a, b in zip(total, e.body_load(phi, Omega, r)))
        return total

    def body_load_phasors(self, Omega0: float, r0: float) -> dict:
        """{order: (Fx, Fz, My) complex} of the body loads in steady rolling at Omega0, the body's centre
        r0 above the road."""
        out = {}
        for e in self.effects:
            for n, ps in e.body_load_phasors(Omega0, r0).items():
                out[n] = tuple(a + b for a, b in zip(out.get(n, (0j, 0j, 0j)), ps))
        return out

    def __add__(self, other: "Nonuniformity") -> "Nonuniformity":
        label = " + ".join(x for x in (self.label, other.label) if x)
        return Nonuniformity(self.effects + other.effects, label)


class RunoutEvaluator:
    """rc(phi) and drc/dphi, fast for scalars: direct sums for a few harmonics, else a fine table.

    ``terms``: the rc channel's Sinusoid terms (or a RunoutProfile).
    """

    def __init__(self, terms):
        if isinstance(terms, RunoutProfile):
            terms = RadialRunout(terms).contact_terms().get(RC, ())
        self.terms = tuple((t.order, t.amplitude, t.phase_rad) for t in terms)
        self.tabulated = len(self.terms) > 4
        if self.tabulated:
            grid = np.arange(TABLE_POINTS + 1) * 2 * np.pi / TABLE_POINTS
            val = np.zeros_like(grid)
            der = np.zeros_like(grid)
            for n, a, p in self.terms:
                val += a * np.sin(n * grid + p)
                der += a * n * np.cos(n * grid + p)
            self._val = val.tolist()
            self._der = der.tolist()
            self._scale = TABLE_POINTS / (2 * math.pi)

    def __call__(self, phi: float) -> tuple:
        if self.tabulated:
            x = (phi % (2 * math.pi)) * self._scale
            i = min(int(x), TABLE_POINTS - 1)
            w = x - i
            v, d = self._val, self._der
            return v[i] + w * (v[i + 1] - v[i]), d[i] + w * (d[i + 1] - d[i])
        val = 0.0
        der = 0.0
        for n, a, p in self.terms:
            arg = n * phi + p
            val += a * math.sin(arg)
            der += a * n * math.cos(arg)
        return val, der
