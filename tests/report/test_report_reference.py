"""Thesis numbers beside ours: which reference rows a study cites, and which of our numbers answer them."""
from dataclasses import replace

import pandas as pd

from nu_exudyn.report.reference import cited, comparisons_for
from nu_exudyn.studies import STUDIES

ROWS = [
    {"id": "figX_peak", "quantity": "peak", "value": "55", "unit": "Hz", "source": "p. 51, Figs. 4.11-4.12",
     "note": "around"},
    {"id": "tabY_k", "quantity": "stiffness", "value": "24", "unit": "N/mm", "source": "p. 28, Table 3.1", "note": ""},
]


def test_cited_expands_ranges():
    assert cited("p. 51, Figs. 4.11-4.13") == {"fig 4.11", "fig 4.12", "fig 4.13"}
    assert cited("Table 3.1, Figs. 3.9, 3.10") == {"table 3.1", "fig 3.9", "fig 3.10"}
    assert cited("Fig. B.1") != cited("Table B.1")
    assert cited("p. 58, section 5.1") == set()


def test_summary_key_and_table_rows_answer_reference_rows():
    study = replace(STUDIES["frf-runout"], figure="Fig. 4.12; Table 3.1")
    summary = {"figX_peak@10mps": 60.0, "points": 3}
    df = pd.DataFrame({"status": ["ok", "ok"], "quantity": ["k", "other"], "value": [25.0, 1.0],
                       "target": [24.0, float("nan")], "target_source": ["p. 28, Table 3.1", ""]})
    by_id = {c.ref_id: c for c in comparisons_for(study, summary, ROWS, df)}
    peak, k = by_id["figX_peak"], by_id["tabY_k"]
    assert peak.ours == 60.0 and peak.ours_label == "10mps" and peak.rel_tol == 0.10
    assert peak.verdict == "agrees"                      # 9.1 % apart, 'around' gives 10 %
    assert k.ours == 25.0 and k.rel_tol == 0.05 and k.verdict == "agrees"   # 4.2 % apart
    assert comparisons_for(study, {"figX_peak": 62.0}, ROWS)[0].verdict == "differs"


def test_uncited_rows_stay_out():
    study = replace(STUDIES["frf-runout"], figure="Fig. 4.9")
    assert comparisons_for(study, {}, ROWS) == []
