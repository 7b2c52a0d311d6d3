#!/usr/bin/env python
"""Fixed-axle uniformity rig: one operating point, force variations printed and plotted.

    python rigs/fixed_axle.py --tyre bias_ply --speed-kmh 100 --runout-mm 2.5
    python rigs/fixed_axle.py --tyre bias_ply --speed-kmh 60 --cfza 30082 --theta-deg 0

A thin script over the package's public API (nu_exudyn). Exit code 2 on bad input.
"""
import argparse
import math
import sys
from pathlib import Path

import nu_exudyn as nu


def number(name, allow_zero=False):
    """argparse type: a finite number > 0 (or >= 0 with allow_zero), errors naming the option."""
    bound = ">= 0" if allow_zero else "> 0"

    def parse(text):
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name}: expected a number, got {text!r}") from None
        if not math.isfinite(v) or v < 0 or (v == 0 and not allow_zero):
            raise argparse.ArgumentTypeError(f"{name}: must be a finite number {bound}, got {text!r}")
        return v
    return parse


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--tyre", default="bias_ply", help="tyre set name (vehicle/tyres/) or .toml path")
    p.add_argument("--speed-kmh", type=number("--speed-kmh"), default=100.0)
    p.add_argument("--runout-mm", type=number("--runout-mm", allow_zero=True), default=2.5, help="first-harmonic radial runout")
    p.add_argument("--cfza", type=number("--cfza", allow_zero=True), default=0.0, help="radial-stiffness variation CFza [N/m]")
    p.add_argument("--theta-deg", type=float, default=0.0, help="phase of the stiffness variation to the runout [deg]")
    p.add_argument("--plot", type=Path, default=Path("fixed_axle.png"), help="where to save the plot")
    args = p.parse_args(argv)
    try:
        tyre = nu.load_tyre(args.tyre)
    except nu.InputError as exc:
        print(f"fixed_axle.py: error: {exc}", file=sys.stderr)
        return 2
    nonuni = nu.Nonuniformity.first_harmonic_runout(args.runout_mm * 1e-3)
    if args.cfza:
        nonuni = nonuni + nu.Nonuniformity.stiffness_variation(args.cfza, math.radians(args.theta_deg))
    law = nu.ContactLaw(tyre, nonuni)
    V = args.speed_kmh / 3.6
    out = nu.steady_rolling(law, tyre.Iw_nonuniformity_kgm2, V)
    print(f"tyre {tyre.name}, V = {args.speed_kmh:g} km/h, {nonuni.label or 'uniform'}")
    for k in ("Fx", "Fz"):
        harm = ", ".join(f"h{n} {out[f'{k}_h{n}_N']:.2f} N" for n in (1, 2, 3, 4))
        print(f"  {k}: peak-to-peak {out[f'{k}_pp_N']:.2f} N ({harm})")
    print(f"  mean Fz {out['Fz_mean_N']:.1f} N, periodicity error {out['periodicity_error']:.1e}")
    _plot(law, tyre, V, args.plot)
    print(f"  plot: {args.plot}")
    return 0


def _plot(law, tyre, V, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    rig = nu.FixedAxleRig(law, tyre.Iw_nonuniformity_kgm2, V)
    T = 2 * math.pi * law.re0_m / V
    res = rig.run(3 * T, [0.0, V / law.re0_m, 0.0], T)
    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(7, 5))
    for ax, k in zip(axes, ("Fx", "Fz")):
        ax.plot(np.degrees(res["phi"]), res[k])
        ax.set_ylabel(f"{k} on the rim [{res.units[k]}]")
    axes[-1].set_xlabel("tyre rotation angle phi [deg] (3 revolutions from the start)")
    fig.suptitle(f"Fixed axle, {tyre.name}, V = {V * 3.6:g} km/h, {law.nonuniformity.label}", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
