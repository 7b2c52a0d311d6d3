"""Match mounting (issue 19 item 2): the rotation of the tyre on its rim that minimises the vibration
predicted at customer speed, against a random mounting and the high-point/low-point marking rule.

Angles: the tyre's harmonics are referred to its index mark, the rim's to its valve, both in the
direction of rotation (the convention of :mod:`~nu_exudyn.diagnose.formats`, x_k = Im(X_k e^{i k phi})).
Mounted with its mark ``alpha`` after the valve, the tyre's point psi sits at wheel angle psi + alpha,
so its order-k phasors turn by e^{-i k alpha}. The rim's radial runout R_k adds to the free radius
the car's tyre sees (a geometric runout, like the tyre's own), so the car's phasors are linear:

    Y(alpha) = U_rc R + e^{-i k alpha} Y_tyre,

U_rc the twin's unit-runout response, Y_tyre the tyre on a true rim (:mod:`.batch`). The optimum is
searched over a 5 deg grid, then refined to 0.25 deg around the best; "random" is the mean over the
uniform grid (the expected value of a mounting at a random angle). The marking rule puts the tyre's
first-harmonic RFV high point (its "red dot") on the rim's first-harmonic runout low point:
alpha = arg F_1 - arg R_1 + pi.
"""
from dataclasses import dataclass
import numpy as np

from ..diagnose.car_prediction import unit_responses
from ..diagnose.table import check_amplitudes, check_phase_units, harmonic_columns, read_table
from ..errors import InputError
from .verdicts import CELLS, confusion, metric_values, severity

MM = 1e-3
COARSE_DEG, FINE_DEG, FINE_SPAN_DEG = 5.0, 0.25, 5.0
CHUNK = 64                 # tyres per vectorised block (memory: tyres x angles x speeds x orders x outputs)


@dataclass(frozen=True)
class Rim:
    source: str
    runout_m: np.ndarray          # (rim, order) complex phasors [m]; one row is every tyre's rim
    orders: tuple
    tyre_ids: tuple = ()          # the tyre each row belongs to, when the file names them

    def for_tyres(self, ids, orders) -> np.ndarray:
        """(tyre, order) phasors in the batch's orders (an order the rim lacks is zero)."""
        cols = np.zeros((len(self.runout_m), len(orders)), complex)
        for j, k in enumerate(orders):
            if k in self.orders:
                cols[:, j] = self.runout_m[:, self.orders.index(k)]
        if not self.tyre_ids:
            return np.repeat(cols[:1], len(ids), axis=0)
        where = {t: i for i, t in enumerate(self.tyre_ids)}
        missing = [t for t in ids if t not in where]
        if missing:
            raise InputError(self.source, "tyre_id", f"no rim for tyre {missing[0]!r} ({len(missing)} tyres without one)")
        return cols[[where[t] for t in ids]]


def read_rim(path) -> Rim:
    """A rim's radial runout: ``H{k}RR_mm`` and ``H{k}RR_phase_deg`` (peak-to-peak and phase of harmonic
    k, the end-of-line convention), one row for every tyre or a ``tyre_id`` column, one row each."""
    table = read_table(path)
    harm, other = harmonic_columns(table, ("RR",))
    if not harm:
        raise InputError(path, "header", "a rim record needs H{k}RR_mm and H{k}RR_phase_deg columns")
    extra = [c for c in other if c != "tyre_id"]
    if extra:
        raise InputError(path, extra[0], "not a rim column (H{k}RR_mm, H{k}RR_phase_deg, optional tyre_id)")
    if not table.rows:
        raise InputError(path, "rows", "no data rows")
    ids = tuple(table.strings("tyre_id")) if "tyre_id" in table.header else ()
    if not ids and len(table.rows) > 1:
        raise InputError(path, "tyre_id", f"{len(table.rows)} rims but no tyre_id column to say whose")
    orders = tuple(sorted(k for _, k in harm))
    phasors = np.zeros((len(table.rows), len(orders)), complex)
    for j, k in enumerate(orders):
        amp_col, ph_col = harm[("RR", k)]
        if ph_col is None:
            raise InputError(path, f"H{k}RR_phase_deg", "missing: match mounting needs where the rim's runout is")
        amp = table.numbers(amp_col)
        check_amplitudes(table, amp_col, amp)
        ph = check_phase_units(table, [ph_col])[ph_col]
        phasors[:, j] = 0.5 * amp * MM * np.exp(1j * ph)
    return Rim(str(path), phasors, orders, ids)


def _turn(alpha, orders):
    """e^{-i k alpha}: (tyre, angle) angles -> (tyre, angle, 1, order, 1)."""
    return np.exp(-1j * np.asarray(alpha)[..., None] * np.asarray(orders))[:, :, None, :, None]


def severity_at(A, Y, alpha, orders, limits) -> np.ndarray:
    """Severity (largest metric / limit) of tyres Y (tyre, speed, order, output) on rims A (the rims'
    car phasors, same shape) mounted at angles alpha (tyre, angle) [rad] -> (tyre, angle)."""
    out = np.empty(np.shape(alpha))
    for s in range(0, len(Y), CHUNK):
        sl = slice(s, s + CHUNK)
        Ya = A[sl, None] + _turn(alpha[sl], orders) * Y[sl, None]
        out[sl] = severity(metric_values(Ya, orders, limits), limits)
    return out


def metric_at(A, Y, alpha, orders, metric) -> np.ndarray:
    """One metric's value (tyre, angle), as :func:`severity_at`."""
    out = np.empty(np.shape(alpha))
    for s in range(0, len(Y), CHUNK):
        sl = slice(s, s + CHUNK)
        out[sl] = metric_values(A[sl, None] + _turn(alpha[sl], orders) * Y[sl, None], orders, [metric])[metric][0]
    return out


def optimum(A, Y, orders, limits, candidates=None) -> tuple:
    """(best angle [rad] per tyre, its severity, the severity over the coarse grid (tyre, angle)).
    ``candidates`` (tyre, m): angles tried besides the search (a rule's), so the optimum is never
    worse than them by the grid's resolution."""
    n = len(Y)
    grid = np.radians(np.arange(0.0, 360.0, COARSE_DEG))
    coarse = severity_at(A, Y, np.broadcast_to(grid, (n, grid.size)), orders, limits)
    best = grid[np.argmin(coarse, axis=1)]
    fine = best[:, None] + np.radians(np.arange(-FINE_SPAN_DEG, FINE_SPAN_DEG + FINE_DEG / 2, FINE_DEG))[None]
    if candidates is not None:
        fine = np.concatenate([fine, candidates], axis=1)
    sev = severity_at(A, Y, fine, orders, limits)
    i = np.argmin(sev, axis=1)
    return np.mod(fine[np.arange(n), i], 2 * np.pi), sev[np.arange(n), i], coarse


def rule_angle(rfv1, rim1) -> np.ndarray:
    """The marking rule's angle: the tyre's H1 RFV high point on the rim's H1 runout low point."""
    return np.mod(np.angle(rfv1) - np.angle(rim1) + np.pi, 2 * np.pi)


def rim_response(params, orders, speeds_kmh, case) -> np.ndarray:
    """The twin's car phasors per metre of runout (speed, order, output), one order at a time."""
    terms = tuple(("runout", k) for k in orders)
    U, _, _ = unit_responses(params, terms, tuple(speeds_kmh), tuple(orders), case)
    return np.stack([U[:, j, :, j] for j in range(len(orders))], axis=1)


def match_mount(batch, rim: Rim, limits, speeds_kmh, case) -> dict:
    """Adds the per-tyre mounting columns to ``batch.tyres`` and ``batch.summary["mounting"]``."""
    orders = batch.summary["orders"]
    t = batch.tyres
    R = rim.for_tyres(list(t["tyre_id"]), orders)
    A = rim_response(batch.params, orders, speeds_kmh, case)[None] * R[:, None, :, None]
    Y = batch.Y
    n = len(Y)
    rule = rule_angle(batch.rfv[:, orders.index(1)], R[:, orders.index(1)]) if 1 in orders else None
    best, sev_opt, coarse = optimum(A, Y, orders, limits, None if rule is None else rule[:, None])
    out = {"mount_opt_deg": np.degrees(best), "severity_opt": sev_opt, "severity_random_mean": coarse.mean(axis=1),
           "shake_probability_random": (coarse > 1.0).mean(axis=1),
           "severity_zero_deg": severity_at(A, Y, np.zeros((n, 1)), orders, limits)[:, 0]}
    headline = next(iter(limits))
    grid = np.radians(np.arange(0.0, 360.0, COARSE_DEG))
    out[f"{headline}_opt"] = metric_at(A, Y, best[:, None], orders, headline)[:, 0]
    out[f"{headline}_random_mean"] = metric_at(A, Y, np.broadcast_to(grid, (n, grid.size)), orders, headline).mean(axis=1)
    summary = {"rim": rim.source, "angles": "tyre index mark after the rim's valve, direction of rotation",
               "search": f"{COARSE_DEG:g} deg grid, refined to {FINE_DEG:g} deg", "headline_metric": headline}
    if rule is not None:
        out["mount_rule_deg"] = np.degrees(rule)
        out["severity_rule"] = severity_at(A, Y, rule[:, None], orders, limits)[:, 0]
        out[f"{headline}_rule"] = metric_at(A, Y, rule[:, None], orders, headline)[:, 0]
    for k, v in out.items():
        t[k] = v
    factory = (t["factory"] == "pass").to_numpy()
    cells = {"optimum": confusion(factory, sev_opt <= 1.0),
             "random (expected)": {c: float(np.mean([confusion(factory, coarse[:, a] <= 1.0)[c]
                                                     for a in range(coarse.shape[1])])) for c in CELLS.values()}}
    if rule is not None:
        cells["rule"] = confusion(factory, out["severity_rule"] <= 1.0)
    summary["confusion_on_rim"] = cells
    t["gain_vs_random"] = 1.0 - t["severity_opt"] / t["severity_random_mean"]
    shake = {"random": float(np.mean(coarse > 1.0)), "optimum": float(np.mean(sev_opt > 1.0)),
             "valve_on_mark": float(np.mean(out["severity_zero_deg"] > 1.0))}
    means = {"random": float(np.mean(out[f"{headline}_random_mean"])), "optimum": float(np.mean(out[f"{headline}_opt"]))}
    if "severity_rule" in out:
        t["gain_vs_rule"] = 1.0 - t["severity_opt"] / t["severity_rule"]
        shake["rule"] = float(np.mean(out["severity_rule"] > 1.0))
        means["rule"] = float(np.mean(out[f"{headline}_rule"]))
        summary["median_gain_vs_rule"] = float(np.median(t["gain_vs_rule"]))
    summary.update({"median_gain_vs_random": float(np.median(t["gain_vs_random"])),
                    "would_shake_rate": shake, f"mean_{headline}": means,
                    "gain": "1 - severity at the optimum / severity of the other mounting (severity: the largest "
                            "customer metric over its limit)"})
    batch.summary["mounting"] = summary
    return summary

