#!/usr/bin/env python
"""The full BMW e39 model: straight running at a speed with a non-uniform front-left tyre (body and
steering-rack accelerations, hub forces), or its static equilibrium and eigenfrequencies.

    python rigs/full_vehicle.py --speed-kmh 80 --nonuniformity runout      # straight run (default)
    python rigs/full_vehicle.py --speed-kmh 60 --nonuniformity none        # uniform tyres
    python rigs/full_vehicle.py --speed-kmh 80 --tyre-model rigid_ring     # the ring on the front left
    python rigs/full_vehicle.py --static --case loaded                     # corner loads, ride heights, modes

A thin script over the package API. Exit code 2 on bad input (one line naming the file and key).
"""
import argparse
import math
import sys

from nu_exudyn.errors import InputError
from nu_exudyn import scriptargs
from nu_exudyn.models.catalogue import named_nonuniformity
from nu_exudyn.models.tyre_body import check_tyre_model
from nu_exudyn.params.tyre import load_tyre
from nu_exudyn.params.vehicle import load_vehicle
from nu_exudyn.vehicle.assembly import FullVehicle, G


def static(car, case):
    from nu_exudyn.vehicle.eigen import modes
    st = FullVehicle(car, case=case).static_equilibrium()
    table = car.mass_case(case).corner_masses_kg
    print(f"static equilibrium ({case}):")
    for c in ("fl", "fr", "rl", "rr"):
        m = st[f"{c}_load_N"] / G
        print(f"  {c}: {m:7.1f} kg (table {table[c]:.1f} kg, {100 * (m / table[c] - 1):+.1f} %), "
              f"wheel centre {1e3 * st[f'{c}_wheel_centre_dz_m']:+6.1f} mm")
    print(f"  ride height change: front {1e3 * st['front_body_dz_m']:+.1f} mm, rear {1e3 * st['rear_body_dz_m']:+.1f} mm")
    fv = FullVehicle(car, case=case, rolling=True)
    fv.static_equilibrium()
    print("modes: " + ", ".join(f"{k} {v:.2f} Hz" for k, v in modes(fv).items()))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--vehicle", default="bmw_e39", help="vehicle set name (vehicle/NAME.toml) or path")
    p.add_argument("--case", default="unloaded", choices=("unloaded", "loaded"))
    p.add_argument("--tyre", default="radial_vehicle", help="tyre set name or .toml path")
    p.add_argument("--speed-kmh", type=scriptargs.speed_kmh, default=80.0)
    p.add_argument("--nonuniformity", default="runout",
                   help="name(s) from vehicle/nonuniformity/catalogue.toml joined by '+', or 'none'")
    p.add_argument("--theta-deg", type=scriptargs.angle_deg, default=None, help="phase of a stiffness variation [deg]")
    p.add_argument("--tyre-model", default="single_point", help="tyre body of the front-left tyre: "
                   "single_point or rigid_ring")
    p.add_argument("--static", action="store_true", help="static equilibrium and eigenfrequencies only")
    args = p.parse_args(argv)
    try:
        car = load_vehicle(args.vehicle)
        tyre = load_tyre(args.tyre)
        theta = None if args.theta_deg is None else math.radians(args.theta_deg)
        nonuni = None if args.nonuniformity == "none" else named_nonuniformity(args.nonuniformity, tyre, theta)
        check_tyre_model(args.tyre_model)
    except InputError as exc:
        print(f"full_vehicle.py: error: {exc}", file=sys.stderr)
        return 2
    if args.static:
        static(car, args.case)
        return 0
    from nu_exudyn.rigs.full_vehicle import straight_run
    out = straight_run(tyre, nonuni, args.speed_kmh, case=args.case, tyre_model=args.tyre_model)
    label = nonuni.label if nonuni is not None else "uniform tyres"
    print(f"full vehicle ({args.case}), {label} on the front-left wheel ({args.tyre_model}), V = {args.speed_kmh:g} km/h "
          f"(mean {out['speed_mean_kmh']:.2f} km/h under cruise control)")
    print(f"  front-left wheel-hub force: Fx amplitude {out['Fx_amp_N']:.1f} N, Fz amplitude {out['Fz_amp_N']:.1f} N")
    print(f"  chassis CoG acceleration amplitudes: x {out['ax_amp_mps2']:.4f}, y {out['ay_amp_mps2']:.4f}, "
          f"z {out['az_amp_mps2']:.4f} m/s^2")
    print(f"  steering rack y acceleration relative to the chassis: {out['rack_ay_rel_amp_mps2']:.4f} m/s^2")
    print(f"  {out['simulated_s']:.1f} s simulated, {out['sim_per_wall']:.2f} simulated s per wall s, "
          f"change between the last two revolutions {100 * out['periodicity_error']:.2f} %")
    if out["lift_off"]:
        print("  WARNING: the front-left tyre leaves the road during the revolution")
    return 0


if __name__ == "__main__":
    sys.exit(main())
