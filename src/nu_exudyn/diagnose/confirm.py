"""Confirmation on the nonlinear model: re-simulate a fitted non-uniformity in the Exudyn fixed-axle rig.

The rig's ``steady_rolling`` reports harmonic phases relative to wherever its record happens to end;
comparing with measured phasors needs phases against the absolute rotation angle phi (phi = 0 where
the measured ``angle_deg`` is 0). So this runs :class:`~nu_exudyn.rigs.fixed_axle.FixedAxleRig` from
its own linear periodic start with the rig's periodicity test, like ``steady_state``, but cuts the
record at a whole multiple of 2 pi before taking the harmonics. (If ``steady_state`` offered
revolutions aligned to phi = 0, this loop could go.)
"""
import math

import numpy as np

from ..analysis.periodic import harmonics, periodicity_error, revolutions
from ..models.contact import ContactLaw
from ..rigs import fixed_axle as fa

KMH = 1 / 3.6


def absolute_revolutions(phi: np.ndarray, x: np.ndarray, n_rev: int) -> np.ndarray:
    """The last n_rev revolutions that start at a multiple of 2 pi (rows on the absolute angle)."""
    end = 2 * math.pi * math.floor(phi[-1] / (2 * math.pi))
    keep = phi < end
    return revolutions(np.append(phi[keep], end), np.append(x[keep], np.interp(end, phi, x)), n_rev)


def rig_phasors(law: ContactLaw, Iw: float, speed_kmh: float, orders, n_rev: int = 2) -> dict:
    """Periodic fixed-axle rolling in Exudyn; complex order phasors of the rim forces on the absolute angle.

    Returns {"Fx": array over orders, "Fz": ..., "periodicity_error": float, "steps": int}.
    """
    rig = fa.FixedAxleRig(law, Iw, speed_kmh * KMH)
    x0, settle, Omega0 = rig.start()
    T = 2 * math.pi / Omega0
    # one revolution more than steady_state runs: the cut at a multiple of 2 pi drops up to one
    t_run = settle + (n_rev + 1.05) * T
    steps = 0
    for _ in range(fa.MAX_EXTENSIONS + 1):
        res = rig.run(t_run, x0, T)
        steps += res.meta["steps"]
        # states resampled by angle, forces evaluated on the grid (as steady_state does)
        states = {k: absolute_revolutions(res["phi"], res[k], n_rev) for k in rig.state_channels}
        revs = dict(zip(("Fx", "Fz"), rig.rim_forces(states)))
        err = max(periodicity_error(revs[k], fa.FORCE_FLOOR_N) for k in revs)
        if err <= fa.PERIODIC_TOL:
            break
        x0 = res.meta["final_state"]
        t_run *= 2
    out = {"periodicity_error": err, "steps": steps}
    for k, rev in revs.items():
        h = harmonics(rev, orders)
        out[k] = np.array([h[n][0] * np.exp(1j * h[n][1]) for n in orders])
    return out


def confirm(law: ContactLaw, Iw: float, speeds_kmh, orders) -> dict:
    """rig_phasors at every speed: {"phasors": (speed, order, 2) complex, "periodicity_error": max}."""
    runs = [rig_phasors(law, Iw, v, orders) for v in speeds_kmh]
    ph = np.stack([np.stack([r["Fx"], r["Fz"]], axis=-1) for r in runs])
    return {"phasors": ph, "periodicity_error": max(r["periodicity_error"] for r in runs),
            "steps": sum(r["steps"] for r in runs)}
