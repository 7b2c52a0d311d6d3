"""Time the fixed-axle-runout sweep: Exudyn DOPRI5 (the rig) against scipy solve_ivp RK45 on the same law.

Both run serially in this one process so the wall times compare like with like; a parallel Exudyn
run (map_points, jobs=2) is printed as an extra line. Usage:
    python bench/bench_fixed_axle.py [--repeat N] [--step-kmh S]
"""
import argparse
from functools import partial
import math
import time

import numpy as np
from scipy.integrate import solve_ivp

from nu_exudyn.analysis.periodic import revolutions, periodicity_error, peak_to_peak, harmonics
from nu_exudyn.models.contact import ContactLaw
from nu_exudyn.params.tyre import load_tyre
from nu_exudyn.rigs import fixed_axle as fa
from nu_exudyn.studies.definitions import get_study
from nu_exudyn.pipeline.executor import map_points

KMH = 1 / 3.6


def scipy_steady_rolling(law, Iw, V, solver=fa.SolverSettings(), n_rev=2):
    """fa.steady_rolling with solve_ivp(RK45) in place of Exudyn; same start, run length and analysis."""
    r = law.tyre.axle_height_m

    def rhs(t, q):
        Fx, Fz, dudt, My = law(q[0], q[1], V, r, q[2])
        return [q[1], My / Iw, dudt]

    lin, x0 = fa._linear_start(law, Iw, V, fa.AxleMotion())
    T = 2 * math.pi / lin.Omega0
    h_max = min(solver.max_step_s, T / solver.steps_per_period_max)
    t_run = fa.SETTLE_FACTOR / lin.slowest_decay_rate + (n_rev + 0.05) * T
    steps = 0
    for _ in range(fa.MAX_EXTENSIONS + 1):
        # t_eval=None keeps every accepted step, as Exudyn's sensor records every step
        sol = solve_ivp(rhs, (0.0, t_run), x0, method="RK45", rtol=solver.relative_tolerance,
                        atol=solver.absolute_tolerance, max_step=h_max)
        if not sol.success:
            raise RuntimeError(f"solve_ivp failed at V = {V:.3f} m/s: {sol.message}")
        phi, Om, u = sol.y
        steps += len(sol.t) - 1
        f = law.evaluate(phi, Om, V, r, u)
        revs = {k: revolutions(phi, f[k + "_N"], n_rev) for k in ("Fx", "Fz")}
        err = max(periodicity_error(revs[k], fa.FORCE_FLOOR_N) for k in revs)
        if err <= fa.PERIODIC_TOL:
            break
        x0 = sol.y[:, -1]
        t_run *= 2
    out = {"Fx_pp_N": peak_to_peak(revs["Fx"]), "Fz_pp_N": peak_to_peak(revs["Fz"])}
    for k in ("Fx", "Fz"):
        for n, (amp, _) in harmonics(revs[k], fa.ORDERS).items():
            out[f"{k}_h{n}_N"] = amp
    out.update({"periodicity_error": err, "steps": steps})
    return out


def _exudyn_point(law, Iw, kmh):
    return fa.steady_rolling(law, Iw, kmh * KMH)


def best_of(repeat, sweep):
    """(best wall seconds, rows of the last repeat)."""
    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        rows = sweep()
        best = min(best, time.perf_counter() - t0)
    return best, rows


def max_rel_diff(a_rows, b_rows, key, speeds):
    a = np.array([row[key] for row in a_rows])
    b = np.array([row[key] for row in b_rows])
    rel = np.abs(a - b) / np.abs(b)
    i = int(np.argmax(rel))
    return rel[i], speeds[i]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=1, help="repeat each sweep N times, keep the best")
    ap.add_argument("--step-kmh", type=float, default=1.0, help="speed resolution of the sweep")
    ap.add_argument("--ring-step-kmh", type=float, default=5.0,
                    help="speed resolution of the rigid-ring vs single-point sweep (0: skip)")
    args = ap.parse_args()

    study = get_study("fixed-axle-runout")
    tyre = load_tyre(study.tyre)
    law = ContactLaw(tyre, study.nonuniformity)
    Iw = tyre.Iw_nonuniformity_kgm2
    n = int(round((150.0 - 1.0) / args.step_kmh))
    speeds = [round(1.0 + i * args.step_kmh, 9) for i in range(n + 1)]
    point = partial(_exudyn_point, law, Iw)

    t_exu, exu_rows = best_of(args.repeat, lambda: [point(v) for v in speeds])
    t_sci, sci_rows = best_of(args.repeat, lambda: [scipy_steady_rolling(law, Iw, v * KMH) for v in speeds])
    t_par, par_rows = best_of(args.repeat, lambda: map_points(point, speeds, jobs=2))

    print(f"fixed-axle-runout: {len(speeds)} speeds {speeds[0]:g}..{speeds[-1]:g} km/h, "
          f"tyre {tyre.name}, Iw = {Iw:g} kg m^2, {fa.SolverSettings()}, best of {args.repeat}")
    for name, t, rows in (("exudyn DOPRI5", t_exu, exu_rows), ("scipy RK45", t_sci, sci_rows)):
        not_periodic = sum(row["periodicity_error"] > fa.PERIODIC_TOL for row in rows)
        print(f"{name:14s} wall {t:8.2f} s   steps {sum(row['steps'] for row in rows):10d}   "
              f"not periodic {not_periodic}")
    for key in ("Fx_h1_N", "Fz_pp_N"):
        d, v = max_rel_diff(exu_rows, sci_rows, key, speeds)
        print(f"check {key}: max rel diff exudyn vs scipy = {d:.2e} (at {v:g} km/h)")
    print(f"ratio exudyn/scipy = {t_exu / t_sci:.2f}")
    failed = sum(row["status"] != "ok" for row in par_rows)
    same = failed == 0 and all(p["Fx_h1_N"] == s["Fx_h1_N"] for p, s in zip(par_rows, exu_rows))
    print(f"extra: exudyn parallel map_points(jobs=2) wall {t_par:.2f} s "
          f"(speed-up {t_exu / t_par:.2f} over serial exudyn; failed {failed}; identical to serial: {same})")
    if args.ring_step_kmh > 0:
        ring_sweep(args.ring_step_kmh, args.repeat)


def ring_sweep(step_kmh, repeat):
    """Rigid-ring against single-point fixed-axle sweep (radial vehicle tyre, 0.9 mm runout), serial."""
    study = get_study("fixed-axle-tyre-models")
    tyre = load_tyre(study.tyre)
    law = ContactLaw(tyre, study.nonuniformity)
    Iw = tyre.Iw_nonuniformity_kgm2
    speeds = list(np.arange(step_kmh, 150.0 + 1e-9, step_kmh))
    times = {}
    for model in ("single_point", "rigid_ring"):
        times[model], rows = best_of(repeat, lambda: [fa.steady_rolling(law, Iw, v * KMH, tyre_model=model)
                                                       for v in speeds])
        print(f"{model:14s} sweep {len(speeds)} speeds {speeds[0]:g}..{speeds[-1]:g} km/h: wall "
              f"{times[model]:7.2f} s, steps {sum(r['steps'] for r in rows):9d}")
    print(f"ratio rigid_ring/single_point = {times['rigid_ring'] / times['single_point']:.1f}")


if __name__ == "__main__":
    main()
