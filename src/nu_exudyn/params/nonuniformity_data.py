"""Non-uniformities as data files: measured radial-force profiles (CSV) and the catalogue TOML.

This module only reads and validates the files; :mod:`nu_exudyn.models.catalogue` turns a catalogue
entry into effects (the layers: params below models).

A force profile CSV has '#' comment lines, then the header ``angle_deg,Fz_N`` and one row per sample of
one revolution (angles strictly increasing within [0, 360)). It becomes a runout profile by dividing the
force variation by the tyre's nominal radial stiffness (thesis section 5.3), scaled so that the
fixed-axle radial force amplitude (half the peak-to-peak) meets a target.
"""
from pathlib import Path
import math
import tomllib

import numpy as np

from ..errors import InputError
from ..paths import vehicle_dir

MIN_SAMPLES = 8


def catalogue_dir() -> Path:
    return vehicle_dir() / "nonuniformity"


def load_force_profile(path) -> tuple:
    """(angle_rad, Fz_N) arrays from a profile CSV; errors name the file and the line."""
    path = Path(path)
    if not path.exists():
        raise InputError(path, None, "profile file not found")
    rows = [(n, l.strip()) for n, l in enumerate(path.read_text().splitlines(), start=1)
            if l.strip() and not l.lstrip().startswith("#")]
    if not rows or rows[0][1].replace(" ", "") != "angle_deg,Fz_N":
        raise InputError(path, f"line {rows[0][0] if rows else 1}", "expected the header 'angle_deg,Fz_N'")
    angles, forces = [], []
    for n, line in rows[1:]:
        parts = line.split(",")
        if len(parts) != 2:
            raise InputError(path, f"line {n}", f"expected 2 fields, got {len(parts)}")
        try:
            a, f = float(parts[0]), float(parts[1])
        except ValueError:
            raise InputError(path, f"line {n}", f"not a number: {line!r}") from None
        if not (math.isfinite(a) and math.isfinite(f)):
            raise InputError(path, f"line {n}", f"NaN or infinite value: {line!r}")
        if not 0.0 <= a < 360.0:
            raise InputError(path, f"line {n}", f"angle_deg {a:g} outside [0, 360)")
        if angles and a == angles[-1]:
            raise InputError(path, f"line {n}", f"duplicate angle {a:g} deg")
        if angles and a < angles[-1]:
            raise InputError(path, f"line {n}", f"angle {a:g} deg decreases (angles must increase)")
        angles.append(a)
        forces.append(f)
    if len(angles) < MIN_SAMPLES:
        raise InputError(path, "angle_deg", f"need at least {MIN_SAMPLES} samples, got {len(angles)}")
    gap = max(np.diff(angles + [angles[0] + 360.0]))
    if gap > 360.0 / MIN_SAMPLES:
        raise InputError(path, "angle_deg", f"samples do not cover a revolution (largest gap {gap:g} deg)")
    return np.radians(angles), np.asarray(forces)


def catalogue() -> dict:
    src = catalogue_dir() / "catalogue.toml"
    try:
        return tomllib.loads(src.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise InputError(src, None, f"malformed TOML ({exc})") from None
