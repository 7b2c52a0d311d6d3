"""Match mounting (issue 19 item 2): a tyre whose radial runout equals the rim's at the opposite angle
is cancelled by the optimum (residual below 5 %), at the angle computed here by hand; the optimum is
never worse than a random mounting or the marking rule."""
import numpy as np
import pytest

from nu_exudyn.diagnose.formats import read_data
from nu_exudyn.params.tyre import load_tyre
from nu_exudyn.production.batch import run_batch
from nu_exudyn.production.mounting import Rim, metric_at, optimum, read_rim, rim_response
from nu_exudyn.production.verdicts import Limit

from production_truth import machine_record, write_eol

PP = Limit("hub_Fz_pp_N", 180.0, "test")
H1 = Limit("hub_Fz_h1_pp_N", 138.0, "test")


def _batch(tmp_path, tyres, rim, limits):
    params = load_tyre("radial_vehicle")
    rng = np.random.default_rng(1)
    recs = {tid: machine_record(rng, rc, {}, 1.0, noise_rr_m=0.0, noise_N=0.0)[0] for tid, rc in tyres.items()}
    eol = read_data(write_eol(tmp_path / "eol.csv", recs), params)
    return run_batch(eol, params, 1000.0, limits, rim=rim)


@pytest.mark.parametrize("orders", [(1,), (1, 2, 3)])
def test_runout_equal_to_the_rims_at_the_opposite_angle_is_cancelled(tmp_path, orders):
    """Tyre runout r_t(psi) = -r_rim(psi + beta): mounted with its mark beta after the valve, the tyre's
    point psi sits at wheel angle psi + beta and adds -r_rim there, so the wheel is round."""
    beta = np.radians(73.13)          # off the search grid
    rim = {1: 0.25e-3 * np.exp(0.4j), 2: 0.08e-3 * np.exp(-1.1j), 3: 0.05e-3 * np.exp(2.0j)}
    tyre = {k: -rim[k] * np.exp(1j * k * beta) for k in orders}       # r_t,k = -R_k e^{i k beta}
    R = Rim("rim", np.array([[rim[k] for k in orders]]), tuple(orders))
    limits = {PP.metric: PP, H1.metric: H1}
    b = _batch(tmp_path, {"T": tyre}, R, limits)
    t = b.tyres.iloc[0]
    assert abs(np.angle(np.exp(1j * (np.radians(t["mount_opt_deg"]) - beta)))) < np.radians(0.5)
    residual = t["hub_Fz_pp_N_opt"] / t["hub_Fz_pp_N"]          # against the tyre alone on a true rim
    print(f"orders {orders}: optimum {t['mount_opt_deg']:.2f} deg (hand: 73.13), residual {100 * residual:.2f} %")
    assert residual < 0.05
    assert t["hub_Fz_pp_N_random_mean"] > 0.8 * t["hub_Fz_pp_N"]      # a random mounting does not cancel
    # the grid search alone (without the marking rule's angle as a candidate) gets there too
    o = b.summary["orders"]
    A = rim_response(b.params, o, b.summary["speeds_kmh"], "unloaded")[None] * R.for_tyres(["T"], o)[:, None, :, None]
    best, _, _ = optimum(A, b.Y, o, limits)
    alone = metric_at(A, b.Y, best[:, None], o, PP.metric)[0, 0] / t["hub_Fz_pp_N"]
    print(f"  search alone: {np.degrees(best[0]):.2f} deg, residual {100 * alone:.2f} %")
    assert alone < 0.05


def test_optimum_beats_random_and_rule_over_a_batch(tmp_path):
    rng = np.random.default_rng(7)
    tyres = {f"T{i}": {k: a * 1e-3 * np.exp(1j * rng.uniform(-np.pi, np.pi))
                       for k, a in zip((1, 2, 3), rng.uniform(0.05, 0.4, 3))} for i in range(12)}
    rim_csv = tmp_path / "rim.csv"
    rim_csv.write_text("H1RR_mm,H1RR_phase_deg,H2RR_mm,H2RR_phase_deg\n0.4,30,0.1,-60\n")
    b = _batch(tmp_path, tyres, read_rim(rim_csv), {PP.metric: PP, H1.metric: H1})
    t = b.tyres
    assert (t["severity_opt"] <= t["severity_random_mean"] + 1e-12).all()
    assert (t["severity_opt"] <= t["severity_rule"] + 1e-12).all()
    m = b.summary["mounting"]
    assert m["median_gain_vs_random"] > 0.2
    print(f"batch gain: median {100 * m['median_gain_vs_random']:.0f} % over random, "
          f"{100 * m['median_gain_vs_rule']:.1f} % over the marking rule")
