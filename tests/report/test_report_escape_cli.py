"""Text from data files is escaped in the HTML; the command line's help, options and exit codes."""
from dataclasses import replace
import io
import subprocess
import sys

import pytest

from nu_exudyn.cli import main
from nu_exudyn.pipeline.cache import ResultCache
from nu_exudyn.pipeline.progress import Progress
from nu_exudyn.pipeline.runner import run_studies
from nu_exudyn.report.html import write_report
from nu_exudyn.studies import STUDIES

EVIL = '<script>alert("x")</script> & <b>bold</b>'


def test_html_escapes_parameter_file_text(tmp_path, root_copy, monkeypatch):
    tyre = root_copy / "vehicle" / "tyres" / "bias_ply.toml"
    text = tyre.read_text()
    start = text.index("description = ")
    end = text.index("\n", start)
    tyre.write_text(text[:start] + "description = '" + EVIL + "'" + text[end:])
    s = replace(STUDIES["frf-runout"], name="escape-me", quick_speeds_kmh=(20.0, 60.0))
    monkeypatch.setitem(STUDIES, s.name, s)
    runs = run_studies([s.name], tmp_path / "out", True, 1, ResultCache(tmp_path / "cache"))
    assert runs[0].summary["tyre_description"] == EVIL        # the text did reach the report
    html = (write_report(tmp_path / "out", runs, pdf=False)["html"]).read_text()
    assert "<script" not in html.lower()
    assert "<b>bold" not in html
    assert "&lt;script&gt;alert(" in html and "&amp; &lt;b&gt;bold" in html


def _cli(*args, cwd):
    return subprocess.run([sys.executable, "-m", "nu_exudyn.cli", *args], cwd=cwd, capture_output=True, text=True)


def test_help_lists_every_command(tmp_path):
    proc = _cli("--help", cwd=tmp_path)
    assert proc.returncode == 0
    for name in ("list", "study", "all", "nightly"):
        assert name in proc.stdout
    assert "exit codes" in proc.stdout


@pytest.mark.parametrize("command", ["study", "all", "nightly"])
def test_per_command_help(tmp_path, command):
    proc = _cli(command, "--help", cwd=tmp_path)
    assert proc.returncode == 0
    for opt in ("--out", "--quick", "--jobs", "--no-cache", "--scheduler"):
        assert opt in proc.stdout, (command, opt)


@pytest.mark.parametrize("args", [["frobnicate"], ["all", "--scheduler", "localhost:8786"], ["nightly", "--jobs", "x"],
                                  ["all", "--bogus"]])
def test_usage_errors_exit_2(tmp_path, args):
    proc = _cli(*args, "--out", str(tmp_path / "o"), cwd=tmp_path)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert not (tmp_path / "o").exists()


def test_unreachable_scheduler_is_input_error(tmp_path):
    pytest.importorskip("distributed")
    proc = _cli("study", "frf-runout", "--quick", "--scheduler", "tcp://127.0.0.1:9", "--out", str(tmp_path / "o"),
                cwd=tmp_path)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr and "--scheduler" in proc.stderr


def test_dask_is_imported_only_when_asked(tmp_path):
    code = ("import sys; from nu_exudyn.cli import main; main(['list']);"
            "import nu_exudyn.pipeline.runner, nu_exudyn.pipeline.nightly;"
            "print(any(m == 'dask' or m.startswith(('dask.', 'distributed')) for m in sys.modules))")
    proc = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True)
    assert proc.returncode == 0 and proc.stdout.strip().splitlines()[-1] == "False", proc.stderr


def test_progress_one_clean_line_per_study_off_a_terminal():
    err, log = io.StringIO(), io.StringIO()
    p = Progress(2, stream=err, log=log, tty=False)
    for name in ("a", "b"):
        cb = p.points(name)
        for i in range(1, 4):
            cb(i, 3)
        p.done(name, 3, 0, 1.0, cached=name == "b")
    assert err.getvalue() == ""
    lines = log.getvalue().splitlines()
    assert lines == ["[1/2] a: 3 points, 0 failed, 1.0 s (simulated)", "[2/2] b: 3 points, 0 failed, 1.0 s (from cache)"]


def test_progress_bar_on_a_terminal():
    err, log = io.StringIO(), io.StringIO()
    p = Progress(1, stream=err, log=log, tty=True)
    cb = p.points("a")
    cb(1, 4)
    cb(4, 4)
    bars = err.getvalue().split("\r")
    assert "[1/1] a" in bars[1] and "1/4 points" in bars[1] and "#" * 7 in bars[1]
    assert "#" * 30 in bars[2] and "4/4 points" in bars[2]
