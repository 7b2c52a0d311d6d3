#!/usr/bin/env python
"""Quarter-car rig (thesis Fig. 5.2): one operating point, joint forces and body acceleration printed.

    python rigs/quarter_car.py --speed-kmh 80 --nonuniformity runout
    python rigs/quarter_car.py --speed-kmh 60 --nonuniformity peak --tyre-model rigid_ring
    python rigs/quarter_car.py --modes            # bounce / wheel-hop frequencies and their speeds

A thin script over the package's public API. Exit code 2 on bad input.
"""
import argparse
import math
import sys

import nu_exudyn as nu
from nu_exudyn import scriptargs


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--tyre", default="radial_vehicle", help="tyre set name or .toml path")
    p.add_argument("--tyre-model", default="single_point", help="single_point | rigid_ring")
    p.add_argument("--speed-kmh", type=scriptargs.speed_kmh, default=80.0)
    p.add_argument("--nonuniformity", default="runout",
                   help="name(s) from vehicle/nonuniformity/catalogue.toml joined by '+'")
    p.add_argument("--theta-deg", type=scriptargs.angle_deg, default=None, help="phase of a stiffness variation [deg]")
    p.add_argument("--modes", action="store_true", help="print the eigen-analysis and stop")
    args = p.parse_args(argv)
    try:
        tyre = nu.load_tyre(args.tyre)
        nu.check_tyre_model(args.tyre_model)
        theta = None if args.theta_deg is None else math.radians(args.theta_deg)
        nonuni = nu.named_nonuniformity(args.nonuniformity, tyre, theta)
        rig = nu.QuarterCarRig(tyre, nonuni, args.speed_kmh / 3.6, args.tyre_model)
    except nu.InputError as exc:
        print(f"quarter_car.py: error: {exc}", file=sys.stderr)
        return 2
    if args.modes:
        re = rig.V / rig.Omega0
        for m in rig.eigenmodes():
            print(f"  {m['dominant']:10s} {m['freq_hz']:7.2f} Hz  damping ratio {m['damping_ratio']:.3f}  "
                  f"wheel order 1 meets it at {2 * math.pi * m['freq_hz'] * re * 3.6:6.1f} km/h")
        return 0
    out = nu.steady_state(rig)
    print(f"quarter car, tyre {tyre.name} ({args.tyre_model}), V = {args.speed_kmh:g} km/h, {nonuni.label}")
    print(f"  wheel-hub joint: Fx amplitude {out['Fx_pp_N'] / 2:.1f} N, Fz amplitude {out['Fz_pp_N'] / 2:.1f} N")
    print(f"  body vertical acceleration amplitude {out['az_body_pp_mps2'] / 2:.3f} m/s^2")
    if out["lift_off"]:
        print("  WARNING: the tyre leaves the road during the revolution")
    return 0


if __name__ == "__main__":
    sys.exit(main())
