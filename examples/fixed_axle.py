"""The fixed-axle uniformity rig from Python: a bias-ply tyre with 2.5 mm first-harmonic runout at
three speeds; the force variations (RFV, TFV) and the plot of the steady-state revolutions.

    python examples/fixed_axle.py [OUT_DIR]
"""
import nu_exudyn as nu
from _out import out_dir

out = out_dir()
runout = nu.Nonuniformity.first_harmonic_runout(2.5e-3)        # SI inside: metres
for speed_kmh in (20, 60, 100):                                # speeds at the surface: km/h, in the name
    run = nu.fixed_axle("bias_ply", speed_kmh=speed_kmh, nonuniformity=runout)
    s = run.scalars
    print(f"{speed_kmh:5.0f} km/h: Fz peak-to-peak (RFV) {s['Fz_pp_N']:7.1f} N, "
          f"Fx peak-to-peak (TFV) {s['Fx_pp_N']:6.1f} N")
fig = run.figure()                      # a matplotlib Figure; your backend is left as it is
fig.savefig(out / "fixed_axle.png", dpi=100)
print(f"plot: {out / 'fixed_axle.png'}")
