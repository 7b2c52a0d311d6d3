"""Time the full BMW e39 model (chassis, McPherson front with steering, integral multilink rear; 147
ODE2 coordinates, 158 constraints): simulated seconds per wall second of a free body vibration from
static equilibrium (wheels braked on point-spring tyres), generalized-alpha at a fixed step, with the
sparse and the dense linear solver; plus the time of the static equilibrium and the eigen-analysis.
Then the rolling car (baseline: that free vibration, same step): straight running at 80 km/h with the
single-point non-uniform tyre (0.9 mm runout) on the front-left wheel and Magic Formula tyres on the
others, cruise control on; ratio rolling / free vibration of the simulated seconds per wall second.
Usage:
    python bench/bench_vehicle.py [--step-ms 1.0] [--t-end 2.0] [--speed-kmh 80]
"""
import argparse
import time

from nu_exudyn.vehicle.assembly import FullVehicle
from nu_exudyn.vehicle.eigen import modes


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--step-ms", type=float, default=1.0)
    ap.add_argument("--t-end", type=float, default=2.0)
    ap.add_argument("--speed-kmh", type=float, default=80.0)
    a = ap.parse_args(argv)
    t0 = time.perf_counter()
    fv = FullVehicle(rolling=True)
    t1 = time.perf_counter()
    fv.static_equilibrium()
    t2 = time.perf_counter()
    f = modes(fv)
    t3 = time.perf_counter()
    print(f"build (incl. K&C preload) {t1 - t0:6.2f} s   static {t2 - t1:6.2f} s   eigen {t3 - t2:6.2f} s")
    print("modes: " + ", ".join(f"{k} {v:.2f} Hz" for k, v in f.items()))
    for sparse in (True, False):
        r = FullVehicle(rolling=True).free_vibration(t_end_s=a.t_end, step_s=a.step_ms / 1e3, sparse=sparse)
        m = r.meta
        steps = int(round(a.t_end / (a.step_ms / 1e3)))
        print(f"{'EigenSparse' if sparse else 'dense      '} h = {a.step_ms} ms: {m['wall_s']:6.2f} s wall for "
              f"{a.t_end} s, {steps / m['wall_s']:7.0f} steps/s, simulated/wall = {m['sim_per_wall']:.2f}")
        if sparse:
            base = m["sim_per_wall"]
    from nu_exudyn.models.catalogue import named_nonuniformity
    from nu_exudyn.params.tyre import load_tyre
    from nu_exudyn.vehicle.rolling_car import RollingCar
    car = RollingCar(nonuniformity=named_nonuniformity("runout", load_tyre("radial_vehicle"), None))
    r = car.run(a.speed_kmh, a.t_end, step_s=a.step_ms / 1e3)
    m = r.meta
    print(f"rolling car, straight at {a.speed_kmh:g} km/h, single-point non-uniform tyre front left, "
          f"h = {a.step_ms} ms: {m['wall_s']:6.2f} s wall for {a.t_end} s, simulated/wall = "
          f"{m['sim_per_wall']:.2f}; ratio rolling/free vibration = {m['sim_per_wall'] / base:.2f}")


if __name__ == "__main__":
    main()
