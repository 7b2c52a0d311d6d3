"""Non-uniformities as data: measured radial-force profiles (CSV) and the named catalogue.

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
from ..models.nonuniformity import Harmonic, Nonuniformity, RunoutProfile
from ..paths import vehicle_dir
from .tyre import TyreParams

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


def runout_from_force_profile(angle_rad, Fz_N, CFz_N_per_m: float, target_fz_amp_N: float | None = None) -> RunoutProfile:
    """Runout profile rc = (Fz - mean)/CFz, optionally scaled so that CFz * ptp(rc)/2 = target."""
    rc = (np.asarray(Fz_N, float) - np.mean(Fz_N)) / CFz_N_per_m
    if target_fz_amp_N is not None:
        amp = CFz_N_per_m * np.ptp(rc) / 2
        if amp <= 0:
            raise InputError("force profile", "Fz_N", "profile has no variation to scale")
        rc = rc * (target_fz_amp_N / amp)
    return RunoutProfile(samples_angle_rad=tuple(float(a) for a in angle_rad),
                         samples_rc_m=tuple(float(r) for r in rc))


def _number(src, name, entry, key, default=None):
    if key not in entry:
        if default is None:
            raise InputError(src, f"{name}.{key}", "missing key")
        return default
    v = entry[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(float(v)):
        raise InputError(src, f"{name}.{key}", f"expected a finite number, got {v!r}")
    return float(v)


def catalogue() -> dict:
    src = catalogue_dir() / "catalogue.toml"
    try:
        return tomllib.loads(src.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise InputError(src, None, f"malformed TOML ({exc})") from None


def named_nonuniformity(name: str, tyre: TyreParams, theta_rad: float | None = None) -> Nonuniformity:
    """A catalogue entry (or several joined by '+') for a tyre set; theta_rad overrides a stiffness phase."""
    cat = catalogue()
    src = catalogue_dir() / "catalogue.toml"
    total = Nonuniformity()
    for part in name.split("+"):
        part = part.strip()
        if part not in cat:
            raise InputError("nonuniformity", part, f"unknown name; known: {', '.join(cat)}")
        total = total + _entry(src, part, cat[part], tyre, theta_rad)
    return Nonuniformity(**{**total.__dict__, "label": name})


def _entry(src, name, e, tyre, theta_rad):
    kind = e.get("kind")
    if kind == "runout":
        order = int(_number(src, name, e, "order", 1))
        return Nonuniformity(runout=RunoutProfile(harmonics=(Harmonic(order, _number(src, name, e, "amplitude_mm") * 1e-3,
                                                                      math.radians(_number(src, name, e, "phase_deg", 0.0))),)))
    if kind == "stiffness_variation":
        cfza = (_number(src, name, e, "cfza_N_per_m") if "cfza_N_per_m" in e
                else _number(src, name, e, "target_fz_amp_N") / tyre.rho0_m)
        theta = theta_rad if theta_rad is not None else math.radians(_number(src, name, e, "theta_deg", 0.0))
        return Nonuniformity.stiffness_variation(cfza, theta)
    if kind == "force_profile":
        angle, fz = load_force_profile(catalogue_dir() / str(e.get("file", "")))
        target = _number(src, name, e, "target_fz_amp_N") if "target_fz_amp_N" in e else None
        return Nonuniformity(runout=runout_from_force_profile(angle, fz, tyre.CFz_N_per_m, target))
    if kind == "unbalance":
        return Nonuniformity.mass_unbalance(_number(src, name, e, "unbalance_gm") * 1e-3,
                                            math.radians(_number(src, name, e, "angle_deg", 0.0)))
    raise InputError(src, f"{name}.kind", f"unknown kind {kind!r}")
