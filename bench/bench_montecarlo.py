"""Time a Monte Carlo population (issue 19 item 3) on this machine and on a dask LocalCluster, in one run.

Local: ``production.montecarlo.run`` in this process (one core) on the committed synthetic example spec,
10^5 tyres by default; the unit responses (the fixed axle at 6 km/h and the car twin at the customer
speeds, built once) are timed apart. Cluster: the same draw, the same chunk function, mapped over a
``distributed.LocalCluster`` through the pipeline's ``DaskBackend`` (what ``nu-report montecarlo
--scheduler`` does); the two populations are asserted equal, and the overhead printed as the ratio
cluster wall / local wall, cold (workers import the package on their first chunk) and warm.
With ``--nonlinear``, one time-domain car point (``rigs.full_vehicle.straight_run``, 0.9 mm runout,
80 km/h) is the baseline: tyres judged through the twin in the time of that one point.
Usage:
    python bench/bench_montecarlo.py [--n 100000] [--workers 2] [--threads] [--nonlinear]
"""
import argparse
import time

import pandas as pd

from nu_exudyn.pipeline.executor import DaskBackend, map_points
from nu_exudyn.production.montecarlo import build_plant, run
from nu_exudyn.production.spec import load_spec
from nu_exudyn.studies.kinds.production_montecarlo import example_spec_path


def _timed(spec, plant, mapper=None):
    t = time.perf_counter()
    table, shares, _ = run(spec, mapper, plant=plant)
    return time.perf_counter() - t, table, shares


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=100_000)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--threads", action="store_true", help="in-process cluster (threads), not worker processes")
    ap.add_argument("--nonlinear", action="store_true", help="also time one nonlinear car point (~1 min)")
    a = ap.parse_args(argv)
    spec = load_spec(example_spec_path()).with_run(a.n)
    t = time.perf_counter()
    plant = build_plant(spec)
    print(f"unit responses ({len(spec.terms)} terms, fixed axle + twin at {len(spec.customer_kmh)} speeds, "
          f"car build included): {time.perf_counter() - t:.2f} s")
    local_s, local, shares = _timed(spec, plant)
    print(f"local, one process: {a.n} tyres in {local_s:.2f} s = {a.n / local_s:,.0f} tyres/s "
          f"({spec.chunk} per chunk, {len(local['chunk'].unique())} chunks)")
    import distributed
    with distributed.LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=not a.threads,
                                  dashboard_address=":0") as cluster:
        backend = DaskBackend(cluster.scheduler_address)
        try:
            def mapper(fn, args):
                return map_points(fn, args, backend)
            cold_s, remote, _ = _timed(spec, plant, mapper)
            warm_s, remote_warm, _ = _timed(spec, plant, mapper)
        finally:
            backend.close()
    pd.testing.assert_frame_equal(remote, local, check_exact=True)
    pd.testing.assert_frame_equal(remote_warm, local, check_exact=True)
    kind = "threads in this process" if a.threads else "worker processes"
    print(f"LocalCluster ({a.workers} {kind}): cold {cold_s:.2f} s, warm {warm_s:.2f} s; population EQUAL "
          f"to the local one (every column, exactly)")
    print(f"ratio cluster / local wall: cold {cold_s / local_s:.2f}, warm {warm_s / local_s:.2f}")
    if a.nonlinear:
        from nu_exudyn.models.catalogue import named_nonuniformity
        from nu_exudyn.params.tyre import load_tyre
        from nu_exudyn.rigs.full_vehicle import _preload, straight_run
        tyre = load_tyre(spec.tyre)
        _preload(spec.case)
        t = time.perf_counter()
        straight_run(tyre, named_nonuniformity("runout", tyre), 80.0)
        point_s = time.perf_counter() - t
        print(f"baseline: one nonlinear car point (runout 0.9 mm, 80 km/h): {point_s:.1f} s; in that time the "
              f"twin judges {point_s * a.n / local_s:,.0f} tyres at {len(spec.customer_kmh)} speeds "
              f"(ratio per tyre and speed {point_s * a.n * len(spec.customer_kmh) / local_s:,.0f}x)")
    s = shares.set_index("quantity")
    for q in ("scrapped", "shakes", "scrapped_but_fine", "passed_but_shakes"):
        r = s.loc[q]
        print(f"  {q}: {r['share']:.4f} [{r['ci_low']:.4f}, {r['ci_high']:.4f}]")


if __name__ == "__main__":
    main()
