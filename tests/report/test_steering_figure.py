"""The steering-wheel figure and caption on a synthetic table: A4 width, legible type, the effects
ranked by their largest weighted shake (largest first), the car's lateral effects beside the twin."""
import pandas as pd

from nu_exudyn.report.figures import study_figure
from nu_exudyn.report.figures_steering import steering_caption
from nu_exudyn.report.plotting import MIN_FONT_PT, TEXT_WIDTH_IN
from nu_exudyn.studies.definitions import STUDIES
from nu_exudyn.studies.kinds import KINDS


def _table():
    rows = []
    for model, steering, effect, scale in (("full_vehicle_twin", "free", "runout", 2.0),
                                           ("full_vehicle_twin", "held", "runout", 2.0),
                                           ("full_vehicle_twin", "free", "unbalance", 1.0),
                                           ("full_vehicle", "free", "lfv", 3.0)):
        for v in (40.0, 80.0, 120.0):
            rows.append({"model": model, "steering": steering, "effect": effect, "speed_kmh": v, "status": "ok",
                         "error": "", "rack_force_pp_N": scale * v, "sw_rim_rms_mps2": scale * v / 100,
                         "sw_rim_Wh_rms_mps2": scale * v / 120,
                         "Fx_h1_N": 100.0, "Fy_h1_N": scale * v / 10,
                         "Fz_h1_N": 300.0 - abs(v - 80.0)})
    return pd.DataFrame(rows)


def test_steering_figure_and_caption():
    df = _table()
    study = STUDIES["steering-wheel"]
    summary = KINDS["steering_wheel"].summary(study, df, None)
    fig = study_figure(df, study, summary)
    assert fig.get_size_inches()[0] <= TEXT_WIDTH_IN + 1e-9
    fig.canvas.draw()
    from matplotlib.text import Text
    small = [t.get_text() for t in fig.findobj(Text) if t.get_visible() and t.get_text().strip()
             and t.get_fontsize() < MIN_FONT_PT]
    assert not small
    text = " ".join(steering_caption(df, summary))
    twin = text[text.index("twin, the effects"):]
    assert twin.index("runout") < twin.index("unbalance")          # largest first
    assert "car, the effects by their largest Wh-weighted shake: lfv 3 m/s2 at 120 km/h" in text
    # the lateral leakage of the in-plane effects: the twin's first-order hub Fy against the larger of Fx
    # (100 N) and Fz (300 - |v - 80| N) where that is largest (80 km/h), largest first
    assert (f"(twin): runout {100 * 2.0 * 80 / 10 / 300:.3g} % at 80 km/h, unbalance {100 * 80 / 10 / 300:.3g} % at "
            "80 km/h. Not the lateral terms") in text
