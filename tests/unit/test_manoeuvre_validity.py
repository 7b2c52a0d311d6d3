"""Issue 20 item 4: a manoeuvre run that leaves its path or spins is `failed` with the reason, never
`ok`; the standstill rules of the brake and the contact. Synthetic trajectories whose answers are
written out here (a car on a circle of known radius, a car in or out of a cone lane)."""
import math

import numpy as np
import pandas as pd
import pytest

from nu_exudyn.analysis.handling import circle_departure, lane_departures, path_radius_series, standstill_metrics
from nu_exudyn.driver.paths import iso3888_1_gates
from nu_exudyn.studies import manoeuvre_tests as mt
from nu_exudyn.studies import manoeuvres as ms
from nu_exudyn.vehicle.rolling import STANDSTILL_SPEED_MPS, brake_torque, standstill_weight


def _circle_run(radius_m, V=20.0, sw_deg=30.0, beta_deg=-1.0, t_end=6.0, dt=0.01):
    """Histories of a car driving steadily on a circle of ``radius_m`` at V: yaw rate V / radius, a_y
    V^2 / radius (the channels the ISO 4138 point reads)."""
    t = np.arange(0.0, t_end, dt)
    one = np.ones_like(t)
    r = V / radius_m
    return {"time": t, "v_body_mps": V * one, "yaw_rate_radps": r * one, "ay_body_mps2": V * r * one,
            "delta_sw_rad": math.radians(sw_deg) * one, "beta_rad": math.radians(beta_deg) * one,
            "roll_rad": math.radians(2.0) * one}


@pytest.mark.parametrize("radius, failed", [(100.0, False), (108.0, False), (92.0, False), (111.0, True),
                                            (89.0, True), (1055.0, True)])
def test_a_point_whose_path_radius_departs_by_more_than_10_percent_is_failed(radius, failed):
    """Acceptance (issue 20): the ISO 4138 point's own logic on a synthetic trajectory of a known radius.
    (1055 m is the loaded 7 m/s^2 point of the report the issue read, which was marked ok.)"""
    out = mt.steady_circle_point(_circle_run(radius), 4.0, 100.0, 4.0)
    assert (out.get("status") == "failed") is failed
    if failed:
        assert "left the circle" in out["error"] and f"{radius:.0f} m" in out["error"]
    path = next(y for q, x, y, *_ in out["rows"] if q == "path_radius")
    assert path == pytest.approx(radius)
    assert circle_departure(radius, 100.0) != "" if failed else circle_departure(radius, 100.0) == ""


def test_a_spun_car_is_failed_even_on_radius():
    out = mt.steady_circle_point(_circle_run(100.0, beta_deg=-25.0), 4.0, 100.0, 4.0)
    assert out["status"] == "failed" and "spun" in out["error"]
    assert "infinite" in circle_departure(math.inf, 100.0)


def test_path_radius_series():
    assert list(path_radius_series([20.0, 20.0], [0.2, 0.0])) == [100.0, math.inf]


def _study_results(points):
    """map_points-shaped results of ISO 4138 points: each (load state, a_y) is a car on a circle at
    a_y whose path radius is given (None: the solver failed)."""
    out = []
    for ls, ay, radius in points:
        if radius is None:
            out.append({"status": "failed", "error": "RuntimeError: rolling car: time integration failed"})
            continue
        V = math.sqrt(ay * 100.0)
        res = _circle_run(radius, V=V, sw_deg=30.0 + 2.0 * ay, beta_deg=-0.3 * ay)
        out.append({"status": "ok", "error": "", **mt.steady_circle_point(res, 4.0, 100.0, ay)})
    return out


class _Ctx:
    quick = False

    def __init__(self, results):
        self.results = results

    def points(self, fn, grid, label):
        return self.results


def test_the_study_reports_a_run_off_its_circle_as_failed_and_keeps_it_out_of_the_fit(monkeypatch):
    """The study's logic on synthetic points: the loaded 7 m/s^2 step off its circle is failed with the
    reason (its rows kept for data.csv, out of the gradients), the summary says so per run; the
    unloaded 8 m/s^2 step failed in the solver, so the highest held step is no limit (failed metric)."""
    grid = [("unloaded", a) for a in (1.0, 2.0, 3.0, 7.0, 8.0)] + [("loaded", a) for a in (1.0, 2.0, 3.0, 7.0)]
    radii = {("unloaded", 8.0): None, ("loaded", 7.0): 1055.0}
    results = _study_results([(ls, a, radii.get((ls, a), 100.0)) for ls, a in grid])
    monkeypatch.setattr(ms, "manoeuvre_grid", lambda study, quick: grid)
    study = type("S", (), {"name": "iso4138-steady-circular"})()
    df = ms.run_manoeuvre_study(study, _Ctx(results))
    loaded7 = df[(df["load_state"] == "loaded") & (df["variant"] == "7")]
    assert set(loaded7["status"]) == {"failed"} and loaded7["error"].str.contains("left the circle").all()
    assert (loaded7["quantity"] == "path_radius").any()            # what the run did stays in the table
    s = ms.manoeuvre_summary(study, df)
    assert s["run_status@loaded,7"].startswith("failed: left the circle")
    assert s["run_status@loaded,3"] == "ok"
    assert s["failed_points"] == 2
    assert s["max_ay_on_circle_mps2@loaded"] == pytest.approx(3.0)               # the failed step is no held step
    assert "max_ay_on_circle_mps2@unloaded" not in s              # 7 is only a lower bound
    assert "numerical reason" in s["max_ay_on_circle_mps2_status@unloaded"]
    assert "sec34_steady_ay_max@unloaded car" not in s           # so it is not compared with the thesis


def test_lane_departures_name_the_lane_and_the_excess():
    width = 1.8
    lanes = iso3888_1_gates(width)
    x = np.linspace(0.0, 125.0, 1251)
    centre = np.interp(x, [l[0] for l in lanes] + [l[1] for l in lanes], [l[2] for l in lanes] * 2)
    y_ok = np.zeros_like(x)
    for xs, xe, yc, w in lanes:
        y_ok[(x >= xs) & (x <= xe)] = yc
    assert lane_departures(x, y_ok, lanes, width) == []
    xs, xe, yc, w = lanes[1]
    y_out = y_ok.copy()
    shift = 0.5 * w - 0.5 * width + 0.25           # the body edge 0.25 m past the cones of lane 3
    y_out[(x >= xs) & (x <= xe)] = yc + shift
    (lane, excess), = lane_departures(x, y_out, lanes, width)
    assert lane == 3 and excess == pytest.approx(0.25)
    assert centre.shape == x.shape


def test_brake_holds_the_wheel_when_it_can_and_slides_otherwise():
    # at rest and able to hold: exactly the holding torque
    assert brake_torque(2000.0, 0.2, -700.0) == -700.0
    # holding needs more than the brake gives: it slides, full torque against the spin
    assert brake_torque(500.0, 0.2, -700.0) == pytest.approx(-500.0 * math.tanh(0.2 / 0.5))
    # spinning: the sliding torque whatever the holding torque
    assert brake_torque(2000.0, 50.0, -10.0) == pytest.approx(-2000.0)
    assert brake_torque(0.0, 0.2, -700.0) == 0.0


def test_standstill_weight_is_pac2002s_low_speed_fade():
    assert standstill_weight(0.0) == 1.0
    assert standstill_weight(STANDSTILL_SPEED_MPS) == 0.0 and standstill_weight(30.0) == 0.0
    assert standstill_weight(0.5 * STANDSTILL_SPEED_MPS) == pytest.approx(0.5)
    assert standstill_weight(-0.25) == standstill_weight(0.25)


def test_standstill_metrics_on_a_roll_back():
    t = np.linspace(0.0, 2.0, 201)
    v = np.where(t < 1.0, 1.0 - t, -0.1 * np.sin(np.pi * (t - 1.0)))     # stops at 1 s, rolls back
    ax = np.gradient(v, t)
    m = standstill_metrics(t, v, v, ax, 1.0)
    assert m["min_speed_mps"] == pytest.approx(-0.1, abs=1e-3)
    assert m["wheel_travel_back_m"] == pytest.approx(0.2 / np.pi, rel=1e-3)
    assert m["max_ax_mps2"] == pytest.approx(0.1 * np.pi, rel=2e-2)


def test_caption_names_each_failed_run_and_its_reason():
    from nu_exudyn.report.figures_manoeuvres import manoeuvre_caption
    s = {"study": "iso3888-lane-change", "run_status@unloaded": "ok",
         "run_status@loaded": "failed: the car's body leaves lane 3 by 0.07 m (a cone hit, ISO 3888-1)"}
    text = " ".join(manoeuvre_caption(pd.DataFrame(), s))
    assert "1 of 2 ok" in text and "loaded failed: the car's body leaves lane 3 by 0.07 m" in text


def test_braking_drift_is_explained_by_the_cog_offset_in_the_summary():
    rows = [dict(load_state="unloaded", variant="100", status="ok", error="", quantity=q, x=math.nan, y=y,
                 unit="m", x_name="", x_unit="", thesis_value=math.nan)
            for q, y in (("lateral_drift", 0.17), ("cog_lateral_offset", -0.014))]
    study = type("S", (), {"name": "braking-straight"})()
    s = ms.manoeuvre_summary(study, pd.DataFrame(rows))
    assert "+0.17 m with the body CoG -14 mm off the centre line" in s["finding"]
    assert s["run_status@unloaded,100"] == "ok" and s["points"] == 1


def _spinning_run(t_spin=6.0, t_end=8.0, dt=0.01, ay_max=8.2):
    """A car on its circle raising a_y to ``ay_max`` until ``t_spin``, then its side slip running away."""
    t = np.arange(0.0, t_end, dt)
    beta = np.where(t < t_spin, -0.02, -0.02 - 0.5 * (t - t_spin))
    ay = np.where(t < t_spin, ay_max * t / t_spin, ay_max * np.exp(-(t - t_spin)))
    return {"time": t, "beta_rad": beta, "ay_body_mps2": ay}


@pytest.mark.parametrize("spun", [True, False])
def test_a_circle_run_the_solver_gave_up_on_is_a_grip_limit_if_the_car_spun_first(monkeypatch, spun):
    """Issue 15: the full report's unloaded and loaded 8 m/s^2 steps failed in the solver after the car had
    spun (side slip 85 deg, wheels off the ground): a handling limit, named so, not a crash. A car still
    on its circle when the solver stops is a numerical failure, as before."""
    from nu_exudyn.vehicle.rolling_car import RunFailed
    partial = _spinning_run() if spun else _circle_run(100.0, t_end=5.0)

    def drive(*a, **k):
        raise RunFailed("rolling car: time integration failed at t = 11.373 s", 11.373, partial)
    monkeypatch.setattr(mt, "_car", lambda load_state: None)
    monkeypatch.setattr(mt, "_driver", lambda car, man: None)
    monkeypatch.setattr(mt, "_drive", drive)
    out = mt.point_steady_circular("unloaded", 8.0, mt.Timing(4.5, 7.5))
    assert out["status"] == "failed"
    if spun:
        t_spin = 6.0 + (math.radians(10.0) - 0.02) / 0.5        # where the side slip passes 10 deg
        assert out["error"].startswith(f"grip limit: the car spun at t = {t_spin:.1f} s")
        assert "a_y 8.20 m/s^2 at most, so it cannot hold 8 m/s^2" in out["error"]
        assert "gave up on the spinning car at t = 11.4 s" in out["error"]
    else:
        assert out["error"].startswith("solver failure, not a handling limit")
    # the study reads a spun step as the car's limit, a numerical one as a lower bound (circle_limit)
    assert ("spun" in out["error"]) is spun


def test_the_limit_is_read_against_the_steps_by_name_not_their_measured_a_y(monkeypatch):
    """A held step's measured a_y sits below its nominal one (path radius 101 m): the step above it is
    the next one of the grid, not itself."""
    grid = [("unloaded", a) for a in (1.0, 2.0, 7.0, 8.0)]
    radii = {("unloaded", 8.0): None}
    results = _study_results([(ls, a, radii.get((ls, a), 101.0)) for ls, a in grid])
    monkeypatch.setattr(ms, "manoeuvre_grid", lambda study, quick: grid)
    study = type("S", (), {"name": "iso4138-steady-circular"})()
    s = ms.manoeuvre_summary(study, ms.run_manoeuvre_study(study, _Ctx(results)))
    assert "numerical reason" in s["max_ay_on_circle_mps2_status@unloaded"]
    assert "8 m/s^2" in s["max_ay_on_circle_mps2_status@unloaded"]


def test_a_circle_run_that_spun_ends_early_failed_at_its_grip_limit(monkeypatch):
    """The run stops once the side slip passes SPUN_STOP_DEG (RollingCar.run's ``stop``): failed at the
    grip limit with the a_y held, no window read."""
    from nu_exudyn.results import Result
    seen = {}

    def drive(car, man, **kw):
        seen["stop"] = kw["stop"]
        run = _spinning_run(t_end=6.8)
        return Result(channels=run, units={k: "-" for k in run}, meta={"stopped_s": 6.79})
    monkeypatch.setattr(mt, "_car", lambda load_state: None)
    monkeypatch.setattr(mt, "_driver", lambda car, man: None)
    monkeypatch.setattr(mt, "_drive", drive)
    out = mt.point_steady_circular("loaded", 8.0, mt.Timing(4.5, 7.5))
    assert out["status"] == "failed" and out["error"].startswith("grip limit: the car spun at t = 6.3 s")
    assert out["error"].endswith(f"the run ended at t = 6.8 s, side slip past {mt.SPUN_STOP_DEG:g} deg")
    stop = seen["stop"]
    slip = math.radians(mt.SPUN_STOP_DEG)
    assert not stop(5.0, {"v": 20.0, "vy": -20.0 * math.tan(0.9 * slip)})
    assert stop(5.0, {"v": 20.0, "vy": -20.0 * math.tan(1.1 * slip)})
    assert not stop(5.0, {"v": 0.5, "vy": 0.5})                 # (a car at walking pace has no side slip)
