"""Time the PAC2002 Magic Formula: microseconds per scalar call (the path an Exudyn user function
takes) and per point of an array evaluation, on vehicle/tyres/Sedan_Pac02Tire.tir. Usage:
    python bench/bench_magic_formula.py [--calls N] [--points N]
"""
import argparse
import time

import numpy as np

from nu_exudyn.models.magic_formula import MagicFormulaTyre


def per_call_us(fn, args_list):
    t0 = time.perf_counter()
    for args in args_list:
        fn(*args)
    return (time.perf_counter() - t0) / len(args_list) * 1e6


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--calls", type=int, default=50000)
    ap.add_argument("--points", type=int, default=100000)
    a = ap.parse_args(argv)
    tyre = MagicFormulaTyre.from_file()
    rng = np.random.default_rng(0)
    n = a.calls
    k, al = rng.uniform(-0.2, 0.2, n).tolist(), rng.uniform(-0.2, 0.2, n).tolist()
    g, Fz = rng.uniform(-0.03, 0.03, n).tolist(), rng.uniform(1000.0, 8000.0, n).tolist()
    forces = list(zip(k, al, g, Fz, [20.0] * n))
    rates = list(zip(k, al, [0.0] * n, [0.0] * n, [20.0] * n, Fz))
    for label, fn, args in (("forces(kappa, alpha, gamma, Fz, Vx)", tyre.forces, forces),
                            ("forces_and_moments(...)", tyre.forces_and_moments, forces),
                            ("slip_rates(...)", tyre.slip_rates, rates)):
        print(f"{label:<40s} {per_call_us(fn, args):7.2f} us/call")
    m = a.points
    arrays = [rng.uniform(-0.2, 0.2, m), rng.uniform(-0.2, 0.2, m), rng.uniform(-0.03, 0.03, m),
              rng.uniform(1000.0, 8000.0, m), np.full(m, 20.0)]
    t0 = time.perf_counter()
    tyre.evaluate(*arrays)
    print(f"{f'evaluate(arrays of {m})':<40s} {(time.perf_counter() - t0) / m * 1e6:7.3f} us/point")


if __name__ == "__main__":
    main()
