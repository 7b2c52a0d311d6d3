"""Time the full car's frequency-domain twin (issue 15 item 4) against one time-domain point, in one run.

Baseline: ``rigs.full_vehicle.straight_run`` (0.9 mm runout, catalogue "runout", 80 km/h, single-point
tyre), the nonlinear car through its settle-and-window steady state. Twin: ``car_order_response`` per
speed (linearisation at that speed, orders 1-4, every output), its one-off build of the linearisable car
(once per tyre set and load case, shared by every speed and non-uniformity) timed apart. Prints both,
the ratio per speed and the ratio with the build spread over the chapter-5 grid (30 speeds), and the two
models' amplitudes at the baseline point.
Usage:
    python bench/bench_twin.py [--speeds 10,20,40,60,80,100,120,150] [--repeat 3]
"""
import argparse
import time

from nu_exudyn.models.catalogue import named_nonuniformity
from nu_exudyn.params.tyre import load_tyre
from nu_exudyn.rigs.full_vehicle import _preload, straight_run
from nu_exudyn.rigs.full_vehicle_twin import car_order_response, linear_car
from nu_exudyn.studies.kinds.chapter5 import FV_SPEEDS


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--speeds", default="10,20,40,60,80,100,120,150")
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args(argv)
    speeds = [float(v) for v in a.speeds.split(",")]
    tyre = load_tyre("radial_vehicle")
    nu = named_nonuniformity("runout", tyre)
    _preload("unloaded")                      # shared by both (one K&C solve per process)
    t = time.perf_counter()
    nl = straight_run(tyre, nu, 80.0)
    baseline = time.perf_counter() - t
    print(f"baseline: nonlinear straight_run, runout 0.9 mm, 80 km/h: {baseline:.2f} s "
          f"(simulated {nl['simulated_s']:.1f} s)")
    t = time.perf_counter()
    linear_car(tyre, "unloaded")
    build = time.perf_counter() - t
    print(f"twin build (once per tyre set and case): {build:.2f} s")
    best = float("inf")
    for _ in range(a.repeat):
        linear_car(tyre, "unloaded").forget_speeds()     # time the linearisation, not the kept twins
        t = time.perf_counter()
        df = car_order_response(tyre, nu, speeds)
        best = min(best, (time.perf_counter() - t) / len(speeds))
    row = car_order_response(tyre, nu, [80.0]).iloc[0]
    print(f"twin per speed (linearisation + orders 1-4, all outputs), best of {a.repeat} over "
          f"{len(speeds)} speeds: {1e3 * best:.1f} ms")
    print(f"ratio nonlinear point / twin per speed = {baseline / best:.0f}x")
    per = (build + best * len(FV_SPEEDS)) / len(FV_SPEEDS)
    print(f"ratio with the build spread over the {len(FV_SPEEDS)}-speed chapter-5 grid = {baseline / per:.0f}x")
    for col in ("Fz_amp_N", "Fx_amp_N", "az_amp_mps2"):
        print(f"  80 km/h {col}: nonlinear {nl[col]:.4g}, twin {row[col]:.4g} "
              f"({100 * (row[col] / nl[col] - 1):+.1f} %)")
    print(df[["speed_kmh", "Fz_amp_N", "Fx_amp_N", "wall_s"]].to_string(index=False))


if __name__ == "__main__":
    main()
