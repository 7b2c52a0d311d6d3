"""The beat of two tyres rolling at slightly different spin rates: the envelope of a force or an
acceleration and its period, beside the kinematic prediction.

Two order-1 excitations at spin rates Omega1 = V/re1 and Omega2 = V/re2 add to A e^{i Omega1 t} +
B e^{i Omega2 t}; the envelope's square is A^2 + B^2 + 2 A B cos(dOmega t + c), whose period is

    T = 2 pi / |Omega1 - Omega2| = 2 pi re1 re2 / (V |re1 - re2|)            (re: effective rolling radii)

:func:`band_envelope` takes the Hilbert envelope of the signal band-passed around the wheel order (the
body modes, the start transient's slow part and the higher orders left out); :func:`beat_fit` fits the
squared envelope with that cosine, its frequency found by a scan and a bounded refinement (a record of
about one beat period determines it: the model is exact for two sinusoids).
"""
import math

import numpy as np

#: half-width of the band around the wheel-order frequency, relative: wide enough for both tyres'
#: orders (a few % apart), narrow enough to keep the second order and the wheel hop out
BAND_HALF_WIDTH = 0.25


def kinematic_beat_period(re1_m: float, re2_m: float, speed_mps: float) -> float:
    """T = 2 pi re1 re2 / (V |re1 - re2|) [s] (inf for equal radii)."""
    d = abs(float(re1_m) - float(re2_m))
    return math.inf if d == 0.0 else 2.0 * math.pi * re1_m * re2_m / (float(speed_mps) * d)


def effective_radius(speed_mps, spin_radps) -> float:
    """Effective rolling radius [m] of a free-rolling tyre: mean forward speed over mean spin rate."""
    return float(np.mean(speed_mps)) / float(np.mean(spin_radps))


def band_envelope(t_s, x, f_hz: float, half_width: float = BAND_HALF_WIDTH):
    """Hilbert envelope of x band-passed (4th-order Butterworth, zero phase) to f (1 -+ half_width)."""
    t, x = np.asarray(t_s, float), np.asarray(x, float)
    fs = 1.0 / float(np.median(np.diff(t)))
    from scipy.signal import butter, hilbert, sosfiltfilt   # here: scipy.signal costs 1.5 s at import
    sos = butter(4, [f_hz * (1.0 - half_width), f_hz * (1.0 + half_width)], btype="band", fs=fs, output="sos")
    return np.abs(hilbert(sosfiltfilt(sos, x - np.mean(x))))


def _cosine_fit(t, y, omega):
    A = np.column_stack([np.ones_like(t), np.cos(omega * t), np.sin(omega * t)])
    coef, *_ = np.linalg.lstsq(A, y, rcond=None)
    return coef, float(np.sum((A @ coef - y) ** 2))


def beat_fit(t_s, envelope, min_period_s: float, max_period_s: float) -> dict:
    """Fit envelope^2 = a + b cos(w t) + c sin(w t) over t with the beat period 2 pi / w in
    [min_period_s, max_period_s]: {period_s, envelope_min, envelope_max (of the fitted curve),
    modulation (1 - min/max), fit_rms (relative residual of the squared envelope)}."""
    t, e2 = np.asarray(t_s, float), np.asarray(envelope, float) ** 2
    t = t - t[0]
    # the envelope is smooth on the scale of a beat: ~2000 samples fit it as well as every step does
    every = max(1, len(t) // 2000)
    t, e2 = t[::every], e2[::every]
    periods = np.geomspace(min_period_s, max_period_s, 200)
    cost = [_cosine_fit(t, e2, 2 * math.pi / T)[1] for T in periods]
    i = int(np.argmin(cost))
    lo, hi = periods[max(i - 1, 0)], periods[min(i + 1, len(periods) - 1)]
    from scipy.optimize import minimize_scalar   # here: scipy.optimize costs ~0.7 s at import
    best = minimize_scalar(lambda T: _cosine_fit(t, e2, 2 * math.pi / T)[1], bounds=(lo, hi), method="bounded",
                           options={"xatol": 1e-6 * hi})
    T = float(best.x)
    (a, b, c), res = _cosine_fit(t, e2, 2 * math.pi / T)
    swing = math.hypot(b, c)
    emax, emin = math.sqrt(max(a + swing, 0.0)), math.sqrt(max(a - swing, 0.0))
    return {"period_s": T, "envelope_min": emin, "envelope_max": emax,
            "modulation": 1.0 - emin / emax if emax > 0 else 0.0,
            "fit_rms": math.sqrt(res / len(t)) / max(float(np.mean(e2)), 1e-300),
            "at_bound": bool(i in (0, len(periods) - 1))}
