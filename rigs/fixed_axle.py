#!/usr/bin/env python
"""Fixed-axle uniformity rig: one operating point, force variations printed and plotted.

    python rigs/fixed_axle.py --tyre bias_ply --speed-kmh 100 --runout-mm 2.5 --plot out/fixed_axle.png
    python rigs/fixed_axle.py --tyre bias_ply --speed-kmh 60 --cfza 30082 --theta-deg 0
    python rigs/fixed_axle.py --tyre radial_vehicle --tyre-model rigid_ring --nonuniformity peak
    python rigs/fixed_axle.py --tyre radial_vehicle --profile my_rfv.csv --target-fz-amp 180

A thin script over the package's public API (nu_exudyn). Exit code 2 on bad input.
"""
import argparse
import math
import sys
from pathlib import Path

import nu_exudyn as nu
from nu_exudyn import scriptargs
from nu_exudyn.report.columns import MACHINE_NAMES
from nu_exudyn.output import check_can_create_dir


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--tyre", default="bias_ply", help="tyre set name (vehicle/tyres/) or .toml path")
    p.add_argument("--speed-kmh", type=scriptargs.speed_kmh, default=100.0,
                   help="forward speed [km/h] (default: %(default)s)")
    p.add_argument("--runout-mm", type=scriptargs.runout_mm, default=2.5, help="first-harmonic radial runout")
    p.add_argument("--cfza", type=scriptargs.stiffness_variation_N_per_m, default=0.0, help="radial-stiffness variation CFza [N/m]")
    p.add_argument("--theta-deg", type=scriptargs.angle_deg, default=0.0, help="phase of the stiffness variation to the runout [deg]")
    p.add_argument("--tyre-model", default="single_point", choices=nu.TYRE_MODELS,
                   help="tyre body (default: %(default)s)")
    p.add_argument("--nonuniformity", default=None,
                   help="a name from vehicle/nonuniformity/catalogue.toml, or several joined by '+' "
                        "(replaces --runout-mm/--cfza)")
    p.add_argument("--profile", type=Path, default=None,
                   help="measured radial force profile CSV (angle_deg,Fz_N), turned into runout (section 5.3)")
    p.add_argument("--target-fz-amp", type=scriptargs.force_amplitude_N, default=None,
                   help="scale --profile to this fixed-axle Fz amplitude [N]")
    p.add_argument("--plot", type=Path, default=None, metavar="PATH",
                   help="save a plot of the steady-state revolutions here (default: no plot)")
    args = p.parse_args(argv)
    try:
        tyre = nu.load_tyre(args.tyre)
        nu.check_tyre_model(args.tyre_model)
        nonuni = _nonuniformity(args, tyre)
        if args.plot is not None:
            # before simulating: a bad plot path must not cost the run
            check_can_create_dir(args.plot.absolute().parent, "--plot")
    except nu.InputError as exc:
        print(f"fixed_axle.py: error: {exc}", file=sys.stderr)
        return 2
    run = nu.fixed_axle(tyre, args.speed_kmh, nonuni, args.tyre_model)
    out = run.scalars
    print(f"tyre {tyre.name} ({args.tyre_model}), V = {args.speed_kmh:g} km/h, {nonuni.label or 'uniform'}")
    for k in ("Fx", "Fz"):
        harm = ", ".join(f"H{n} {out[f'{k}_h{n}_N']:.2f} N" for n in (1, 2, 3, 4))
        print(f"  {k}: peak-to-peak ({MACHINE_NAMES[k]}) {out[f'{k}_pp_N']:.2f} N ({harm})")
    print(f"  mean Fz {out['Fz_mean_N']:.1f} N, periodicity error {out['periodicity_error']:.1e}")
    if args.plot is not None:
        args.plot.parent.mkdir(parents=True, exist_ok=True)
        run.figure().savefig(args.plot, dpi=110)
        print(f"  plot: {args.plot}")
    return 0


def _nonuniformity(args, tyre):
    if args.profile is not None:
        angle, fz = nu.load_force_profile(args.profile)
        prof = nu.runout_from_force_profile(angle, fz, tyre.CFz_N_per_m, args.target_fz_amp)
        return nu.Nonuniformity(nu.RadialRunout(prof), label=f"profile {args.profile.name}")
    if args.nonuniformity:
        return nu.named_nonuniformity(args.nonuniformity, tyre)
    nonuni = nu.Nonuniformity.first_harmonic_runout(args.runout_mm * 1e-3)
    if args.cfza:
        nonuni = nonuni + nu.Nonuniformity.stiffness_variation(args.cfza, math.radians(args.theta_deg))
    return nonuni


if __name__ == "__main__":
    sys.exit(main())
