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
    assert len(lines) == len(STUDIES)                    # one line per study
    fig_cols, title_cols = set(), set()
    for line, s in zip(lines, STUDIES.values()):
        assert line.split()[0] == s.name
        fig_cols.add(line.index(s.figure, len(s.name)))
        title_cols.add(line.index(s.title, line.index(s.figure, len(s.name)) + len(s.figure)))
    assert len(fig_cols) == 1 and len(title_cols) == 1, (sorted(fig_cols), sorted(title_cols))
    assert any(len(s.figure) > 40 for s in STUDIES.values()), "no long figure name left to test with"
