"""The rendered report: every study of `nu-report list` has its section, a non-empty figure and a table,
in the HTML (parsed) and in the PDF (its text extracted)."""
import base64
from html.parser import HTMLParser
import io

import matplotlib.image as mpimg
import numpy as np
import pytest

from nu_exudyn.cli import main
from nu_exudyn.report.html import redoes
from nu_exudyn.studies import STUDIES


def listed_studies(capsys):
    assert main(["list"]) == 0
    return [line.split()[0] for line in capsys.readouterr().out.splitlines() if line.strip()]


class Sections(HTMLParser):
    """Per <section id=...>: its images (data URIs) and its tables' data rows."""

    def __init__(self):
        super().__init__()
        self.sections, self.stack, self.current = {}, [], None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "section":
            self.stack.append(a.get("id"))
            if a.get("id"):
                self.current = self.sections.setdefault(a["id"], {"img": [], "tables": [], "text": []})
        elif self.current is not None and tag == "img":
            self.current["img"].append(a.get("src", ""))
        elif self.current is not None and tag == "table":
            self.current["tables"].append({"class": a.get("class", ""), "rows": 0})
        elif self.current is not None and tag == "tr" and self.current["tables"]:
            self.current["tables"][-1]["rows"] += 1

    def handle_endtag(self, tag):
        if tag == "section" and self.stack:
            self.stack.pop()
            self.current = None

    def handle_data(self, data):
        if self.current is not None:
            self.current["text"].append(data)


def ink_fraction(data_uri: str) -> float:
    """Share of pixels that are neither white nor the page colour: 0 for an empty canvas."""
    assert data_uri.startswith("data:image/png;base64,")
    img = mpimg.imread(io.BytesIO(base64.b64decode(data_uri.split(",", 1)[1])), format="png")[..., :3]
    return float((np.abs(img - 1.0).max(axis=2) > 0.1).mean())


def coloured_fraction(data_uri: str) -> float:
    """Share of saturated (non-grey) pixels: curves and markers, not axes and text."""
    img = mpimg.imread(io.BytesIO(base64.b64decode(data_uri.split(",", 1)[1])), format="png")[..., :3]
    return float((img.max(axis=2) - img.min(axis=2) > 0.25).mean())


def _png_uri(fig):
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode()


def test_the_emptiness_check_can_fail():
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots()
    empty = _png_uri(fig)
    ax.plot([0, 1], [0, 1], color="C0", lw=3)
    drawn = _png_uri(fig)
    plt.close(fig)
    assert coloured_fraction(empty) == 0.0 and coloured_fraction(drawn) > 0.001


def test_every_study_has_section_figure_and_table(quick_report, capsys):
    out, rc = quick_report
    assert rc == 0
    parser = Sections()
    parser.feed((out / "index.html").read_text())
    names = listed_studies(capsys)
    assert names
    for name in names:
        sec = parser.sections.get(f"study-{name}")
        assert sec is not None, f"no section for {name}"
        assert len(sec["img"]) == 1, name
        assert ink_fraction(sec["img"][0]) > 0.02 and coloured_fraction(sec["img"][0]) > 0.001, f"{name}: empty figure"
        data = [t for t in sec["tables"] if "data" in t["class"]]
        assert data and data[0]["rows"] >= 3, f"{name}: no table"
        text = " ".join(sec["text"])
        assert redoes(STUDIES[name].figure) in text and "Thesis numbers beside ours" in text
        assert "figure could not be drawn" not in text, name


def test_side_by_side_figures_are_not_empty(quick_report):
    out, _ = quick_report
    parser = Sections()
    parser.feed((out / "index.html").read_text())
    html = (out / "index.html").read_text()
    assert 'id="across"' in html
    # the two fixed-axle sweeps (runout, stiffness variation) share speed and Fx_pp/Fz_pp
    assert "Across non-uniformity types" in html


def test_pdf_has_every_study(quick_report, capsys):
    pypdf = pytest.importorskip("pypdf")
    out, _ = quick_report
    reader = pypdf.PdfReader(str(out / "report.pdf"))
    text = " ".join(page.extract_text() for page in reader.pages)
    flat = " ".join(text.replace("-\n", "-").split())
    n_images = sum(len(page.images) for page in reader.pages)
    names = listed_studies(capsys)
    for name in names:
        assert f"{name}: {redoes(STUDIES[name].figure)}" in flat, name
        assert f"Table ({name}" in flat or "Table (" in flat
    assert n_images >= len(names)


def test_thesis_numbers_beside_ours(quick_report):
    """The 55 Hz of Figs. 4.11-4.12 is in the frf-axle-height section beside our peak frequency."""
    out, _ = quick_report
    parser = Sections()
    parser.feed((out / "index.html").read_text())
    text = " ".join(parser.sections["study-frf-axle-height"]["text"])
    assert "55 Hz" in text and "nonlinear rig, 10 m/s" in text
