"""Every study's data.csv has the columns its issue promises (reads the session's quick report)."""
import pandas as pd

from nu_exudyn.studies import STUDIES

CH5 = {"model", "nonuniformity", "phase_rad", "speed_kmh", "Fx_amp_N", "Fz_amp_N", "tyre_model"}
REQUIRED = {
    "fixed-axle-runout": {"speed_kmh", "Fx_pp_N", "Fz_pp_N"},
    "fixed-axle-stiffness": {"speed_kmh", "Fx_pp_N", "Fz_pp_N"},
    "steering-wheel": {"model", "effect", "speed_kmh", "steering", "rack_force_pp_N", "rack_force_h1_N"},
    "frf-axle-height": {"speed_mps", "freq_hz", "gain_linear_N_per_m", "gain_nonlinear_N_per_m"},
    "frf-runout": {"speed_kmh", "gain_linear_N_per_m", "gain_nonlinear_N_per_m"},
    "fixed-axle-tyre-models": {"tyre_model", "speed_kmh", "Fx_pp_N", "Fz_pp_N", "Fx_h1_N", "Fz_h1_N"},
    "kc-front": {"test", "quantity", "value", "unit", "target", "target_source"},
    "kc-rear": {"test", "quantity", "value", "unit", "target", "target_source"},
    "ch5-runout": CH5, "ch5-stiffness": CH5, "ch5-peak": CH5, "ch5-harmonic": CH5, "ch5-phase": CH5,
    "ch5-accelerations": {"nonuniformity", "phase_rad", "speed_kmh", "ax_amp_mps2", "ay_amp_mps2", "az_amp_mps2",
                          "rack_ay_rel_amp_mps2", "az_wk_rms_mps2", "ax_wd_rms_mps2"},
}


def test_required_columns(quick_report):
    out, rc = quick_report
    assert rc == 0
    for name in STUDIES:
        if name not in REQUIRED:
            continue
        df = pd.read_csv(out / name / "data.csv")
        assert REQUIRED[name] <= set(df.columns), name
        assert len(df) >= 5 and (df["status"] == "ok").all(), name


def test_chapter5_rows_cover_both_models_and_tyres(quick_report):
    out, _ = quick_report
    df = pd.read_csv(out / "ch5-runout" / "data.csv")
    assert set(df["model"]) == {"fixed_axle", "quarter_car", "full_vehicle", "full_vehicle_twin"}
    assert set(df["tyre_model"]) == {"single_point", "rigid_ring"}
    assert set(df[df["model"] == "full_vehicle"]["tyre_model"]) == {"single_point", "rigid_ring"}   # issue 15
    # the phase study runs the thesis's full car (section 5.5) and the fixed axle, both tyre bodies
    df = pd.read_csv(out / "ch5-phase" / "data.csv")
    assert set(df["model"]) == {"fixed_axle", "full_vehicle", "full_vehicle_twin"}
    assert set(df[df["model"] == "full_vehicle"]["tyre_model"]) == {"single_point", "rigid_ring"}
    assert set(df[df["model"] == "fixed_axle"]["tyre_model"]) == {"single_point", "rigid_ring"}
    assert len(set(df["phase_rad"].round(6))) == 4
    html = (out / "index.html").read_text()
    assert "quarter car is not run in this study" in html


def test_ring_rows_compared_between_the_cars():
    """Quarter-car and full-car Fz amplitude per tyre body at 80 km/h: the summary's numbers are the
    table's rows (other speeds, models and failed points do not count), and the caption says them."""
    from types import SimpleNamespace
    from nu_exudyn.report.captions import _tyre_bodies_on_cars
    from nu_exudyn.studies.kinds.chapter5 import tyre_bodies_on_cars
    study = SimpleNamespace(tyre_models=("single_point", "rigid_ring"), nonuniformity_names=("runout",),
                            phases_rad=(None,))
    rows = [("quarter_car", "single_point", 80.0, "ok", 300.0), ("full_vehicle", "single_point", 80.0, "ok", 240.0),
            ("quarter_car", "rigid_ring", 80.0, "ok", 200.0), ("full_vehicle", "rigid_ring", 80.0, "ok", 250.0),
            ("full_vehicle", "rigid_ring", 30.0, "ok", 999.0), ("fixed_axle", "rigid_ring", 80.0, "ok", 999.0),
            ("full_vehicle", "single_point", 80.0, "failed", 999.0)]
    df = pd.DataFrame([{"model": m, "tyre_model": t, "speed_kmh": v, "status": s, "Fz_amp_N": a,
                        "nonuniformity": "runout", "phase_rad": float("nan")} for m, t, v, s, a in rows])
    out = tyre_bodies_on_cars(study, df)
    assert out["Fz_amp_full_over_quarter_at_80kmh_single_point"] == 0.8
    assert out["Fz_amp_full_over_quarter_at_80kmh_rigid_ring"] == 1.25
    assert out["Fz_amp_N_at_80kmh_full_vehicle_rigid_ring"] == 250.0
    [text] = _tyre_bodies_on_cars(out)
    assert "single-point tyre: 300 N on the quarter car, 240 N on the full car (x0.80)" in text
    assert "rigid-ring tyre: 200 N on the quarter car, 250 N on the full car (x1.25)" in text


def test_quick_report_compares_the_ring_on_both_cars(quick_report):
    import json
    out, _ = quick_report
    summary = json.loads((out / "ch5-runout" / "summary.json").read_text())
    assert {f"Fz_amp_full_over_quarter_at_80kmh_{tm}" for tm in ("single_point", "rigid_ring")} <= set(summary)
    assert "on the full car" in (out / "index.html").read_text()
