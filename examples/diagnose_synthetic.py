"""The diagnosis on synthetic uniformity-machine data: a 'real' tyre with runout AND a radial-stiffness
variation is rolled on the fixed axle, its forces recorded like a machine would (speed_kmh, angle_deg,
Fx_N, Fz_N, sensor noise added), and the diagnosis asked what the runout-only model gets wrong.

    python examples/diagnose_synthetic.py [OUT_DIR]
"""
import csv
import math

import numpy as np

import nu_exudyn as nu
from nu_exudyn.diagnose import diagnose
from nu_exudyn.diagnose.report import write_outputs
from _out import out_dir

out = out_dir()
real_tyre = (nu.Nonuniformity.first_harmonic_runout(1.0e-3)
             + nu.Nonuniformity.stiffness_variation(20000.0, math.radians(60.0)))
rng = np.random.default_rng(1)
data = out / "machine.csv"
with open(data, "w", newline="") as fh:
    w = csv.writer(fh)
    w.writerow(["speed_kmh", "angle_deg", "Fx_N", "Fz_N"])
    for speed_kmh in (10, 30, 50, 70, 90, 110):
        rev = nu.fixed_axle("bias_ply", speed_kmh, real_tyre, n_rev=4).revolutions()
        # a machine records whole revolutions from its angle mark: from the first wrap to the last
        wraps = np.flatnonzero(np.diff(rev["phi_deg"].to_numpy()) < -180.0) + 1
        rev = rev.iloc[wraps[0]:wraps[-1]]
        for phi, fx, fz in zip(rev["phi_deg"], rev["Fx_N"], rev["Fz_N"]):
            w.writerow([speed_kmh, f"{phi:.4f}", f"{fx + rng.normal(0, 2.0):.3f}", f"{fz + rng.normal(0, 4.0):.3f}"])

d = diagnose(data, "bias_ply")
paths = write_outputs(d, out / "diagnosis")
print(f"cause found: {d.summary['cause']} (the synthetic tyre has a radial-stiffness variation)")
print(d.summary["discrepancy"])
print("written:", ", ".join(str(p) for p in paths.values()))
