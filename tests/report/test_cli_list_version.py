"""`nu-report --version`, and `nu-report list` with every title starting in one column however long
the figure reference."""
import pytest

from nu_exudyn import __version__
from nu_exudyn.cli import main
from nu_exudyn.studies import STUDIES


def test_version(capsys):
    with pytest.raises(SystemExit) as done:
        main(["--version"])
    assert done.value.code == 0 and capsys.readouterr().out.strip() == f"nu-report (nu_exudyn) {__version__}"


def test_list_rows_aligned(capsys):
    assert main(["list"]) == 0
    lines = capsys.readouterr().out.splitlines()
    starts, figures = set(), {}
    for s in STUDIES.values():
        [row] = [i for i, line in enumerate(lines) if line.startswith(s.name + " ")]
        starts.add(lines[row].index(s.title, len(s.name)))
        # the figure reference, wrapped lines included, is all there
        wrapped = [lines[row][len(s.name):lines[row].index(s.title, len(s.name))].strip()]
        for line in lines[row + 1:]:
            if not line.startswith(" "):
                break
            wrapped.append(line.strip())
        figures[s.name] = " ".join(wrapped)
    assert len(starts) == 1, f"titles start in columns {sorted(starts)}"
    assert figures == {s.name: s.figure for s in STUDIES.values()}
    assert any(len(s.figure) > 40 for s in STUDIES.values()), "no long figure name left to test with"
