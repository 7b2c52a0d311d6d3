"""The report: one jinja2 template (autoescaped: text from data files cannot inject markup), figures
inline as PNG, written to OUT/index.html, the same HTML to OUT/report.pdf, and OUT/numbers.json."""
import base64
from datetime import datetime, timezone
import hashlib
import io
import json
from pathlib import Path
import shutil

import jinja2

from ..paths import templates_dir
from .captions import agreement, caption, redoes
from .columns import LONG, axes, key_label, label_of, linear_pairs, result_columns, sample_rows, summarise_long, unit_of
from .crossfig import comparison_figures
from .periodicity import periodicity_check
from .plotting import save
from ..analysis.wheel_orders import Resonance, resonance_scalars
from .numbers import changed, reported_numbers
from ..studies.thesis_reference import CAUSES, load_causes, load_reference
from .facts import thesis_facts
from .reference import comparisons_for
from .structure import BEFORE_COMPARISONS as MODEL_PARTS, ordered_parts

PERIODICITY_NUMBER = "report: ok points above their periodicity tolerance"


def _b64(data: bytes) -> str:
    return base64.b64encode(data).decode()


def _fig_b64(fig) -> str:
    buf = io.BytesIO()
    save(fig, buf)
    return _b64(buf.getvalue())


MAX_LONG_ROWS = 40


def _table(df, summary):
    """(columns, keys, labels, rows, note): what the section's table shows and how it relates to the data."""
    points = summary.get("points", len(df))
    if LONG <= set(df.columns):        # time histories: one row per point and quantity, not per sample
        table = summarise_long(df)
        # the quantity is part of a row's name (numbers.json ids), as the load state and variant are
        keys = [c for c in ("load_state", "variant") if c in table.columns] + ["quantity"]
        rows = table.head(MAX_LONG_ROWS).to_dict(orient="records")
        note = (f"{len(rows)} of {len(table)} quantities of {points} operating point(s), each time history "
                f"summarised from {len(df)} rows")
        return list(table.columns), keys, {c: label_of(c) for c in table.columns}, rows, note
    x, groups = axes(df)
    keys = groups + ([x] if x else [])
    cols = result_columns(df)
    if x is None:       # a table of named results (K&C, variants): each row is a result, shown whole if short
        rows = (df if len(df) <= MAX_LONG_ROWS else sample_rows(df, MAX_LONG_ROWS)).to_dict(orient="records")
        return cols, keys, {c: label_of(c) for c in cols}, rows, f"{len(rows)} of {len(df)} rows"
    rows = sample_rows(df).to_dict(orient="records") if len(df) else []
    what = "operating points" if len(df) == points else f"rows ({points} operating points)"
    return cols, keys, {c: label_of(c) for c in cols}, rows, f"{len(rows)} of {len(df)} {what}"


def _scalars(summary, ref_ids) -> dict:
    """The summary's numbers a reader wants beside the table, by human label; the thesis's ids are in the
    comparison table already."""
    return {key_label(k): v for k, v in summary.items()
            if isinstance(v, float) and k != "wall_s" and k.split("@")[0] not in ref_ids}


def _section(run, out: Path, ref_rows) -> dict:
    df, study, summary = run.df, run.study, run.summary
    comps = comparisons_for(study, summary, ref_rows, df)
    cols, keys, labels, rows, note = _table(df, summary)
    failed = df[df["status"] != "ok"]
    ok = df[df["status"] == "ok"]
    fkeys = [k for k in keys if k in failed.columns and k != "quantity"]
    return {"study": study.name, "anchor": f"study-{study.name}", "summary": summary, "comparisons": comps,
            "figure_b64": _b64((Path(out) / study.name / "figure.png").read_bytes()),
            "caption": caption(df, study, summary, comps), "columns": cols, "keys": keys,
            "labels": labels, "rows": rows, "table_note": note,
            "failed": failed.drop_duplicates(fkeys + ["error"])[fkeys + ["error"]].to_dict(orient="records")
                      if len(failed) else [],
            "failed_keys": fkeys,
            "agreement": [t for t in (agreement(ok, a, b) for a, b in linear_pairs(ok) if unit_of(a) != "rad") if t]
                      if len(ok) and not LONG <= set(df.columns) else [],
            "scalars": _scalars(summary, {r["id"] for r in ref_rows}),
            "resonance_keys": {key_label(k) for k in resonance_scalars([Resonance.from_dict(d)
                                                                        for d in summary.get("resonances", [])])}}


def _once(sections):
    """The eigenfrequency block (the resonance scalars) shown in the first section that has it; a later
    section with the same block says where it is instead of repeating it."""
    shown = {}
    for sec in sections:
        block = {k: sec["scalars"][k] for k in sec["resonance_keys"] if k in sec["scalars"]}
        key = tuple(sorted(block.items()))
        if block and key in shown:
            sec["scalars"] = {k: v for k, v in sec["scalars"].items() if k not in block}
            sec["eigen_in"] = shown[key]
        elif block:
            shown[key] = sec["study"]


def build_document(runs, out: Path, previous: dict | None = None, meta: dict | None = None) -> dict:
    ref_rows = load_reference()
    sections = {r.study.name: _section(r, out, ref_rows) for r in runs}
    parts = [{"id": pid, "title": title, "sections": [sections[s.name] for s in studies]}
             for pid, title, studies in ordered_parts([r.study for r in runs])]
    _once([sec for p in parts for sec in p["sections"]])
    cross = comparison_figures(runs)
    for c in cross:
        c["figure_b64"] = _fig_b64(c.pop("figure"))
    comps = [c for s in sections.values() for c in s["comparisons"]]
    tables = {r.study.name: r.df for r in runs}
    facts = thesis_facts(comps, ref_rows, load_causes(), tables.get("conclusions"), tables.get("thesis-variants"))
    numbers = reported_numbers(list(sections.values()))
    periodicity = periodicity_check(runs)
    numbers[PERIODICITY_NUMBER] = float(periodicity["over"])
    return {
        "generated": datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "meta": {"quick": any(r.summary.get("quick") for r in runs), "versions": {}, **(meta or {})},
        "model_parts": [p for p in parts if p["id"] in MODEL_PARTS],
        "other_parts": [p for p in parts if p["id"] not in MODEL_PARTS],
        "cross": cross,
        "sections": list(sections.values()),
        "agree": [c for c in comps if c.verdict == "agrees"],
        "differ": [c for c in comps if c.verdict == "differs"],
        "open": [c for c in comps if c.verdict == "not computed"],
        "facts": facts, "cause_vocabulary": CAUSES,
        "facts_by_verdict": {v: [f for f in facts if f.verdict == v] for v in ("agrees", "differs", "not computed")},
        "failed_studies": [s for s in sections.values()
                           if s["summary"]["failed_points"] or "figure_error" in s["summary"]],
        "changes": None if previous is None else changed(previous, numbers),
        "numbers": numbers,
        "periodicity": periodicity,
        "wall_s": sum(r.summary["wall_s"] for r in runs),
    }


def _env():
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(templates_dir())),
                             autoescape=jinja2.select_autoescape(["html", "j2"]), undefined=jinja2.StrictUndefined)
    env.filters["redoes"] = redoes
    env.filters["num"] = lambda v: v if isinstance(v, str) else ("" if v != v else f"{v:.4g}")
    return env


def render_html(doc: dict) -> str:
    return _env().get_template("report.html.j2").render(**doc)


def _write_atomic(path: Path, data: bytes):
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_bytes(data)
    tmp.replace(path)


#: what a report says of the run that made it, not of its results: left out of its digest
RUN_FIELDS = ("wall_s", "cached", "simulated_points")


def content_digest(doc: dict) -> str:
    """The report's content without the run that made it (when it was generated, what moved since the
    report before, each study's wall time and whether the cache served it): two runs with the same
    digest show the same results, figures and text."""
    saved = [(sec["summary"], {k: sec["summary"][k] for k in RUN_FIELDS if k in sec["summary"]})
             for sec in doc["sections"]]
    try:
        for summary, fields in saved:
            summary.update(dict.fromkeys(fields, 0))
        html = render_html({**doc, "generated": "", "changes": None, "wall_s": 0.0})
    finally:
        for summary, fields in saved:
            summary.update(fields)
    return hashlib.sha256(html.encode()).hexdigest()


REPORT_FILES = ("index.html", "numbers.json", "report.pdf")


def _same_report(last: Path, digest: str, pdf: bool) -> bool:
    """Does ``last`` hold the complete report (its PDF too if one is asked for) of this digest?"""
    try:
        stored = json.loads((last / "numbers.json").read_text()).get("digest")
    except (OSError, ValueError):
        return False
    return stored == digest and (last / "index.html").is_file() and (not pdf or (last / "report.pdf").is_file())


def write_report(out: Path, runs, previous: dict | None = None, pdf: bool = True, meta: dict | None = None,
                 last: Path | None = None) -> dict:
    """OUT/index.html, OUT/report.pdf (same HTML) and OUT/numbers.json; returns their paths.

    When ``last`` (default OUT: the report there before this run) already holds a report of the same
    content (:func:`content_digest`), it is kept as it is, PDF included (WeasyPrint takes most of an
    unchanged rerun), and ``paths["unchanged"]`` is the time that report was generated: its run table
    stays the one of the run that made it."""
    out = Path(out)
    last = out if last is None else Path(last)
    doc = build_document(runs, out, previous, meta)
    digest = content_digest(doc)
    paths = {"html": out / "index.html", "numbers": out / "numbers.json"}
    if pdf:
        paths["pdf"] = out / "report.pdf"
    if _same_report(last, digest, pdf):
        if last.resolve() != out.resolve():
            for name in REPORT_FILES:
                if (last / name).is_file():
                    shutil.copy2(last / name, out / name)
        paths["unchanged"] = json.loads((last / "numbers.json").read_text()).get("generated", "")
        return paths
    html = render_html(doc)
    if pdf:
        from .pdf import html_to_pdf
        _write_atomic(paths["pdf"], html_to_pdf(html, base_url=str(out)))
    _write_atomic(paths["html"], html.encode())
    # numbers.json last: its digest vouches for the HTML and PDF beside it
    _write_atomic(paths["numbers"], (json.dumps({"generated": doc["generated"], "digest": digest,
                                                 "numbers": doc["numbers"]}, indent=1) + "\n").encode())
    return paths
