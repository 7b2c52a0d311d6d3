"""A first HTML index of the study outputs (jinja2, autoescaped, figures inline)."""
import base64
from pathlib import Path

import jinja2
import pandas as pd

from ..paths import templates_dir


def write_index(out: Path, summaries: list) -> Path:
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(templates_dir())),
                             autoescape=jinja2.select_autoescape(["html"]))
    sections = []
    for s in summaries:
        folder = Path(out) / s["study"]
        png = base64.b64encode((folder / "figure.png").read_bytes()).decode()
        df = pd.read_csv(folder / "data.csv")
        sections.append({"summary": s, "figure_b64": png,
                         "table": df.head(12).to_dict(orient="records"), "columns": list(df.columns)[:10]})
    html = env.get_template("index.html.j2").render(sections=sections)
    path = Path(out) / "index.html"
    tmp = path.with_suffix(".html.tmp")
    tmp.write_text(html)
    tmp.replace(path)
    return path
