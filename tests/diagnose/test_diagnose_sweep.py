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
