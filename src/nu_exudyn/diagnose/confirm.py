"""Confirmation on the nonlinear model: re-simulate a fitted non-uniformity in the Exudyn fixed-axle rig
(what a time series allows and a table does not: a time signal to compare a simulation with).

Comparing with measured phasors needs phases against the absolute rotation angle phi (phi = 0 where
the measured ``angle_deg`` is 0), so the rig's one periodic steady state (:mod:`..rigs.steady`) runs
with revolutions aligned to multiples of 2 pi of phi.
"""
import math

import numpy as np

from ..models.contact import ContactLaw
from ..models.nonuniformity import Nonuniformity
from ..rigs import fixed_axle as fa
from ..rigs.steady import steady_point, with_rule

KMH = 1 / 3.6


def rig_phasors(law: ContactLaw, Iw: float, speed_kmh: float, orders, n_rev: int = 2, body=None) -> dict:
    """Periodic fixed-axle rolling in Exudyn; complex order phasors of the rim forces on the absolute angle
    (``body``: a tyre body carrying its own law, e.g. the rigid ring; None: the single point on ``law``).

    Returns {"Fx": array over orders, "Fz": ..., "periodicity_error": float, "converged": bool,
    "steps": int}.
    """
    rig = fa.FixedAxleRig(law, Iw, speed_kmh * KMH, body=body)
    st = steady_point(rig, with_rule(rig, n_rev=n_rev, aligned=True))
    return {"Fx": st.phasors("Fx", orders), "Fz": st.phasors("Fz", orders),
            "periodicity_error": st.periodicity_error, "converged": st.converged, "steps": st.steps}


def confirm(law: ContactLaw, Iw: float, speeds_kmh, orders) -> dict:
    """rig_phasors at every speed: {"phasors": (speed, order, 2) complex, "periodicity_error": max,
    "converged": all speeds met the tolerance}."""
    runs = [rig_phasors(law, Iw, v, orders) for v in speeds_kmh]
    ph = np.stack([np.stack([r["Fx"], r["Fz"]], axis=-1) for r in runs])
    return {"phasors": ph, "periodicity_error": max(r["periodicity_error"] for r in runs),
            "converged": all(r["converged"] for r in runs), "steps": sum(r["steps"] for r in runs)}


def product_corrected_nonuniformity(f, CFz_N_per_m: float | None = None, label: str = "",
                                    n_iter: int = 3) -> Nonuniformity:
    """The non-uniformity of a fitted single-point model (diagnose.causes.Fit): every term's effect.

    The linear fit has no product terms, so the product of a stiffness variation and the runout,
    CFza(phi) rc(phi), which the nonlinear law adds at the sum and difference orders, is booked in the
    fitted runout of those orders; with ``CFz_N_per_m`` it is taken out of them again (a fixed point,
    the same product as the end-of-line split's, analysis.periodic.product_phasors), so that the rig does
    not count it twice."""
    from .causes import RUNOUT, fit_nonuniformity
    from ..analysis.periodic import product_phasors
    terms = list(zip(f.terms, (complex(p) for p in f.p)))
    cfza = [(n, p) for (c, n), p in terms if c == "radial_stiffness_variation"]
    if cfza and CFz_N_per_m:
        orders = np.arange(1, max(n for (_, n), _ in terms) + 1)
        a = np.zeros((1, len(orders)), complex)
        for n, p in cfza:
            a[0, n - 1] += p
        fitted = {n: p for (c, n), p in terms if c == RUNOUT}
        rc = np.array([[fitted.get(n, 0j) for n in orders]])
        b = rc.copy()
        for _ in range(n_iter):
            b = rc - product_phasors(a, b, orders) / CFz_N_per_m
        terms = [((c, n), complex(b[0, n - 1]) if c == RUNOUT else p) for (c, n), p in terms]
    return fit_nonuniformity([t for t, _ in terms], [p for _, p in terms], label)


def rms_per_channel(measured: np.ndarray, model: np.ndarray) -> dict:
    """rms over the revolution of the periodic residual, mean over speeds, per channel [N]:
    sqrt(mean_speeds sum_n |X_meas - X_model|^2 / 2); arrays (speed, order, channel)."""
    d = np.abs(measured - model) ** 2
    return {ch: float(math.sqrt(np.mean(np.sum(d[:, :, c], axis=1) / 2))) for c, ch in enumerate(("Fx", "Fz"))}


def confirm_gain(params, base, ext, obs) -> dict:
    """Baseline and extended fits (diagnose.causes.Fit, single point) re-simulated in the Exudyn fixed-axle
    rig at the measured speeds: their residuals against the measured harmonics and the reduction.
    A rigid-ring fit is not re-simulated (its reduced form fits one frequency, not a full ring)."""
    if ext.body != "single_point":
        return {"status": "not run", "reason": "the extended model is on the rigid ring; the fit gives its vertical "
                "frequency only, not the ring's masses and sidewalls the rig needs"}
    Iw = params.Iw_nonuniformity_kgm2
    sims = {}
    for name, f in (("baseline", base), ("extended", ext)):
        if f is base and name == "extended":          # cause none: the extended model is the baseline
            sims[name] = sims["baseline"]
            continue
        nu = product_corrected_nonuniformity(f, params.CFz_N_per_m, name)
        sims[name] = confirm(ContactLaw(params, nu), Iw, obs.speeds_kmh, obs.orders)
    rms = {k: rms_per_channel(obs.values, s["phasors"]) for k, s in sims.items()}

    def red(ch):
        b = rms["baseline"][ch]
        return 0.0 if b == 0 else 1.0 - rms["extended"][ch] / b
    return {"status": "ok", "verified_by": "exudyn", "baseline_rms_N": rms["baseline"],
            "extended_rms_N": rms["extended"], "fx_residual_reduction": red("Fx"),
            "fz_residual_reduction": red("Fz"),
            "periodicity_error": max(s["periodicity_error"] for s in sims.values()),
            "converged": all(s["converged"] for s in sims.values()),
            "steps": sum(s["steps"] for k, s in sims.items() if k == "baseline" or s is not sims["baseline"]),
            "phasors": {k: s["phasors"] for k, s in sims.items()}}
