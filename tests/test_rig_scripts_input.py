"""The rig scripts refuse impossible input before simulating: exit 2, one error line naming the option
or the file and key (issue 18, item 3). Each case below ran, hung or crashed before the check existed."""
import os
import subprocess
import sys

import pytest

from thesis_eqs import ROOT

GOOD_TYRE = (ROOT / "vehicle" / "tyres" / "bias_ply.toml").read_text()


def _run(script, *args, cwd):
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src"), "MPLBACKEND": "Agg"}
    # a timeout, not a hang, is how the old code fails the 1e6 km/h case
    return subprocess.run([sys.executable, str(ROOT / "rigs" / script), *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=120)


def _error_line(proc):
    assert proc.returncode == 2, (proc.returncode, proc.stdout, proc.stderr)
    assert "Traceback" not in proc.stderr
    errors = [line for line in proc.stderr.splitlines() if "error:" in line]
    assert len(errors) == 1, proc.stderr
    assert not (proc.stdout.strip()), proc.stdout        # nothing simulated, nothing printed
    return errors[0]


@pytest.mark.parametrize("script, option, value", [
    ("fixed_axle.py", "--theta-deg", "nan"),       # exited 0 printing "peak-to-peak nan N"
    ("quarter_car.py", "--theta-deg", "nan"),      # ended in a traceback
    ("fixed_axle.py", "--speed-kmh", "1e6"),       # ran silently for minutes
    ("fixed_axle.py", "--speed-kmh", "1e9"),       # ended in a traceback from the solver
    ("fixed_axle.py", "--theta-deg", "inf"),
    ("fixed_axle.py", "--runout-mm", "2500"),
    ("quarter_car.py", "--speed-kmh", "-80"),
    ("full_vehicle.py", "--speed-kmh", "1e6"),
    ("full_vehicle.py", "--theta-deg", "nan"),
])
def test_out_of_band_options_are_usage_errors(tmp_path, script, option, value):
    line = _error_line(_run(script, option, value, "--tyre", "bias_ply", cwd=tmp_path))
    assert option in line and value in line
    assert not (tmp_path / "fixed_axle.png").exists()


def test_tyre_file_with_a_slipped_unit_names_file_and_key(tmp_path):
    # kN/m written for N/m: the static deflection is 15.8 m on a 0.325 m tyre
    bad = tmp_path / "slipped.toml"
    bad.write_text(GOOD_TYRE.replace("CFz_N_per_m = 190000.0", "CFz_N_per_m = 190"))
    line = _error_line(_run("fixed_axle.py", "--tyre", str(bad), "--speed-kmh", "60", cwd=tmp_path))
    assert str(bad) in line and "CFz_N_per_m" in line and "kN/m" in line and "15.79" in line


def test_a_good_operating_point_still_runs(tmp_path):
    proc = _run("fixed_axle.py", "--speed-kmh", "60", "--theta-deg", "-90", "--cfza", "30082",
                "--plot", str(tmp_path / "p.png"), cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert "peak-to-peak" in proc.stdout and "nan" not in proc.stdout


def test_a_study_with_a_slipped_tyre_file_stops_before_simulating(tmp_path):
    # the same file made a 10-point --quick study run for more than 10 minutes
    bad = tmp_path / "slipped.toml"
    bad.write_text(GOOD_TYRE.replace("CFz_N_per_m = 190000.0", "CFz_N_per_m = 190"))
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src"), "MPLBACKEND": "Agg"}
    proc = subprocess.run([sys.executable, "-m", "nu_exudyn.cli", "study", "fixed-axle-runout", "--quick",
                           "--no-cache", "--jobs", "1", "--tyre", str(bad), "--out", str(tmp_path / "out")],
                          cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr, proc.stderr
    lines = [line for line in proc.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and str(bad) in lines[0] and "CFz_N_per_m" in lines[0], proc.stderr
    assert not (tmp_path / "out" / "fixed-axle-runout" / "data.csv").exists()
