"""The production part's figure reads on A4 (16 cm, type >= 7 pt, nothing outside the page) and its
caption says the numbers of the table it is given: a synthetic table, no simulation."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.text import Text  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from nu_exudyn.report.captions import caption  # noqa: E402
from nu_exudyn.report.figures import study_figure  # noqa: E402
from nu_exudyn.report.plotting import MIN_FONT_PT, TEXT_WIDTH_IN  # noqa: E402
from nu_exudyn.studies import STUDIES  # noqa: E402
from nu_exudyn.studies.kinds import KINDS  # noqa: E402


def _table(n=40):
    rng = np.random.default_rng(0)
    rfv = rng.uniform(30, 300, n)
    fz = 0.8 * rfv * rng.uniform(0.8, 1.2, n)
    sev = fz / 180.0
    factory = np.where(rfv <= 100.0, "pass", "scrap")
    customer = np.where(sev <= 1.0, "fine", "would_shake")
    cell = [{("pass", "fine"): "passed_and_fine", ("pass", "would_shake"): "passed_but_would_shake",
             ("scrap", "fine"): "scrapped_but_fine", ("scrap", "would_shake"): "scrapped_and_would_shake"}[(f, c)]
            for f, c in zip(factory, customer)]
    opt = 0.4 * fz
    return pd.DataFrame({"status": "ok", "error": "", "tyre_id": [f"T{i}" for i in range(n)], "rfv_pp_N": rfv,
                         "rfv_limit_N": 100.0, "factory": factory, "customer": customer, "cell": cell,
                         "hub_Fz_pp_N": fz, "customer_severity": sev, "severity_opt": 0.4 * sev,
                         "severity_random_mean": 1.1 * sev, "severity_rule": 0.45 * sev,
                         "shake_probability_random": (sev > 0.9).astype(float), "gain_vs_random": 0.6,
                         "gain_vs_rule": 0.1, "hub_Fz_pp_N_opt": opt, "hub_Fz_pp_N_random_mean": 1.1 * fz,
                         "hub_Fz_pp_N_rule": 0.45 * fz})


def test_figure_reads_on_a4_and_the_caption_says_the_table():
    study = STUDIES["production-batch"]
    df = _table()
    summary = {"points": len(df), "failed_points": 0,
               **KINDS["production-batch"].summary(study, df, None)}
    fig = study_figure(df, study, summary)
    w, H = fig.get_size_inches()
    assert w <= TEXT_WIDTH_IN + 1e-9
    small = [(t.get_text()[:30], t.get_fontsize()) for t in fig.findobj(Text) if t.get_text() and t.get_fontsize() < MIN_FONT_PT]
    assert not small, small
    box = fig.get_tightbbox()
    assert box.x0 >= -0.02 and box.y0 >= -0.02 and box.x1 <= w + 0.02 and box.y1 <= H + 0.02, box
    plt.close(fig)
    text = caption(df, study, summary, [])
    n_cell = int((df["cell"] == "scrapped_but_fine").sum())
    assert f"{n_cell} scrapped but fine" in text and "SYNTHETIC" in text and "Demic [13]" in text
    assert "nan" not in text
