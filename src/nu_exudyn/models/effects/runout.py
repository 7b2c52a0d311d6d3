"""Radial runout: the free radius varies as rc(phi) (eq. 4.1), a harmonic series or samples.

rc(phi) = sum_n a_n sin(n phi + psi_n). A sampled profile (angle, rc) is turned into its trigonometric
interpolant (FFT); the contact law tabulates long series (models.nonuniformity.RunoutEvaluator).
Catalogue kinds: ``runout`` (one harmonic: amplitude_mm, order, phase_deg) and ``force_profile`` (a
measured radial-force CSV turned into runout by dividing by CFz, thesis section 5.3).
Diagnose uses runout as its baseline (every harmonic of the low-speed Fz is runout), not as a candidate.
"""
from dataclasses import dataclass, field
import math

import numpy as np

from ...errors import InputError
from .base import RC, Effect, Sinusoid, register

MAX_SAMPLED_ORDER = 64


@dataclass(frozen=True)
class Harmonic:
    """One runout harmonic: amplitude_m * sin(order * phi + phase_rad)."""

    order: int
    amplitude_m: float
    phase_rad: float = 0.0


@dataclass(frozen=True)
class RunoutProfile:
    """A free-radius variation rc(phi): a harmonic series, or samples (angle_rad, rc_m) over a revolution."""

    harmonics: tuple = ()
    samples_angle_rad: tuple = ()
    samples_rc_m: tuple = ()

    def __post_init__(self):
        for h in self.harmonics:
            if not isinstance(h, Harmonic) or h.order < 1:
                raise InputError("runout", "harmonics", f"bad harmonic {h!r} (order must be >= 1)")
        if len(self.samples_angle_rad) != len(self.samples_rc_m):
            raise InputError("runout", "samples", "angles and radii differ in length")

    @property
    def is_zero(self) -> bool:
        return not self.samples_rc_m and all(h.amplitude_m == 0.0 for h in self.harmonics)

    def series(self) -> tuple:
        """The profile as a tuple of Harmonic (sampled profiles via their FFT, mean removed)."""
        if not self.samples_rc_m:
            return tuple(h for h in self.harmonics if h.amplitude_m != 0.0)
        return self.harmonics + _harmonics_of_samples(self.samples_angle_rad, self.samples_rc_m)

    def scaled(self, factor: float) -> "RunoutProfile":
        return RunoutProfile(
            harmonics=tuple(Harmonic(h.order, h.amplitude_m * factor, h.phase_rad) for h in self.harmonics),
            samples_angle_rad=self.samples_angle_rad,
            samples_rc_m=tuple(r * factor for r in self.samples_rc_m))


def _harmonics_of_samples(angle, rc) -> tuple:
    """Harmonics of a sampled periodic profile: periodic linear interpolation onto a uniform grid, FFT."""
    angle = np.asarray(angle, float)
    rc = np.asarray(rc, float)
    n = 1024
    grid = np.arange(n) * 2 * np.pi / n
    values = np.interp(grid, angle, rc, period=2 * np.pi)
    spec = np.fft.rfft(values) / n
    out = []
    for k in range(1, min(MAX_SAMPLED_ORDER, n // 2 - 1) + 1):
        c = spec[k]
        amp = 2 * abs(c)
        if amp > 0:
            # 2 Re(c e^{ik phi}) = amp cos(k phi + arg c) = amp sin(k phi + arg c + pi/2)
            out.append(Harmonic(k, float(amp), float(np.angle(c) + np.pi / 2)))
    return tuple(out)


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


@register
@dataclass(frozen=True)
class RadialRunout(Effect):
    """A free-radius variation rc(phi): contributes to the rc channel (and so to drc/dphi)."""

    profile: RunoutProfile = field(default_factory=RunoutProfile)

    catalogue_kinds = ("runout", "force_profile")

    @staticmethod
    def first_harmonic(rc_m: float, phase_rad: float = 0.0) -> "RadialRunout":
        return RadialRunout(RunoutProfile(harmonics=(Harmonic(1, rc_m, phase_rad),)))

    @staticmethod
    def of_orders(phasors) -> "RadialRunout":
        """Runout with the complex amplitude phasors[j] at order j + 1 (zero orders kept out)."""
        return RadialRunout(RunoutProfile(harmonics=tuple(
            Harmonic(j + 1, abs(p), math.atan2(p.imag, p.real)) for j, p in enumerate(phasors))))

    def contact_terms(self) -> dict:
        series = self.profile.series()
        return {RC: tuple(Sinusoid(h.order, h.amplitude_m, h.phase_rad) for h in series)} if series else {}

    @classmethod
    def from_catalogue(cls, entry, tyre) -> "RadialRunout":
        if entry.entry.get("kind") == "force_profile":
            angle, fz = entry.profile("file")
            target = entry.number("target_fz_amp_N") if entry.has("target_fz_amp_N") else None
            return cls(runout_from_force_profile(angle, fz, tyre.CFz_N_per_m, target))
        return cls(RunoutProfile(harmonics=(Harmonic(entry.order("order"), entry.number("amplitude_mm") * 1e-3,
                                                     math.radians(entry.number("phase_deg", 0.0))),)))

    def describe(self) -> str:
        return f"runout {len(self.profile.series())} harmonics"
