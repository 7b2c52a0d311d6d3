"""Every repository path a parameter file cites exists (issue 18: the tyre sets cited a path that was not
in the repository)."""
from pathlib import Path
import re

ROOT = Path(__file__).resolve().parents[2]
CITED = re.compile(r"\b((?:vehicle|shared)/[\w./-]+\.(?:tir|toml|csv|md))\b")


def test_cited_paths_exist():
    cited = {(f.relative_to(ROOT), m) for f in (ROOT / "vehicle").rglob("*.toml")
             for m in CITED.findall(f.read_text())}
    assert cited, "no citation found: the pattern is wrong"
    assert [(str(f), m) for f, m in sorted(cited) if not (ROOT / m).exists()] == []
