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
    from nu_exudyn.vehicle.tuning import tune, apply, FRONT_FREE
    if axle != "front":
        print("kc_rig.py: error: --tune: only the front axle has a tuning set so far", file=sys.stderr)
        return 2
    ref = _reference()
    targets = {}
    for q, rid in REFERENCE_IDS.items():
        key = f"{TABLE[axle]}_{rid}"
        if key in ref.index and q != "toe-in per lateral force":
            targets[q] = float(ref.loc[key, "value"])

    def rates_of(c):
        return {q: v for _, q, v, _ in KCRig(c, axle=axle).rates()}

    u, rates, sol = tune(car, targets, rates_of)
    tuned = apply(car, FRONT_FREE, u)
    for f, x in zip(FRONT_FREE, u):
        print(f"{f.name:>18}: {math.exp(x):.4f} x tabled" if f.kind == "rate" else f"{f.name:>18}: {1e3 * x:+.2f} mm")
    for q, t in targets.items():
        print(f"{q:>30}: {rates[q]:.4g} (target {t:g}, {100 * (rates[q] / t - 1):+.1f} %)")
    hp = tuned.front.hardpoints
    for n in ("tierod_outer", "tierod_inner", "lca_front", "lca_rear"):
        print(f"{n} = [{', '.join(f'{v:.5f}' for v in hp.left(n))}]")
    print(f"bushing_ky_N_per_m = {tuned.front.bushing.stiffness[1][1]:.4g}")
    print(f"arb_rate_N_per_m = {tuned.front.springs.arb_rate_N_per_m:.5g}")
    print(f"steering_compliance_rate_rack_N_per_m = {tuned.steering.compliance_rate_rack_N_per_m:.4g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
