"""The command line as a user meets it: outputs, columns, and bad input -> exit 2, no partial output."""
import subprocess
import sys

import pytest

from nu_exudyn.cli import main
from nu_exudyn.studies import STUDIES
from thesis_eqs import ROOT

def test_list_names_every_study_and_its_figure(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    for s in STUDIES.values():
        assert s.name in out and s.figure in out


def _run(args, cwd):
    return subprocess.run([sys.executable, *args], cwd=cwd, capture_output=True, text=True)


def _assert_clean_error(proc, *needles):
    assert proc.returncode == 2, proc.stderr
    lines = [l for l in proc.stderr.splitlines() if l.strip()]
    assert "Traceback" not in proc.stderr
    assert any(all(n in l for n in needles) for l in lines), proc.stderr


def test_unknown_study(tmp_path):
    proc = _run(["-m", "nu_exudyn.cli", "study", "no-such-study", "--out", str(tmp_path / "o")], tmp_path)
    _assert_clean_error(proc, "no-such-study")
    assert not (tmp_path / "o").exists() or not any((tmp_path / "o").iterdir())


@pytest.mark.parametrize("edit, key", [
    (lambda s: s.replace("CFx_N_per_m = 1.0e6", ""), "CFx_N_per_m"),
    (lambda s: s.replace("[values]", "[values"), "malformed"),
    (lambda s: s.replace("CFz_N_per_m = 190000.0", "CFz_N_per_m = 0.0"), "CFz_N_per_m"),
])
def test_bad_tyre_file_leaves_no_output(tmp_path, edit, key):
    bad = tmp_path / "bad.toml"
    bad.write_text(edit((ROOT / "vehicle" / "tyres" / "bias_ply.toml").read_text()))
    out = tmp_path / "out"
    proc = _run(["-m", "nu_exudyn.cli", "study", "fixed-axle-runout", "--quick", "--tyre", str(bad),
                 "--out", str(out)], tmp_path)
    _assert_clean_error(proc, "bad.toml", key)
    assert not (out / "fixed-axle-runout").exists()


@pytest.mark.parametrize("speed", ["-5", "fast", "nan"])
def test_rig_script_rejects_bad_speed(tmp_path, speed):
    proc = _run([str(ROOT / "rigs" / "fixed_axle.py"), "--speed-kmh", speed, "--plot", str(tmp_path / "p.png")], tmp_path)
    _assert_clean_error(proc, "--speed-kmh")
    assert not (tmp_path / "p.png").exists()


def test_rig_script_runs(tmp_path):
    proc = _run([str(ROOT / "rigs" / "fixed_axle.py"), "--tyre", "bias_ply", "--speed-kmh", "100",
                 "--runout-mm", "2.5", "--plot", str(tmp_path / "p.png")], tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert "peak-to-peak" in proc.stdout and (tmp_path / "p.png").exists()


def test_bad_jobs_is_usage_error(tmp_path):
    proc = _run(["-m", "nu_exudyn.cli", "all", "--jobs", "0", "--out", str(tmp_path / "o")], tmp_path)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr


def test_quarter_car_script(tmp_path):
    proc = _run([str(ROOT / "rigs" / "quarter_car.py"), "--speed-kmh", "60", "--nonuniformity", "runout"], tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert "Fz amplitude" in proc.stdout
    bad = _run([str(ROOT / "rigs" / "quarter_car.py"), "--nonuniformity", "wobble"], tmp_path)
    _assert_clean_error(bad, "wobble")


def test_diagnose_is_a_nu_report_command(tmp_path):
    proc = _run(["-m", "nu_exudyn.cli", "diagnose", str(tmp_path / "missing.csv"), "--tyre", "bias_ply",
                 "--out", str(tmp_path / "d")], tmp_path)
    _assert_clean_error(proc, "missing.csv")
    assert not (tmp_path / "d").exists()
