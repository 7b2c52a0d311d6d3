"""Monte Carlo populations (issue 19 item 3): shares against known exceedance probabilities, the matrix
product against the twin run directly per tyre, the draw's correlations and angles, the intervals, bad specs.

The known case: a Rayleigh-distributed first-order runout a (scale s) is the only drawn term, so both
judges are a times a constant and P(over a limit L) = exp(-(L / c)^2 / (2 s^2)), c the constant computed
here independently (the fixed axle's state space, the twin's own ``car_order_response``)."""
import math

import numpy as np
import pandas as pd
import pytest
from scipy import special, stats

from nu_exudyn.cli import main
from nu_exudyn.models.contact import ContactLaw
from nu_exudyn.models.effects import RadialRunout
from nu_exudyn.models.effects.stiffness import StiffnessVariation
from nu_exudyn.models.effects.unbalance import MassUnbalance
from nu_exudyn.models.linear import linearise_fixed_axle, order_phasors
from nu_exudyn.models.nonuniformity import Nonuniformity
from nu_exudyn.params.tyre import load_tyre
from nu_exudyn.paths import vehicle_dir
from nu_exudyn.production.montecarlo import build_plant, draw, run, wilson
from nu_exudyn.production.spec import load_spec
from nu_exudyn.rigs.full_vehicle_twin import car_order_response

TYRE = "radial_vehicle"
SPEEDS = (80.0, 120.0)
SCALE_M = 0.1e-3
P_FACTORY, P_CUSTOMER = 0.10, 0.20


def _unit_factory_N_per_m() -> float:
    tyre = load_tyre(TYRE)
    lin = linearise_fixed_axle(ContactLaw(tyre), 6.0 / 3.6, tyre.Iw_nonuniformity_kgm2)
    return abs(order_phasors(lin, Nonuniformity.first_harmonic_runout(1.0), (1,))[0, 1])


def _unit_rack_mps2_per_m() -> float:
    a = 1e-4
    df = car_order_response(load_tyre(TYRE), Nonuniformity.first_harmonic_runout(a), SPEEDS)
    return float(df["rack_ay_rel_h1_mps2"].max()) / a


def _limit(c, p) -> float:
    """L with exp(-(L/c)^2 / 2 s^2) = p."""
    return float(c * SCALE_M * math.sqrt(-2 * math.log(p)))


@pytest.fixture(scope="module")
def rayleigh(tmp_path_factory):
    gf, gc = _unit_factory_N_per_m(), _unit_rack_mps2_per_m()
    path = tmp_path_factory.mktemp("spec") / "rayleigh.toml"
    path.write_text(f"""
[population]
tyre = "{TYRE}"
chunk = 5000
[speeds]
factory_kmh = 6.0
customer_kmh = [{SPEEDS[0]}, {SPEEDS[1]}]
[limits.factory]
rfv_h1_N = {_limit(gf, P_FACTORY)!r}
[limits.customer]
rack_ay_rel_mps2 = {_limit(gc, P_CUSTOMER)!r}
[draw.runout.h1]
distribution = "rayleigh"
scale_mm = {SCALE_M * 1e3!r}
""")
    spec = load_spec(path)
    return spec, build_plant(spec)


def _share(shares, q):
    return shares.set_index("quantity").loc[q]


def test_shares_converge_as_one_over_sqrt_n(rayleigh):
    """RMS error of the shares over 40 seeds, at N = 100, 1000, 10000: sqrt(N) RMS / sqrt(p (1 - p)) is ~1
    at each N (slope -1/2 on log-log; 40 seeds estimate an RMS to ~11 %, so the bounds are > 3.5 sd
    away), and the 95 % Wilson intervals hold the true p."""
    spec, plant = rayleigh
    ns, seeds = (100, 1000, 10000), range(40)
    rms, covered, cases = {}, 0, 0
    for n in ns:
        err = {"factory_over_rfv_h1_N": [], "customer_over_rack_ay_rel_mps2": []}
        for seed in seeds:
            _, shares, _ = run(spec.with_run(n, seed), plant=plant)
            for q, p in zip(err, (P_FACTORY, P_CUSTOMER)):
                row = _share(shares, q)
                err[q].append(row["share"] - p)
                covered += row["ci_low"] <= p <= row["ci_high"]
                cases += 1
        rms[n] = {q: float(np.sqrt(np.mean(np.square(e)))) for q, e in err.items()}
    for q, p in zip(rms[ns[0]], (P_FACTORY, P_CUSTOMER)):
        normed = [rms[n][q] * math.sqrt(n / (p * (1 - p))) for n in ns]
        slope = np.polyfit(np.log(ns), np.log([rms[n][q] for n in ns]), 1)[0]
        print(f"{q}: sqrt(N) RMS / sqrt(p(1-p)) = {', '.join(f'{x:.2f}' for x in normed)}; slope {slope:.3f}")
        assert all(0.6 < x < 1.5 for x in normed), normed
        assert -0.65 < slope < -0.35, slope
    assert covered / cases >= 0.85, f"{covered} of {cases} intervals hold the true share"


def test_confusion_of_one_cause_is_the_gap_between_the_limits(rayleigh):
    """Both judges grow with the one amplitude: the customer limit is the stricter (p 0.2 against 0.1), so no
    tyre is scrapped and fine, and 'passed but shakes' is P_CUSTOMER - P_FACTORY."""
    spec, plant = rayleigh
    n = 40000
    _, shares, _ = run(spec.with_run(n, 7), plant=plant)
    assert _share(shares, "scrapped_but_fine")["count"] == 0
    gap = P_CUSTOMER - P_FACTORY
    got = _share(shares, "passed_but_shakes")["share"]
    assert abs(got - gap) < 4 * math.sqrt(gap * (1 - gap) / n), got
    assert _share(shares, "caught_of_shaking")["share"] == pytest.approx(P_FACTORY / P_CUSTOMER, abs=0.03)


def test_matrix_product_equals_the_twin_run_per_tyre(tmp_path):
    """Every term of the example spec drawn; three tyres' factory RFV and customer maxima through the unit
    responses equal the fixed axle and the twin (car_order_response) run with those tyres' effects."""
    spec = load_spec(vehicle_dir() / "production" / "example_population.toml").with_run(3, 11)
    from dataclasses import replace
    spec = replace(spec, customer_kmh=SPEEDS, chunk=3)
    table, _, _ = run(spec)
    tyre = load_tyre(TYRE)
    lin = linearise_fixed_axle(ContactLaw(tyre), spec.factory_kmh / 3.6, tyre.Iw_nonuniformity_kgm2)
    for _, row in table.iterrows():
        runout = [0j] * 4
        effects = []
        for v in spec.variables:
            stem = v.name.replace(".", "_")
            unit = {"runout": "m", "stiffness": "N_per_m", "unbalance": "kgm"}[v.name.split(".")[0]]
            a, ph = row[f"{stem}_{unit}"], row[f"{stem}_phase_rad"]
            if unit == "m":
                runout[v.order - 1] = a * np.exp(1j * ph)
            elif unit == "N_per_m":
                effects.append(StiffnessVariation(a, ph, v.order))
            else:
                effects.append(MassUnbalance(a, ph))
        nu = Nonuniformity.of(RadialRunout.of_orders(runout), *effects)
        F = order_phasors(lin, nu, (1, 2, 3, 4))[:, 1]
        np.testing.assert_allclose(row[[f"rfv_h{k}_N" for k in (1, 2, 3, 4)]].to_numpy(float), np.abs(F),
                                   rtol=1e-6)
        twin = car_order_response(tyre, nu, SPEEDS)
        for stem, unit in (("Fz", "N"), ("Fx", "N"), ("rack_ay_rel", "mps2")):
            worst = twin[[f"{stem}_h{k}_{unit}" for k in (1, 2, 3, 4)]].to_numpy().max()
            key = f"hub_{stem}" if stem != "rack_ay_rel" else stem
            assert row[f"{key}_max_{unit}"] == pytest.approx(worst, rel=1e-6)


@pytest.mark.parametrize("runout_mm", [0.5, 30.0])
def test_lift_off_is_the_twins_own_flag(tmp_path, runout_mm):
    """A tyre whose contact-force swing exceeds the static load is flagged as the twin flags it."""
    path = tmp_path / "s.toml"
    path.write_text(_spec_text().replace('distribution = "lognormal"\nmedian_mm = 0.1\nsigma_ln = 0.5',
                                         f'distribution = "constant"\nvalue_mm = {runout_mm}')
                    .replace("scale_N_per_m = 1000.0", "scale_N_per_m = 1.0"))
    table, _, facts = run(load_spec(path).with_run(5, 0))
    twin = car_order_response(load_tyre(TYRE), Nonuniformity.first_harmonic_runout(runout_mm * 1e-3), (100.0,))
    assert list(table["lift_off"]) == [bool(twin["lift_off"].iloc[0])] * 5
    assert facts["lift_off_tyres"] == (5 if runout_mm > 10 else 0)


def _spec_text(extra_draw="", correlation=""):
    return f"""
[population]
tyre = "{TYRE}"
chunk = 1000
[speeds]
customer_kmh = [100.0]
[limits.factory]
rfv_pp_N = 100.0
[limits.customer]
hub_Fz_N = 80.0
[draw.runout.h1]
distribution = "lognormal"
median_mm = 0.1
sigma_ln = 0.5
[draw.stiffness.h1]
distribution = "rayleigh"
scale_N_per_m = 1000.0
angle = "von_mises"
angle_mean_deg = 90.0
angle_kappa = 2.0
angle_relative_to = "runout.h1"
{extra_draw}
{correlation}
"""


def test_draw_has_the_copula_correlation_and_the_relative_angles(tmp_path):
    """Spearman's rho of a Gaussian copula is (6/pi) asin(rho/2); a von Mises offset about another angle has
    mean resultant I1(kappa)/I0(kappa) at its mean direction; the lognormal median is kept."""
    path = tmp_path / "s.toml"
    path.write_text(_spec_text(correlation='[[correlation]]\nvariables = ["runout.h1", "stiffness.h1"]\nrho = 0.6'))
    spec = load_spec(path)
    amp, ang = draw(spec, 0, 40000)
    rs = stats.spearmanr(amp[:, 0], amp[:, 1]).statistic
    assert rs == pytest.approx(6 / math.pi * math.asin(0.3), abs=0.02)
    assert np.median(amp[:, 0]) == pytest.approx(1e-4, rel=0.02)
    d = np.exp(1j * (ang[:, 1] - ang[:, 0]))
    assert abs(d.mean()) == pytest.approx(float(special.i1(2.0) / special.i0(2.0)), abs=0.01)
    assert np.angle(d.mean()) == pytest.approx(math.pi / 2, abs=0.02)


def test_a_chunk_is_drawn_from_its_own_seed(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text(_spec_text())
    spec = load_spec(path)
    a = run(spec.with_run(2500, 3))[0]
    b = run(spec.with_run(3000, 3))[0]
    pd.testing.assert_frame_equal(a.iloc[:2000], b.iloc[:2000])      # chunks 0 and 1 whole in both
    assert list(a["chunk"].unique()) == [0, 1, 2] and len(a) == 2500


def test_cli_writes_the_population_whole_or_not_at_all(tmp_path, monkeypatch, capsys):
    """The happy path writes Parquet, shares and summary that agree with each other; a chunk that fails
    leaves no folder at all (exit 1)."""
    import nu_exudyn.production.montecarlo as mc
    path = tmp_path / "s.toml"
    path.write_text(_spec_text())
    out = tmp_path / "ok"
    assert main(["montecarlo", str(path), "--n", "1500", "--out", str(out)]) == 0
    table = pd.read_parquet(out / "population.parquet")
    shares = pd.read_csv(out / "shares.csv").set_index("quantity")
    assert len(table) == 1500 and shares.loc["scrapped", "count"] == table["scrapped"].sum()
    assert shares.loc["shakes", "count"] == (table["hub_Fz_max_N"] > 80.0).sum()
    assert (out / "summary.json").is_file()
    real = mc.evaluate_chunk

    def second_fails(spec, plant, index):
        if index == 1:
            raise RuntimeError("disk on fire")
        return real(spec, plant, index)
    monkeypatch.setattr(mc, "evaluate_chunk", second_fails)
    bad = tmp_path / "bad"
    assert main(["montecarlo", str(path), "--n", "1500", "--out", str(bad)]) == 1
    assert "disk on fire" in capsys.readouterr().err and not bad.exists()


def test_composite_rfv_is_the_dense_peak_to_peak():
    """The sampled-then-refined peak-to-peak of a four-order series equals a 200 000-point sampling."""
    from nu_exudyn.production.montecarlo import _peak_to_peak
    rng = np.random.default_rng(4)
    F = rng.normal(size=(50, 4)) + 1j * rng.normal(size=(50, 4))
    F[:, 1:] *= rng.uniform(0.2, 1.5, size=(50, 3))
    phi = np.linspace(0, 2 * math.pi, 200_000, endpoint=False)
    dense = np.imag(F @ np.exp(1j * np.outer((1, 2, 3, 4), phi)))
    np.testing.assert_allclose(_peak_to_peak(F, (1, 2, 3, 4)), np.ptp(dense, axis=1), rtol=1e-8)


@pytest.mark.parametrize("k,n", [(0, 20), (3, 40), (50, 100), (999, 1000)])
def test_wilson_interval_matches_scipy(k, n):
    ci = stats.binomtest(k, n).proportion_ci(confidence_level=0.95, method="wilson")
    assert wilson(k, n) == pytest.approx((ci.low, ci.high), abs=1e-12)


@pytest.mark.parametrize("edit,key", [
    (lambda s: s.replace("[speeds]", "colour = 3\n[speeds]"), "population.colour"),
    (lambda s: s + '[draw.unbalance.h2]\ndistribution = "rayleigh"\nscale_gm = 1.0\n', "draw.unbalance.h2"),
    (lambda s: s + '[[correlation]]\nvariables = ["runout.h1", "stiffness.h1"]\nrho = 1.5\n', "correlation[0].rho"),
    (lambda s: s.replace("scale_N_per_m = 1000.0", "scale_N_per_m = 1e12"), "draw.stiffness.h1.scale_N_per_m"),
    (lambda s: s.replace("median_mm = 0.1\n", ""), "draw.runout.h1.median_mm"),
    (lambda s: s.replace('angle_relative_to = "runout.h1"', 'angle_relative_to = "runout.h7"'),
     "draw.stiffness.h1.angle_relative_to"),
    (lambda s: s.replace("hub_Fz_N = 80.0", "hub_Fz_N = -1.0"), "limits.customer.hub_Fz_N"),
    (lambda s: s.replace("[100.0]", "[100.0, 0.0]"), "speeds.customer_kmh"),
    (lambda s: "synthetic = 1\n" + s, "synthetic"),
    (lambda s: s.replace('distribution = "lognormal"', 'distribution = "weibull"'), "draw.runout.h1.distribution"),
])
def test_bad_spec_exits_2_naming_file_and_key(tmp_path, capsys, edit, key):
    path = tmp_path / "bad.toml"
    path.write_text(edit(_spec_text()))
    out = tmp_path / "out"
    assert main(["montecarlo", str(path), "--n", "10", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and str(path) in err and key in err, err
    assert not out.exists()
