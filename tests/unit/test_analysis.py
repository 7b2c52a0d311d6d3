"""Order-domain analysis on signals built in the test."""
import math

import numpy as np
import pytest

from nu_exudyn.analysis import revolutions, peak_to_peak, harmonics, periodicity_error, sine_fit


def test_revolutions_harmonics_and_pp():
    phi = np.linspace(0, 6 * math.pi, 5001) + 0.3
    x = 10 + 3 * np.sin(phi + 0.2) + 0.5 * np.sin(2 * phi - 1.0)
    rev = revolutions(phi, x, 2)
    h = harmonics(rev, (1, 2))
    assert h[1][0] == pytest.approx(3, rel=1e-4)
    assert h[2][0] == pytest.approx(0.5, rel=1e-3)
    assert periodicity_error(rev, 1.0) < 1e-4
    grid = np.linspace(0, 2 * math.pi, 100001)
    assert peak_to_peak(rev) == pytest.approx(np.ptp(3 * np.sin(grid + 0.2) + 0.5 * np.sin(2 * grid - 1.0)), rel=1e-3)


def test_periodicity_error_sees_a_decaying_transient():
    phi = np.linspace(0, 4 * math.pi, 4001)
    x = np.sin(phi) * (1 + np.exp(-phi / 3))
    assert periodicity_error(revolutions(phi, x, 2), 0.1) > 0.05


def test_too_short_record_raises():
    with pytest.raises(ValueError):
        revolutions(np.linspace(0, 3, 100), np.zeros(100), 2)


def test_sine_fit():
    t = np.linspace(0, 1, 20001)
    w = 2 * math.pi * 13
    X = sine_fit(t, 2 + 4 * np.sin(w * t + 0.7), w, 5)
    assert abs(X) == pytest.approx(4, rel=1e-4)
    assert np.angle(X) == pytest.approx(0.7, abs=1e-3)


def test_absolute_revolutions_start_at_whole_turns():
    from nu_exudyn.analysis.periodic import absolute_revolutions
    phi = np.linspace(0.4, 0.4 + 7.3 * math.pi, 8001)
    x = 2 * np.sin(phi + 0.5)
    rev = absolute_revolutions(phi, x, 2)
    assert rev.shape == (2, 720)
    # rows start at a multiple of 2 pi: the phase against the absolute angle comes out
    amp, ph = harmonics(rev, (1,))[1]
    assert amp == pytest.approx(2, rel=1e-4) and ph == pytest.approx(0.5, abs=1e-4)
    # the default counts back from the last sample instead (another phase here)
    assert abs(harmonics(revolutions(phi, x, 2), (1,))[1][1] - 0.5) > 0.1


def test_revolutions_refuse_an_end_beyond_the_record():
    phi = np.linspace(0, 6 * math.pi, 1000)
    with pytest.raises(ValueError):
        revolutions(phi, np.zeros(1000), 2, end=7 * math.pi)


def test_cubic_resampling_meets_its_error_bound_on_sparse_uneven_records():
    """Records ~45 a revolution at uneven spacing (an adaptive integrator's steps), one of them repeated
    (a run's start sample): the spline keeps an order-m sine within 5 (m h)^4 / 384 of its amplitude,
    h the largest spacing, where linear interpolation loses up to (m h)^2 / 8 (both bounds analytic)."""
    rng = np.random.default_rng(1)
    steps = rng.uniform(0.7, 1.0, 160) * (2 * math.pi / 45)
    phi = np.concatenate([[0.0], np.cumsum(steps)])
    phi = np.insert(phi, 50, phi[50])
    h = float(np.max(np.diff(phi)))
    exact = lambda p: 5.0 + 2.0 * np.sin(p + 0.3) + 0.4 * np.sin(3 * p - 1.0)  # noqa: E731
    end = phi[-1] - 0.2
    grid = end - 4 * math.pi + np.arange(2 * 720) * (2 * math.pi / 720)
    truth = exact(grid).reshape(2, 720)
    cubic = revolutions(phi, exact(phi), 2, end=end, kind="cubic")
    linear = revolutions(phi, exact(phi), 2, end=end)
    bound = lambda m, amp, p: amp * (m * h) ** p  # noqa: E731
    assert np.max(np.abs(cubic - truth)) < 5 / 384 * (bound(1, 2.0, 4) + bound(3, 0.4, 4))
    assert np.max(np.abs(cubic - truth)) < 1e-4 * np.ptp(truth)
    assert np.max(np.abs(linear - truth)) > 1e-3 * np.ptp(truth)       # what the spline is for
    assert harmonics(cubic, (1, 3))[3][0] == pytest.approx(0.4, rel=1e-4)


def test_unknown_resampling_is_refused():
    from nu_exudyn.errors import InputError
    from nu_exudyn.rigs.steady import Periodicity
    with pytest.raises(ValueError):
        revolutions(np.linspace(0, 13, 100), np.zeros(100), 2, kind="quadratic")
    with pytest.raises(InputError):
        Periodicity(resampling="quadratic")
