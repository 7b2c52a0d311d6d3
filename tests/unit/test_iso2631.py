"""ISO 2631-1 weightings against the standard's own tabulated factors, and the time-domain filter against
the frequency-domain formula."""
import math

import numpy as np
import pytest

from nu_exudyn.analysis import iso2631
from nu_exudyn.errors import InputError

# ISO 2631-1:1997 Table 3, "principal frequency weightings in one-third octaves" (factor, x1000 in the
# standard), one-third-octave bands 0.5 Hz (band -3) to 80 Hz (band 19). Transcribed from public copies
# of the table (found through the search tool: ride-comfort scripts quoting Table 3; two transcriptions
# agree for Wk and for Wd up to 20 Hz, the one matching the standard's formulas is kept above 20 Hz).
BANDS_HZ = [0.5, 0.63, 0.8, 1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0, 10.0, 12.5, 16.0, 20.0,
            25.0, 31.5, 40.0, 50.0, 63.0, 80.0]
TABLE3_WK = [0.418, 0.459, 0.477, 0.482, 0.484, 0.494, 0.531, 0.631, 0.804, 0.967, 1.039, 1.054, 1.036,
             0.988, 0.902, 0.768, 0.636, 0.513, 0.405, 0.314, 0.246, 0.186, 0.132]
TABLE3_WD = [0.853, 0.944, 0.992, 1.011, 1.008, 0.968, 0.890, 0.776, 0.642, 0.512, 0.409, 0.323, 0.253,
             0.212, 0.161, 0.125, 0.100, 0.0800, 0.0632, 0.0494, 0.0388, 0.0295, 0.0211]
# The table's 10 Hz Wd entry (0.212) is 5 % above what the standard's Annex A equations give (0.202,
# the neighbours 8 and 12.5 Hz match to 1 %): a misprint in the table or its transcription; checked loosely.
LOOSE = {("Wd", 10.0): 0.06}
# ISO 8041 states each weighting's value at its reference frequency 100 rad/s (15.915 Hz) to 4 digits.
ISO8041_WD_AT_100_RAD_S = 0.1261


def _exact_band(f_nominal):
    """The exact one-third-octave centre 10^(n/10) Hz behind a nominal one (1.25 -> 1.2589)."""
    return 10 ** (round(10 * math.log10(f_nominal)) / 10)


@pytest.mark.parametrize("name, table", [("Wk", TABLE3_WK), ("Wd", TABLE3_WD)])
def test_weighting_matches_table3(name, table):
    f = np.array([_exact_band(x) for x in BANDS_HZ])
    ours = iso2631.magnitude(f, name)
    for fn, w, ref in zip(BANDS_HZ, ours, table):
        tol = LOOSE.get((name, fn), 0.02)     # the table is rounded to three figures
        assert abs(w - ref) <= tol * ref, f"{name} at {fn} Hz: {w:.4f} vs Table 3 {ref}"


def test_wd_at_iso8041_reference_frequency():
    assert iso2631.magnitude(100 / (2 * math.pi), "Wd") == pytest.approx(ISO8041_WD_AT_100_RAD_S, abs=1e-4)


def test_weighting_shape_limits():
    """Band limits: |W| falls as f^2 far below 0.4 Hz; Wd as 1/f between 2 and 100 Hz (velocity range);
    Wk's upward step takes it from (2.37/3.35)^2 at ~1 Hz to ~1 at 6 Hz."""
    lo = iso2631.magnitude(np.array([0.01, 0.02]), "Wk")
    assert lo[1] / lo[0] == pytest.approx(4.0, rel=0.01)
    mid = iso2631.magnitude(np.array([10.0, 20.0]), "Wd")
    assert mid[0] / mid[1] == pytest.approx(2.0, rel=0.03)
    assert iso2631.magnitude(1.0, "Wk") == pytest.approx((2.37 / 3.35) ** 2, rel=0.04)


@pytest.mark.parametrize("name, f_hz", [("Wk", 1.0), ("Wk", 5.0), ("Wk", 40.0), ("Wd", 0.8), ("Wd", 8.0)])
def test_time_domain_rms_of_a_sine_equals_frequency_domain(name, f_hz):
    fs = 2000.0
    t = np.arange(0.0, 24.0, 1 / fs)
    amp = 0.7
    a = amp * np.sin(2 * math.pi * f_hz * t + 0.3)
    # drop the filter's start-up; keep a whole number of periods of the rest
    settle = 8.0
    n_keep = int(math.floor((t[-1] - settle) * f_hz)) / f_hz
    a = a[: int(round((settle + n_keep) * fs))]
    aw_time = iso2631.weighted_rms(a, fs, name, settle_s=settle)
    aw_freq = amp * iso2631.magnitude(f_hz, name) / math.sqrt(2)
    assert aw_time == pytest.approx(aw_freq, rel=5e-3)


def test_harmonic_sum_formula_against_time_domain():
    fs = 2000.0
    t = np.arange(0.0, 28.0, 1 / fs)
    amps, freqs = [0.3, 0.2, 0.05], [1.5, 3.0, 12.0]     # all periods divide 2 s
    a = sum(A * np.cos(2 * math.pi * f * t + k) for k, (A, f) in enumerate(zip(amps, freqs)))
    aw_time = iso2631.weighted_rms(a, fs, "Wk", settle_s=8.0)
    assert iso2631.weighted_rms_harmonics(amps, freqs, "Wk") == pytest.approx(aw_time, rel=5e-3)
    # and the formula is what it says: sqrt(sum (|W| a)^2 / 2)
    w = iso2631.magnitude(np.array(freqs), "Wk")
    assert iso2631.weighted_rms_harmonics(amps, freqs, "Wk") == pytest.approx(
        math.sqrt(sum((wi * ai) ** 2 for wi, ai in zip(w, amps)) / 2))


def test_bad_input_names_the_field():
    with pytest.raises(InputError, match="Wz"):
        iso2631.magnitude(1.0, "Wz")
    with pytest.raises(InputError, match="fs_hz"):
        iso2631.weighted_rms(np.zeros(100), 150.0, "Wk")
    with pytest.raises(InputError, match="a_mps2"):
        iso2631.weighted_rms(np.array([0.0, float("nan"), 0.0]), 1000.0, "Wk")
    with pytest.raises(InputError, match="amplitudes"):
        iso2631.weighted_rms_harmonics([1.0, 2.0], [1.0], "Wk")
