"""Nightly: atomic swap, dated history, "changed since last run"; SIGTERM or bad input midway leaves
the previous report whole."""
from dataclasses import replace
from datetime import datetime, timezone
import json
import signal
import subprocess
import sys
import time

import pytest

from nu_exudyn.pipeline.cache import ResultCache
from nu_exudyn.pipeline.nightly import nightly
from nu_exudyn.studies import STUDIES

ROOT = __import__("pathlib").Path(__file__).resolve().parents[2]


@pytest.fixture
def small(monkeypatch):
    a = replace(STUDIES["frf-runout"], name="n-runout", quick_speeds_kmh=(20.0, 60.0, 100.0))
    b = replace(STUDIES["fixed-axle-stiffness"], name="n-stiffness", quick_speeds_kmh=(20.0, 60.0, 100.0))
    monkeypatch.setitem(STUDIES, a.name, a)
    monkeypatch.setitem(STUDIES, b.name, b)
    return [a.name, b.name]


def _nightly(names, out, cache, day):
    return nightly(names, out, True, 1, ResultCache(cache), pdf=False,
                   now=datetime(2026, 12, day, 3, 0, tzinfo=timezone.utc))


def test_history_and_changes_since_last_run(tmp_path, small):
    out = tmp_path / "reports"
    _nightly(small, out, tmp_path / "cache", 1)
    assert (out / "history" / "2026-12-01T030000Z" / "index.html").is_file()
    assert "No previous report" in (out / "index.html").read_text()
    # pretend last night's run had another Fz_pp at 60 km/h: the new report must list exactly that move
    numbers = json.loads((out / "numbers.json").read_text())
    key = next(k for k in numbers["numbers"] if k.startswith("n-stiffness: Fz_pp_N at speed_kmh=60"))
    true_value = numbers["numbers"][key]
    numbers["numbers"][key] = true_value * 1.1
    numbers.pop("digest")           # that run's report showed another number: another content
    (out / "numbers.json").write_text(json.dumps(numbers))
    _nightly(small, out, tmp_path / "cache", 2)
    assert sorted(p.name for p in (out / "history").iterdir()) == ["2026-12-01T030000Z", "2026-12-02T030000Z"]
    html = (out / "index.html").read_text()
    section = html.split('id="changes"', 1)[1].split("<h2", 1)[0]
    assert "1 reported number(s) moved" in section
    assert key in section and f"{true_value * 1.1:.4g}" in section and f"{true_value:.4g}" in section
    assert not list(tmp_path.glob(".reports.*")), "build folders left behind"


def test_bad_input_keeps_previous_report(tmp_path, small, root_copy):
    out = tmp_path / "reports"
    _nightly(small, out, tmp_path / "cache", 1)
    before = (out / "index.html").read_bytes()
    tyre = root_copy / "vehicle" / "tyres" / "bias_ply.toml"
    tyre.write_text(tyre.read_text().replace("CFz_N_per_m = 190000.0", "CFz_N_per_m = -1.0"))
    from nu_exudyn.errors import InputError
    with pytest.raises(InputError):
        _nightly(small, out, tmp_path / "cache", 2)
    assert (out / "index.html").read_bytes() == before
    assert [p.name for p in (out / "history").iterdir()] == ["2026-12-01T030000Z"]
    assert not list(tmp_path.glob(".reports.*"))


def test_sigterm_midway_leaves_previous_report(tmp_path, small):
    out = tmp_path / "reports"
    _nightly(small, out, tmp_path / "cache", 1)
    before = {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()}
    proc = subprocess.Popen([sys.executable, "-m", "nu_exudyn.cli", "nightly", "--quick", "--jobs", "1",
                             "--no-cache", "--no-pdf", "--out", str(out), "--cache-dir", str(tmp_path / "cache")],
                            cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while time.time() < deadline and proc.poll() is None:
        builds = list(tmp_path.glob(".reports.build.*"))
        if builds and any(p.is_dir() for p in builds[0].iterdir()):      # at least one study done
            break
        time.sleep(0.02)
    assert proc.poll() is None, f"nightly ended before it could be killed: {proc.communicate()}"
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode != 0
    assert "Traceback" not in err and "interrupted" in err
    after = {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()}
    assert after == before
    assert "n-runout" in (out / "index.html").read_text()
    assert not list(tmp_path.glob(".reports.*")), "build folder left behind"


def test_failed_study_keeps_previous_report(tmp_path, small, monkeypatch):
    from nu_exudyn.pipeline.nightly import StudyFailed
    out = tmp_path / "reports"
    _nightly(small, out, tmp_path / "cache", 1)
    before = (out / "index.html").read_bytes()
    broken = replace(STUDIES["n-runout"], name="n-broken", quick_speeds_kmh=(-5.0, -10.0))  # V < 0 cannot roll
    monkeypatch.setitem(STUDIES, broken.name, broken)
    with pytest.raises(StudyFailed, match="n-broken"):
        _nightly(small + [broken.name], out, tmp_path / "cache", 2)
    assert (out / "index.html").read_bytes() == before
    assert not list(tmp_path.glob(".reports.*"))


@pytest.mark.slow
def test_nightly_after_editing_one_profile_reruns_only_its_points(tmp_path, root_copy, monkeypatch):
    """Slow (two nightly reports); its reduced form in the default run is
    test_point_cache.py::test_editing_one_profile_or_entry_reruns_only_its_points."""
    import nu_exudyn.pipeline.runner as runner
    names = []
    for profile in ("peak", "harmonic"):
        s = replace(STUDIES[f"ch5-{profile}"], name=f"n-{profile}", models=("fixed_axle",),
                    tyre_models=("single_point",), quick_speeds_kmh=(30.0, 80.0))
        monkeypatch.setitem(STUDIES, s.name, s)
        names.append(s.name)
    out = tmp_path / "reports"
    _nightly(names, out, tmp_path / "cache", 1)
    simulated = []
    real = runner.map_points
    monkeypatch.setattr(runner, "map_points", lambda fn, args, *a, **kw: simulated.extend(args) or real(fn, args, *a, **kw))
    csv = root_copy / "vehicle" / "nonuniformity" / "peak.csv"
    lines = csv.read_text().splitlines()
    i = next(n for n, line in enumerate(lines) if line[:1].isdigit())
    angle, force = lines[i].split(",")
    lines[i] = f"{angle},{float(force) + 1.0}"
    csv.write_text("\n".join(lines) + "\n")
    runs, _ = _nightly(names, out, tmp_path / "cache", 2)
    assert sorted({p[2] for p in simulated}) == ["peak"] and len(simulated) == 2
    assert [r.cached for r in runs] == [False, True]
