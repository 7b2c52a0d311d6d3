"""The quarter car (thesis Fig. 5.2) with a non-uniform tyre at two speeds: the hub force and the body
acceleration amplitudes once the run is periodic.

    python examples/quarter_car.py [OUT_DIR]
"""
import nu_exudyn as nu
from _out import out_dir

out = out_dir()
tyre = nu.load_tyre("radial_vehicle")
runout = nu.named_nonuniformity("runout", tyre)          # a name from vehicle/nonuniformity/catalogue.toml
rows = []
for speed_kmh in (40, 80):
    rig = nu.QuarterCarRig(tyre, runout, speed_mps=speed_kmh / 3.6)   # the rig's argument says m/s
    s = nu.steady_state(rig)
    rows.append((speed_kmh, s["Fz_pp_N"], s["Fx_pp_N"]))
    print(f"{speed_kmh:4.0f} km/h: hub Fz peak-to-peak {s['Fz_pp_N']:7.1f} N, Fx peak-to-peak {s['Fx_pp_N']:6.1f} N")
with open(out / "quarter_car.csv", "w") as fh:
    fh.write("speed_kmh,Fz_pp_N,Fx_pp_N\n")
    fh.writelines(f"{v:g},{fz:.6g},{fx:.6g}\n" for v, fz, fx in rows)
print(f"table: {out / 'quarter_car.csv'}")
