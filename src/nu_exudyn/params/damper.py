"""Damper curves (force against extension speed) from ``vehicle/dampers/NAME.csv``.

Files: '#' comment lines (the source and, for stand-ins, why the numbers are what they are), then a
header ``velocity_mps,force_N``. Strict: the curve must pass through (0, 0), velocities must increase,
and the damper must dissipate (force has the sign of the velocity).
"""
from dataclasses import dataclass
from pathlib import Path
import bisect
import math

from ..errors import InputError
from ..paths import vehicle_dir


@dataclass(frozen=True)
class DamperCurve:
    name: str
    source_file: str
    velocity_mps: tuple
    force_N: tuple

    def force(self, v: float) -> float:
        """Damper force [N] at extension speed v [m/s]; linear inter- and extrapolation."""
        xs, ys = self.velocity_mps, self.force_N
        i = min(max(bisect.bisect_right(xs, v) - 1, 0), len(xs) - 2)
        return ys[i] + (ys[i + 1] - ys[i]) * (v - xs[i]) / (xs[i + 1] - xs[i])

    def linear_damping_Ns_per_m(self) -> float:
        """Equivalent linear rate for small motion: the mean of the bump and rebound slopes at v = 0."""
        i = self.velocity_mps.index(0.0)
        up = (self.force_N[i + 1]) / self.velocity_mps[i + 1]
        down = (self.force_N[i - 1]) / self.velocity_mps[i - 1]
        return 0.5 * (up + down)


def load_damper(name_or_path) -> DamperCurve:
    p = Path(name_or_path)
    if p.suffix != ".csv":
        p = vehicle_dir() / "dampers" / f"{name_or_path}.csv"
    if not p.exists():
        raise InputError(p, None, "damper curve file not found")
    lines = [(n, l.strip()) for n, l in enumerate(p.read_text().splitlines(), start=1)
             if l.strip() and not l.lstrip().startswith("#")]
    if not lines or lines[0][1].replace(" ", "") != "velocity_mps,force_N":
        raise InputError(p, "header", "expected the header 'velocity_mps,force_N'")
    v, f = [], []
    for n, line in lines[1:]:
        parts = line.split(",")
        try:
            a, b = (float(x) for x in parts)
        except ValueError:
            raise InputError(p, f"line {n}", f"expected two numbers, got {line!r}") from None
        if not (math.isfinite(a) and math.isfinite(b)):
            raise InputError(p, f"line {n}", "non-finite number")
        v.append(a)
        f.append(b)
    if len(v) < 3 or any(b <= a for a, b in zip(v, v[1:])):
        raise InputError(p, "velocity_mps", "need >= 3 rows with strictly increasing velocity")
    if 0.0 not in v or f[v.index(0.0)] != 0.0:
        raise InputError(p, "force_N", "the curve must pass through (0, 0)")
    for n, (a, b) in enumerate(zip(v, f)):
        if a * b < 0 or (a != 0 and b == 0):
            raise InputError(p, "force_N", f"not dissipative at velocity {a} m/s (force {b} N)")
    return DamperCurve(name=p.stem, source_file=str(p), velocity_mps=tuple(v), force_N=tuple(f))
