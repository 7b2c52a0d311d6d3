"""A study with failed points (and a figure that drew) is listed on the front page, not a crash."""
from nu_exudyn.report.html import render_html


def test_front_page_lists_a_study_with_failed_points():
    section = {"anchor": "s-x", "study": "x", "summary": {"failed_points": 2, "points": 3}}
    doc = {"generated": "now", "meta": {"quick": True, "versions": {}}, "model_parts": [], "other_parts": [],
           "cross": [], "sections": [], "agree": [], "differ": [], "open": [], "failed_studies": [section],
           "changes": None, "numbers": {}, "wall_s": 0.0}
    try:
        html = render_html(doc)
    except Exception as exc:        # the template may need more keys of a real document: then say which
        raise AssertionError(f"front page with a failed study did not render: {exc}") from exc
    assert "2 of 3 points failed" in html
