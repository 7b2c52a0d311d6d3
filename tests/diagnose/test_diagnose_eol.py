"""End-of-line records from an independent truth written here: the low-speed radial force of a tyre
whose real radial stiffness is off its sheet by up to 10 %, Fz = (CFz + CFza(phi)) (rho0 + rc(phi))
(thesis eq. 4.12 on a fixed axle, product term included), runout and stiffness variation at several
orders, gauge and force-channel noise; harmonics by FFT. The split must name stiffness variation where
it is hidden and only there, recover CFza within 20 % or its interval, keep honest intervals over 50
draws, and say what amplitudes-only or runout-less records cannot decide."""
import csv
import json
import math

import numpy as np
import pytest

from nu_exudyn.diagnose.cli import main
from nu_exudyn.diagnose.eol_diagnosis import diagnose_eol
from nu_exudyn.diagnose.formats import read_data

CFZ, FZ0 = 190000.0, 3000.0        # bias-ply sheet (vehicle/tyres/bias_ply.toml), typed in
ORDERS = (1, 2, 3)


def _series(terms, phi):
    return sum(a * np.sin(n * phi + p) for n, a, p in terms)


def _harm(x, n):
    return 2j * np.mean(x * np.exp(-1j * n * np.arange(len(x)) * 2 * np.pi / len(x)))


def record(rng, runout, cfza=(), sheet=1.0, noise_rr_m=0.005e-3, noise_N=0.5):
    """{order: (rr phasor [m], rfv phasor [N])} of one tyre at low speed (quasi-static)."""
    phi = np.arange(256) * 2 * np.pi / 256
    cfz = CFZ * sheet
    rc = _series(runout, phi)
    fz = (cfz + _series(cfza, phi)) * (FZ0 / cfz + rc)
    out = {}
    for n in ORDERS:
        rr = _harm(rc, n) + noise_rr_m * (rng.standard_normal() + 1j * rng.standard_normal()) / math.sqrt(2)
        f = _harm(fz, n) + noise_N * (rng.standard_normal() + 1j * rng.standard_normal()) / math.sqrt(2)
        out[n] = (rr, f)
    return out


def write_eol(path, tyres, phases=True, runout=True):
    header = ["tyre_id", "speed_kmh"]
    for n in ORDERS:
        if runout:
            header += [f"H{n}RR_mm"] + ([f"H{n}RR_phase_deg"] if phases else [])
        header += [f"H{n}RFV_N"] + ([f"H{n}RFV_phase_deg"] if phases else [])
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        for tid, rec in tyres.items():
            row = [tid, 6.0]
            for n in ORDERS:
                rr, f = rec[n]
                if runout:
                    row += [f"{2 * abs(rr) * 1e3:.6g}"] + ([f"{math.degrees(np.angle(rr)):.5g}"] if phases else [])
                row += [f"{2 * abs(f):.6g}"] + ([f"{math.degrees(np.angle(f)):.5g}"] if phases else [])
            w.writerow(row)
    return path


RUNOUT = ((1, 0.8e-3, 0.3), (2, 0.25e-3, 2.0), (3, 0.1e-3, -1.0))
CASES = {
    "runout_only": dict(runout=RUNOUT, sheet=1.08),
    "stiffness_h1": dict(runout=RUNOUT, cfza=((1, 2.0e4, 1.0),), sheet=0.93),
    "stiffness_h2": dict(runout=RUNOUT, cfza=((2, 1.2e4, -0.5),), sheet=1.05),
}


def _orders(d, tid):
    return {o["order"]: o for o in next(t for t in d["tyres"] if t["tyre_id"] == tid)["orders"]}


def test_split_per_order_and_tyre(tmp_path):
    rng = np.random.default_rng(3)
    tyres = {k: record(rng, **v) for k, v in CASES.items()}
    d = diagnose_eol(read_data(write_eol(tmp_path / "eol.csv", tyres), "bias_ply"), "bias_ply")
    assert all(o["verdict"] == "runout" for o in _orders(d, "runout_only").values()), _orders(d, "runout_only")
    h1 = _orders(d, "stiffness_h1")
    assert h1[1]["verdict"] in ("stiffness_variation", "both")
    lo, hi = h1[1]["cfza_ci95_N_per_m"]
    assert h1[1]["cfza_N_per_m"] == pytest.approx(2.0e4, rel=0.2) or lo <= 2.0e4 <= hi
    # the product CFza_1 rc_1 lands on order 2; it must not be booked as a stiffness variation there
    assert h1[2]["verdict"] == "runout", h1[2]
    h2 = _orders(d, "stiffness_h2")
    assert h2[2]["verdict"] in ("stiffness_variation", "both") and h2[1]["verdict"] == "runout"
    assert h2[2]["cfza_N_per_m"] == pytest.approx(1.2e4, rel=0.2)
    assert d["cause"] == "radial_stiffness_variation"


def test_intervals_cover_the_truth(tmp_path):
    """50 tyres, each with its own sheet error (uniform +-10 %) and noise: CFza's 95 % interval holds the
    truth for 85-100 % of them."""
    rng = np.random.default_rng(11)
    tyres = {f"t{k}": record(rng, RUNOUT, ((1, 2.0e4, 1.0),), sheet=rng.uniform(0.9, 1.1)) for k in range(50)}
    d = diagnose_eol(read_data(write_eol(tmp_path / "cov.csv", tyres), "bias_ply"), "bias_ply")
    hits = sum(lo <= 2.0e4 <= hi for t in d["tyres"] for o in t["orders"] if o["order"] == 1
               for lo, hi in [o["cfza_ci95_N_per_m"]])
    assert 0.85 <= hits / 50 <= 1.0, hits


def test_amplitudes_only_and_no_runout_are_not_separable(tmp_path):
    rng = np.random.default_rng(5)
    tyres = {"a": record(rng, **CASES["stiffness_h1"])}
    d = diagnose_eol(read_data(write_eol(tmp_path / "amp.csv", tyres, phases=False), "bias_ply"), "bias_ply")
    o = _orders(d, "a")[1]
    assert o["verdict"] == "not separable" and "phase" in o["separate_by"]
    lo, hi = o["cfza_range_N_per_m"]
    assert lo <= 2.0e4 <= hi
    d = diagnose_eol(read_data(write_eol(tmp_path / "norr.csv", tyres, runout=False), "bias_ply"), "bias_ply")
    o = _orders(d, "a")[1]
    assert o["verdict"] == "not separable" and "geometric radial runout" in o["separate_by"]
    assert any("all runout" in r for r in o["rivals"]) and any("all stiffness" in r for r in o["rivals"])


def test_cli_on_many_tyres(tmp_path):
    rng = np.random.default_rng(8)
    tyres = {f"T{k:03d}": record(rng, **CASES[list(CASES)[k % 3]]) for k in range(30)}
    path = write_eol(tmp_path / "many.csv", tyres)
    assert main([str(path), "--tyre", "bias_ply", "--out", str(tmp_path / "out")]) == 0
    d = json.loads((tmp_path / "out" / "diagnosis.json").read_text())
    assert d["format"] == "end_of_line" and len(d["tyres"]) == 30
    assert d["verdict_counts"]["H1"].get("runout", 0) >= 20
    assert (tmp_path / "out" / "diagnosis.html").stat().st_size > 5_000


def test_nothing_to_fit_is_bad_input_exit_2(tmp_path, capsys):
    hsu = tmp_path / "totals.csv"
    hsu.write_text("speed_kmh,RFV_N,H1LFV_N\n120,100,10\n180,120,12\n")
    eol = tmp_path / "rr_only.csv"
    eol.write_text("tyre_id,speed_kmh,H1RR_mm,H1RR_phase_deg\nA,6,0.8,10\n")
    for path in (hsu, eol):
        out = tmp_path / f"out_{path.stem}"
        assert main([str(path), "--tyre", "bias_ply", "--out", str(out)]) == 2
        assert not out.exists()
        err = capsys.readouterr().err
        assert path.name in err and len(err.strip().splitlines()) == 1


def test_nonlinear_rig_confirms_the_split_of_one_record(tmp_path):
    """The record with the largest stiffness share, re-run on the nonlinear Exudyn fixed axle with its
    runout and split stiffness variation, gives the measured RFV harmonics; a split off by 20 % fails."""
    from nu_exudyn.diagnose.eol_diagnosis import confirm_record
    from nu_exudyn.params.tyre import load_tyre
    rng = np.random.default_rng(5)
    tyres = {"A": record(rng, ((1, 0.5e-3, 0.2), (2, 0.2e-3, 1.0)), cfza=((1, 2.0e4, 0.7),), sheet=1.05),
             "B": record(rng, ((1, 0.4e-3, -0.5),))}
    eol = read_data(write_eol(tmp_path / "e.csv", tyres), "bias_ply")
    d = diagnose_eol(eol, "bias_ply", car=False)
    c = d["confirmation"]
    assert c["status"] == "confirmed" and c["tyre_id"] == "A" and c["max_relative_difference"] < 0.05, c
    assert "nonlinear fixed axle" in d["verified_by"]
    rec = eol.records[0]
    rr = [rec.runout_m[k].phasor() for k in ORDERS]
    rfv = [rec.rfv_N[k].phasor() for k in ORDERS]
    split_cfza = [complex(o["cfza_N_per_m"]) * np.exp(1j * o["cfza_phase_rad"]) for o in d["tyres"][0]["orders"]]
    bad = confirm_record(load_tyre("bias_ply"), rec, ORDERS, rr, [1.2 * x for x in split_cfza], rfv, [True] * 3)
    assert bad["status"] == "failed" and bad["max_relative_difference"] > 0.05, bad
