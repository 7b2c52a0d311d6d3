"""The tyre of one corner of the car: its non-uniformity, its free radius and how it sits on its rim.

A car's four tyres are never the same: each has its own effects, a free radius a few tenths of a
millimetre off the set's (wear, manufacturing) and its own mounting angle on the rim (see
:mod:`~nu_exudyn.models.effects.mounted`). :class:`CornerTyre` holds that; :func:`corner_tyre_params`
gives the tyre set of a corner whose free radius is offset.

A free-radius offset dr is a change of the whole tread circle, as a zero-order runout: the free radius
rf0 and, at the same deflection, the effective rolling radius (re0 of eq. 4.19, or every value of the
re(rho) table) grow by dr (the contact law adds a runout rc to both in the same way, eqs. 4.1, 4.19).
"""
from dataclasses import dataclass, replace
import hashlib
import math

from ..errors import InputError
from ..models.effects.mounted import mounted
from ..models.nonuniformity import Nonuniformity
from ..params.tyre import TyreParams

#: an offset beyond this [m] is no tyre-to-tyre scatter any more (it moves the wheel loads by CFz dr)
MAX_FREE_RADIUS_OFFSET_M = 0.02


@dataclass(frozen=True)
class CornerTyre:
    """``nonuniformity`` of the tyre on a corner, ``free_radius_offset_m`` against the set's rf0 and its
    ``mounting_angle_rad`` on the rim (the material angle at rim angle phi is phi + angle)."""

    nonuniformity: Nonuniformity = Nonuniformity()
    free_radius_offset_m: float = 0.0
    mounting_angle_rad: float = 0.0

    def __post_init__(self):
        if not isinstance(self.nonuniformity, Nonuniformity):
            raise InputError("corner tyre", "nonuniformity", f"not a Nonuniformity: {self.nonuniformity!r}")
        for key in ("free_radius_offset_m", "mounting_angle_rad"):
            v = getattr(self, key)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise InputError("corner tyre", key, f"expected a finite number, got {v!r}")
        if abs(self.free_radius_offset_m) > MAX_FREE_RADIUS_OFFSET_M:
            raise InputError("corner tyre", "free_radius_offset_m",
                             f"{self.free_radius_offset_m!r} m: beyond +-{MAX_FREE_RADIUS_OFFSET_M} m")

    @property
    def mounted_nonuniformity(self) -> Nonuniformity:
        return mounted(self.nonuniformity, self.mounting_angle_rad)


def corner_tyre(spec) -> CornerTyre:
    """A :class:`CornerTyre` from itself or from a bare :class:`Nonuniformity` (offset 0, angle 0)."""
    if isinstance(spec, CornerTyre):
        return spec
    if isinstance(spec, Nonuniformity):
        return CornerTyre(spec)
    raise InputError("corner tyres", "value", f"expected a CornerTyre or a Nonuniformity, got {spec!r}")


def corner_tyre_params(tyre: TyreParams, free_radius_offset_m: float) -> TyreParams:
    """The set ``tyre`` with its free radius and effective rolling radius offset by the same dr (the
    same object for dr = 0); its content hash names the offset (studies cache on it)."""
    dr = float(free_radius_offset_m)
    if not dr:
        return tyre
    table = tuple(r + dr for r in tyre.re_table_re_m) if tyre.re_table_re_m is not None else None
    digest = hashlib.sha256(f"{tyre.content_hash}|free_radius_offset_m={dr!r}".encode()).hexdigest()[:16]
    return replace(tyre, rf0_m=tyre.rf0_m + dr, r0_m=tyre.r0_m + dr, re0_m=tyre.re0_m + dr if tyre.re0_m is not None else None,
                   re_table_re_m=table, content_hash=digest)
