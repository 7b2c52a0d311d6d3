"""Write the SYNTHETIC end-of-line batch and rim record the production part of the report reads:
``vehicle/production/eol_synthetic.csv`` and ``vehicle/production/rim_synthetic.csv``.

No tyre here was measured. Each is drawn (fixed seed) as a geometric radial runout of orders 1-4 with
uniform phases and, for a share of the tyres, a radial stiffness variation; its low-speed force is the
quasi-static product (CFz' + CFza(phi)) (Fz0 / CFz' + rc(phi)) of a tyre whose real CFz' is off its
sheet by up to 10 %, plus gauge and force-channel noise, and its harmonics are taken by FFT. The
factory limit in the file (``RFV_limit_N``) is a CHOICE for the example, not a manufacturer's figure.

    python examples/make_production_example.py --out vehicle/production [--tyres 400] [--seed 19]

regenerates the committed files; without ``--out`` it writes where every example writes ($NU_EXAMPLES_OUT or
a new temporary folder), never over the committed data.
"""
import argparse
import csv
import math
import os
from pathlib import Path
import tempfile

import numpy as np

CFZ_N_PER_M, FZ0_N = 200000.0, 4000.0      # vehicle/tyres/radial_vehicle.toml
MACHINE_KMH = 6.0
RFV_LIMIT_N = 100.0                        # a choice for the synthetic example
ORDERS = (1, 2, 3, 4)
RUNOUT_MEDIAN_MM = {1: 0.12, 2: 0.05, 3: 0.03, 4: 0.02}      # half peak-to-peak, lognormal medians (a choice)
STIFF_SHARE = 0.35                         # share of tyres with a stiffness variation (a choice)
STIFF_MEDIAN_N_PER_M = {1: 1500.0, 2: 1200.0, 3: 900.0, 4: 700.0}
RIM_MM = {1: 0.15, 2: 0.04}                # the rim's runout, half peak-to-peak (a choice)
RIM_PHASE_DEG = {1: 40.0, 2: -70.0}
POINTS = 360


def draw(rng, n):
    phi = np.arange(POINTS) * 2 * math.pi / POINTS
    rows = []
    for i in range(n):
        rc = np.zeros(POINTS)
        cfza = np.zeros(POINTS)
        stiff = rng.random() < STIFF_SHARE
        for k in ORDERS:
            rc += RUNOUT_MEDIAN_MM[k] * 1e-3 * rng.lognormal(0.0, 0.6) * np.sin(k * phi + rng.uniform(-math.pi, math.pi))
            if stiff:
                cfza += STIFF_MEDIAN_N_PER_M[k] * rng.lognormal(0.0, 0.7) * np.sin(k * phi + rng.uniform(-math.pi, math.pi))
        cfz = CFZ_N_PER_M * rng.uniform(0.9, 1.1)
        fz = (cfz + cfza) * (FZ0_N / cfz + rc)
        rr_gauge = rc + rng.normal(0.0, 0.003e-3, POINTS)
        fz_gauge = fz + rng.normal(0.0, 1.0, POINTS)
        row = {"tyre_id": f"S{i + 1:04d}", "speed_kmh": MACHINE_KMH}
        for k in ORDERS:
            for name, x, scale in (("RR", rr_gauge, 1e3), ("RFV", fz_gauge, 1.0)):
                X = 2j * np.mean(x * np.exp(-1j * k * phi))         # x_k = Im(X e^{i k phi})
                unit = "mm" if name == "RR" else "N"
                row[f"H{k}{name}_{unit}"] = f"{2 * abs(X) * scale:.5g}"
                row[f"H{k}{name}_phase_deg"] = f"{math.degrees(np.angle(X)):.2f}"
        row["RFV_limit_N"] = f"{RFV_LIMIT_N:g}"
        rows.append(row)
    return rows


def write(path, rows):
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tyres", type=int, default=400)
    ap.add_argument("--seed", type=int, default=19)
    ap.add_argument("--out", type=Path, default=None, help="folder (vehicle/production: the committed files)")
    a = ap.parse_args(argv)
    OUT = a.out or Path(os.environ.get("NU_EXAMPLES_OUT") or tempfile.mkdtemp(prefix="nu_exudyn_examples_"))
    OUT.mkdir(parents=True, exist_ok=True)
    write(OUT / "eol_synthetic.csv", draw(np.random.default_rng(a.seed), a.tyres))
    rim = {}
    for k, mm in RIM_MM.items():
        rim[f"H{k}RR_mm"] = f"{2 * mm:g}"
        rim[f"H{k}RR_phase_deg"] = f"{RIM_PHASE_DEG[k]:g}"
    write(OUT / "rim_synthetic.csv", [rim])
    print(f"wrote {OUT / 'eol_synthetic.csv'} ({a.tyres} synthetic tyres) and {OUT / 'rim_synthetic.csv'}")


if __name__ == "__main__":
    main()
