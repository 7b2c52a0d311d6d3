"""The independent truth of a synthetic end-of-line batch, written here: tyres with known runout and
stiffness variation per order, their low-speed force at the machine as the quasi-static product
Fz = (CFz' + CFza(phi)) (Fz0 / CFz' + rc(phi)) of a tyre whose real CFz' is off its sheet by up to
10 % (thesis eq. 4.12 on a fixed axle, product term included), gauge and force-channel noise, harmonics
by FFT; and the car's response to the true causes through the twin's own solve (order_phasors of the
true non-uniformity: not the batch's unit responses, split, or synthesis)."""
import csv
from functools import lru_cache
import math

import numpy as np

CFZ, FZ0 = 200000.0, 4000.0       # vehicle/tyres/radial_vehicle.toml, typed in
ORDERS = (1, 2, 3, 4)
N_PHI = 512


def series(terms, phi):
    """terms: {order: phasor}, x = sum Im(X e^{i k phi})."""
    return sum(np.imag(p * np.exp(1j * k * phi)) for k, p in terms.items())


def harmonic(x, k):
    return 2j * np.mean(x * np.exp(-1j * k * np.arange(len(x)) * 2 * np.pi / len(x)))


def machine_record(rng, rc, cfza, sheet, noise_rr_m=0.003e-3, noise_N=0.5):
    """({order: (rr phasor [m], rfv phasor [N])}, the true RFV peak-to-peak [N]) of one tyre."""
    phi = np.arange(N_PHI) * 2 * np.pi / N_PHI
    cfz = CFZ * sheet
    r = series(rc, phi)
    fz = (cfz + series(cfza, phi)) * (FZ0 / cfz + r)
    rr_meas = r + noise_rr_m * rng.standard_normal(N_PHI)
    fz_meas = fz + noise_N * rng.standard_normal(N_PHI)
    return {k: (harmonic(rr_meas, k), harmonic(fz_meas, k)) for k in ORDERS}, float(np.ptp(fz))


def write_eol(path, tyres, rfv_limit_N=None):
    header = ["tyre_id", "speed_kmh"]
    for k in ORDERS:
        header += [f"H{k}RR_mm", f"H{k}RR_phase_deg", f"H{k}RFV_N", f"H{k}RFV_phase_deg"]
    if rfv_limit_N is not None:
        header.append("RFV_limit_N")
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        for tid, rec in tyres.items():
            row = [tid, 6.0]
            for k in ORDERS:
                rr, f = rec[k]
                row += [f"{2e3 * abs(rr):.7g}", f"{math.degrees(np.angle(rr)):.6g}",
                        f"{2 * abs(f):.7g}", f"{math.degrees(np.angle(f)):.6g}"]
            if rfv_limit_N is not None:
                row.append(f"{rfv_limit_N:g}")
            w.writerow(row)
    return path


@lru_cache(maxsize=4)
def twins(tyre, speeds_kmh: tuple) -> dict:
    from nu_exudyn.rigs.full_vehicle_twin import linear_car
    lc = linear_car(tyre, "unloaded")
    return {v: lc.at_speed(float(v)) for v in speeds_kmh}


def true_car(tyre, rc, cfza, speeds_kmh):
    """{speed: {order: output phasors}} of the car twin fed the true causes."""
    from nu_exudyn.models.effects.runout import RadialRunout
    from nu_exudyn.models.effects.stiffness import StiffnessVariation
    from nu_exudyn.models.nonuniformity import Nonuniformity
    from nu_exudyn.rigs.full_vehicle_twin import order_phasors
    effects = [RadialRunout.of_orders([rc.get(k, 0j) for k in ORDERS])]
    effects += [StiffnessVariation(abs(p), float(np.angle(p)), k) for k, p in cfza.items() if abs(p) > 0]
    nu = Nonuniformity.of(*effects)
    return {v: order_phasors(twin, nu) for v, twin in twins(tyre, tuple(speeds_kmh)).items()}


def pp_of(phasors: dict, index: int) -> float:
    phi = np.arange(1024) * 2 * np.pi / 1024
    return float(np.ptp(sum(np.imag(y[index] * np.exp(1j * k * phi)) for k, y in phasors.items())))
