"""Tyres per second per core of ``nu-report batch`` through the car twin against one nonlinear car point,
in one run (issue 19).

Baseline: ``rigs.full_vehicle.straight_run`` of the first tyre of the batch (its measured runout and its
split stiffness variation, orders 1-4) at 100 km/h: the nonlinear car's cost of ONE tyre at ONE speed.
Batch: ``production.batch.run_batch`` on the synthetic end-of-line file (every tyre: the split, the twin
at 5 customer speeds x 4 orders, the verdicts; with ``--rim`` also match mounting), one process, one
thread (``OMP_NUM_THREADS=1`` is set here before numpy loads), after the twin's one-off build and unit
responses, which are timed apart. Prints tyres/s, s per tyre and the ratio of the nonlinear point's time
to the twin's time per tyre (every speed).

    python bench/bench_batch.py [--tyres 400] [--repeat 3] [--rim] [--no-baseline]
"""
import os

os.environ.setdefault("OMP_NUM_THREADS", "1")       # per core: the linear algebra on one thread
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import argparse  # noqa: E402
from dataclasses import replace  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

from nu_exudyn.params.tyre import load_tyre  # noqa: E402
from nu_exudyn.paths import vehicle_dir  # noqa: E402
from nu_exudyn.production.batch import CHECK_SPEED_KMH, read_batch, run_batch, tyre_nonuniformity  # noqa: E402
from nu_exudyn.production.mounting import read_rim  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tyres", type=int, default=400)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--rim", action="store_true", help="add match mounting on the synthetic rim")
    ap.add_argument("--no-baseline", action="store_true", help="skip the nonlinear point (no ratio)")
    a = ap.parse_args(argv)
    params = load_tyre("radial_vehicle")
    eol, limit, _ = read_batch(vehicle_dir() / "production" / "eol_synthetic.csv", params)
    eol = replace(eol, records=eol.records[:a.tyres])
    limit = limit[:a.tyres]
    rim = read_rim(vehicle_dir() / "production" / "rim_synthetic.csv") if a.rim else None
    t = time.perf_counter()
    first = run_batch(replace(eol, records=eol.records[:1]), params, limit[:1])
    build = time.perf_counter() - t
    print(f"twin build + unit responses (once per tyre set and case): {build:.2f} s")
    best = float("inf")
    for _ in range(a.repeat):
        t = time.perf_counter()
        run_batch(eol, params, limit, rim=rim)
        best = min(best, time.perf_counter() - t)
    n = len(eol.records)
    per = best / n
    what = "with match mounting" if rim else "verdicts only"
    print(f"batch ({what}): {n} tyres in {best:.3f} s (best of {a.repeat}) = {n / best:.0f} tyres/s per core, "
          f"{1e3 * per:.2f} ms per tyre (5 speeds x 4 orders)")
    if a.no_baseline:
        return
    from nu_exudyn.rigs.full_vehicle import _preload, straight_run
    _preload("unloaded")
    from nu_exudyn.diagnose.eol_diagnosis import _arrays
    rr, _, _, _ = _arrays(eol.records[:1], tuple(first.summary["orders"]))
    row = first.tyres.iloc[0]
    cfza = [row[f"H{k}_cfza_N_per_m"] * np.exp(1j * row[f"H{k}_cfza_phase_rad"]) for k in first.summary["orders"]]
    nu = tyre_nonuniformity(rr[0], cfza, first.summary["orders"])
    t = time.perf_counter()
    nl = straight_run(params, nu, CHECK_SPEED_KMH)
    baseline = time.perf_counter() - t
    print(f"baseline: nonlinear straight_run, tyre {first.tyres['tyre_id'].iloc[0]}, {CHECK_SPEED_KMH:g} km/h: "
          f"{baseline:.2f} s (simulated {nl['simulated_s']:.1f} s)")
    print(f"ratio nonlinear point / twin tyre (all 5 speeds): {baseline / per:.0f}x; per speed: "
          f"{baseline / (per / 5):.0f}x")


if __name__ == "__main__":
    main()
