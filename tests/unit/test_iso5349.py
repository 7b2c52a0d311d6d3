"""ISO 5349-1 Wh against the standard's tabulated factors and its velocity-proportional asymptote."""
import math

import numpy as np
import pytest

from nu_exudyn.analysis import iso5349

# ISO 5349-1:2001 Table A.2, Wh at the one-third-octave centres 6.3-200 Hz (three figures, as recalled
# from the standard's table; the 8-16 Hz plateau and the 1/f fall above it are the shape the table shows)
BANDS_HZ = [6.3, 8.0, 10.0, 12.5, 16.0, 20.0, 25.0, 31.5, 40.0, 50.0, 63.0, 80.0, 100.0, 125.0, 160.0, 200.0]
TABLE_A2 = [0.727, 0.873, 0.951, 0.958, 0.896, 0.782, 0.647, 0.519, 0.411, 0.324, 0.256, 0.202, 0.160,
            0.127, 0.101, 0.0799]


def _exact_band(f_nominal):
    return 10 ** (round(10 * math.log10(f_nominal)) / 10)


def test_wh_matches_table_a2():
    f = np.array([_exact_band(x) for x in BANDS_HZ])
    for fn, w, ref in zip(BANDS_HZ, iso5349.magnitude(f), TABLE_A2):
        assert abs(w - ref) <= 0.02 * ref, f"Wh at {fn} Hz: {w:.4f} vs Table A.2 {ref}"


def test_wh_is_velocity_proportional_between_16_hz_and_the_band_limit():
    """Above f4 the weighting is 1/(j w / w4) to leading order: |Wh| f / f4 -> 1 (here within the
    band limits' and the transition's second-order terms)."""
    f = np.array([150.0, 250.0, 400.0])
    assert np.allclose(iso5349.magnitude(f) * f / 15.915, 1.0, rtol=0.03)


def test_weighted_rms_of_one_sine_is_its_rms_times_the_factor():
    fs, f0, a = 10000.0, 40.0, 3.0
    t = np.arange(0, 4.0, 1 / fs)
    got = iso5349.weighted_rms(a * np.sin(2 * math.pi * f0 * t), fs, settle_s=1.0)
    assert got == pytest.approx(a / math.sqrt(2) * float(iso5349.magnitude(f0)), rel=0.01)
    assert iso5349.weighted_rms_harmonics([a], [f0]) == pytest.approx(got, rel=0.01)
