"""The Effect interface: what one tyre non-uniformity tells the contact law, the rigs, the linear model,
the catalogue and diagnose.

An effect speaks to the contact law through three channels, each a sum of sinusoids in the rotation
angle phi (a sampled profile is first turned into its harmonics):
    rc   free-radius variation [m] (its slope drc/dphi follows from the same terms)     eq. 4.1
    cfz  radial-stiffness variation [N/m], added to CFz0                                 eq. 4.12
    dre  effective-rolling-radius variation not tied to runout [m]                       (4.19)
A term ``Sinusoid(n, a, p)`` is a sin(n phi + p); its order-n phasor is a e^{ip} (x = Im(X e^{i n phi})),
which is all the linearised model needs. An effect that is not a contact input (the mass unbalance, the
tangential tread force) gives a load on the body that carries the tread instead, with its phasors for the
linear model: forces (Fx, Fz) at the body's centre and a moment My about its spin axis, positive as the
spin, with the sign of the contact law's My (eq. 4.11: a force F along x at the road gives My = -r F).

Subclasses are frozen dataclasses (hashable: they are part of a study's cache key) and register
themselves with :func:`register`; the catalogue kinds they answer to are class data.
"""
from typing import ClassVar, NamedTuple
import math
from pathlib import Path

from ...errors import InputError

RC, CFZ, DRE = "rc", "cfz", "dre"
CHANNELS = (RC, CFZ, DRE)


class Sinusoid(NamedTuple):
    """amplitude * sin(order * phi + phase_rad), amplitude in the channel's unit."""

    order: int
    amplitude: float
    phase_rad: float = 0.0

    @property
    def phasor(self) -> complex:
        return self.amplitude * complex(math.cos(self.phase_rad), math.sin(self.phase_rad))


class FitBasis(NamedTuple):
    """How diagnose fits an effect: one first-harmonic complex amplitude p per effect.

    name:    the candidate's name in diagnosis.json (e.g. ``radial_stiffness_variation``)
    keys:    (amplitude key, phase key) of the fitted parameters
    shown:   (label, unit, scale) for the diagnosis text
    rank:    place among the candidates (smaller first)
    """

    name: str
    keys: tuple
    shown: tuple
    rank: int


class CatalogueEntry:
    """One named catalogue block, with validation that names the file and the key."""

    def __init__(self, src, name: str, entry: dict, directory: Path, overrides: dict, load_profile):
        self.src, self.name, self.entry, self.directory = src, name, entry, Path(directory)
        self.overrides = overrides
        self._load_profile = load_profile

    def number(self, key: str, default: float | None = None) -> float:
        if key not in self.entry:
            if default is None:
                raise InputError(self.src, f"{self.name}.{key}", "missing key")
            return default
        v = self.entry[key]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(float(v)):
            raise InputError(self.src, f"{self.name}.{key}", f"expected a finite number, got {v!r}")
        return float(v)

    def has(self, key: str) -> bool:
        return key in self.entry

    def order(self, key: str = "order") -> int:
        v = self.number(key, 1.0)
        if v != int(v) or v < 1:
            raise InputError(self.src, f"{self.name}.{key}", f"expected a whole number >= 1, got {v!r}")
        return int(v)

    def profile(self, key: str = "file"):
        """(angle_rad, values) of the profile file the entry names, relative to the catalogue."""
        return self._load_profile(self.directory / str(self.entry.get(key, "")))


class Effect:
    """One non-uniformity effect. Override what applies; the defaults say "nothing"."""

    catalogue_kinds: ClassVar[tuple] = ()      # catalogue ``kind`` values this class reads
    fit_basis: ClassVar[FitBasis | None] = None

    # ---- contact law -----------------------------------------------------------------------------
    def contact_terms(self) -> dict:
        """{channel: tuple of Sinusoid} this effect adds to the contact law's inputs."""
        return {}

    # ---- load on the body that carries it -------------------------------------------------------
    loads_body: ClassVar[bool] = False

    def body_load(self, phi, Omega, r):
        """(Fx [N], Fz [N], My [N m]) on the body carrying the effect: forces in (x forward, z up) at its
        centre, moment about its spin axis (positive as the spin); r [m] is the body's centre to the road,
        the lever arm of a force at the contact. Arrays or scalars."""
        zero = 0.0 * phi
        return zero, zero, zero

    def body_load_phasors(self, Omega0: float, r0: float) -> dict:
        """{order: (Fx, Fz, My) complex phasors} of :meth:`body_load` in steady rolling at Omega0 with the
        body's centre at r0 above the road."""
        return {}

    # ---- linearised model ------------------------------------------------------------------------
    def contact_phasors(self) -> dict:
        """{order: {channel: complex}}: the inputs to the linearised model (from the contact terms)."""
        out = {}
        for ch, terms in self.contact_terms().items():
            for t in terms:
                d = out.setdefault(t.order, {})
                d[ch] = d.get(ch, 0.0) + t.phasor
        return out

    # ---- catalogue -------------------------------------------------------------------------------
    @classmethod
    def from_catalogue(cls, entry: CatalogueEntry, tyre) -> "Effect":
        raise InputError(entry.src, f"{entry.name}.kind", f"{cls.__name__} has no catalogue form")

    # ---- diagnose --------------------------------------------------------------------------------
    @classmethod
    def from_fit(cls, p: complex) -> "Effect":
        """The effect of first-harmonic complex amplitude p (the unknown of the least squares)."""
        raise NotImplementedError(f"{cls.__name__} is not fitted")

    @classmethod
    def fit_values(cls, p: complex) -> dict:
        """{amplitude key: |.|, phase key: rad} of the fitted amplitude p, in the effect's conventions."""
        a, ph = cls.fit_basis.keys
        return {a: float(abs(p)), ph: wrap_angle(math.atan2(p.imag, p.real))}

    def describe(self) -> str:
        return type(self).__name__


def wrap_angle(a: float) -> float:
    """a wrapped into [-pi, pi)."""
    return float((a + math.pi) % (2 * math.pi) - math.pi)


_REGISTRY: dict = {}
_KINDS: dict = {}


def register(cls):
    """Class decorator: make the effect known to the catalogue (by its kinds) and to diagnose."""
    _REGISTRY[cls.__name__] = cls
    for kind in cls.catalogue_kinds:
        if kind in _KINDS:
            raise ValueError(f"catalogue kind {kind!r} registered twice")
        _KINDS[kind] = cls
    return cls


def effect_for_kind(kind):
    return _KINDS.get(kind)


def catalogue_kinds() -> tuple:
    return tuple(_KINDS)


def fitted_effects() -> tuple:
    """Effect classes diagnose fits as candidates, in their rank order."""
    return tuple(sorted((c for c in _REGISTRY.values() if c.fit_basis is not None), key=lambda c: c.fit_basis.rank))

