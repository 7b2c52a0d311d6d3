"""The Campbell study: every crossing speed is the analytic n-th order one, V = 2 pi f re / n, with the
rolling radius the quarter-car rig rolls on, and the modes are those of the cars' eigen-analyses."""
import math

import numpy as np
import pytest

from nu_exudyn.params.tyre import load_tyre
from nu_exudyn.rigs.quarter_car import QuarterCarRig
from nu_exudyn.studies import get_study, run_study
from nu_exudyn.analysis.wheel_orders import order_frequency_hz
from nu_exudyn.studies.campbell import crossings


@pytest.fixture(scope="module")
def table():
    return run_study(get_study("campbell"))


def test_crossing_speeds_are_the_nth_order_formula(table):
    rig = QuarterCarRig(load_tyre("radial_vehicle"), None, 20.0, "single_point")
    re = rig.V / rig.Omega0                      # the radius the rolling wheel actually has
    ok = table[table["status"] == "ok"]
    assert len(ok) == len(table) and set(ok["order"]) == {1, 2, 3, 4}
    for r in ok.itertuples():
        v_mps = 2 * math.pi * r.freq_hz * re / r.order
        assert r.speed_kmh == pytest.approx(3.6 * v_mps, rel=2e-4), (r.mode, r.order)
        # at that speed the order's frequency, order x wheel rotation frequency, is the mode's
        assert r.order * (r.speed_kmh / 3.6 / re) / (2 * math.pi) == pytest.approx(r.freq_hz, rel=2e-4)


def test_modes_cover_both_cars(table):
    modes = set(zip(table["model"], table["mode"]))
    assert {("full_vehicle", m) for m in ("body bounce", "body pitch", "body roll", "front wheel hop",
                                          "rear wheel hop")} <= modes
    assert {("quarter_car", "bounce"), ("quarter_car", "wheel hop")} <= modes
    f = table.set_index(["model", "mode"])["freq_hz"]
    # the physics orders them: body modes near 1-2 Hz, wheel hop near 10-12 Hz (thesis 5.1)
    assert 0.8 < f["full_vehicle", "body bounce"].iloc[0] < 2.0
    assert 8.0 < f["full_vehicle", "front wheel hop"].iloc[0] < 16.0


def test_quarter_car_modes_are_its_eigen_analysis(table):
    rig = QuarterCarRig(load_tyre("radial_vehicle"), None, 10.0, "single_point")
    modes = rig.eigenmodes()
    want = {"bounce": next(m for m in modes if m["dominant"] == "body_z")["freq_hz"],
            "wheel hop": next(m for m in modes if m["dominant"] == "hub_z")["freq_hz"]}
    sub = table[(table["model"] == "quarter_car") & (table["tyre_model"] == "single_point")]
    for mode, f in want.items():
        assert sub[sub["mode"] == mode]["freq_hz"].iloc[0] == pytest.approx(f, rel=1e-9)


def test_crossings_of_synthetic_modes():
    re = 0.3
    rows = crossings([{"model": "m", "tyre_model": "t", "mode": "x", "freq_hz": 10.0}], re, 100.0)
    speeds = {r["order"]: r["speed_kmh"] for r in rows}
    # by hand: 2 pi 10 Hz 0.3 m = 18.85 m/s = 67.86 km/h for order 1
    assert speeds[1] == pytest.approx(67.858, abs=1e-3)
    assert speeds[2] == pytest.approx(67.858 / 2, abs=1e-3) and speeds[4] == pytest.approx(67.858 / 4, abs=1e-3)
    assert [r["in_range"] for r in rows] == [True, True, True, True]
    assert order_frequency_hz(np.array([speeds[3]]), 3, re)[0] == pytest.approx(10.0)


def test_figure_lines_pass_through_the_crossings():
    from nu_exudyn.report.figures_vehicle import campbell
    import matplotlib.pyplot as plt
    re = 0.31
    fig = campbell([("hop", 11.0), ("bounce", 1.2)], re, 150.0)
    ax = fig.axes[0]
    line = next(l for l in ax.lines if l.get_label() == "wheel order 2")
    v, f = line.get_data()
    vc = 2 * math.pi * 11.0 * re / 2 * 3.6
    assert np.interp(vc, v, f) == pytest.approx(11.0, rel=1e-3)
    assert ax.get_xlabel() == "forward speed V [km/h]" and ax.get_ylabel() == "frequency [Hz]"
    plt.close(fig)
