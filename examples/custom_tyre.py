"""Your own tyre: a TOML written to a folder (here a copy of the bias-ply set, 10 % stiffer radially),
loaded by path and rolled on the fixed axle beside the original. Every key carries its unit (SI).

    python examples/custom_tyre.py [OUT_DIR]
"""
import nu_exudyn as nu
from nu_exudyn.params.tyre import resolve_tyre_path
from _out import out_dir

out = out_dir()
base = resolve_tyre_path("bias_ply").read_text()
stiffer = base.replace("CFz_N_per_m = 190000.0", "CFz_N_per_m = 209000.0")
if stiffer == base:
    raise SystemExit("custom_tyre.py: the bias-ply set no longer has CFz_N_per_m = 190000.0")
path = out / "my_stiff_tyre.toml"
path.write_text(stiffer.replace('description = "', 'description = "10 % stiffer radially: '))

runout = nu.Nonuniformity.first_harmonic_runout(1.0e-3)
for tyre in ("bias_ply", path):
    params = nu.load_tyre(tyre)                       # a name, or a path to your own file
    run = nu.fixed_axle(params, speed_kmh=60, nonuniformity=runout)
    print(f"{params.name}: CFz {params.CFz_N_per_m:.0f} N/m, "
          f"Fz peak-to-peak (RFV) {run.scalars['Fz_pp_N']:.1f} N at 60 km/h (2 CFz rc = {2 * params.CFz_N_per_m * 1e-3:.1f} N)")
