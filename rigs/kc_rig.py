#!/usr/bin/env python
"""Kinematics & Compliance rig (thesis section 3.2): one axle, chassis fixed, forces at the wheel pads.

    python rigs/kc_rig.py --axle front                  # the Table 3.1 quantities beside the thesis's
    python rigs/kc_rig.py --axle front --test bounce    # and one test's curve (left wheel)
    python rigs/kc_rig.py --axle front --untuned        # with the tabled (Appendix A) values only
    python rigs/kc_rig.py --axle front --tune           # rerun the K&C tuning, print the [front.tuned] values
    python rigs/kc_rig.py --axle front --tune --warm    # the same, from the data file's tuned values
    python rigs/kc_rig.py --axle front --ackermann ack.csv   # the Ackermann curve (Fig. 3.6) into a CSV

A thin script over the package API. Exit code 2 on bad input (one line naming the file and key).
"""
import argparse
import math
import sys

from nu_exudyn.errors import InputError
from nu_exudyn.params.vehicle import load_vehicle
from nu_exudyn.rigs.kc import (AXLES, TESTS, CURVE_STEPS, KCRig, run_kc, ackermann_curve, curve_share,
                               kc_quantities, tuning_targets)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--axle", default="front", choices=sorted(AXLES))
    p.add_argument("--test", default=None, choices=TESTS, help="also print this test's curve")
    p.add_argument("--vehicle", default="bmw_e39", help="vehicle set name (vehicle/NAME.toml) or path")
    p.add_argument("--untuned", action="store_true", help="ignore the [front.tuned] values")
    p.add_argument("--tune", action="store_true", help="run the K&C tuning and print the tuned values")
    p.add_argument("--warm", action="store_true", help="with --tune: start from the data file's tuned values")
    p.add_argument("--ackermann", metavar="CSV", default=None,
                   help="front axle: write the Ackermann curve (inner/outer steer angle against rack travel) here")
    args = p.parse_args(argv)
    if args.ackermann and args.axle != "front":
        p.error("--ackermann needs --axle front (the steered axle)")
    try:
        car = load_vehicle(args.vehicle, tuned=not (args.untuned or args.tune))
    except InputError as exc:
        print(f"kc_rig.py: error: {exc}", file=sys.stderr)
        return 2
    if args.tune:
        return _tune(car, args.axle, load_vehicle(args.vehicle) if args.warm else None)
    if args.ackermann:
        curve = ackermann_curve(car)
        curve.to_csv(args.ackermann, index=False)
        print(curve.to_string(index=False))
        print(f"Ackermann share over the curve: {100 * curve_share(curve):.1f} %  (written to {args.ackermann})")
        return 0
    table = run_kc(args.axle, vehicle=car)
    print(table.to_string(index=False))
    if args.test:
        rig = KCRig(car, axle=args.axle)
        step = CURVE_STEPS[args.test]
        print(f"\n{args.test}: left wheel, change from the design state")
        print(f"{'load':>9} {'x_mm':>8} {'y_mm':>8} {'z_mm':>8} {'toe_in_deg':>11} {'camber_deg':>11}")
        for r in rig.curve(args.test, [step * k / 5 for k in range(-5, 6)]):
            print(f"{r['load']:9.1f} {1e3 * r['x_m']:8.3f} {1e3 * r['y_m']:8.3f} {1e3 * r['z_m']:8.3f} "
                  f"{math.degrees(r['toe_in_rad']):11.4f} {math.degrees(r['camber_rad']):11.4f}")
    return 0


def _tune(car, axle, start=None):
    from nu_exudyn.vehicle.tuning import tune, apply, u_of, FREE, AIMS

    targets = tuning_targets(axle)
    u0 = None if start is None else u_of(car, start, axle)
    u, rates, sol = tune(car, targets, lambda c: kc_quantities(c, axle), axle=axle, u0=u0)
    for f, x in zip(FREE[axle], u):
        print(f"{f.name:>22}: {math.exp(x):.4f} x tabled" if f.kind == "rate" else f"{f.name:>22}: {1e3 * x:+.2f} mm")
    for q, t in targets.items():
        print(f"{q:>30}: {rates[q]:.4g} (target {t:g}, {100 * (rates[q] / t - 1):+.1f} %)")
    for q in dict.fromkeys(a[0] for a in AIMS[axle]):
        print(f"{q:>30}: {rates[q]:.4g} (aim)")
    tuned = apply(car, FREE[axle], u, axle)
    before, after = getattr(car, axle).hardpoints, getattr(tuned, axle).hardpoints
    for n in after.names:
        if (after.left(n) != before.left(n)).any():
            print(f"{n} = [{', '.join(f'{v:.5f}' for v in after.left(n))}]")
    if axle == "front":
        from nu_exudyn.rigs.kc import pinion_radius_for_steer_ratio
        print(f"pinion_radius_m = {pinion_radius_for_steer_ratio(tuned):.7f}   "
              f"(overall steering ratio {tuned.global_.steer_ratio:g}, Table A.2)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
