"""ISO 5349-1:2001 hand-arm vibration: the frequency weighting Wh (Annex A) and the weighted rms a_hw.

The standard defines Wh as ISO 2631-1 defines its weightings (:mod:`.iso2631`): a cascade of analogue
filters in s = j 2 pi f, with (ISO 5349-1:2001, Annex A, Table A.1; ISO 8041 restates them)

  band limiting   high-pass  s^2 / (s^2 + w1/Q1 s + w1^2), low-pass w2^2 / (s^2 + w2/Q2 s + w2^2),
                  f1 = 6.310 Hz, f2 = 1258.9 Hz, Q1 = Q2 = 1/sqrt(2) (second-order Butterworth)
  weighting       (1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2),  f3 = f4 = 15.915 Hz, Q4 = 0.64, K = 1
                  (proportional to acceleration below ~16 Hz, to velocity above: |Wh| ~ f4 / f)

with no upward step. The sections, the frequency response and the digital filter are those of
:mod:`.iso2631` (one implementation of the cascade); this module holds Wh's parameters and the
hand-arm names. Note: the 1258.9 Hz band limit asks for a sample rate above 2.5 kHz for the time-domain
filter; a steady sum of wheel-order harmonics (the car's periodic state) is weighted exactly at any rate
by :func:`weighted_rms_harmonics`.

Applied here to the steering wheel's rotational acceleration times the rim radius (the tangential
acceleration the hands feel; ISO 5349-1 weights the translational acceleration at the hand).
"""
import math

from . import iso2631
from .iso2631 import Weighting

INF = math.inf
#: ISO 5349-1:2001 Table A.1
WH = Weighting("Wh", 6.310, 1258.9, 15.915, 15.915, 0.64, INF, 1.0, INF, 1.0)


def response(f_hz):
    """Complex frequency response Wh(j 2 pi f) (f in Hz, arrays or scalars)."""
    return iso2631.response(f_hz, WH)


def magnitude(f_hz):
    """|Wh(f)|, the weighting factor (ISO 5349-1 Table A.2 lists it at one-third-octave centres)."""
    return iso2631.magnitude(f_hz, WH)


def weighted(a_mps2, fs_hz: float):
    """The Wh-weighted acceleration history (causal filter from rest; ``fs_hz`` > 2 f2 = 2518 Hz)."""
    return iso2631.weighted(a_mps2, fs_hz, WH)


def weighted_rms(a_mps2, fs_hz: float, settle_s: float = 0.0) -> float:
    """a_hw = rms of the Wh-weighted history after ``settle_s`` (ISO 5349-1 eq. 1 for one axis)."""
    return iso2631.weighted_rms(a_mps2, fs_hz, WH, settle_s)


def weighted_rms_harmonics(amplitudes_mps2, freqs_hz) -> float:
    """a_hw of a steady sum of sines: sqrt(sum (|Wh(f_i)| a_i)^2 / 2) (distinct frequencies)."""
    return iso2631.weighted_rms_harmonics(amplitudes_mps2, freqs_hz, WH)
