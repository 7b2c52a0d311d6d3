"""The beat's analysis on two exact sinusoids (period 2 pi / |Omega1 - Omega2|), and the tyre-beat
study's table, figure and caption drawn from it (no car run: the points are these synthetic runs)."""
import json
import math

import matplotlib
matplotlib.use("Agg")
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from nu_exudyn.models.contact import ContactConstants, effective_radius_uniform  # noqa: E402
from nu_exudyn.params.tyre import load_tyre  # noqa: E402
from nu_exudyn.report.captions import caption  # noqa: E402
from nu_exudyn.report.figures import study_figure  # noqa: E402
from nu_exudyn.report.html import _table  # noqa: E402
from nu_exudyn.report.plotting import MIN_FONT_PT, TEXT_WIDTH_IN  # noqa: E402
from nu_exudyn.results import Result  # noqa: E402
from nu_exudyn.rigs.tyre_beat import SIGNALS, analyse  # noqa: E402
from nu_exudyn.studies.definitions import STUDIES  # noqa: E402
from nu_exudyn.studies.kinds import KINDS, RunContext  # noqa: E402

V, R1 = 27.0, 0.311


def _two_tyres(dr_m, t_end=6.0, h=1e-3):
    """Channels of a run whose fronts spin at V/R1 and V/(R1 + dr) and whose signals are the sum of
    one order-1 sinusoid per tyre (amplitudes 1 and 0.6, the hub's 1 and 0.1) on a slow drift."""
    t = np.arange(0.0, t_end, h)
    w1, w2 = V / R1, V / (R1 + dr_m)
    s = np.sin(w1 * t) + 0.6 * np.sin(w2 * t + 0.4) + 0.3 * np.sin(2 * math.pi * 1.2 * t)
    hub = 50.0 * (np.sin(w1 * t) + 0.1 * np.sin(w2 * t))
    ch = {"time": t, "v_wheels_mps": np.full_like(t, V), "fl_Omega_radps": np.full_like(t, w1),
          "fr_Omega_radps": np.full_like(t, w2), "rack_ay_rel_mps2": s, "az_mps2": 0.2 * s,
          "hub_Fx_N": hub, "hub_Fz_N": 2 * hub, "fl_Fz_N": np.full_like(t, 4e3), "fr_Fz_N": np.full_like(t, 4e3)}
    return Result(channels=ch, units={}, meta={"step_s": h, "sim_per_wall": 1.0}), 2 * math.pi / abs(w1 - w2)


def test_the_fitted_beat_is_the_difference_frequency_of_two_sinusoids():
    res, T = _two_tyres(0.01)
    m = analyse(res, 0.01)["metrics"]
    assert m["re_fl_m"][0] == pytest.approx(R1) and m["re_fr_m"][0] == pytest.approx(R1 + 0.01)
    assert m["beat_period_kinematic_s"][0] == pytest.approx(T, rel=1e-9)
    for q, _ in SIGNALS.values():
        assert m[f"beat_period_{q}_s"][0] == pytest.approx(T, rel=0.01), q
    # |1 + 0.6 e^{i x}| runs from 0.4 to 1.6; the hub's from 45 to 55 N
    assert m["envelope_rack_acceleration_min_mps2"][0] == pytest.approx(0.4, abs=0.02)
    assert m["envelope_rack_acceleration_max_mps2"][0] == pytest.approx(1.6, abs=0.02)
    assert m["envelope_hub_Fx_max_N"][0] == pytest.approx(55.0, rel=0.01)


def test_tyre_beat_table_figure_and_caption(monkeypatch):
    study, kind = STUDIES["tyre-beat"], KINDS["tyre_beat"]
    from nu_exudyn.studies.kinds import tyre_beat as module

    def fake_points(fn, grid, jobs, label, progress):
        rows = []
        for speed, dr_mm in grid:
            res, _ = _two_tyres(dr_mm * 1e-3 * 3, t_end=4.0, h=2e-3)
            rows.append({"status": "ok", "error": "", "result": analyse(res, dr_mm * 1e-3)})
        return rows
    ctx = RunContext(quick=True, map_points=fake_points)
    monkeypatch.setattr(module, "named_nonuniformity", lambda name, params: None)   # the fake points read none
    df = kind.run(study, None, ctx)
    summary = {**kind.summary(study, df, None), "study": study.name}
    assert summary["points"] == len(kind.grid(study, True)) and (df["status"] == "ok").all()
    cols, keys, labels, rows, note = _table(df, summary)
    assert keys == ["variant", "quantity"]
    assert {r["quantity"] for r in rows} >= {"beat_period_kinematic_s", "beat_period_rack_acceleration_s"}
    fig = study_figure(df, study, summary)
    assert fig.get_size_inches()[0] <= TEXT_WIDTH_IN + 1e-9
    fig.canvas.draw()
    from matplotlib.text import Text
    small = [t.get_text()[:30] for t in fig.findobj(Text) if t.get_visible() and t.get_text().strip()
             and t.get_fontsize() < MIN_FONT_PT]
    assert not small, small
    text = caption(df, study, summary, [])
    assert "kinematic" in text and "nan" not in text and "(no label)" not in text


def test_quick_report_beat_period_is_the_kinematic_one(quick_report):
    """Issue 17's acceptance on the quick report's run (150 km/h, fronts 10 mm apart, a bit more than one
    beat): the steering's (rack's) and the body's beat period within 5 % of 2 pi r1 r2 / (V |r1 - r2|),
    with the effective radii the run measured; those radii are the contact law's at the run's mean loads
    (eq. 4.19 or the set's table, plus the offset) to 0.05 mm (the runout moves re over a revolution and
    the window is no whole number of revolutions)."""
    out, rc = quick_report
    s = json.loads((out / "tyre-beat" / "summary.json").read_text())
    (label,) = [k.split("@", 1)[1] for k in s if k.startswith("beat_period_kinematic_s@")]
    g = lambda q: s[f"{q}@{label}"]      # noqa: E731
    assert s[f"run_status@{label}"] == "ok"
    tyre = load_tyre(STUDIES["tyre-beat"].tyre)
    c = ContactConstants.of(tyre)
    for corner, offset in (("fl", 0.0), ("fr", g("free_radius_offset_mm") * 1e-3)):
        law_re = effective_radius_uniform(c, g(f"Fz_{corner}_mean_N") / tyre.CFz_N_per_m) + offset
        assert g(f"re_{corner}_m") == pytest.approx(law_re, abs=5e-5), corner
    r1, r2, V = g("re_fl_m"), g("re_fr_m"), g("speed_mean_kmh") / 3.6
    T = 2 * math.pi * r1 * r2 / (V * abs(r1 - r2))
    assert 1.0 < T < 2.5
    for q in ("rack_acceleration", "chassis_az"):
        assert g(f"beat_period_{q}_s") == pytest.approx(T, rel=0.05), q
        assert g(f"modulation_{q}") > 0.5, q           # it swells and fades: a beat, not a ripple
