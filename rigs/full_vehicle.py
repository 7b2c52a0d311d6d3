#!/usr/bin/env python
"""The full BMW e39 model: static equilibrium (corner loads, ride heights), eigenfrequencies, and a free
body vibration from equilibrium with its body accelerations.

    python rigs/full_vehicle.py                       # unloaded (Table A.2)
    python rigs/full_vehicle.py --case loaded         # loaded (Table A.4), set up at kerb height
    python rigs/full_vehicle.py --bump-mps 0.2        # body released with 0.2 m/s upwards

Straight running at a speed needs the rolling tyres on the car (issue 5, item 3): not in yet.
A thin script over the package API. Exit code 2 on bad input (one line naming the file and key).
"""
import argparse
import sys

import numpy as np

from nu_exudyn.errors import InputError
from nu_exudyn.params.vehicle import load_vehicle
from nu_exudyn.vehicle.assembly import FullVehicle, G
from nu_exudyn.vehicle.eigen import modes


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--vehicle", default="bmw_e39", help="vehicle set name (vehicle/NAME.toml) or path")
    p.add_argument("--case", default="unloaded", choices=("unloaded", "loaded"))
    p.add_argument("--bump-mps", type=float, default=0.1, help="initial vertical body velocity [m/s]")
    p.add_argument("--t-end", type=float, default=2.0, help="simulated time [s]")
    args = p.parse_args(argv)
    try:
        car = load_vehicle(args.vehicle)
    except InputError as exc:
        print(f"full_vehicle.py: error: {exc}", file=sys.stderr)
        return 2
    st = FullVehicle(car, case=args.case).static_equilibrium()
    table = car.mass_case(args.case).corner_masses_kg
    print(f"static equilibrium ({args.case}):")
    for c in ("fl", "fr", "rl", "rr"):
        m = st[f"{c}_load_N"] / G
        print(f"  {c}: {m:7.1f} kg (table {table[c]:.1f} kg, {100 * (m / table[c] - 1):+.1f} %), "
              f"wheel centre {1e3 * st[f'{c}_wheel_centre_dz_m']:+6.1f} mm")
    print(f"  ride height change: front {1e3 * st['front_body_dz_m']:+.1f} mm, rear {1e3 * st['rear_body_dz_m']:+.1f} mm")
    fv = FullVehicle(car, case=args.case, rolling=True)
    fv.static_equilibrium()
    print("modes: " + ", ".join(f"{k} {v:.2f} Hz" for k, v in modes(fv).items()))
    r = FullVehicle(car, case=args.case, rolling=True).free_vibration(
        t_end_s=args.t_end, body_velocity_mps=(0.0, 0.0, args.bump_mps))
    a = r["body_acceleration_z"]
    late = r["time"] > 0.2
    print(f"free vibration: body z acceleration rms {np.sqrt(np.mean(a[late] ** 2)):.3f} m/s^2, "
          f"peak {np.abs(a[late]).max():.3f} m/s^2 (after 0.2 s); simulated/wall {r.meta['sim_per_wall']:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
