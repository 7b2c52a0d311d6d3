"""Reference paths for the path-following driver: a circle and a polyline (e.g. the ISO 3888-1 track).

Frame: the ground plane of ISO 8855, x forward at the start, y left. A path is parameterised by arc
length ``s`` [m]; ``nearest(x, y, s_hint)`` finds the closest point and ``point(s)`` goes back. The
hint makes a polyline search local (a driver keeps to its path), so it stays fast on long paths.
"""
import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError


@dataclass(frozen=True)
class Circle:
    """Circle of ``radius_m`` about (``xc_m``, ``yc_m``), driven counter-clockwise (a left turn,
    ``direction=+1``) or clockwise (``-1``); ``s = 0`` at polar angle ``theta0_rad``."""

    radius_m: float
    xc_m: float = 0.0
    yc_m: float = 0.0
    direction: int = 1
    theta0_rad: float = -math.pi / 2

    def __post_init__(self):
        if not (isinstance(self.radius_m, (int, float)) and math.isfinite(self.radius_m) and self.radius_m > 0):
            raise InputError("Circle", "radius_m", f"must be a finite number > 0, got {self.radius_m!r}")
        if self.direction not in (1, -1):
            raise InputError("Circle", "direction", f"must be +1 or -1, got {self.direction!r}")

    @classmethod
    def through_origin(cls, radius_m, direction=1):
        """The circle a car at the origin heading +x follows for a left (+1) or right (-1) turn."""
        return cls(radius_m, 0.0, direction * radius_m, direction, -direction * math.pi / 2)

    def point(self, s: float) -> tuple:
        th = self.theta0_rad + self.direction * s / self.radius_m
        return self.xc_m + self.radius_m * math.cos(th), self.yc_m + self.radius_m * math.sin(th)

    def heading(self, s: float) -> float:
        return self.theta0_rad + self.direction * (s / self.radius_m + math.pi / 2)

    def curvature(self, s: float) -> float:
        return self.direction / self.radius_m

    def nearest(self, x: float, y: float, s_hint=None) -> tuple:
        """(s, signed lateral offset [m], positive = left of the direction of travel)."""
        th = math.atan2(y - self.yc_m, x - self.xc_m)
        dth = (th - self.theta0_rad) * self.direction
        s = self.radius_m * dth
        if s_hint is not None:
            lap = 2.0 * math.pi * self.radius_m
            s += lap * round((s_hint - s) / lap)
        rho = math.hypot(x - self.xc_m, y - self.yc_m)
        return s, self.direction * (self.radius_m - rho)

    @property
    def length_m(self):
        return math.inf


@dataclass(frozen=True)
class Polyline:
    """A path through points (``x_m``, ``y_m``) (tuples); beyond its ends it runs on straight."""

    x_m: tuple
    y_m: tuple
    _s: np.ndarray = field(init=False, compare=False, hash=False, repr=False)

    def __post_init__(self):
        x = np.asarray(self.x_m, float)
        y = np.asarray(self.y_m, float)
        if x.shape != y.shape or x.ndim != 1 or x.size < 2:
            raise InputError("Polyline", "x_m", "need two equally long sequences of at least 2 points")
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
            raise InputError("Polyline", "x_m", "points must be finite")
        seg = np.hypot(np.diff(x), np.diff(y))
        if np.any(seg <= 0.0):
            raise InputError("Polyline", "x_m", f"repeated point at index {int(np.argmin(seg)) + 1}")
        object.__setattr__(self, "x_m", tuple(x.tolist()))
        object.__setattr__(self, "y_m", tuple(y.tolist()))
        object.__setattr__(self, "_s", np.concatenate([[0.0], np.cumsum(seg)]))

    @property
    def length_m(self):
        return float(self._s[-1])

    def _segment(self, s):
        return int(np.clip(np.searchsorted(self._s, s, side="right") - 1, 0, len(self._s) - 2))

    def point(self, s: float) -> tuple:
        """The point at arc length ``s``; beyond the ends the first/last segment continues straight."""
        i = self._segment(s)
        f = (s - self._s[i]) / (self._s[i + 1] - self._s[i])
        x0, y0, x1, y1 = self.x_m[i], self.y_m[i], self.x_m[i + 1], self.y_m[i + 1]
        return x0 + f * (x1 - x0), y0 + f * (y1 - y0)

    def heading(self, s: float) -> float:
        i = self._segment(s)
        return math.atan2(self.y_m[i + 1] - self.y_m[i], self.x_m[i + 1] - self.x_m[i])

    def nearest(self, x: float, y: float, s_hint=None, window_m=20.0) -> tuple:
        """(s, signed lateral offset [m], positive = left); searches ``window_m`` around the hint."""
        if s_hint is None:
            lo, hi = 0, len(self._s) - 1
        else:
            lo = self._segment(s_hint - window_m)
            hi = min(self._segment(s_hint + window_m) + 1, len(self._s) - 1)
        px = np.asarray(self.x_m[lo:hi + 1])
        py = np.asarray(self.y_m[lo:hi + 1])
        dx, dy = np.diff(px), np.diff(py)
        seg2 = dx * dx + dy * dy
        f = ((x - px[:-1]) * dx + (y - py[:-1]) * dy) / seg2
        # beyond the first and last point the path runs on straight, so s runs on too
        f_lo, f_hi = np.zeros_like(f), np.ones_like(f)
        if lo == 0:
            f_lo[0] = -np.inf
        if hi == len(self._s) - 1:
            f_hi[-1] = np.inf
        f = np.clip(f, f_lo, f_hi)
        d2 = (x - px[:-1] - f * dx) ** 2 + (y - py[:-1] - f * dy) ** 2
        j = int(np.argmin(d2))
        s = float(self._s[lo + j] + f[j] * math.sqrt(seg2[j]))
        cross = (dx[j] * (y - py[j]) - dy[j] * (x - px[j])) / math.sqrt(seg2[j])
        return s, float(cross)


def smooth_shift(x_m, x0_m, length_m, offset_m):
    """Lateral position of a cosine lane shift: 0 before ``x0_m``, ``offset_m`` after ``x0_m + length_m``."""
    f = np.clip((np.asarray(x_m, float) - x0_m) / length_m, 0.0, 1.0)
    return offset_m * (0.5 - 0.5 * np.cos(np.pi * f))


#: ISO 3888-1 double lane change, Table 1: section lengths [m] (1 entry lane, 2 lane change, 3 side
#: lane, 4 lane change back, 5 exit lane, 6 run-out) and the lane widths as (factor, add) of the vehicle
#: width b: width = factor * b + add [m].
ISO3888_1_SECTIONS_M = (15.0, 30.0, 25.0, 25.0, 15.0, 15.0)
ISO3888_1_WIDTH = {1: (1.1, 0.25), 3: (1.2, 0.25), 5: (1.3, 0.25)}


def iso3888_1_path(vehicle_width_m, lateral_offset_m=3.5, run_in_m=50.0, step_m=0.5, direction=1):
    """Centreline polyline through the ISO 3888-1 double lane change (first shift to the left for
    ``direction=+1``), starting ``run_in_m`` before the entry gate at x = 0.

    The driver's line: lane 1's centre, a cosine shift over section 2 to lane 3's centre, a cosine
    shift back over section 4 to lane 5's centre. Lanes 1 and 5 share their right edge and lane 3's
    right edge lies ``lateral_offset_m`` to the left of it (ASSUMPTION: our reading of ISO 3888-1 Fig. 1;
    the standard's text is not among our sources, check against the edition you test to).
    """
    b = float(vehicle_width_m)
    if not (math.isfinite(b) and b > 0.0):
        raise InputError("iso3888_1_path", "vehicle_width_m", f"must be > 0, got {vehicle_width_m!r}")
    w1, w3, w5 = (f * b + a for f, a in (ISO3888_1_WIDTH[1], ISO3888_1_WIDTH[3], ISO3888_1_WIDTH[5]))
    y1 = 0.0
    y3 = direction * (lateral_offset_m + 0.5 * (w3 - w1))
    y5 = direction * 0.5 * (w5 - w1)
    l1, l2, l3, l4, l5, l6 = ISO3888_1_SECTIONS_M
    x = np.arange(-run_in_m, sum(ISO3888_1_SECTIONS_M) + run_in_m + step_m / 2, step_m)
    y = (y1 + smooth_shift(x, l1, l2, y3 - y1)
         + smooth_shift(x, l1 + l2 + l3, l4, y5 - y3))
    return Polyline(tuple(x.tolist()), tuple(y.tolist()))


def iso3888_1_gates(vehicle_width_m, lateral_offset_m=3.5, direction=1):
    """(x_start, x_end, y_centre, width) of lanes 1, 3 and 5, for drawing and for a cone-hit check."""
    b = float(vehicle_width_m)
    w1, w3, w5 = (f * b + a for f, a in (ISO3888_1_WIDTH[1], ISO3888_1_WIDTH[3], ISO3888_1_WIDTH[5]))
    l1, l2, l3, l4, l5, _ = ISO3888_1_SECTIONS_M
    return ((0.0, l1, 0.0, w1),
            (l1 + l2, l1 + l2 + l3, direction * (lateral_offset_m + 0.5 * (w3 - w1)), w3),
            (l1 + l2 + l3 + l4, l1 + l2 + l3 + l4 + l5, direction * 0.5 * (w5 - w1), w5))
