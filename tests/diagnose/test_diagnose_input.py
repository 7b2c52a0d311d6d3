"""Bad input: a one-line error on stderr naming the file and the field, exit code 2, nothing written."""
import math
import subprocess
import sys

import pytest

from nu_exudyn.diagnose.cli import main

HEADER = "speed_kmh,angle_deg,Fx_N,Fz_N"


def good_lines(speeds=(10.0, 60.0, 120.0), n_rev=2, n=72, fz_scale=1.0):
    """A plausible file (errors are caught before any fitting, so the physics need not be exact)."""
    lines = [HEADER]
    for v in speeds:
        for _ in range(n_rev):
            for k in range(n):
                a = 360.0 * k / n
                phi = math.radians(a)
                lines.append(f"{v},{a},{20 * math.sin(phi):.4f},{(3000 + 190 * math.sin(phi)) * fz_scale:.6g}")
    return lines


def _edit_row(lines, i, col, text):
    cells = lines[i].split(",")
    cells[col] = text
    out = list(lines)
    out[i] = ",".join(cells)
    return out


BAD = {
    "missing column": ([l.rsplit(",", 1)[0] for l in good_lines()], "Fz_N"),
    "renamed column": (["speed_kmh,angle_deg,Fx_kN,Fz_N"] + good_lines()[1:], "Fx_N"),
    "NaN": (_edit_row(good_lines(), 40, 3, "nan"), "Fz_N"),
    "not a number": (_edit_row(good_lines(), 7, 2, "12,5".replace(",", ";")), "Fx_N"),
    "non-monotonic angle": (_edit_row(good_lines(), 30, 1, "100"), "angle_deg"),
    "two speeds": (good_lines(speeds=(10.0, 60.0)), "speed_kmh"),
    "forces in kN": (good_lines(fz_scale=1e-3), "Fz_N"),
    "angles in radians": ([HEADER] + [f"{v},{2 * math.pi * k / 72:.5f},0.0,3000.0" for v in (10, 60, 120)
                                      for k in range(72)], "angle_deg"),
    "partial revolution": (good_lines()[:-30], "angle_deg"),
    "zero speed": (_edit_row(good_lines(), 3, 0, "0"), "speed_kmh"),
    "angle above 360": (_edit_row(good_lines(), 5, 1, "400"), "angle_deg"),
    "header only": ([HEADER], "rows"),
    "Fz with z down": (good_lines(fz_scale=-1.0), "Fz_N"),
}


def _one_error_line(err: str, *needles):
    lines = [l for l in err.splitlines() if l.strip()]
    assert len(lines) == 1, err
    assert "Traceback" not in err
    for n in needles:
        assert n in lines[0], (n, lines[0])


@pytest.mark.parametrize("case", list(BAD))
def test_bad_file_is_refused(tmp_path, capsys, case):
    lines, field = BAD[case]
    data = tmp_path / "bad.csv"
    data.write_text("\n".join(lines) + "\n")
    out = tmp_path / "out"
    assert main([str(data), "--tyre", "bias_ply", "--out", str(out)]) == 2
    _one_error_line(capsys.readouterr().err, "bad.csv", field)
    assert not out.exists()


def test_good_lines_pass_validation(tmp_path):
    # the fixture above really is valid apart from the edit each case makes
    from nu_exudyn.diagnose.data import load_measurement
    data = tmp_path / "good.csv"
    data.write_text("\n".join(good_lines()) + "\n")
    meas = load_measurement(data, 3000.0)
    assert [r.n_rev for r in meas.records] == [2, 2, 2]


def test_unknown_tyre_and_missing_file(tmp_path, capsys):
    data = tmp_path / "good.csv"
    data.write_text("\n".join(good_lines()) + "\n")
    assert main([str(data), "--tyre", "no_such_tyre", "--out", str(tmp_path / "o")]) == 2
    _one_error_line(capsys.readouterr().err, "tyre", "no_such_tyre")
    assert main([str(tmp_path / "absent.csv"), "--tyre", "bias_ply", "--out", str(tmp_path / "o")]) == 2
    _one_error_line(capsys.readouterr().err, "absent.csv")
    assert not (tmp_path / "o").exists()


def test_failed_run_leaves_earlier_outputs_untouched(tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    (out / "diagnosis.json").write_text("{\"cause\": \"earlier\"}\n")
    data = tmp_path / "bad.csv"
    data.write_text("\n".join(BAD["NaN"][0]) + "\n")
    assert main([str(data), "--tyre", "bias_ply", "--out", str(out)]) == 2
    assert (out / "diagnosis.json").read_text() == "{\"cause\": \"earlier\"}\n"
    assert sorted(p.name for p in out.iterdir()) == ["diagnosis.json"]


def test_module_entry_point_exit_code(tmp_path):
    data = tmp_path / "kn.csv"
    data.write_text("\n".join(BAD["forces in kN"][0]) + "\n")
    proc = subprocess.run([sys.executable, "-m", "nu_exudyn.diagnose.cli", str(data), "--tyre", "bias_ply",
                           "--out", str(tmp_path / "o")], capture_output=True, text=True, cwd=tmp_path)
    assert proc.returncode == 2, proc.stderr
    _one_error_line(proc.stderr, "kn.csv", "Fz_N", "kN")
    assert not (tmp_path / "o").exists()
    proc = subprocess.run([sys.executable, "-m", "nu_exudyn.diagnose.cli", str(data)], capture_output=True,
                          text=True, cwd=tmp_path)
    assert proc.returncode == 2 and "--tyre" in proc.stderr


def test_subcommand_wires_into_a_parent_parser(tmp_path, capsys):
    import argparse
    from nu_exudyn.diagnose.cli import add_subcommand, run
    parser = argparse.ArgumentParser(prog="nu-report")
    sub = parser.add_subparsers(dest="command", required=True)
    add_subcommand(sub)
    data = tmp_path / "bad.csv"
    data.write_text("\n".join(BAD["two speeds"][0]) + "\n")
    args = parser.parse_args(["diagnose", str(data), "--tyre", "bias_ply", "--out", str(tmp_path / "o")])
    assert args.command == "diagnose" and args.tyre == "bias_ply"
    assert run(args) == 2
    _one_error_line(capsys.readouterr().err, "bad.csv", "speed_kmh")
