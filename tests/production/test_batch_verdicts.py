"""Issue 19 acceptance: the verdicts of a synthetic batch with known causes (production_truth.py: an independent
machine model and the true causes through the twin's own solve) agree with the verdicts computed from
the truth, precision and recall >= 95 % on clear cases; the CLI writes all or nothing."""
import json

import numpy as np
import pytest

from nu_exudyn.diagnose.predict import CUSTOMER_SPEEDS_KMH
from nu_exudyn.params.tyre import load_tyre
from nu_exudyn.production.batch import read_batch, run_batch
from nu_exudyn.production.batch_cli import DEFAULT_OUT  # noqa: F401 - the CLI module imports cleanly
from nu_exudyn.cli import main

from production_truth import ORDERS, machine_record, pp_of, true_car, write_eol

RFV_LIMIT_N = 150.0
HUB_FZ = 1                        # OUTPUTS order: Fx, Fz, ...
DEMIC_PP_N, DEMIC_H1_PP_N = 180.0, 138.0     # vehicle/production/customer_limits.toml, typed in
CLEAR = 0.10                      # a case is clear when its truth is more than 10 % from a limit


def _draw(rng, n):
    tyres = []
    for i in range(n):
        rc = {k: a * 1e-3 * np.exp(1j * rng.uniform(-np.pi, np.pi))
              for k, a in zip(ORDERS, (rng.uniform(0.05, 0.6), rng.uniform(0.0, 0.2), rng.uniform(0.0, 0.1),
                                       rng.uniform(0.0, 0.05)))}
        cfza = {}
        if rng.random() < 0.4:
            cfza = {k: a * np.exp(1j * rng.uniform(-np.pi, np.pi))
                    for k, a in zip(ORDERS[:2], (rng.uniform(0.0, 8000.0), rng.uniform(0.0, 4000.0)))}
        tyres.append((f"T{i:03d}", rc, cfza, rng.uniform(0.9, 1.1)))
    return tyres


def precision_recall(pred, truth):
    tp = np.sum(pred & truth)
    return tp / max(np.sum(pred), 1), tp / max(np.sum(truth), 1)


@pytest.fixture(scope="module")
def batch_and_truth(tmp_path_factory):
    rng = np.random.default_rng(19)
    params = load_tyre("radial_vehicle")
    tyres = _draw(rng, 80)
    recs, rfv_true, sev_true = {}, [], []
    for tid, rc, cfza, sheet in tyres:
        recs[tid], pp = machine_record(rng, rc, cfza, sheet)
        rfv_true.append(pp)
        car = true_car(params, rc, cfza, CUSTOMER_SPEEDS_KMH)
        pp_car = max(pp_of(ph, HUB_FZ) for ph in car.values())
        h1 = max(2 * abs(ph[1][HUB_FZ]) for ph in car.values())
        sev_true.append(max(pp_car / DEMIC_PP_N, h1 / DEMIC_H1_PP_N))
    path = write_eol(tmp_path_factory.mktemp("batch") / "eol.csv", recs, RFV_LIMIT_N)
    eol, limit, notes = read_batch(path, params)
    assert notes == [] and np.all(limit == RFV_LIMIT_N)
    return run_batch(eol, params, limit), np.array(rfv_true), np.array(sev_true)


def test_verdicts_agree_with_the_truth_on_clear_cases(batch_and_truth):
    b, rfv_true, sev_true = batch_and_truth
    t = b.tyres
    scrap_true, shake_true = rfv_true > RFV_LIMIT_N, sev_true > 1.0
    clear_f = np.abs(rfv_true / RFV_LIMIT_N - 1) > CLEAR
    clear_c = np.abs(sev_true - 1) > CLEAR
    assert clear_f.sum() >= 50 and clear_c.sum() >= 50
    assert 10 <= shake_true[clear_c].sum() <= clear_c.sum() - 10      # both verdicts occur
    p_f, r_f = precision_recall((t["factory"] == "scrap").to_numpy()[clear_f], scrap_true[clear_f])
    p_c, r_c = precision_recall((t["customer"] == "would_shake").to_numpy()[clear_c], shake_true[clear_c])
    print(f"factory scrap: precision {p_f:.3f}, recall {r_f:.3f} ({clear_f.sum()} clear tyres); "
          f"customer would-shake: precision {p_c:.3f}, recall {r_c:.3f} ({clear_c.sum()} clear tyres)")
    assert min(p_f, r_f, p_c, r_c) >= 0.95
    # and the severity itself: the prediction from the record against the truth's
    rel = np.abs(t["customer_severity"].to_numpy() / sev_true - 1)
    assert np.median(rel) < 0.05, np.median(rel)


def test_confusion_table_counts_every_tyre_once(batch_and_truth):
    b, _, _ = batch_and_truth
    c = b.summary["confusion"]
    assert sum(c.values()) == len(b.tyres) == 80
    t = b.tyres
    assert c["passed_but_would_shake"] == int(((t["factory"] == "pass") & (t["customer"] == "would_shake")).sum())
    assert all(lim["source"] for lim in b.summary["customer_limits"])


def test_cli_writes_three_files_and_refuses_bad_input_whole(tmp_path, capsys):
    rng = np.random.default_rng(5)
    recs = {f"A{i}": machine_record(rng, {1: 3e-4 + 0j, 2: 1e-4j}, {}, 1.0)[0] for i in range(3)}
    good = write_eol(tmp_path / "good.csv", recs)
    out = tmp_path / "out"
    assert main(["batch", str(good), "--tyre", "radial_vehicle", "--rfv-limit-N", "100", "--out", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["batch_orders.csv", "batch_summary.json", "batch_tyres.csv"]
    s = json.loads((out / "batch_summary.json").read_text())
    assert s["n_tyres"] == 3 and s["factory_rule"]["from"] == "option"
    bad_out = tmp_path / "bad"
    # no factory limit anywhere
    assert main(["batch", str(good), "--tyre", "radial_vehicle", "--out", str(bad_out)]) == 2
    # a phase column missing
    text = good.read_text().splitlines()
    header = text[0].split(",")
    j = header.index("H2RR_phase_deg")
    rows = [",".join(c for i, c in enumerate(line.split(",")) if i != j) for line in text]
    nophase = tmp_path / "nophase.csv"
    nophase.write_text("\n".join(rows) + "\n")
    assert main(["batch", str(nophase), "--tyre", "radial_vehicle", "--rfv-limit-N", "100", "--out", str(bad_out)]) == 2
    assert main(["batch", str(good), "--tyre", "radial_vehicle", "--rfv-limit-N", "100",
                 "--customer-limit", "hub_Fz_pp_kN=3", "--out", str(bad_out)]) == 2
    assert main(["batch", str(good), "--tyre", "radial_vehicle", "--rfv-limit-N", "100",
                 "--rim", str(tmp_path / "no_rim.csv"), "--out", str(bad_out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 4 and "H2RR_phase_deg" in err[1] and "hub_Fz_pp_kN" in err[2] and "no_rim" in err[3], err
    assert not bad_out.exists()
