"""Issue 18, items 6 and 8 and the two tracebacks: the notebook API, the examples, the fixed-axle script's
options and plot, unit-bearing labels, the tyre passed through to the full car, --out checked first.

Scripts run as subprocesses with an absolute PYTHONPATH to this checkout's src; each check would fail on
the code before the change (named in the comment)."""
import os
import subprocess
import sys
import time

import pytest

from thesis_eqs import ROOT

EXAMPLES = sorted(p for p in (ROOT / "examples").glob("*.py") if not p.name.startswith("_"))
BIAS_PLY = {"CFz_N_per_m": 190000.0}       # Table C.1, typed in again


def _env(**extra):
    return {**os.environ, "PYTHONPATH": str(ROOT / "src"), "MPLBACKEND": "Agg", **extra}


def _script(path, *args, cwd, timeout=120, **env):
    return subprocess.run([sys.executable, str(path), *args], cwd=cwd, env=_env(**env), capture_output=True,
                          text=True, timeout=timeout)


def _one_error_line(proc):
    assert proc.returncode == 2, (proc.returncode, proc.stdout, proc.stderr)
    assert "Traceback" not in proc.stderr
    lines = [ln for ln in proc.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, proc.stderr
    return lines[0]


# --- tracebacks -----------------------------------------------------------------------------------

@pytest.mark.parametrize("out", ["/dev/null/x", "/dev/null"])
def test_an_output_folder_that_cannot_be_made_fails_before_simulating(tmp_path, out):
    # before: NotADirectoryError traceback after the study had simulated
    t0 = time.time()
    proc = _script("-m", "nu_exudyn.cli", "study", "fixed-axle-runout", "--quick", "--jobs", "1", "--no-cache",
                   "--out", out, cwd=tmp_path)
    line = _one_error_line(proc)
    assert "--out" in line and out in line and "/dev/null" in line and "not a folder" in line
    assert "[1/1]" not in proc.stdout + proc.stderr          # nothing was simulated
    assert time.time() - t0 < 60


def test_fixed_axle_plot_path_that_cannot_be_made_fails_before_simulating(tmp_path):
    line = _one_error_line(_script(ROOT / "rigs" / "fixed_axle.py", "--plot", "/dev/null/p.png", cwd=tmp_path))
    assert "--plot" in line and "not a folder" in line


def test_full_vehicle_runs_a_tyre_given_by_path(tmp_path):
    # before: "InputError: unknown tyre set" (the tyre was reloaded by its file stem)
    own = tmp_path / "elsewhere" / "my_own_tyre.toml"
    own.parent.mkdir()
    own.write_text((ROOT / "vehicle" / "tyres" / "radial_vehicle.toml").read_text())
    proc = _script(ROOT / "rigs" / "full_vehicle.py", "--tyre", str(own), "--speed-kmh", "80", cwd=tmp_path,
                   timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert "wheel-hub force" in proc.stdout and "Traceback" not in proc.stderr


def test_chapter5_full_vehicle_point_passes_the_tyre_not_its_name(tmp_path, monkeypatch):
    # before: straight_run(tyre.name, ...): a tyre from a path (nu-report ... --tyre PATH) was looked up by stem
    import nu_exudyn.rigs.full_vehicle as fv
    from nu_exudyn import load_tyre
    from nu_exudyn.studies.kinds.chapter5 import full_vehicle_point
    own = tmp_path / "not_a_known_name.toml"
    own.write_text((ROOT / "vehicle" / "tyres" / "radial_vehicle.toml").read_text())
    tyre = load_tyre(own)
    seen = {}

    def fake(t, nonuni, speed_kmh, **kw):
        seen["tyre"] = load_tyre(t)          # what the car would load: must be the file's, not a name lookup
        return {"periodicity_error": 0.0}
    monkeypatch.setattr(fv, "straight_run", fake)
    full_vehicle_point(tyre, "single_point", None, 80.0)
    assert seen["tyre"] is tyre


# --- the fixed-axle script ------------------------------------------------------------------------

def test_fixed_axle_writes_no_file_unless_asked_and_the_plot_where_asked(tmp_path):
    # before: fixed_axle.png always landed in the current folder
    proc = _script(ROOT / "rigs" / "fixed_axle.py", "--speed-kmh", "60", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert list(tmp_path.iterdir()) == []
    assert "(RFV)" in proc.stdout and "(TFV)" in proc.stdout and "H1" in proc.stdout
    target = tmp_path / "plots" / "fa.png"
    proc = _script(ROOT / "rigs" / "fixed_axle.py", "--speed-kmh", "60", "--plot", str(target), cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert target.stat().st_size > 1000 and sorted(p.name for p in tmp_path.iterdir()) == ["plots"]


def test_fixed_axle_options_have_help_defaults_and_choices(tmp_path):
    from nu_exudyn import TYRE_MODELS
    helptext = _script(ROOT / "rigs" / "fixed_axle.py", "--help", cwd=tmp_path).stdout
    flat = " ".join(helptext.split())
    assert "forward speed [km/h] (default: 100.0)" in flat
    assert "--tyre-model {" + ",".join(TYRE_MODELS) + "}" in flat
    proc = _script(ROOT / "rigs" / "fixed_axle.py", "--tyre-model", "ring", cwd=tmp_path)
    assert proc.returncode == 2 and not proc.stdout
    [line] = [ln for ln in proc.stderr.splitlines() if "error:" in ln]     # argparse: usage, then one error
    assert "invalid choice: 'ring'" in line


def test_the_plot_shows_the_steady_state_revolutions():
    # before: the first three revolutions from the start were plotted while the steady ones were printed
    import numpy as np
    import nu_exudyn as nu
    rc = 2.5e-3
    run = nu.fixed_axle("bias_ply", speed_kmh=60, nonuniformity=nu.Nonuniformity.first_harmonic_runout(rc))
    rev = run.revolutions()
    st = run.steady
    phi = np.asarray(st.result["phi"])
    assert rev["angle_deg"].max() == pytest.approx(720.0, abs=1.0)     # the two analysed revolutions
    # the LAST two revolutions of the run (the ones the scalars are taken from), not the first from the start
    assert st.window_rad[0] + np.radians(rev["angle_deg"].max()) == pytest.approx(phi[-1], abs=1e-6)
    # what is drawn has the printed peak-to-peak, which is the linear 2 CFz rc (eq. 4.14) at this speed
    assert rev["Fz_N"].max() - rev["Fz_N"].min() == pytest.approx(run.scalars["Fz_pp_N"], rel=2e-3)
    assert run.scalars["Fz_pp_N"] == pytest.approx(2 * BIAS_PLY["CFz_N_per_m"] * rc, rel=5e-3)
    fig = run.figure()
    assert [ax.get_ylabel() for ax in fig.axes] == ["Fx on the rim [N]", "Fz on the rim [N]"]
    assert "(RFV)" in fig.axes[1].get_title()


def test_fixed_axle_refuses_a_bad_speed():
    import nu_exudyn as nu
    with pytest.raises(nu.InputError, match="speed_kmh"):
        nu.fixed_axle("bias_ply", speed_kmh=float("nan"))


# --- the notebook API -----------------------------------------------------------------------------

def test_importing_the_package_and_its_figures_keeps_the_users_backend(tmp_path):
    # before: report/plotting.py and diagnose/report.py called matplotlib.use("Agg") at import
    code = ("import matplotlib; matplotlib.use('svg'); import nu_exudyn as nu; import nu_exudyn.report.figures; "
            "import nu_exudyn.report.html; import nu_exudyn.diagnose.report; print(matplotlib.get_backend())")
    proc = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=_env(MPLBACKEND="svg"),
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "svg"


def test_run_a_study_through_the_cache(tmp_path):
    import matplotlib.figure
    import nu_exudyn as nu
    first = nu.run("fixed-axle-runout", quick=True, cache_dir=tmp_path / "cache", jobs=1)
    assert isinstance(first, nu.StudyResult) and not first.cached and not first.failed
    df = first.to_frame()
    assert len(df) == first.summary["points"] and "Fz_pp_N" in df
    df.loc[:, "Fz_pp_N"] = -1.0                                  # a copy: the result is not changed
    assert (first.table["Fz_pp_N"] > 0).all()
    again = nu.run("fixed-axle-runout", quick=True, cache_dir=tmp_path / "cache", jobs=1)
    assert again.cached
    assert again.to_frame()["Fz_pp_N"].tolist() == pytest.approx(first.table["Fz_pp_N"].tolist(), rel=1e-12)
    # runout only, Table C.1: the radial force variation is 2 CFz rc at every speed (eq. 4.14)
    assert first.table["Fz_pp_N"].tolist() == pytest.approx([2 * BIAS_PLY["CFz_N_per_m"] * 2.5e-3] * len(df),
                                                             rel=2e-2)
    fig = first.figure()
    assert isinstance(fig, matplotlib.figure.Figure)
    import matplotlib.pyplot as plt
    plt.close(fig)
    folder = first.save(tmp_path / "out")
    assert (folder / "data.csv").exists() and (folder / "figure.png").exists()
    with pytest.raises(nu.InputError, match="unknown study|study"):
        nu.run("no-such-study", quick=True, cache=False)


def test_report_labels_show_units_and_the_uniformity_vocabulary():
    from nu_exudyn.report.columns import label_of, unit_of
    # before: "az_amp_mps2" with no unit; "Fz_pp [N]"
    assert label_of("az_amp_mps2") == "az amplitude [m/s²]"
    assert unit_of("rack_ay_rel_amp_mps2") == "m/s²"
    assert label_of("Fz_pp_N") == "Fz peak-to-peak (RFV) [N]"
    assert label_of("Fx_pp_linear_N") == "Fx peak-to-peak (TFV) linear [N]"
    assert label_of("Fz_h1_N") == "Fz H1 [N]"
    assert label_of("speed_kmh") == "speed [km/h]"
    assert label_of("periodicity_error") == "periodicity error"


# --- the examples ---------------------------------------------------------------------------------

def test_there_are_the_four_examples():
    assert {p.stem for p in EXAMPLES} >= {"fixed_axle", "quarter_car", "diagnose_synthetic", "custom_tyre"}


@pytest.mark.parametrize("example", EXAMPLES, ids=lambda p: p.stem)
def test_example_runs(tmp_path, example):
    out, cwd = tmp_path / "out", tmp_path / "cwd"
    cwd.mkdir()
    t0 = time.time()
    proc = _script(example, cwd=cwd, timeout=120, NU_EXAMPLES_OUT=str(out))
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert time.time() - t0 < 60
    assert list(cwd.iterdir()) == []                  # writes only where it was told
    assert any(out.iterdir())



UNIT_WORDS = ("speed", "freq", "radius", "angle", "theta", "phase", "stiffness", "mass")
UNIT_SUFFIXES = ("_mps", "_kmh", "_hz", "_m", "_mm", "_rad", "_deg", "_N_per_m", "_kgm2", "_kg")


def test_every_physical_argument_of_the_front_door_names_its_unit():
    """One convention at the public surface (issue 18): a quantity's unit is in its name, whatever the unit."""
    import inspect
    import nu_exudyn as nu
    missing = []
    for name in nu.__all__:
        obj = getattr(nu, name)
        try:
            params = inspect.signature(obj).parameters if callable(obj) else {}
        except (TypeError, ValueError):
            continue
        missing += [f"{name}({p})" for p in params if any(w in p for w in UNIT_WORDS) and not p.endswith(UNIT_SUFFIXES)]
    assert missing == []
