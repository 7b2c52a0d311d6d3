#!/usr/bin/env python
"""Kinematics & Compliance rig (thesis section 3.2): one axle, chassis fixed, forces at the wheel pads.

    python rigs/kc_rig.py --axle front                  # the Table 3.1 quantities beside the thesis's
    python rigs/kc_rig.py --axle front --test bounce    # and one test's curve (left wheel)
    python rigs/kc_rig.py --axle front --untuned        # with the tabled (Appendix A) values only
    python rigs/kc_rig.py --axle front --tune           # rerun the K&C tuning, print the [front.tuned] values

A thin script over the package API. Exit code 2 on bad input (one line naming the file and key).
"""
import argparse
import math
import sys

from nu_exudyn.errors import InputError
from nu_exudyn.params.vehicle import load_vehicle
from nu_exudyn.rigs.kc import AXLES, TESTS, CURVE_STEPS, KCRig, run_kc, REFERENCE_IDS, TABLE, _reference


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--axle", default="front", choices=sorted(AXLES))
    p.add_argument("--test", default=None, choices=TESTS, help="also print this test's curve")
    p.add_argument("--vehicle", default="bmw_e39", help="vehicle set name (vehicle/NAME.toml) or path")
    p.add_argument("--untuned", action="store_true", help="ignore the [front.tuned] values")
    p.add_argument("--tune", action="store_true", help="run the K&C tuning and print the tuned values")
    args = p.parse_args(argv)
    try:
        car = load_vehicle(args.vehicle, tuned=not (args.untuned or args.tune))
    except InputError as exc:
        print(f"kc_rig.py: error: {exc}", file=sys.stderr)
        return 2
    if args.tune:
        return _tune(car, args.axle)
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


def _tune(car, axle):
    from nu_exudyn.vehicle.tuning import tune, apply, FREE

    def rates_of(c):
        return {q: v for _, q, v, _ in KCRig(c, axle=axle).rates()}

    produced = rates_of(car)
    ref = _reference()
    targets = {q: float(ref.loc[f"{TABLE[axle]}_{rid}", "value"]) for q, rid in REFERENCE_IDS.items()
               if q in produced and f"{TABLE[axle]}_{rid}" in ref.index}
    u, rates, sol = tune(car, targets, rates_of, axle=axle)
    for f, x in zip(FREE[axle], u):
        print(f"{f.name:>22}: {math.exp(x):.4f} x tabled" if f.kind == "rate" else f"{f.name:>22}: {1e3 * x:+.2f} mm")
    for q, t in targets.items():
        print(f"{q:>30}: {rates[q]:.4g} (target {t:g}, {100 * (rates[q] / t - 1):+.1f} %)")
    tuned = apply(car, FREE[axle], u, axle)
    before, after = getattr(car, axle).hardpoints, getattr(tuned, axle).hardpoints
    for n in after.names:
        if (after.left(n) != before.left(n)).any():
            print(f"{n} = [{', '.join(f'{v:.5f}' for v in after.left(n))}]")
    return 0


if __name__ == "__main__":
    sys.exit(main())
