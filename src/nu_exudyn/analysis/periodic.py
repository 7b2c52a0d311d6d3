"""Analysis over whole revolutions (order domain) and whole excitation periods (time domain)."""
import math

import numpy as np

SAMPLES_PER_REV = 720


RESAMPLING = ("linear", "cubic")


def revolutions(phi: np.ndarray, x: np.ndarray, n_rev: int = 2, n_per_rev: int = SAMPLES_PER_REV,
                end: float = None, kind: str = "linear") -> np.ndarray:
    """The last ``n_rev`` whole revolutions of x, resampled on a uniform angle grid: shape (n_rev, n_per_rev).

    Revolutions are counted back from ``end`` (default: the last recorded angle), so every row covers
    exactly 2 pi of phi. ``kind``: "linear" interpolation between the records, or "cubic" (a not-a-knot
    cubic spline through them). Between records h apart in angle, a sine of order m is off by up to
    (m h)^2 / 8 of its amplitude linearly, 5 (m h)^4 / 384 with the spline: records of a smooth state
    ~45 a revolution (150 km/h, 1 ms steps) lose ~2e-3 of its order-1 amplitude linearly, ~5e-6 with
    the spline.
    """
    if kind not in RESAMPLING:
        raise ValueError(f"resampling must be one of {RESAMPLING}, got {kind!r}")
    phi = np.asarray(phi, float)
    end = phi[-1] if end is None else float(end)
    start = end - 2 * math.pi * n_rev
    # 1e-9 rad: a record of whole runs ends within float rounding of its nominal time (the quarter car's
    # 7 s revolution at 1 km/h: 1e-12 s short, 2e-12 rad), which must not count as a missing revolution
    if phi[0] > start + 1e-9 or end > phi[-1] + 1e-9:
        raise ValueError(f"record covers {(phi[-1] - phi[0]) / (2 * math.pi):.2f} revolutions, "
                         f"need {n_rev} ending at {end:.3f} rad")
    grid = start + np.arange(n_rev * n_per_rev) * (2 * math.pi / n_per_rev)
    x = np.asarray(x, float)
    if kind == "cubic":
        return _spline(phi, x, grid).reshape(n_rev, n_per_rev)
    return np.interp(grid, phi, x).reshape(n_rev, n_per_rev)


def _spline(phi: np.ndarray, x: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """Cubic spline of x(phi) on ``grid``, fitted to the records spanning it (and 3 more each side, so
    that the end conditions act outside the grid); records that do not advance the angle (a run's
    repeated start sample) are dropped."""
    from scipy.interpolate import CubicSpline
    lo = max(int(np.searchsorted(phi, grid[0], side="right")) - 4, 0)
    hi = min(int(np.searchsorted(phi, grid[-1], side="left")) + 4, len(phi))
    p, y = phi[lo:hi], x[lo:hi]
    keep = np.concatenate([[True], np.diff(p) > 0])
    p, y = p[keep], y[keep]
    if len(p) < 4:
        return np.interp(grid, p, y)
    return CubicSpline(p, y)(grid)


def last_whole_turn(phi: np.ndarray) -> float:
    """The last multiple of 2 pi the angle record reached: rows ending there start at phi = 0 (mod 2 pi)."""
    return 2 * math.pi * math.floor(np.asarray(phi, float)[-1] / (2 * math.pi))


def absolute_revolutions(phi: np.ndarray, x: np.ndarray, n_rev: int) -> np.ndarray:
    """The last n_rev revolutions that start at a multiple of 2 pi (rows on the absolute angle)."""
    return revolutions(phi, x, n_rev, end=last_whole_turn(phi))


def peak_to_peak(rev: np.ndarray) -> float:
    """Peak-to-peak of the last revolution."""
    return float(np.ptp(rev[-1]))


def harmonics(rev: np.ndarray, orders=(1, 2, 3, 4)) -> dict:
    """Amplitude [unit of x] and phase [rad] of order n over the last revolution.

    Convention: x = mean + sum_n amp_n sin(n phi_rel + phase_n), phi_rel the angle from the row start.
    """
    row = rev[-1]
    spec = np.fft.rfft(row) / len(row)
    out = {}
    for n in orders:
        c = spec[n]
        out[n] = (float(2 * abs(c)), float(np.angle(c) + math.pi / 2))
    return out


def periodicity_error(rev: np.ndarray, floor: float) -> float:
    """max |last revolution - the one before| relative to max(peak-to-peak, floor)."""
    diff = np.max(np.abs(rev[-1] - rev[-2]))
    return float(diff / max(np.ptp(rev[-1]), floor))


def sine_fit(t: np.ndarray, x: np.ndarray, omega: float, n_periods: int) -> complex:
    """Complex amplitude X of x ~ Im(X e^{i omega t}) over the last ``n_periods`` whole periods.

    x is resampled uniformly (64 points a period) and projected; the mean is removed.
    """
    T = 2 * math.pi / omega
    t_end = t[-1]
    n = 64 * n_periods
    grid = t_end - n_periods * T + np.arange(n) * (T / 64)
    if grid[0] < t[0] - 1e-12:
        raise ValueError("record shorter than the requested periods")
    xs = np.interp(grid, t, x)
    xs = xs - xs.mean()
    # Im(X e^{iwt}) = Re(X) sin(wt) + Im(X) cos(wt)
    s, c = np.sin(omega * grid), np.cos(omega * grid)
    return complex(2 * np.mean(xs * s), 2 * np.mean(xs * c))


def remove_trend(t_rows: np.ndarray, rows: np.ndarray, degree: int = 2) -> np.ndarray:
    """``rows`` (revolutions x angle samples, times ``t_rows``) less a polynomial trend in time of
    ``degree`` (no constant), fitted jointly with an arbitrary wheel-periodic part g(angle sample).

    The model x[i, j] = g[j] + sum_k a_k t[i, j]^k is linear; g is eliminated exactly by removing each
    angle sample's mean over the revolutions, which leaves a least-squares problem in the a_k alone. A
    periodic signal of any order content therefore leaves the fitted trend untouched (a plain polynomial
    fit in time takes up part of the periodic signal: ~16 % of an order-1 amplitude over two revolutions).
    Needs at least two revolutions."""
    x, t = np.asarray(rows, float), np.asarray(t_rows, float)
    if x.shape != t.shape or x.shape[0] < 2:
        raise ValueError("remove_trend needs two or more revolution rows of times and values of one shape")
    tau = (t - t[0, 0]) / max(float(np.ptp(t)), 1e-300)       # scaled: the powers stay well conditioned
    basis = [tau ** k for k in range(1, degree + 1)]
    A = np.column_stack([(b - b.mean(axis=0)).ravel() for b in basis])
    coef = np.linalg.lstsq(A, (x - x.mean(axis=0)).ravel(), rcond=None)[0]
    return x - sum(c * b for c, b in zip(coef, basis))


def product_phasors(a, b, orders, n_grid: int = 64) -> np.ndarray:
    """Order phasors of the product a(phi) b(phi) of two harmonic series given by their phasors
    (tyre, order) in the convention x = Im(X e^{i n phi}); vectorised over tyres."""
    phi = np.arange(n_grid) * 2 * np.pi / n_grid
    E = np.exp(1j * np.outer(orders, phi))                      # (order, grid)
    xa = np.imag(np.nan_to_num(a) @ E)
    xb = np.imag(np.nan_to_num(b) @ E)
    c = (xa * xb) @ np.conj(E).T / n_grid                      # (tyre, order): mean of x e^{-i n phi}
    return 2j * c
