"""The result cache: a rerun with nothing changed simulates nothing; a changed parameter file reruns
only the studies that read it; cached tables equal simulated ones."""
from dataclasses import replace
import os

import pandas as pd
import pytest

from nu_exudyn.pipeline.cache import ResultCache, cache_key
from nu_exudyn.pipeline.runner import run_studies
from nu_exudyn.studies import STUDIES

FEW = (20.0, 60.0)


@pytest.fixture
def two_studies(monkeypatch):
    """A bias-ply study and a radial-tyre one (same runner), on two speeds each."""
    a = replace(STUDIES["frf-runout"], name="t-bias", quick_speeds_kmh=FEW)
    b = replace(STUDIES["frf-runout"], name="t-radial", tyre="radial_pacejka", quick_speeds_kmh=FEW)
    monkeypatch.setitem(STUDIES, a.name, a)
    monkeypatch.setitem(STUDIES, b.name, b)
    return [a.name, b.name]


def _run(names, tmp_path, **kw):
    return run_studies(names, tmp_path / "out", True, 1, ResultCache(tmp_path / "cache"), **kw)


def test_second_run_simulates_nothing(tmp_path, two_studies, simulations):
    first = _run(two_studies, tmp_path)
    assert simulations == two_studies
    second = _run(two_studies, tmp_path)
    assert simulations == two_studies, "the second run simulated"
    assert all(r.cached for r in second)
    for a, b in zip(first, second):
        pd.testing.assert_frame_equal(a.df, b.df, check_exact=True)   # the CSV round trip loses nothing
    _run(two_studies, tmp_path, refresh=True)            # --no-cache
    assert simulations == two_studies * 2


def test_touching_one_parameter_file_reruns_only_its_studies(tmp_path, root_copy, two_studies, simulations):
    _run(two_studies, tmp_path)
    radial = root_copy / "vehicle" / "tyres" / "radial_pacejka.toml"
    os.utime(radial, (1, 1))                              # a new mtime alone changes nothing
    _run(two_studies, tmp_path)
    assert simulations == two_studies
    radial.write_text(radial.read_text() + "\n# touched by a test\n")
    _run(two_studies, tmp_path)
    assert simulations == two_studies + ["t-radial"]
    bias = root_copy / "vehicle" / "tyres" / "bias_ply.toml"
    bias.write_text(bias.read_text() + "\n# touched too\n")
    _run(two_studies, tmp_path)
    assert simulations == two_studies + ["t-radial", "t-bias"]


def test_key_covers_definition_grid_and_override(two_studies):
    s = STUDIES["t-bias"]
    k = cache_key(s, True)[0]
    assert k == cache_key(s, True)[0]
    assert k != cache_key(s, False)[0]
    assert k != cache_key(replace(s, quick_speeds_kmh=(20.0, 61.0)), True)[0]
    assert k != cache_key(replace(s, z0_m=2e-4), True)[0]
    assert k != cache_key(s, True, tyre="radial_pacejka")[0]
    parts = cache_key(s, True)[1]
    assert {"exudyn", "nu_exudyn", "source"} <= set(parts["versions"]) and parts["solver"]


def test_moved_checkout_keeps_its_keys(two_studies, root_copy, monkeypatch):
    s = STUDIES["t-bias"]
    k_copy = cache_key(s, True)[0]
    monkeypatch.delenv("NU_EXUDYN_ROOT")
    assert cache_key(s, True)[0] == k_copy               # same contents under another root


@pytest.mark.parametrize("error, rerun", [("RuntimeError: injected", False),
                                          ("timeout: the point ran over its 600 s wall-clock limit", True)])
def test_a_table_is_cached_unless_the_machine_failed_a_point(tmp_path, two_studies, monkeypatch, error, rerun):
    """A study whose failed points failed on their own (not periodic, a divergence) is cached like any; one
    with a point that ran out of time (executor.RETRIED_FAILURES) is simulated again."""
    import nu_exudyn.pipeline.runner as runner
    real = runner.run_study
    calls = []

    def half_failing(study, *a, **kw):
        calls.append(study.name)
        df = real(study, *a, **kw)
        df.loc[0, ["status", "error"]] = ["failed", error]
        return df
    monkeypatch.setattr(runner, "run_study", half_failing)
    first = _run(two_studies[:1], tmp_path)
    assert first[0].summary["failed_points"] == 1 and not first[0].failed
    again = _run(two_studies[:1], tmp_path)
    assert calls == (["t-bias", "t-bias"] if rerun else ["t-bias"])
    assert again[0].summary["failed_points"] == 1


def _entry_csv(tmp_path):
    [csv] = (tmp_path / "cache").glob("*/*/data.csv")
    return csv


def test_cut_entry_is_discarded_said_once_and_recomputed(tmp_path, two_studies, simulations, capsys):
    first = _run(two_studies[:1], tmp_path)[0].df
    csv = _entry_csv(tmp_path)
    raw = csv.read_bytes()
    csv.write_bytes(raw[: len(raw) // 2])                 # a partial write / full disk
    capsys.readouterr()
    again = _run(two_studies[:1], tmp_path)[0]
    err = capsys.readouterr().err
    assert not again.cached and simulations == ["t-bias", "t-bias"]
    pd.testing.assert_frame_equal(again.df, first, check_exact=True)   # the full table, not the cut one
    assert len(again.df) == len(first) == 2
    assert err.count("damaged") == 1 and "t-bias" in err and "discarded, recomputing" in err
    assert _entry_csv(tmp_path).read_bytes() == raw       # stored afresh, whole
    third = _run(two_studies[:1], tmp_path)[0]
    assert third.cached and "damaged" not in capsys.readouterr().err


def test_edited_entry_with_same_rows_is_not_served(tmp_path, two_studies, simulations, capsys):
    first = _run(two_studies[:1], tmp_path)[0].df
    csv = _entry_csv(tmp_path)
    lines = csv.read_text().splitlines()
    lines[1] = lines[1].replace("1", "7", 1)              # same row count, one digit changed
    csv.write_text("\n".join(lines) + "\n")
    again = _run(two_studies[:1], tmp_path)[0]
    assert not again.cached and "checksum" in capsys.readouterr().err
    pd.testing.assert_frame_equal(again.df, first, check_exact=True)


def test_entry_records_rows_and_checksum(tmp_path, two_studies):
    import hashlib
    import json
    _run(two_studies[:1], tmp_path)
    csv = _entry_csv(tmp_path)
    meta = json.loads((csv.parent / "meta.json").read_text())
    assert meta["rows"] == len(pd.read_csv(csv)) == 2
    assert meta["data_sha256"] == hashlib.sha256(csv.read_bytes()).hexdigest()


def test_unchanged_rerun_copies_the_figure_and_new_drawing_code_redraws(tmp_path, two_studies, monkeypatch):
    import nu_exudyn.pipeline.cache as cache_mod
    import nu_exudyn.report.figures as figures
    drawn = []
    real = figures.study_figure

    def counting(df, study, summary):
        drawn.append(study.name)
        return real(df, study, summary)
    monkeypatch.setattr(figures, "study_figure", counting)
    _run(two_studies, tmp_path)
    png = (tmp_path / "out" / "t-bias" / "figure.png").read_bytes()
    assert drawn == two_studies
    _run(two_studies, tmp_path)
    assert drawn == two_studies, "an unchanged study's figure was drawn again"
    assert (tmp_path / "out" / "t-bias" / "figure.png").read_bytes() == png
    monkeypatch.setattr(cache_mod, "report_source_hash", lambda: "other drawing code")
    _run(two_studies, tmp_path)
    assert drawn == two_studies * 2


@pytest.mark.parametrize("error, redrawn", [("RuntimeError: not periodic", False), ("timeout: over its limit", True)])
def test_the_figure_of_a_table_with_failed_points_is_kept_as_the_table_is(tmp_path, two_studies, monkeypatch,
                                                                          error, redrawn):
    """A failed point of its own (kept in the cache) keeps the figure too; one the machine failed (rerun
    next time) has its figure drawn again. The study folder's data.csv is the table either way."""
    import nu_exudyn.pipeline.runner as runner
    import nu_exudyn.report.figures as figures
    real_run, real_fig = runner.run_study, figures.study_figure
    drawn = []

    def half_failing(study, *a, **kw):
        df = real_run(study, *a, **kw)
        df.loc[0, ["status", "error"]] = ["failed", error]
        return df
    monkeypatch.setattr(runner, "run_study", half_failing)
    monkeypatch.setattr(figures, "study_figure", lambda df, study, summary: drawn.append(study.name)
                        or real_fig(df, study, summary))
    _run(two_studies[:1], tmp_path)
    again = _run(two_studies[:1], tmp_path)
    assert drawn == (["t-bias", "t-bias"] if redrawn else ["t-bias"])
    assert (tmp_path / "out" / "t-bias" / "data.csv").read_text() == again[0].df.to_csv(index=False)


def test_a_table_with_empty_text_columns_comes_back_as_it_was(tmp_path):
    """An all-empty text column (a manoeuvre's ``variant``) and a key column come back as strings, not
    NaN floats: the report's summary of a long table grouped by them lost every row from the cache."""
    from nu_exudyn.report.columns import summarise_long
    df = pd.DataFrame({"tyre": ["t"] * 3, "load_state": ["unloaded"] * 3, "variant": ["", "", ""],
                       "status": ["ok"] * 3, "error": ["", "", ""], "quantity": ["a", "a", "b"],
                       "x": [0.0, 1.0, float("nan")], "y": [1.0, 2.0, 3.0], "unit": ["m", "m", "s"],
                       "note": ["x", None, "y"]})
    cache = ResultCache(tmp_path)
    cache.put("k" * 16, df, {"study": "s"})
    back, _ = cache.get("k" * 16)
    pd.testing.assert_frame_equal(back.drop(columns="note"), df.drop(columns="note"), check_exact=True)
    assert back["note"].isna().tolist() == [False, True, False]     # a column with a real gap keeps it
    pd.testing.assert_frame_equal(summarise_long(back), summarise_long(df))
    assert len(summarise_long(back)) == 2
