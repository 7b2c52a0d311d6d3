"""Crosswind load on a car driving through a wind zone front first (ISO 12021-1, wind generators).

The thesis applied the whole side force at the CoG at once and says that differs from the test, where
the wind acts first on the front, then the middle, then the rear (Appendix B). Here the side force is
spread evenly along the car's length and only the part of the car inside the zone is loaded, so the
load builds up front to rear on entry and fades front to rear on exit; its point of action is the
centre of the immersed part, which gives the yaw moment about the CoG.
"""
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..params._toml import take_number

AIR_DENSITY_KG_PER_M3 = 1.2  # ISO 2533 standard atmosphere, 15 degC sea level (1.225; rounded)


@dataclass(frozen=True)
class CrosswindZone:
    """``zone_start_m``, ``zone_length_m``: the wind zone along the road x; the car (length
    ``car_length_m``, its front ``front_overhang_m`` ahead of the CoG) is fully immersed with side
    force ``side_force_N`` (positive = towards +y, wind blowing from the right)."""

    zone_start_m: float
    zone_length_m: float
    side_force_N: float
    car_length_m: float
    front_overhang_m: float

    def __post_init__(self):
        for name in ("zone_start_m", "zone_length_m", "side_force_N", "car_length_m", "front_overhang_m"):
            take_number("CrosswindZone", name, getattr(self, name))
        if self.zone_length_m <= 0.0 or self.car_length_m <= 0.0:
            raise InputError("CrosswindZone", "zone_length_m", "zone and car lengths must be > 0")

    def load(self, x_cog_m):
        """(F_y [N], M_z about the CoG [N m]) with the CoG at road position ``x_cog_m`` (arrays ok)."""
        x = np.asarray(x_cog_m, float)
        front = x + self.front_overhang_m
        rear = front - self.car_length_m
        lo = np.maximum(rear, self.zone_start_m)
        hi = np.minimum(front, self.zone_start_m + self.zone_length_m)
        wet = np.clip(hi - lo, 0.0, None)
        fy = self.side_force_N * wet / self.car_length_m
        arm = np.where(wet > 0.0, 0.5 * (lo + hi) - x, 0.0)
        if fy.ndim == 0:
            return float(fy), float(fy * arm)
        return fy, fy * arm


def side_force_N(wind_speed_mps, side_area_m2, side_force_coefficient, air_density=AIR_DENSITY_KG_PER_M3):
    """Static side force 0.5 rho v_w^2 A c_y of a wind blowing square to the road."""
    return 0.5 * air_density * wind_speed_mps ** 2 * side_area_m2 * side_force_coefficient
