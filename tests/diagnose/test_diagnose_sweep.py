"""Many random hidden effects (slow): the rules were not tuned to the few cases of the default tests.

Each case draws a runout (sometimes with a second harmonic), a model-form error (loaded radius and
eta off), sensor noise and one effect of clearly practical size (or none) with random phase; the
diagnosis must name it every time. Effects near the practical-size threshold are left out on purpose:
there the answer ``none`` is the rule working, not failing.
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


@pytest.mark.slow
def test_random_hidden_effects(tmp_path):
    rng = np.random.default_rng(2026)
    wrong = []
    for k in range(32):
        kind = KINDS[k % 4]
        truth = _case(rng, kind)
        rows = measured_rows(clean_run(truth), noise_x=rng.uniform(1, 10), noise_z=rng.uniform(2, 20), seed=k)
        d = diagnose(write_csv(tmp_path / "data.csv", rows), "bias_ply").summary
        if d["cause"] != kind or (kind != "none" and d["gain"]["fx_residual_reduction"] < 0.5):
            wrong.append((k, kind, d["cause"], truth))
    assert not wrong


# ---- the order-harmonic formats: HSU tables (ring truth) and end-of-line records --------------------

HSU_KINDS = ("radial_stiffness_variation", "mass_unbalance", "effective_radius_variation",
             "tangential_force_variation", "rigid_ring", "none")


def _hsu_case(rng, kind):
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
    return Tyre(runout=runout, sheet=sheet, **extra)


def _hsu_wrong(tmp_path, rng, k, speeds, phases):
    from nu_exudyn.diagnose.formats import read_data
    from nu_exudyn.diagnose.hsu_diagnosis import diagnose_hsu
    from ring_truth import clean_phasors, hsu_rows, write
    kind = HSU_KINDS[k % len(HSU_KINDS)]
    tyre = _hsu_case(rng, kind)
    header, rows = hsu_rows(clean_phasors(tyre, speeds), noise_N=rng.uniform(0.5, 3.0), seed=k, phases=phases)
    d = diagnose_hsu(read_data(write(tmp_path / "hsu.csv", header, rows), "bias_ply"), "bias_ply")[0]
    # a cause not separable from a rival names every candidate: "a|b"
    named = {c for part in d["cause"].split("+") for c in part.split("|")} | {r["rival"].split(" ")[0] for r in d["rivals"]}
    if kind == "none":
        return None if d["cause"] == "none" or d["verdict"] == "not separable" else (k, kind, d["cause"])
    if kind not in named or d["gain"]["residual_reduction"] < 0.5:
        return (k, kind, d["cause"], [r["rival"] for r in d["rivals"]], d["gain"]["residual_reduction"])
    return None


@pytest.mark.slow
def test_random_hidden_effects_hsu(tmp_path):
    """Each effect of practical size named (chosen, or declared not separable from the chosen one), the
    residual at least halved; no effect: none (or an honest not separable)."""
    rng = np.random.default_rng(2027)
    speeds = (120.0, 140.0, 160.0, 180.0, 200.0, 220.0, 240.0)
    wrong = [w for k in range(24) if (w := _hsu_wrong(tmp_path, rng, k, speeds, phases=k % 2 == 0))]
    assert not wrong


def test_random_hidden_effects_hsu_reduced(tmp_path):
    """The default run's form of the sweep: two random cases at three speeds."""
    rng = np.random.default_rng(7)
    wrong = [w for k in (0, 1) if (w := _hsu_wrong(tmp_path, rng, k, (120.0, 180.0, 240.0), phases=True))]
    assert not wrong


def test_random_end_of_line_records(tmp_path):
    """Runout and stiffness variation at random orders, sizes, phases and sheet errors over 40 tyres: a
    stiffness variation of practical size is named at its order, a clean order is not."""
    from nu_exudyn.diagnose.eol_diagnosis import diagnose_eol
    from nu_exudyn.diagnose.formats import read_data
    from test_diagnose_eol import record, write_eol
    rng = np.random.default_rng(99)
    tyres, hidden = {}, {}
    for k in range(40):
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
    assert not wrong
