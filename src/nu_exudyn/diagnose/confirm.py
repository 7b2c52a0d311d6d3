"""Confirmation on the nonlinear model: re-simulate a fitted non-uniformity in the Exudyn fixed-axle rig.

Comparing with measured phasors needs phases against the absolute rotation angle phi (phi = 0 where
the measured ``angle_deg`` is 0), so the rig's one periodic steady state (:mod:`..rigs.steady`) runs
with revolutions aligned to multiples of 2 pi of phi.
"""
import numpy as np

from ..models.contact import ContactLaw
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
