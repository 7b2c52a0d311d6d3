"""Prediction at customer speed: the diagnosed tyre's Fx and Fz per order on the fixed axle, with the
fit's covariance carried through (the model is linear in the amplitudes; the ring frequencies enter by
finite differences), and the full car's hub forces and rack acceleration (:mod:`.car_prediction`).
"""
import math

import numpy as np
from scipy.stats import t as student_t

from .car_prediction import car_prediction
from .causes import CHANNELS, CI_LEVEL, Fit, _design, _unpack, plant

CUSTOMER_SPEEDS_KMH = (80.0, 90.0, 100.0, 110.0, 120.0)


def _x_of(f: Fit) -> np.ndarray:
    x = []
    for kind, j in f.layout:
        x.append({"re": lambda: f.p[j].real, "im": lambda: f.p[j].imag,
                  "fz": lambda: f.ring_hz["Fz"], "fx": lambda: f.ring_hz["Fx"]}[kind]())
    return np.array(x, float)


def predicted_phasors(f: Fit, pl, x=None) -> np.ndarray:
    p, fr = (f.p, f.ring_hz) if x is None else _unpack(x, f.layout, len(f.terms), f.ring_hz)
    return _design(pl, f.terms, fr) @ p


def predict_fixed_axle(f: Fit, law, Iw: float, orders, speeds_kmh=CUSTOMER_SPEEDS_KMH, car: bool = True) -> dict:
    """{"speeds_kmh", "orders", "Fx"/"Fz": {"amplitude_N", "sd_N", "low_N", "high_N"} as (speed, order)
    lists, "phasors": complex array (speed, order, channel), "level", "car"}; "car" is the full car
    (:func:`.car_prediction.car_prediction`) unless ``car`` is False."""
    causes = tuple(sorted({c for c, _ in f.terms}))
    pl = plant(law, Iw, speeds_kmh, orders, causes)
    x0 = _x_of(f)
    F0 = predicted_phasors(f, pl)
    J = np.zeros(F0.shape + (len(x0),), complex)
    for k in range(len(x0)):
        # a ring frequency's step is larger: the ring's responses come from a finite-difference linearisation
        h = (1e-4 if f.layout[k][0] in ("fz", "fx") else 1e-6) * max(abs(x0[k]), 1e-12)
        xp = x0.copy()
        xp[k] += h
        J[..., k] = (predicted_phasors(f, pl, xp) - F0) / h
    mag = np.maximum(np.abs(F0), 1e-300)
    g = np.real(np.conj(F0)[..., None] * J) / mag[..., None]          # d|F| / dx
    var = np.einsum("...i,ij,...j->...", g, np.nan_to_num(f.cov, nan=np.inf, posinf=1e300), g)
    sd = np.sqrt(np.maximum(var, 0.0))
    q = float(student_t.ppf(0.5 + CI_LEVEL / 2, f.dof)) if f.dof > 0 else math.inf
    out = {"speeds_kmh": list(speeds_kmh), "orders": list(orders), "level": CI_LEVEL,
           "model": f.name, "rig": "fixed axle, linearised contact law", "phasors": F0,
           "wheel_hz": (pl.omega0 / (2 * math.pi)).tolist()}
    for c, ch in enumerate(CHANNELS):
        a, s = np.abs(F0[..., c]), sd[..., c]
        out[ch] = {"amplitude_N": a.tolist(), "sd_N": s.tolist(),
                   "low_N": np.maximum(a - q * s, 0.0).tolist(), "high_N": (a + q * s).tolist()}
    out["car"] = car_prediction(f, law.tyre, orders, speeds_kmh) if car else \
        {"status": "not computed", "reason": "predict_fixed_axle(..., car=False)"}
    return out
