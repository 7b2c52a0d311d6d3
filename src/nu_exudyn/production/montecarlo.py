"""Monte Carlo populations: the share of tyres over the factory's RFV limit and over the customer's limit on
predicted vibration at 80-120 km/h, with confidence intervals (issue 19 item 3).

Both judges are linear in each drawn term's complex amplitude p_j (runout, stiffness variation, unbalance
per order), so each term's unit response is computed ONCE and a population is a matrix product:

* factory: the order-k radial force on the end-of-line machine, the linearised single-point fixed axle at
  its low speed (diagnose.causes.plant: models.linear's state space of the one contact law), F_k = sum_j
  G_j p_j over the terms of order k; the composite RFV is the peak-to-peak of sum_k Im(F_k e^{i k phi});
* customer: the full car's frequency-domain twin (rigs.full_vehicle_twin through
  diagnose.car_prediction.unit_responses, the non-uniform tyre front left): Y(v, k, out) = sum_j U_j p_j,
  and a tyre's vibration per output is its largest order amplitude over the customer speeds (what an
  order-tracking measurement of a complaint reports).

Draws: chunk i of the population is drawn from ``SeedSequence(seed, spawn_key=(i,))`` alone, so the result
does not depend on where or in which order chunks run (a dask cluster gives the local result exactly).
Amplitudes come through a Gaussian copula (production.spec), angles per variable (uniform, fixed, von Mises,
optionally about another variable's angle).

Shares: Wilson score intervals (E. B. Wilson, "Probable inference, the law of succession, and statistical
inference", J. Am. Stat. Assoc. 22 (1927) 209-212), which keep their coverage near 0 and 1 where the
normal (Wald) interval collapses; a share of n Monte Carlo draws has sd sqrt(p (1 - p) / n), so it
converges as 1/sqrt(n).
"""
from dataclasses import dataclass
from functools import partial
import math
import time

import numpy as np
import pandas as pd
from scipy import stats

from ..diagnose.car_prediction import unit_responses
from ..diagnose.causes import plant as fixed_axle_plant
from ..models.contact import ContactLaw
from ..params.tyre import load_tyre
from ..vehicle.linear_car import OUTPUTS
from .spec import CAUSES, CUSTOMER_KEYS, PopulationSpec

CI_LEVEL = 0.95
_Z95 = float(stats.norm.ppf(0.5 + CI_LEVEL / 2))
RFV_POINTS = 72                   # samples per revolution of the composite RFV before its peaks are refined
NEWTON_STEPS = 3
_STEMS = list(OUTPUTS)
_SI_UNIT = {"runout": "m", "stiffness": "N_per_m", "unbalance": "kgm"}


class ChunkFailed(RuntimeError):
    """A chunk of the population did not compute: nothing is written (the result is all or nothing)."""


@dataclass(frozen=True)
class Plant:
    """The unit responses a chunk needs (small arrays: shipped to cluster workers as they are)."""
    orders: tuple
    factory_G: np.ndarray      # (order, term) complex: factory Fz per unit p_j (0 off the term's order)
    U: np.ndarray              # (term, speed * order * output) complex: customer outputs per unit p_j
    shape: tuple               # (speed, order, output) of U's columns
    outputs: tuple             # customer limit keys in U's output order (then the contact force)
    wheel_hz: tuple            # per customer speed
    static_Fz_N: float         # the non-uniform tyre's static load: a dynamic part above it lifts the tyre off
    build_s: float


def build_plant(spec: PopulationSpec) -> Plant:
    """Unit responses of every drawn term: the fixed axle at the factory speed, the twin at the customer
    speeds (the car built once per process, ~5 s)."""
    t0 = time.perf_counter()
    tyre = load_tyre(spec.tyre)
    orders = spec.orders
    causes = tuple(dict.fromkeys(c for c, _ in spec.terms))
    pl = fixed_axle_plant(ContactLaw(tyre), tyre.Iw_nonuniformity_kgm2, [spec.factory_kmh], orders, causes)
    G = np.zeros((len(orders), len(spec.terms)), complex)
    for j, (c, k) in enumerate(spec.terms):
        G[orders.index(k), j] = pl.unit[(c, k)][0, 1]            # channel Fz
    U, wheel_hz, static = unit_responses(tyre, spec.terms, tuple(spec.customer_kmh), orders, spec.case)
    keys = tuple(CUSTOMER_KEYS)
    U = U[:, :, [_STEMS.index(CUSTOMER_KEYS[k][0]) for k in keys] + [_STEMS.index("contact_Fz")], :]
    shape = U.shape[:3]
    return Plant(orders, G, np.moveaxis(U, -1, 0).reshape(len(spec.terms), -1), shape, keys,
                 tuple(float(f) for f in wheel_hz), float(static), time.perf_counter() - t0)


def chunks(spec: PopulationSpec) -> list:
    """[(chunk index, first tyre, tyres)] of the population."""
    return [(i, start, min(spec.chunk, spec.n - start)) for i, start in enumerate(range(0, spec.n, spec.chunk))]


def combine(coef, rows) -> np.ndarray:
    """coef @ rows as a sum of rows in a fixed order: a BLAS product's summation order depends on its
    threads and blocking, so a worker with other BLAS threads would differ in the last bits; this does
    not (equal on the same numpy build and CPU, wherever the chunk runs)."""
    out = np.zeros((coef.shape[0], rows.shape[1]), np.result_type(coef, rows))
    term = np.empty_like(out)
    for j in range(rows.shape[0]):
        np.multiply(coef[:, j, None], rows[j], out=term)
        out += term
    return out


def _amplitudes(var, z) -> np.ndarray:
    q = stats.norm.sf(z)           # upper tail: amplitude = F^-1(1 - q) = isf(q), exact in the far tail
    d, p = var.distribution, var.params
    if d == "rayleigh":
        return stats.rayleigh.isf(q, scale=p[0])
    if d == "lognormal":
        return stats.lognorm.isf(q, s=p[1], scale=p[0])
    if d == "halfnormal":
        return stats.halfnorm.isf(q, scale=p[0])
    return np.full(len(z), p[0])


def draw(spec: PopulationSpec, index: int, size: int) -> tuple:
    """(amplitudes, angles [rad]) (tyre, variable) of chunk ``index``, from its own seed only."""
    rng = np.random.default_rng(np.random.SeedSequence(spec.seed, spawn_key=(index,)))
    L = np.linalg.cholesky(spec.correlation)
    z = combine(rng.standard_normal((size, len(spec.variables))), L.T)
    amp = np.column_stack([_amplitudes(v, z[:, j]) for j, v in enumerate(spec.variables)])
    ang = np.zeros_like(amp)
    for j, v in enumerate(spec.variables):
        if v.angle == "uniform":
            ang[:, j] = rng.uniform(0.0, 2 * math.pi, size)
        elif v.angle == "von_mises":
            ang[:, j] = rng.vonmises(v.angle_params[0], v.angle_params[1], size)
        else:
            ang[:, j] = v.angle_params[0]
    names = [v.name for v in spec.variables]
    for j, v in enumerate(spec.variables):
        if v.relative_to is not None:
            ang[:, j] += ang[:, names.index(v.relative_to)]
    return amp, np.mod(ang, 2 * math.pi)


def phasors(spec: PopulationSpec, amp, ang) -> np.ndarray:
    """Each term's complex amplitude in diagnose's convention (causes.unit_nonuniformity): runout and
    stiffness a e^{i phase}, the unbalance m e e^{-i alpha} (models/effects/unbalance.py)."""
    sign = np.array([-1.0 if v.cause == CAUSES["unbalance"][2] else 1.0 for v in spec.variables])
    return amp * np.exp(1j * sign * ang)


def _columns(spec) -> list:
    return [(v.name.replace(".", "_"), _SI_UNIT[v.name.split(".")[0]]) for v in spec.variables]


def evaluate_chunk(spec: PopulationSpec, plant: Plant, index: int) -> dict:
    """{"table": one row per tyre of chunk ``index``}: the draw, the factory RFV, the customer vibration
    and the verdicts (the unit of work a cluster worker runs)."""
    _, start, size = chunks(spec)[index]
    amp, ang = draw(spec, index, size)
    p = phasors(spec, amp, ang)
    cols = {"tyre_index": np.arange(start, start + size), "chunk": np.full(size, index)}
    for j, (stem, unit) in enumerate(_columns(spec)):
        cols[f"{stem}_{unit}"] = amp[:, j]
        cols[f"{stem}_phase_rad"] = ang[:, j]
    F = combine(p, plant.factory_G.T)                           # (tyre, order)
    for i, k in enumerate(plant.orders):
        cols[f"rfv_h{k}_N"] = np.abs(F[:, i])
    cols["rfv_pp_N"] = _peak_to_peak(F, plant.orders)
    Y = np.abs(combine(p, plant.U)).reshape((size,) + plant.shape)      # (tyre, speed, order, output)
    worst = Y.max(axis=(1, 2))
    for i, key in enumerate(plant.outputs):
        cols[metric_column(key)] = worst[:, i]
    # the orders' contact-force amplitudes summed bound its swing: beyond the static load the tyre would
    # leave the road and the linear twin no longer describes that tyre (flagged, not clipped)
    cols["lift_off"] = Y[..., -1].sum(axis=2).max(axis=1) >= plant.static_Fz_N
    scrap = np.zeros(size, bool)
    for key, lim in spec.factory_limits.items():
        cols[f"factory_over_{key}"] = over = cols[key] > lim
        scrap |= over
    shakes = np.zeros(size, bool)
    for key, lim in spec.customer_limits.items():
        cols[f"customer_over_{key}"] = over = cols[metric_column(key)] > lim
        shakes |= over
    cols["scrapped"], cols["shakes"] = scrap, shakes
    return {"table": pd.DataFrame(cols)}


def _peak_to_peak(F, orders) -> np.ndarray:
    """Peak-to-peak of f(phi) = sum_k Im(F_k e^{i k phi}) per tyre: 2 |F| for one order; else f sampled
    every 360/RFV_POINTS degrees and each tyre's extremes refined by Newton steps on f' (the series is
    known exactly, so the refined peaks are exact to round-off)."""
    if len(orders) == 1:
        return 2 * np.abs(F[:, 0])
    k = np.asarray(orders, float)
    a, b = F.real, F.imag                          # f = sum a_k sin(k phi) + b_k cos(k phi)
    grid = np.arange(RFV_POINTS) * 2 * math.pi / RFV_POINTS
    kphi = np.outer(k, grid)
    signal = combine(np.hstack([a, b]), np.vstack([np.sin(kphi), np.cos(kphi)]))
    rows = np.arange(len(F))

    def refined(idx, sign):
        phi = grid[idx]
        best = signal[rows, idx]
        for _ in range(NEWTON_STEPS):
            s, c = np.sin(np.outer(phi, k)), np.cos(np.outer(phi, k))
            d1 = (k * (a * c - b * s)).sum(axis=1)
            d2 = -(k * k * (a * s + b * c)).sum(axis=1)
            ok = sign * d2 < 0                                   # a maximum of sign * f
            phi = np.where(ok, phi - d1 / np.where(ok, d2, 1.0), phi)
        value = (a * np.sin(np.outer(phi, k)) + b * np.cos(np.outer(phi, k))).sum(axis=1)
        return np.where(sign * value > sign * best, value, best)
    return refined(signal.argmax(axis=1), 1.0) - refined(signal.argmin(axis=1), -1.0)


def metric_column(key: str) -> str:
    """The table column a limit key judges: a factory key is its column, a customer key its largest order
    amplitude (hub_Fz_N -> hub_Fz_max_N)."""
    if key not in CUSTOMER_KEYS:
        return key
    unit = CUSTOMER_KEYS[key][1]
    return f"{key[:-len(unit) - 1]}_max_{unit}"


def wilson(k, n, level: float = CI_LEVEL) -> tuple:
    """Wilson score interval (low, high) of a binomial share k/n (module docstring)."""
    if n <= 0:
        return math.nan, math.nan
    z = _Z95 if level == CI_LEVEL else float(stats.norm.ppf(0.5 + level / 2))
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return max(0.0, centre - half), min(1.0, centre + half)


def shares(table: pd.DataFrame, spec: PopulationSpec) -> pd.DataFrame:
    """One row per judged quantity: count, of how many, share and its Wilson interval; the confusion
    cells (scrapped but fine, passed but shakes, ...) and the factory's catch rate among the tyres that
    shake and the share of the scrapped that would shake."""
    s, h = table["scrapped"].to_numpy(bool), table["shakes"].to_numpy(bool)
    rows = []

    def add(quantity, what, mask, of, limit=math.nan):
        k, n = int(np.count_nonzero(mask & of)), int(np.count_nonzero(of))
        lo, hi = wilson(k, n)
        rows.append({"quantity": quantity, "description": what, "count": k, "of": n,
                     "share": k / n if n else math.nan, "ci_low": lo, "ci_high": hi, "limit": limit})

    every = np.ones(len(table), bool)
    for key, lim in spec.factory_limits.items():
        add(f"factory_over_{key}", f"factory: {key} over {lim:g}", table[f"factory_over_{key}"].to_numpy(bool),
            every, lim)
    for key, lim in spec.customer_limits.items():
        add(f"customer_over_{key}", f"customer: largest order amplitude of {key} over {lim:g} at "
            f"{min(spec.customer_kmh):g}-{max(spec.customer_kmh):g} km/h",
            table[f"customer_over_{key}"].to_numpy(bool), every, lim)
    add("scrapped", "scrapped by the factory (any factory limit)", s, every)
    add("shakes", "would shake the customer's car (any customer limit)", h, every)
    add("scrapped_but_fine", "confusion: scrapped, would not shake", s & ~h, every)
    add("passed_but_shakes", "confusion: passed, would shake", ~s & h, every)
    add("scrapped_and_shakes", "confusion: scrapped, would shake", s & h, every)
    add("passed_and_fine", "confusion: passed, would not shake", ~s & ~h, every)
    add("caught_of_shaking", "of the tyres that would shake, the share the factory scraps (recall)", s, h)
    add("shaking_of_scrapped", "of the scrapped tyres, the share that would shake (precision)", h, s)
    return pd.DataFrame(rows)


def write_outputs(out, table: pd.DataFrame, share_rows: pd.DataFrame, facts: dict) -> dict:
    """OUT/{population.parquet, shares.csv, summary.json}, the folder whole or not at all."""
    from ..output import atomic_dir, write_json
    with atomic_dir(out) as tmp:
        table.to_parquet(tmp / "population.parquet", index=False)
        share_rows.to_csv(tmp / "shares.csv", index=False)
        write_json(tmp / "summary.json", {**facts, "shares": share_rows.to_dict(orient="records")})
    return {name: out / name for name in ("population.parquet", "shares.csv", "summary.json")}


def _local_map(fn, args) -> list:
    return [{"status": "ok", "error": "", **fn(a)} for a in args]


def run(spec: PopulationSpec, mapper=None, plant: Plant | None = None) -> tuple:
    """(population table, shares table, facts). ``mapper(fn, args)`` runs the chunks and returns one row
    per chunk, ``{"status": "ok" | "failed", "error", "table"}`` in ``args`` order (the pipeline's
    executor: local or a dask cluster); default: in this process. Raises ChunkFailed when any chunk
    failed (a population is judged whole or not at all)."""
    plant = plant or build_plant(spec)
    t0 = time.perf_counter()
    parts = chunks(spec)
    results = (mapper or _local_map)(partial(evaluate_chunk, spec, plant), [i for i, _, _ in parts])
    bad = [(i, r) for i, r in enumerate(results) if r is None or r.get("status") != "ok"]
    if bad:
        i, r = bad[0]
        raise ChunkFailed(f"{len(bad)} of {len(parts)} chunks failed; chunk {i}: "
                          f"{(r or {}).get('error', 'no result')}")
    table = pd.concat([r["table"] for r in results], ignore_index=True)
    share_rows = shares(table, spec)
    wall = time.perf_counter() - t0
    facts = {"spec": spec.source, "synthetic": spec.synthetic, "description": spec.description,
             "tyre": spec.tyre, "case": spec.case, "n": spec.n, "seed": spec.seed, "chunk": spec.chunk,
             "chunks": len(parts), "orders": list(plant.orders),
             "variables": [v.name for v in spec.variables], "factory_kmh": spec.factory_kmh,
             "customer_kmh": list(spec.customer_kmh), "wheel_hz": list(plant.wheel_hz),
             "factory_limits": dict(spec.factory_limits), "customer_limits": dict(spec.customer_limits),
             "limits_source": spec.limits_source, "ci": f"Wilson score, {CI_LEVEL:.0%}",
             "factory_model": "linearised single-point fixed axle (diagnose.causes.plant)",
             "customer_model": f"full car twin (rigs.full_vehicle_twin, case {spec.case}), non-uniform tyre "
                               "front left; largest order amplitude over the customer speeds",
             "lift_off_tyres": int(table["lift_off"].sum()), "static_Fz_N": plant.static_Fz_N,
             "plant_build_s": plant.build_s, "population_s": wall,
             "tyres_per_s": spec.n / wall if wall > 0 else math.inf}
    return table, share_rows, facts
