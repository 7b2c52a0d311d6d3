"""The cache per operating point: one more speed, one edited profile or one edited catalogue entry
reruns only the points that read it; rows served equal the simulated ones; failed points are not
stored; a damaged entry is discarded and recomputed."""
from dataclasses import replace

import pandas as pd
import pytest

from nu_exudyn.pipeline.cache import ResultCache
from nu_exudyn.pipeline.point_cache import PointCache, _decode, _encode
from nu_exudyn.pipeline.runner import run_cached
from nu_exudyn.studies import STUDIES

SPEEDS = (30.0, 80.0)


@pytest.fixture
def simulated(monkeypatch):
    """Every operating point handed to the executor (so: not served by a cache), in order."""
    import nu_exudyn.pipeline.runner as runner
    seen = []
    real = runner.map_points

    def counting(fn, args, *a, **kw):
        args = list(args)
        seen.extend(args)
        return real(fn, args, *a, **kw)
    monkeypatch.setattr(runner, "map_points", counting)
    return seen


@pytest.fixture
def profiles(monkeypatch):
    """Two chapter-5 studies on the fixed axle, one per measured profile, two speeds each."""
    names = []
    for profile in ("peak", "harmonic"):
        s = replace(STUDIES[f"ch5-{profile}"], name=f"p-{profile}", models=("fixed_axle",),
                    tyre_models=("single_point",), quick_speeds_kmh=SPEEDS)
        monkeypatch.setitem(STUDIES, s.name, s)
        names.append(s.name)
    return names


def _run(names, tmp_path, cache=True):
    """The studies' runs (tables and summaries; no figures: they are not what is tested here)."""
    store = ResultCache(tmp_path / "cache") if cache else None
    return [run_cached(STUDIES[n], True, 1, cache=store) for n in names]


def _names(points):
    return sorted({p[2] for p in points})


def test_one_more_speed_runs_one_point_and_rows_equal_simulated(tmp_path, profiles, simulated, monkeypatch):
    [first] = _run(profiles[:1], tmp_path)
    assert len(simulated) == 2
    wider = replace(STUDIES["p-peak"], quick_speeds_kmh=SPEEDS + (140.0,))
    monkeypatch.setitem(STUDIES, "p-peak", wider)
    [second] = _run(profiles[:1], tmp_path)
    assert not second.cached and simulated[2:] == [("fixed_axle", "single_point", "peak", None, 140.0)]
    assert second.summary["simulated_points"] == 1
    pd.testing.assert_frame_equal(second.df.iloc[:2], first.df, check_exact=True)   # served = simulated
    fresh = _run(profiles[:1], tmp_path, cache=False)[0].df
    pd.testing.assert_frame_equal(second.df, fresh, check_exact=True)


def test_editing_one_profile_or_entry_reruns_only_its_points(tmp_path, root_copy, profiles, simulated):
    _run(profiles, tmp_path)
    assert _names(simulated) == ["harmonic", "peak"] and len(simulated) == 4
    nonuni = root_copy / "vehicle" / "nonuniformity"
    lines = (nonuni / "peak.csv").read_text().splitlines()
    i = next(n for n, l in enumerate(lines) if l[:1].isdigit())
    a, f = lines[i].split(",")
    lines[i] = f"{a},{float(f) + 5.0}"
    (nonuni / "peak.csv").write_text("\n".join(lines) + "\n")
    del simulated[:]
    runs = _run(profiles, tmp_path)
    assert _names(simulated) == ["peak"] and len(simulated) == 2
    assert [r.cached for r in runs] == [False, True]
    # an entry no study reads: every study key moves (the catalogue is one of their files), no point does
    cat = nonuni / "catalogue.toml"
    cat.write_text(cat.read_text().replace("amplitude_mm = 0.3", "amplitude_mm = 0.4"))
    del simulated[:]
    runs = _run(profiles, tmp_path)
    assert simulated == [] and not any(r.cached for r in runs)
    cat.write_text(cat.read_text().replace('file = "harmonic.csv"\ntarget_fz_amp_N = 180.0',
                                           'file = "harmonic.csv"\ntarget_fz_amp_N = 170.0'))
    runs = _run(profiles, tmp_path)
    assert _names(simulated) == ["harmonic"] and len(simulated) == 2


@pytest.mark.parametrize("error, retried", [("RuntimeError: injected", False),
                                            ("timeout: the point ran over its 600 s wall-clock limit", True),
                                            ("worker: the point's process ended (exit code -9) before returning", True)])
def test_a_failed_point_is_kept_unless_the_machine_failed_it(tmp_path, profiles, simulated, monkeypatch,
                                                               error, retried):
    """A point's own failure (not periodic, a solver's divergence) is its result: served again, not
    simulated again; a failure of the machine's (its time limit, a lost worker) is retried next run."""
    import nu_exudyn.pipeline.runner as runner
    counting = runner.map_points

    def first_fails(fn, args, *a, **kw):
        rows = counting(fn, args, *a, **kw)
        rows[0] = {"status": "failed", "error": error}
        return rows
    monkeypatch.setattr(runner, "map_points", first_fails)
    [run] = _run(profiles[:1], tmp_path)
    assert run.summary["failed_points"] == 1
    monkeypatch.setattr(runner, "map_points", counting)
    [run] = _run(profiles[:1], tmp_path)
    if retried:
        assert simulated == [simulated[0], simulated[1], simulated[0]] and run.summary["failed_points"] == 0
    else:
        assert len(simulated) == 2 and run.summary["failed_points"] == 1
        assert (run.df["error"] == error).any()


def test_damaged_point_entry_is_discarded_and_recomputed(tmp_path, profiles, simulated, capsys, monkeypatch):
    [first] = _run(profiles[:1], tmp_path)
    entries = sorted((tmp_path / "cache" / "points").glob("*/*.json"))
    assert len(entries) == 2
    head, body = entries[0].read_bytes().split(b"\n", 1)
    entries[0].write_bytes(head + b"\n" + body.replace(b"1", b"7", 1))      # one digit of the row changed
    monkeypatch.setitem(STUDIES, "p-peak", replace(STUDIES["p-peak"], title="retitled"))   # study key moves
    capsys.readouterr()
    [again] = _run(profiles[:1], tmp_path)
    assert len(simulated) == 3 and "damaged" in capsys.readouterr().err
    pd.testing.assert_frame_equal(again.df, first.df, check_exact=True)


def test_row_encoding_brings_values_back_exactly(tmp_path):
    import numpy as np
    row = {"a": 0.1 + 0.2, "n": np.int64(3), "b": np.bool_(True), "x": float("nan"), "t": (1, "s", 2.5),
           "arr": np.linspace(0, 1, 7), "rows": [("q", 1.0, 2.0)], "f": np.float64(1e-300)}
    back = _decode(_encode(row))
    assert back["a"] == row["a"] and back["n"] == 3 and back["b"] is True and back["x"] != back["x"]
    assert back["t"] == (1, "s", 2.5) and back["rows"] == [("q", 1.0, 2.0)] and back["f"] == 1e-300
    assert back["arr"].dtype == row["arr"].dtype and (back["arr"] == row["arr"]).all()
    store = PointCache(tmp_path)
    assert store.put("ab" * 16, row, {}) and store.get("ab" * 16)["a"] == row["a"]
    assert not store.put("cd" * 16, {"obj": object()}, {})             # not storable: not stored
    assert store.get("cd" * 16) is None


def test_chapter5_points_read_their_entry_and_their_model_only():
    from nu_exudyn.studies.kinds import KINDS
    kind, study = KINDS["chapter5"], STUDIES["ch5-peak"]

    def files(point):
        return {p.name for p in kind.point_files(study, point)}
    axle = files(("fixed_axle", "single_point", "peak", None, 80.0))
    assert "peak.csv" in axle and not {"catalogue.toml", "harmonic.csv", "bmw_e39.toml", "quarter_car.toml"} & axle
    assert "bmw_e39.toml" in files(("full_vehicle", "rigid_ring", "peak", None, 80.0))
    assert "quarter_car.toml" in files(("quarter_car", "rigid_ring", "peak", None, 80.0))
    assert "peak.csv" not in files(("fixed_axle", "single_point", "runout", None, 80.0))
    ident = kind.point_identity(study, ("fixed_axle", "single_point", "runout+stiffness", 0.0, 80.0), True)
    assert set(ident["catalogue"]) == {"runout", "stiffness"}


def test_a_model_the_file_rule_does_not_know_reads_every_file():
    from nu_exudyn.studies.kinds import KINDS
    study = STUDIES["ch5-peak"]
    point = ("full_vehicle_linear", "single_point", "peak", None, 80.0)
    assert set(KINDS["chapter5"].point_files(study, point)) == set(study.parameter_files())
