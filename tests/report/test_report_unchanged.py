"""A rerun whose report would show the same content keeps the report on disk (its PDF is not rendered
again); a change of any shown number renders it anew."""
import json

import pandas as pd

from nu_exudyn.pipeline import runner
from nu_exudyn.report import html as report_html
from nu_exudyn.report import pdf as report_pdf


def _runs(tmp_path, monkeypatch, fx):
    df = pd.DataFrame({"speed_kmh": [10.0, 20.0], "Fx_pp_N": [1.0, fx], "Fz_pp_N": [5.0, 6.0],
                       "status": ["ok", "ok"], "error": ["", ""]})
    monkeypatch.setattr(runner, "run_study", lambda *a, **k: df.copy())
    return runner.run_studies(["fixed-axle-runout"], tmp_path, quick=True)


def test_an_unchanged_report_is_kept_and_a_changed_one_rendered(tmp_path, monkeypatch):
    rendered = []
    monkeypatch.setattr(report_pdf, "html_to_pdf", lambda html, base_url=".": rendered.append(html) or b"%PDF-stub")
    first = report_html.write_report(tmp_path, _runs(tmp_path, monkeypatch, 2.0), pdf=True)
    assert "unchanged" not in first and len(rendered) == 1
    stamp = json.loads((tmp_path / "numbers.json").read_text())["generated"]
    page = (tmp_path / "index.html").read_text()

    # same results, a later run (it compares against the first's numbers): the report is kept
    previous = {k: float(v) for k, v in json.loads((tmp_path / "numbers.json").read_text())["numbers"].items()}
    again = report_html.write_report(tmp_path, _runs(tmp_path, monkeypatch, 2.0), previous, pdf=True)
    assert again["unchanged"] == stamp and len(rendered) == 1
    assert (tmp_path / "index.html").read_text() == page

    # without a PDF on disk the PDF is asked for: rendered
    (tmp_path / "report.pdf").unlink()
    report_html.write_report(tmp_path, _runs(tmp_path, monkeypatch, 2.0), previous, pdf=True)
    assert len(rendered) == 2 and (tmp_path / "report.pdf").is_file()

    # one number of the table moved: a new report
    moved = report_html.write_report(tmp_path, _runs(tmp_path, monkeypatch, 2.5), previous, pdf=True)
    assert "unchanged" not in moved and len(rendered) == 3
    assert "2.5" in (tmp_path / "index.html").read_text()


def test_nightly_takes_an_unchanged_report_over_from_the_last(tmp_path, monkeypatch):
    """``last=``: the report of the same content in another folder (nightly's live report) is copied
    into the folder being built instead of rendered."""
    rendered = []
    monkeypatch.setattr(report_pdf, "html_to_pdf", lambda html, base_url=".": rendered.append(html) or b"%PDF-stub")
    live, build = tmp_path / "live", tmp_path / "build"
    live.mkdir(), build.mkdir()
    report_html.write_report(live, _runs(live, monkeypatch, 2.0), pdf=True)
    out = report_html.write_report(build, _runs(build, monkeypatch, 2.0), pdf=True, last=live)
    assert "unchanged" in out and len(rendered) == 1
    assert (build / "report.pdf").read_bytes() == b"%PDF-stub"
    assert (build / "index.html").read_text() == (live / "index.html").read_text()


def test_the_digest_leaves_out_the_run_and_nothing_else():
    """Wall times, the cache's part and the stamp do not change the digest; a shown number does."""
    doc = {"sections": [{"summary": {"wall_s": 1.0, "cached": False, "simulated_points": 3, "points": 3}}]}
    shown = []
    real = report_html.render_html
    try:
        report_html.render_html = lambda d: shown.append(repr(d)) or repr(
            (d["generated"], d["changes"], d["wall_s"], d["sections"][0]["summary"]))
        a = report_html.content_digest({**doc, "generated": "t1", "changes": {"moved": [1]}, "wall_s": 5.0})
        doc["sections"][0]["summary"].update(wall_s=9.0, cached=True, simulated_points=0)
        b = report_html.content_digest({**doc, "generated": "t2", "changes": None, "wall_s": 1.0})
        assert a == b and doc["sections"][0]["summary"]["wall_s"] == 9.0      # the document is left as it was
        doc["sections"][0]["summary"]["points"] = 4
        assert report_html.content_digest({**doc, "generated": "t2", "changes": None, "wall_s": 1.0}) != a
    finally:
        report_html.render_html = real
