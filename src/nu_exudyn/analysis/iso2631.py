"""ISO 2631-1:1997 frequency weightings of whole-body vibration (Annex A) and the weighted rms a_w.

The standard defines each weighting as a cascade of analogue filters in s = j 2 pi f:

  band limiting   high-pass  s^2 / (s^2 + w1/Q1 s + w1^2), low-pass w2^2 / (s^2 + w2/Q2 s + w2^2),
                  Q1 = Q2 = 1/sqrt(2) (second-order Butterworth)
  a-v transition  (1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2)   (proportional to acceleration below f3,
                  to velocity above f4)
  upward step     (1 + s/(Q5 w5) + s^2/w5^2) / (1 + s/(Q6 w6) + s^2/w6^2) (w5/w6)^2

Wk (vertical, z) and Wd (horizontal, x and y) for a seated, standing or recumbent person; Wd has no
upward step. Parameters as tabulated for the standard's weightings (ISO 8041 restates them).

Pure numpy/scipy: the weighting of a frequency response, a digital filter for time histories
(bilinear transform of each analogue section, so sample well above the 100 Hz band limit), the
weighted rms of a time history and of a steady sum of harmonics.
"""
from dataclasses import dataclass
import math

import numpy as np

from ..errors import InputError

INF = math.inf


@dataclass(frozen=True)
class Weighting:
    name: str
    f1_hz: float      # band limit, high-pass
    f2_hz: float      # band limit, low-pass
    f3_hz: float      # a-v transition
    f4_hz: float
    Q4: float
    f5_hz: float      # upward step (inf: none)
    Q5: float
    f6_hz: float
    Q6: float
    gain: float = 1.0
    Q_band: float = 1.0 / math.sqrt(2.0)

    def sections(self) -> list:
        """[(num, den)] analogue sections, polynomials in s (descending powers), in cascade order."""
        w = {k: 2 * math.pi * getattr(self, f"f{k}_hz") for k in range(1, 7)}
        out = [([1.0, 0.0, 0.0], [1.0, w[1] / self.Q_band, w[1] ** 2]),
               ([w[2] ** 2], [1.0, w[2] / self.Q_band, w[2] ** 2])]
        if math.isfinite(w[4]):
            # (1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2), multiplied through by w4^2
            num = [w[4] ** 2 / w[3], w[4] ** 2] if math.isfinite(w[3]) else [w[4] ** 2]
            out.append((num, [1.0, w[4] / self.Q4, w[4] ** 2]))
        if math.isfinite(w[5]) and math.isfinite(w[6]):
            # the (w5/w6)^2 factor cancels the two denominators' w5^2 and w6^2
            out.append(([1.0, w[5] / self.Q5, w[5] ** 2], [1.0, w[6] / self.Q6, w[6] ** 2]))
        return out


WEIGHTINGS = {
    "Wk": Weighting("Wk", 0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91),
    "Wd": Weighting("Wd", 0.4, 100.0, 2.0, 2.0, 0.63, INF, 1.0, INF, 1.0),
}
#: which weighting ISO 2631-1 applies to which body-acceleration axis (x fore-aft, y lateral, z vertical)
AXIS_WEIGHTING = {"x": "Wd", "y": "Wd", "z": "Wk"}


def get_weighting(name) -> Weighting:
    """The weighting of a name in :data:`WEIGHTINGS`, or a :class:`Weighting` itself (another standard's
    weighting of the same structure: ISO 5349-1's Wh, :mod:`.iso5349`)."""
    if isinstance(name, Weighting):
        return name
    try:
        return WEIGHTINGS[name]
    except KeyError:
        raise InputError("ISO 2631-1 weighting", name, f"unknown; known: {', '.join(WEIGHTINGS)}") from None


def response(f_hz, name: str = "Wk"):
    """Complex frequency response W(j 2 pi f) of the weighting (arrays or scalars, f in Hz)."""
    wt = get_weighting(name)
    f = np.asarray(f_hz, dtype=float)
    s = 2j * math.pi * f
    H = np.full(f.shape, wt.gain, dtype=complex)
    for num, den in wt.sections():
        H = H * np.polyval(num, s) / np.polyval(den, s)
    return H


def magnitude(f_hz, name: str = "Wk"):
    """|W(f)|, the weighting factor (Table 3 of ISO 2631-1 lists it at one-third-octave centres)."""
    return np.abs(response(f_hz, name))


def _check_rate(fs_hz: float, wt: Weighting):
    if not (isinstance(fs_hz, (int, float)) and math.isfinite(fs_hz) and fs_hz > 2 * wt.f2_hz):
        raise InputError("ISO 2631-1 filter", "fs_hz",
                         f"sample rate {fs_hz!r} Hz must exceed twice the {wt.f2_hz:g} Hz band limit")


def digital_filter(name: str, fs_hz: float):
    """Second-order sections (scipy ``sosfilt`` form) of the weighting at sample rate ``fs_hz``.

    Each analogue section goes through the bilinear transform on its own (numerically sound); the
    frequency warping is below 1 % of |W| up to ~fs/20, so sample at 2 kHz or more for the full band.
    """
    wt = get_weighting(name)
    _check_rate(fs_hz, wt)
    rows = []
    for num, den in wt.sections():
        from scipy import signal   # here, not at import: scipy.signal costs 1.5 s in every process
        b, a = signal.bilinear(num, den, fs=fs_hz)
        b = np.concatenate([np.zeros(3 - len(b)), b]) if len(b) < 3 else b
        a = np.concatenate([np.zeros(3 - len(a)), a]) if len(a) < 3 else a
        rows.append(np.concatenate([b / a[0], a / a[0]]))
    sos = np.array(rows)
    sos[0, :3] *= wt.gain
    return sos


def weighted(a_mps2, fs_hz: float, name: str = "Wk"):
    """The frequency-weighted acceleration time history (causal filter, starts from rest)."""
    a = np.asarray(a_mps2, dtype=float)
    if a.ndim != 1 or not np.all(np.isfinite(a)):
        raise InputError("ISO 2631-1 filter", "a_mps2", "expected a finite 1-D acceleration history")
    from scipy import signal
    return signal.sosfilt(digital_filter(name, fs_hz), a)


def weighted_rms(a_mps2, fs_hz: float, name: str = "Wk", settle_s: float = 0.0) -> float:
    """a_w = rms of the weighted history (ISO 2631-1 eq. 1), after dropping the first ``settle_s``
    seconds, where the filter's start from rest still rings (the 0.4 Hz high-pass settles in ~3 s)."""
    aw = weighted(a_mps2, fs_hz, name)
    skip = int(round(settle_s * fs_hz))
    if skip >= len(aw):
        raise InputError("ISO 2631-1 filter", "settle_s", f"{settle_s:g} s leaves no samples")
    return float(np.sqrt(np.mean(aw[skip:] ** 2)))


def weighted_rms_harmonics(amplitudes_mps2, freqs_hz, name: str = "Wk") -> float:
    """a_w of a steady sum of sines: sqrt(sum (|W(f_i)| a_i)^2 / 2), amplitudes a_i at frequencies f_i
    (distinct frequencies; equal ones must be added as phasors first)."""
    amp = np.asarray(amplitudes_mps2, dtype=float)
    f = np.asarray(freqs_hz, dtype=float)
    if amp.shape != f.shape:
        raise InputError("ISO 2631-1 harmonics", "amplitudes_mps2", "amplitudes and frequencies differ in length")
    if not (np.all(np.isfinite(amp)) and np.all(np.isfinite(f)) and np.all(f >= 0)):
        raise InputError("ISO 2631-1 harmonics", "freqs_hz", "expected finite amplitudes and frequencies >= 0")
    return float(np.sqrt(np.sum((magnitude(f, name) * amp) ** 2) / 2.0))
