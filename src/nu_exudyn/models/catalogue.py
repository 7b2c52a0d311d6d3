"""Named non-uniformities: a catalogue entry (vehicle/nonuniformity/catalogue.toml) -> effects.

The file is read by :mod:`nu_exudyn.params.nonuniformity_data`; each entry's ``kind`` names the effect
module that builds it (models/effects registers them by kind), so a new effect needs no edit here.
"""
from ..errors import InputError
from ..params import nonuniformity_data as data
from ..params.tyre import TyreParams
from .effects import CatalogueEntry, catalogue_kinds, effect_for_kind
from .nonuniformity import Nonuniformity


def named_nonuniformity(name: str, tyre: TyreParams, theta_rad: float | None = None) -> Nonuniformity:
    """A catalogue entry (or several joined by '+') for a tyre set; theta_rad overrides a stiffness phase.

    Each entry's ``kind`` names the effect that reads it (models/effects registers them by kind)."""
    cat = data.catalogue()
    src = data.catalogue_dir() / "catalogue.toml"
    overrides = {} if theta_rad is None else {"theta_rad": theta_rad}
    effects = []
    for part in name.split("+"):
        part = part.strip()
        if part not in cat:
            raise InputError("nonuniformity", part, f"unknown name; known: {', '.join(cat)}")
        e = cat[part]
        if not isinstance(e, dict):
            raise InputError(src, part, "expected a table")
        cls = effect_for_kind(e.get("kind"))
        if cls is None:
            raise InputError(src, f"{part}.kind", f"unknown kind {e.get('kind')!r}; known: {', '.join(catalogue_kinds())}")
        effects.append(cls.from_catalogue(CatalogueEntry(src, part, e, data.catalogue_dir(), overrides, data.load_force_profile), tyre))
    return Nonuniformity(tuple(effects), name)
