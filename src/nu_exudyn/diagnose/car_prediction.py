"""The full car at customer speed from a diagnosis: hub Fx, Fz, Fy and the steering-rack acceleration per
order, with the fit's covariance carried through (issue 16 item 4).

The car is the frequency-domain twin of :mod:`~nu_exudyn.rigs.full_vehicle_twin` (the diagnosed tyre
set on every corner, the non-uniform tyre front left, single point). The twin is linear in each fitted
term's complex amplitude p_j, so one unit response U_j per term, speed and order (the term's own
``Effect.from_fit`` / runout effect through ``order_phasors``) gives the prediction and its Jacobian:

    Y(v, n) = sum_j U_j(v, n) p_j,    dY/dRe p_j = U_j,    dY/dIm p_j = i U_j,

and the amplitude's variance g^T C g with g = Re(conj(Y) dY/dx) / |Y| (C the fit's covariance, the
same linearisation as the fixed-axle band of :mod:`.predict`). The ring's fitted vertical frequency
does not enter: the twin's tyres are single point, so a ``rigid_ring`` fit is carried with its
amplitudes only (said in ``body_note``).

Costs: the car is built once per tyre set and case (``linear_car``'s cache, ~5 s), linearised once
per speed and the unit responses kept (this module's caches), so repeated diagnoses of one tyre pay
a matrix product.
"""
from functools import lru_cache
import math

import numpy as np

from ..rigs.full_vehicle_twin import linear_car, order_phasors
from ..vehicle.linear_car import OUTPUTS
from .causes import CI_LEVEL, RING, unit_nonuniformity

CASE = "unloaded"
#: reported outputs: twin output stem -> report key (the twin's hub is the non-uniform front-left wheel's)
REPORTED = {"Fx": "hub_Fx", "Fz": "hub_Fz", "Fy": "hub_Fy", "rack_ay_rel": "rack_ay_rel"}
_STEMS = list(OUTPUTS)
HUB_FZ = _STEMS.index("Fz")


@lru_cache(maxsize=64)
def _twin_at(tyre, case: str, speed_kmh: float):
    return linear_car(tyre, case).at_speed(speed_kmh)


@lru_cache(maxsize=4096)
def _unit(tyre, case: str, speed_kmh: float, cause: str, order: int) -> tuple:
    """(Omega0 [rad/s], static Fz [N], {order: output phasors}) of a unit term (p = 1) at one speed."""
    twin = _twin_at(tyre, case, speed_kmh)
    return twin.Omega0_radps, twin.static_Fz_N, order_phasors(twin, unit_nonuniformity(cause, order))


def unit_responses(tyre, terms, speeds_kmh, orders, case: str = CASE) -> tuple:
    """(U (speed, order, output, term) complex in OUTPUTS order, wheel_hz per speed, static Fz [N])."""
    U = np.zeros((len(speeds_kmh), len(orders), len(OUTPUTS), len(terms)), complex)
    wheel_hz, static = [], 0.0
    for i, v in enumerate(speeds_kmh):
        for j, (c, n) in enumerate(terms):
            om, static, ph = _unit(tyre, case, float(v), c, int(n))
            for k, y in ph.items():
                if k in orders:
                    U[i, list(orders).index(k), :, j] = y
        if not terms:
            om = _twin_at(tyre, case, float(v)).Omega0_radps
        wheel_hz.append(om / (2 * math.pi))
    return U, wheel_hz, static


def _json(x: float):
    return float(x) if math.isfinite(x) else None


def end_of_line_car(tyre, orders, rr, cfza, G_rc, G_cfz, s_rr, s_rfv, speeds_kmh, case: str = CASE) -> tuple:
    """The car of many end-of-line tyres at once: (Y (tyre, speed, order, output) phasors, sd of their
    amplitudes, common facts). Per tyre and order the runout rr is measured and the stiffness variation
    cfza = (RFV - G_rc rr) / G_cfz split from the loaded force (eol_diagnosis.split), so

        Y = U_rc rr + U_cfz cfza = (U_rc - U_cfz G_rc / G_cfz) rr + (U_cfz / G_cfz) RFV,

    and the gauge's and force channel's errors (circular, sd s_rr and s_rfv) give the amplitude's sd
    sqrt(|a|^2 s_rr^2 + |b|^2 s_rfv^2). The sheet's CFz/rho0 errors of the split are not carried here."""
    orders = tuple(orders)
    terms = tuple([("runout", k) for k in orders] + [("radial_stiffness_variation", k) for k in orders])
    U, wheel_hz, static = unit_responses(tyre, terms, tuple(speeds_kmh), orders, case)
    m = len(orders)
    Ur = np.stack([U[:, j, :, j] for j in range(m)], axis=1)[None]          # (1, speed, order, output)
    Us = np.stack([U[:, j, :, m + j] for j in range(m)], axis=1)[None]
    per = (lambda x: np.asarray(x)[:, None, :, None])                         # (tyre, 1, order, 1)
    Y = Ur * per(rr) + Us * per(cfza)
    a = Ur - Us * per(G_rc / G_cfz)
    b = Us / per(G_cfz)
    sd = np.sqrt(np.abs(a) ** 2 * per(s_rr) ** 2 + np.abs(b) ** 2 * per(s_rfv) ** 2)
    facts = {"status": "ok", "speeds_kmh": [float(v) for v in speeds_kmh], "orders": list(orders), "level": CI_LEVEL,
             "rig": f"full car twin (rigs.full_vehicle_twin, case {case}), non-uniform tyre front left",
             "tyre": getattr(tyre, "name", str(tyre)), "wheel_hz": wheel_hz, "static_Fz_N": static,
             "propagation": "linear in the measured runout and RFV (gauge and force-channel errors; the "
                            "sheet's CFz and rho0 errors of the split are not carried)"}
    facts["lift_off"] = bool(np.any(np.nansum(np.abs(Y[..., _STEMS.index("contact_Fz")]), axis=2) >= static))
    from scipy.stats import norm   # here, not at import: scipy.stats costs ~1.3 s in every process
    return Y, sd, float(norm.ppf(0.5 + CI_LEVEL / 2)), facts


def bands(Y: np.ndarray, sd: np.ndarray, q: float) -> dict:
    """{REPORTED key: {"amplitude_{unit}", "sd_{unit}", "low_{unit}", "high_{unit}"}} of output phasors
    Y (..., output) and their amplitudes' sd, as nested lists (None where unbounded or not known)."""
    out = {}
    for stem, key in REPORTED.items():
        i, unit = _STEMS.index(stem), OUTPUTS[stem]
        a, s = np.abs(Y[..., i]), sd[..., i]
        arrays = (("amplitude", a), ("sd", s), ("low", np.maximum(a - q * s, 0.0)), ("high", a + q * s))
        out[key] = {f"{name}_{unit}": _nested(arr.tolist()) for name, arr in arrays}
    return out


def _nested(x):
    return [_nested(v) for v in x] if isinstance(x, list) else _json(x)


def predict_car(f, tyre, orders, speeds_kmh, case: str = CASE) -> dict:
    """{"status": "ok", "speeds_kmh", "orders", "level", per REPORTED key {"amplitude_{unit}",
    "sd_{unit}", "low_{unit}", "high_{unit}"} as (speed, order) lists (None where the data does not
    bound it), "phasors": (speed, order, output) complex in OUTPUTS order, ...}."""
    U, wheel_hz, static = unit_responses(tyre, tuple(f.terms), tuple(speeds_kmh), tuple(orders), case)
    Y = U @ np.asarray(f.p, complex)
    J = np.zeros(Y.shape + (len(f.layout),), complex)
    for k, (kind, j) in enumerate(f.layout):
        if kind in ("re", "im"):
            J[..., k] = U[..., j] * (1.0 if kind == "re" else 1j)
    mag = np.maximum(np.abs(Y), 1e-300)
    g = np.real(np.conj(Y)[..., None] * J) / mag[..., None]
    cov = np.nan_to_num(np.asarray(f.cov, float), nan=np.inf, posinf=1e300)
    with np.errstate(invalid="ignore", over="ignore"):      # an unbounded parameter: sd inf or nan -> None
        var = np.einsum("...i,ij,...j->...", g, cov, g)
        sd = np.sqrt(np.maximum(var, 0.0))
    from scipy.stats import t as student_t
    q = float(student_t.ppf(0.5 + CI_LEVEL / 2, f.dof)) if f.dof > 0 else math.inf
    out = {"status": "ok", "speeds_kmh": [float(v) for v in speeds_kmh], "orders": list(orders), "level": CI_LEVEL,
           "rig": f"full car twin (rigs.full_vehicle_twin, case {case}), non-uniform tyre front left",
           "tyre": getattr(tyre, "name", str(tyre)), "wheel_hz": wheel_hz, "phasors": Y,
           "propagation": "linear: unit response per fitted parameter (the twin is linear in each amplitude)"}
    if f.body == RING:
        out["body_note"] = ("the car's tyres are single point: the fitted ring frequencies are not carried, "
                            "only the amplitudes fitted on the ring")
    out.update(bands(Y, sd, q))
    contact = np.abs(Y[..., _STEMS.index("contact_Fz")]).sum(axis=1)
    out["static_Fz_N"] = static
    # the orders' amplitudes summed bound the contact force's swing: beyond the static load the linear
    # twin stops describing the car (the tyre would leave the road)
    out["lift_off"] = bool(np.any(contact >= static)) if static else False
    return out


def car_prediction(f, tyre, orders, speeds_kmh, case: str = CASE) -> dict:
    """:func:`predict_car`, or ``{"status": "failed", "reason": ...}`` when the car cannot be built for
    this tyre set (the fixed-axle prediction stands without it)."""
    try:
        out = predict_car(f, tyre, orders, speeds_kmh, case)
    except Exception as exc:          # noqa: BLE001 - the twin's build errors are many; the reason is kept
        return {"status": "failed", "reason": f"{type(exc).__name__}: {exc}"}
    out.pop("phasors")
    return out
