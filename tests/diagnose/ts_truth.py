"""Time series from the independent ring truth model (ring_truth.py): the steady revolution its ODE
reaches at each speed, logged over whole revolutions with sensor noise, as a fixed-axle logger writes
``speed_kmh,angle_deg,Fx_N,Fz_N``. The truth knows more than the fitter: the ring on its sidewalls (both
modes), the tyre sheet off its nominal values, higher runout harmonics, the truth's own nonlinearity."""
from functools import lru_cache

import numpy as np

from ring_truth import KMH, _rolling
from diagnose_truth import write_csv

SPEEDS_KMH = (30.0, 60.0, 90.0, 120.0, 150.0, 180.0, 210.0, 240.0)
N_PER_REV = 360


@lru_cache(maxsize=None)
def clean_revolutions(tyre, speeds_kmh=SPEEDS_KMH, n_per_rev=N_PER_REV) -> dict:
    """{speed: (angle_deg, Fx_N, Fz_N)} of one steady revolution, noise-free."""
    ang = np.arange(n_per_rev) * 360.0 / n_per_rev
    return {v: (ang,) + tuple(_rolling(tyre, v * KMH, n_per_rev)) for v in speeds_kmh}


def rows(clean: dict, n_rev=2, noise_x=2.0, noise_z=4.0, seed=0, mean_removed=False):
    """Rows (speed_kmh, angle_deg, Fx_N, Fz_N): n_rev revolutions of the periodic state per speed,
    Gaussian sensor noise on every sample."""
    rng = np.random.default_rng(seed)
    out = []
    for v, (ang, fx, fz) in clean.items():
        a, x, z = np.tile(ang, n_rev), np.tile(fx, n_rev), np.tile(fz, n_rev)
        x = x + noise_x * rng.standard_normal(x.size)
        z = z + noise_z * rng.standard_normal(z.size)
        if mean_removed:
            x, z = x - x.mean(), z - z.mean()
        out.extend(zip([v] * a.size, a.tolist(), x.tolist(), z.tolist()))
    return out


def write(path, clean, **kw):
    return write_csv(path, rows(clean, **kw))
