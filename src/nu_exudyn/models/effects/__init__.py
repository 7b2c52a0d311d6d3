"""Non-uniformity effects, one module each (see base.Effect for the interface).

Every module in this package is imported here, so an effect registers itself just by existing:
adding an effect is one module (plus a catalogue row if the catalogue should name it).
"""
import importlib
import pkgutil

from .base import (CFZ, CHANNELS, DRE, RC, CatalogueEntry, Effect, FitBasis, Sinusoid, catalogue_kinds,
                   effect_for_kind, fitted_effects, register)
from .runout import Harmonic, RadialRunout, RunoutProfile, runout_from_force_profile

for _m in sorted(m.name for m in pkgutil.iter_modules(__path__)):
    if _m != "base":
        importlib.import_module(f"{__name__}.{_m}")

__all__ = ["CFZ", "CHANNELS", "DRE", "RC", "CatalogueEntry", "Effect", "FitBasis", "Sinusoid",
           "catalogue_kinds", "effect_for_kind", "fitted_effects", "register", "Harmonic", "RadialRunout",
           "RunoutProfile", "runout_from_force_profile"]
