"""Random hidden effects for every format: the rules were not tuned to the few cases of the other tests.

Each case draws a runout (sometimes with higher harmonics), a model-form error (sheet off by up to 10 %,
or loaded radius and eta off), sensor noise and one effect of clearly practical size (or none) with
random phase; the diagnosis must name it (chosen, or declared not separable from the chosen one) and
cut the residual by half. Effects near the practical-size threshold are left out on purpose: there the
answer ``none`` is the rule working, not failing. Each sweep prints its hit rate; the full forms are
``slow``, a reduced form of each runs by default (time series, HSU table, end-of-line records).
"""
import math

import numpy as np
import pytest

from nu_exudyn.diagnose import diagnose
from diagnose_truth import Truth, clean_run, measured_rows, write_csv

KINDS = ("radial_stiffness_variation", "mass_unbalance", "effective_radius_variation", "none")


def _case(rng, kind):
    rc = rng.uniform(0.5e-3, 1.2e-3)
    runout = ((1, rc, rng.uniform(-math.pi, math.pi)),)
    if rng.random() < 0.5:
        runout += ((2, rng.uniform(0.1, 0.5) * rc, rng.uniform(-math.pi, math.pi)),)
    form = dict(axle_offset_m=rng.uniform(-5e-4, 5e-4), eta_offset=rng.uniform(-0.04, 0.04))
    phase = rng.uniform(-math.pi, math.pi)
    effect = {"radial_stiffness_variation": dict(cfza=rng.uniform(0.5, 1.5) * rc * 190000.0 / 0.0158, cfza_phase=phase),
              "mass_unbalance": dict(unbalance=rng.uniform(0.006, 0.015), unbalance_phase=phase),
              "effective_radius_variation": dict(re_var=rng.uniform(0.3, 0.6) * 1e-3, re_var_phase=phase),
              "none": {}}[kind]
    return Truth(runout=runout, **effect, **form)


def hit_rate(name: str, wrong: list, total: int) -> float:
    rate = 1.0 - len(wrong) / total
    print(f"sweep {name}: {total - len(wrong)}/{total} hits ({100 * rate:.0f} %); misses: {wrong}")
    return rate


def _judge(d: dict, kind: str):
    """None if the diagnosis d got the hidden ``kind`` right, else what it said."""
    # a cause not separable from a rival names every candidate: "a|b"
    named = {c for part in d["cause"].split("+") for c in part.split("|")} | {r["rival"].split(" ")[0] for r in d["rivals"]}
    if kind == "none":
        return None if d["cause"] == "none" or d["verdict"] == "not separable" else (kind, d["cause"])
    if kind not in named or d["gain"]["residual_reduction"] < 0.5:
        return (kind, d["cause"], [r["rival"] for r in d["rivals"]], round(d["gain"]["residual_reduction"], 3))
    return None


@pytest.mark.slow
def test_random_hidden_effects(tmp_path):
    """The single-point truth (diagnose_truth.py) with model-form errors, 8 speeds 10-150 km/h."""
    rng = np.random.default_rng(2026)
    wrong = []
    n = 32
    for k in range(n):
        kind = KINDS[k % 4]
        truth = _case(rng, kind)
        rows = measured_rows(clean_run(truth), noise_x=rng.uniform(1, 10), noise_z=rng.uniform(2, 20), seed=k)
        d = diagnose(write_csv(tmp_path / "data.csv", rows), "bias_ply", exudyn=False).summary
        if (w := _judge(d, kind)):
            wrong.append((k,) + w)
    assert hit_rate("time series, single-point truth", wrong, n) >= 0.9


# ---- time series from the ring truth (ring dynamics, sheet +-10 %, higher runout harmonics) ---------

TS_KINDS = ("radial_stiffness_variation", "mass_unbalance", "effective_radius_variation", "rigid_ring", "none")


def _ts_wrong(tmp_path, rng, k, speeds):
    import ts_truth
    kind = TS_KINDS[k % len(TS_KINDS)]
    tyre = _hsu_case(rng, kind, ring_always=kind != "none")
    clean = ts_truth.clean_revolutions(tyre, speeds)
    path = ts_truth.write(tmp_path / "ts.csv", clean, n_rev=int(rng.integers(1, 3)), noise_x=rng.uniform(1, 10),
                          noise_z=rng.uniform(2, 20), seed=k)
    w = _judge(diagnose(path, "bias_ply", exudyn=False).summary, kind)
    return None if w is None else (k,) + w


@pytest.mark.slow
def test_random_hidden_effects_time_series(tmp_path):
    rng = np.random.default_rng(2028)
    n = 20
    wrong = [w for k in range(n) if (w := _ts_wrong(tmp_path, rng, k, (30.0, 60.0, 90.0, 120.0, 150.0, 180.0,
                                                                           210.0, 240.0)))]
    assert hit_rate("time series, ring truth", wrong, n) >= 0.9


def test_random_hidden_effects_time_series_reduced(tmp_path):
    """The default run's form: two random cases at four speeds."""
    rng = np.random.default_rng(11)
    wrong = [w for k in (0, 1) if (w := _ts_wrong(tmp_path, rng, k, (30.0, 90.0, 150.0, 210.0)))]
    assert hit_rate("time series reduced", wrong, 2) == 1.0


# ---- the order-harmonic formats: HSU tables (ring truth) and end-of-line records --------------------

HSU_KINDS = ("radial_stiffness_variation", "mass_unbalance", "effective_radius_variation",
             "tangential_force_variation", "rigid_ring", "none")


def _hsu_case(rng, kind, ring_always=False):
    """A ring-truth tyre with the hidden ``kind``; ``ring_always``: every tyre has the sheet's ring (the
    real tyre's body), the "rigid_ring" kind a softer one."""
    from ring_truth import Ring, Tyre
    rc = rng.uniform(0.6e-3, 1.2e-3)
    runout = ((1, rc, rng.uniform(-math.pi, math.pi)),)
    if kind == "rigid_ring" or rng.random() < 0.5:
        runout += ((2, rng.uniform(0.2, 0.4) * rc, rng.uniform(-math.pi, math.pi)),
                   (3, rng.uniform(0.1, 0.3) * rc, rng.uniform(-math.pi, math.pi)))
    phase = rng.uniform(-math.pi, math.pi)
    sheet = tuple(rng.uniform(0.9, 1.1, 5))
    extra = {"radial_stiffness_variation": dict(cfza=((1, rng.uniform(0.5, 1.5) * rc * 190000.0 / 0.0158, phase),)),
             "mass_unbalance": dict(unbalance=rng.uniform(0.006, 0.015), unbalance_phase=phase),
             "effective_radius_variation": dict(re_var=((1, rng.uniform(0.3, 0.6) * 1e-3, phase),)),
             "tangential_force_variation": dict(ft=((1, rng.uniform(0.3, 0.6) * rc * 190000.0, phase),)),
             "rigid_ring": dict(ring=Ring().softer_vertical(rng.uniform(0.45, 1.0))),
             "none": {}}[kind]
    if ring_always and "ring" not in extra:
        extra["ring"] = Ring()
    return Tyre(runout=runout, sheet=sheet, **extra)


def _hsu_wrong(tmp_path, rng, k, speeds, phases):
    from nu_exudyn.diagnose.formats import read_data
    from nu_exudyn.diagnose.hsu_diagnosis import diagnose_hsu
    from ring_truth import clean_phasors, hsu_rows, write
    kind = HSU_KINDS[k % len(HSU_KINDS)]
    tyre = _hsu_case(rng, kind)
    header, rows = hsu_rows(clean_phasors(tyre, speeds), noise_N=rng.uniform(0.5, 3.0), seed=k, phases=phases)
    d = diagnose_hsu(read_data(write(tmp_path / "hsu.csv", header, rows), "bias_ply"), "bias_ply")[0]
    w = _judge(d, kind)
    return None if w is None else (k,) + w


@pytest.mark.slow
def test_random_hidden_effects_hsu(tmp_path):
    """Each effect of practical size named (chosen, or declared not separable from the chosen one), the
    residual at least halved; no effect: none (or an honest not separable)."""
    rng = np.random.default_rng(2027)
    speeds = (120.0, 140.0, 160.0, 180.0, 200.0, 220.0, 240.0)
    wrong = [w for k in range(24) if (w := _hsu_wrong(tmp_path, rng, k, speeds, phases=k % 2 == 0))]
    assert hit_rate("HSU, ring truth", wrong, 24) >= 0.9


def test_random_hidden_effects_hsu_reduced(tmp_path):
    """The default run's form of the sweep: two random cases at three speeds."""
    rng = np.random.default_rng(7)
    wrong = [w for k in (0, 1) if (w := _hsu_wrong(tmp_path, rng, k, (120.0, 180.0, 240.0), phases=True))]
    assert hit_rate("HSU reduced", wrong, 2) == 1.0


def _eol_sweep(tmp_path, seed, n_tyres):
    """Runout and stiffness variation at random orders, sizes, phases and sheet errors over n_tyres
    tyres: a stiffness variation of practical size is named at its order, a clean order is not."""
    from nu_exudyn.diagnose.eol_diagnosis import diagnose_eol
    from nu_exudyn.diagnose.formats import read_data
    from test_diagnose_eol import record, write_eol
    rng = np.random.default_rng(seed)
    tyres, hidden = {}, {}
    for k in range(n_tyres):
        runout = tuple((n, rng.uniform(0.1, 0.8) * 1e-3 / n, rng.uniform(-math.pi, math.pi)) for n in (1, 2, 3))
        n_h = int(rng.integers(0, 4))          # 0: no stiffness variation
        cfza = ((n_h, rng.uniform(0.8, 2.5) * 1e4, rng.uniform(-math.pi, math.pi)),) if n_h else ()
        tyres[f"T{k}"] = record(rng, runout, cfza, sheet=rng.uniform(0.9, 1.1))
        hidden[f"T{k}"] = n_h
    d = diagnose_eol(read_data(write_eol(tmp_path / "eol.csv", tyres), "bias_ply"), "bias_ply")
    wrong = []
    for t in d["tyres"]:
        for o in t["orders"]:
            named = o["verdict"] in ("stiffness_variation", "both")
            if named != (o["order"] == hidden[t["tyre_id"]]):
                wrong.append((t["tyre_id"], o["order"], hidden[t["tyre_id"]], o["verdict"]))
    return hit_rate(f"end of line, {n_tyres} tyres (tyre x order)", wrong,
                    sum(len(t["orders"]) for t in d["tyres"]))


def test_random_end_of_line_records(tmp_path):
    """The default run's form: 40 tyres."""
    assert _eol_sweep(tmp_path, 99, 40) == 1.0


@pytest.mark.slow
def test_random_end_of_line_records_full(tmp_path):
    assert _eol_sweep(tmp_path, 100, 1000) >= 0.99
