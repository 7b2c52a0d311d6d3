"""The cost of one chapter-5 full-car point with the per-step savings of issue 15 against the settings they
replaced, on the same points, in one run (the rigid ring too).

Each point (runout 0.9 mm, ``rigs.full_vehicle.straight_run``, the solved periodic state) runs warm: the
rolling equilibrium and the twin are computed first and kept, as in a worker after its first point at
that speed. Measured as CPU time (a busy machine inflates wall time, not the work), best of ``--repeat``:

- ``old``: Newton to 1e-8 in the car's runs (``NEWTON_TOLERANCE``), every channel recorded
  (``StraightRunRig.recorded_channels = None``), the standing car built and settled for each point
  (``rolling_car._STANDING`` cleared), BLAS with its default thread count;
- ``new``: the defaults (Newton 1e-5, the rig's channels, the standing car once per process, BLAS on one
  thread as in the point workers, ``pipeline.executor``).

Prints, per point, both times, the ratio old / new, the steps, and the change of the hub amplitudes and
of the periodicity error. The Python savings that have no old path left (plain floats in the tyre step
and the strut, the tyre's Fz alone in the vertical spring) are in both.
Usage:
    python bench/bench_full_vehicle_step.py [--points 10:single_point,80:single_point,150:single_point,80:rigid_ring]
                                            [--repeat 2]
"""
import argparse
import time

from threadpoolctl import threadpool_limits

from nu_exudyn.models.catalogue import named_nonuniformity
from nu_exudyn.params.tyre import load_tyre
from nu_exudyn.rigs import full_vehicle as fv
from nu_exudyn.vehicle import rolling_car

NEW = {"tolerance": fv.NEWTON_TOLERANCE, "record": fv.StraightRunRig.recorded_channels}
OLD_TOLERANCE = 1e-8      # RollingCar.run's default, the car's runs before


def _point(tyre, nu, speed_kmh, tyre_model, old: bool):
    fv.NEWTON_TOLERANCE = OLD_TOLERANCE if old else NEW["tolerance"]
    fv.StraightRunRig.recorded_channels = None if old else NEW["record"]
    if old:
        rolling_car._STANDING.clear()
    c = time.process_time()
    if old:
        out = fv.straight_run(tyre, nu, speed_kmh, tyre_model=tyre_model)
    else:
        with threadpool_limits(limits=1):
            out = fv.straight_run(tyre, nu, speed_kmh, tyre_model=tyre_model)
    return out, time.process_time() - c


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", default="10:single_point,80:single_point,150:single_point,80:rigid_ring")
    ap.add_argument("--repeat", type=int, default=2)
    a = ap.parse_args(argv)
    tyre = load_tyre("radial_vehicle")
    nu = named_nonuniformity("runout", tyre, None)
    fv._preload("unloaded")
    total = {False: 0.0, True: 0.0}
    try:
        for item in a.points.split(","):
            v, tm = item.split(":")
            v = float(v)
            _point(tyre, nu, v, tm, old=False)           # the equilibrium and the twin at this speed, kept
            best = {}
            for old in (True, False):
                for _ in range(a.repeat):
                    out, cpu = _point(tyre, nu, v, tm, old)
                    if old not in best or cpu < best[old][1]:
                        best[old] = (out, cpu)
            (o, c_old), (n, c_new) = best[True], best[False]
            total[True] += c_old
            total[False] += c_new
            print(f"{v:5.0f} km/h {tm:<12} old {c_old:6.2f} s  new {c_new:6.2f} s  ratio old/new {c_old / c_new:4.2f}  "
                  f"steps {o['steps']}/{n['steps']}  Fz_pp {n['Fz_pp_N']:.3f} N ({1e2 * (n['Fz_pp_N'] / o['Fz_pp_N'] - 1):+.4f} %)  "
                  f"Fx_pp {n['Fx_pp_N']:.3f} N ({1e2 * (n['Fx_pp_N'] / o['Fx_pp_N'] - 1):+.4f} %)  "
                  f"periodicity {o['periodicity_error']:.5f} -> {n['periodicity_error']:.5f}", flush=True)
    finally:
        fv.NEWTON_TOLERANCE, fv.StraightRunRig.recorded_channels = NEW["tolerance"], NEW["record"]
    print(f"all points: old {total[True]:.2f} s, new {total[False]:.2f} s CPU, ratio old/new {total[True] / total[False]:.2f}")


if __name__ == "__main__":
    main()
