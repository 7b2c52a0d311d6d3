"""Tyre non-uniformities as hashable data: radial runout profiles and radial-stiffness variation.

Angles follow eq. 4.1: phi is the tyre rotation angle, runout rc(phi) = sum_n a_n sin(n phi + psi_n).
A sampled profile (angle, rc) is turned into its trigonometric interpolant (FFT) and tabulated on a fine
grid, so that the contact law reads value and slope by interpolation at O(1) cost per call.
"""
from dataclasses import dataclass, field
import math

import numpy as np

from ..errors import InputError

TABLE_POINTS = 4096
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


@dataclass(frozen=True)
class Nonuniformity:
    """Any combination of the non-uniformities the contact law and the rigs know.

    runout:                 free-radius variation rc(phi) (eq. 4.1)
    cfza_N_per_m, cfza_phase_rad:
                            CFz = CFz0 + CFza sin(phi + theta), theta relative to the runout (eq. 4.12)
    re_var_m, re_var_phase_rad:
                            effective-rolling-radius variation not tied to runout (e.g. tread-thickness
                            variation, left out by the thesis): re += re_var sin(phi + phase)
    unbalance_kgm, unbalance_phase_rad:
                            mass unbalance m*e at material angle alpha (the mass is at the contact when
                            phi = alpha); its centrifugal force on the wheel centre is
                            m e Omega^2 (-sin(phi - alpha), -cos(phi - alpha)) in (x forward, z up).
    """

    runout: RunoutProfile = field(default_factory=RunoutProfile)
    cfza_N_per_m: float = 0.0
    cfza_phase_rad: float = 0.0
    re_var_m: float = 0.0
    re_var_phase_rad: float = 0.0
    unbalance_kgm: float = 0.0
    unbalance_phase_rad: float = 0.0
    label: str = ""

    @staticmethod
    def first_harmonic_runout(rc_m: float, phase_rad: float = 0.0) -> "Nonuniformity":
        return Nonuniformity(runout=RunoutProfile(harmonics=(Harmonic(1, rc_m, phase_rad),)),
                             label=f"runout {rc_m * 1e3:g} mm")

    @staticmethod
    def stiffness_variation(cfza_N_per_m: float, theta_rad: float = 0.0) -> "Nonuniformity":
        return Nonuniformity(cfza_N_per_m=cfza_N_per_m, cfza_phase_rad=theta_rad,
                             label=f"CFza {cfza_N_per_m:g} N/m")

    @staticmethod
    def mass_unbalance(unbalance_kgm: float, phase_rad: float = 0.0) -> "Nonuniformity":
        return Nonuniformity(unbalance_kgm=unbalance_kgm, unbalance_phase_rad=phase_rad,
                             label=f"unbalance {unbalance_kgm * 1e3:g} g m")

    @staticmethod
    def effective_radius_variation(re_var_m: float, phase_rad: float = 0.0) -> "Nonuniformity":
        return Nonuniformity(re_var_m=re_var_m, re_var_phase_rad=phase_rad,
                             label=f"re variation {re_var_m * 1e3:g} mm")

    def unbalance_force(self, phi, Omega):
        """Centrifugal force of the unbalance on the wheel centre, (Fx, Fz) [N]; arrays or scalars."""
        if not self.unbalance_kgm:
            return 0.0 * phi, 0.0 * phi
        f = self.unbalance_kgm * Omega * Omega
        a = phi - self.unbalance_phase_rad
        return -f * np.sin(a), -f * np.cos(a)

    def __add__(self, other: "Nonuniformity") -> "Nonuniformity":
        def pick(amp, phase):
            a, b = getattr(self, amp), getattr(other, amp)
            if a and b:
                raise InputError("nonuniformity", amp, "cannot add two of this kind; give one with both")
            src = self if a else other
            return getattr(src, amp), getattr(src, phase)
        cfza, theta = pick("cfza_N_per_m", "cfza_phase_rad")
        re_var, re_phase = pick("re_var_m", "re_var_phase_rad")
        unb, unb_phase = pick("unbalance_kgm", "unbalance_phase_rad")
        a, b = self.runout, other.runout
        if a.samples_rc_m and b.samples_rc_m:
            raise InputError("nonuniformity", "runout", "cannot combine two sampled profiles")
        s = a if a.samples_rc_m else b
        runout = RunoutProfile(harmonics=a.harmonics + b.harmonics,
                               samples_angle_rad=s.samples_angle_rad, samples_rc_m=s.samples_rc_m)
        label = " + ".join(x for x in (self.label, other.label) if x)
        return Nonuniformity(runout=runout, cfza_N_per_m=cfza, cfza_phase_rad=theta, re_var_m=re_var,
                             re_var_phase_rad=re_phase, unbalance_kgm=unb, unbalance_phase_rad=unb_phase,
                             label=label)


class RunoutEvaluator:
    """rc(phi) and drc/dphi, fast for scalars: direct sums for a few harmonics, else a fine table."""

    def __init__(self, profile: RunoutProfile):
        self.terms = tuple((h.order, h.amplitude_m, h.phase_rad) for h in profile.series())
        self.tabulated = len(self.terms) > 4
        if self.tabulated:
            grid = np.arange(TABLE_POINTS + 1) * 2 * np.pi / TABLE_POINTS
            val = np.zeros_like(grid)
            der = np.zeros_like(grid)
            for n, a, p in self.terms:
                val += a * np.sin(n * grid + p)
                der += a * n * np.cos(n * grid + p)
            self._val = val.tolist()
            self._der = der.tolist()
            self._scale = TABLE_POINTS / (2 * math.pi)

    def __call__(self, phi: float) -> tuple:
        if self.tabulated:
            x = (phi % (2 * math.pi)) * self._scale
            i = min(int(x), TABLE_POINTS - 1)
            w = x - i
            v, d = self._val, self._der
            return v[i] + w * (v[i + 1] - v[i]), d[i] + w * (d[i + 1] - d[i])
        val = 0.0
        der = 0.0
        for n, a, p in self.terms:
            arg = n * phi + p
            val += a * math.sin(arg)
            der += a * n * math.cos(arg)
        return val, der

