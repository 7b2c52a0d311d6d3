"""Each measured-data format written from known values, read back by header, and compared."""
import cmath
import math

import numpy as np
import pytest

from nu_exudyn.diagnose.data import Measurement, harmonics_of, load_measurement
from nu_exudyn.diagnose.formats import (Column, EOLFile, HSUTable, input_notes, phase_from_high_point,
                                        read_data)
from formats_files import HSU_TRUTH, eol_lines, eol_truth, hsu_lines, time_series_lines, write


def test_time_series_round_trip_with_part_revolutions(tmp_path):
    fz = {1: (380.0, 0.3), 2: (60.0, 1.1), 3: (12.0, -2.0)}
    fx = {1: (40.0, -0.7), 4: (6.0, 2.5)}
    fy = {1: (14.0, 0.9)}
    lead, tail = (350.0, 355.0, 359.904), 17         # a logger started just before the mark, stopped mid-revolution
    path = write(tmp_path / "ts.csv", time_series_lines(fz=fz, fx=fx, fy=fy, lead=lead, tail=tail,
                                                        extra=("temp_C", 21.5)))
    meas = read_data(path, "bias_ply")
    assert isinstance(meas, Measurement)
    assert [r.n_rev for r in meas.records] == [2, 2, 2]
    assert meas.dropped == {10.0: 20, 60.0: 20, 120.0: 20}
    assert meas.unused_columns == ("temp_C",)
    assert meas.records[0].line == 2 + len(lead)
    h = harmonics_of(meas)
    for chan, truth in (("Fz", fz), ("Fx", fx), ("Fy", fy)):
        for k in (1, 2, 3, 4):
            pp, ph = truth.get(k, (0.0, 0.0))
            want = 0.5 * pp * cmath.exp(1j * ph)        # the stated convention: (pp/2) sin(k phi + phase)
            np.testing.assert_allclose(h.channel(chan)[:, k - 1], want, atol=1e-4)
    np.testing.assert_allclose(h.mean_Fz_N, 3000.0, atol=1e-6)
    notes = input_notes(meas)
    assert notes[0] == "not used: temp_C"
    assert "20 samples at 10 km/h" in notes[1]


def test_time_series_without_fy_and_the_old_entry_point(tmp_path):
    path = write(tmp_path / "ts.csv", time_series_lines())
    meas = load_measurement(path, 3000.0)
    assert meas.records[0].Fy_N is None and harmonics_of(meas).Fy is None
    assert meas.dropped == {10.0: 0, 60.0: 0, 120.0: 0} and input_notes(meas) == []


@pytest.mark.parametrize("phases", [True, False])
def test_hsu_round_trip(tmp_path, phases):
    order = [180.0, 240.0, 120.0]                # rows in any order, returned sorted by speed
    path = write(tmp_path / "hsu.csv", hsu_lines(phases=phases, order=order, extra=("rim", "6Jx15")))
    t = read_data(path, "bias_ply")
    assert isinstance(t, HSUTable)
    assert t.speeds_kmh == (120.0, 180.0, 240.0)
    assert t.has_phases is phases and t.unused_columns == ("rim",)
    assert t.families() == ("RFV", "TFV", "LFV") and t.orders("RFV") == (1, 2)
    for s in t.speeds:
        harm, totals = HSU_TRUTH[s.speed_kmh]
        assert s.total_pp_N == totals
        assert set(s.harmonics) == set(harm)
        for key, (pp, ph_deg) in harm.items():
            col = s.harmonics[key]
            assert col.pp == pp
            if phases:
                assert col.phase_rad == pytest.approx(math.radians(ph_deg), abs=1e-12)
                assert col.phasor() == pytest.approx(0.5 * pp * cmath.exp(1j * math.radians(ph_deg)))
            else:
                assert col.phase_rad is None
    assert t.speeds[1].line == 2                 # 180 km/h is the first data row


def test_hsu_two_speeds_amplitudes_only(tmp_path):
    truth = {v: HSU_TRUTH[v] for v in (120.0, 240.0)}
    path = write(tmp_path / "hsu2.csv", hsu_lines(truth, phases=False))
    t = read_data(path)
    assert t.speeds_kmh == (120.0, 240.0) and not t.has_phases


def test_hsu_totals_only(tmp_path):
    path = write(tmp_path / "tot.csv", ["speed_kmh,RFV_N,TFV_N", "100,120,40", "160,140,70"])
    t = read_data(path, "bias_ply")
    assert [s.total_pp_N for s in t.speeds] == [{"RFV": 120.0, "TFV": 40.0}, {"RFV": 140.0, "TFV": 70.0}]
    assert t.speeds[0].harmonics == {} and not t.has_phases


def test_eol_round_trip_mm_to_m(tmp_path):
    truth = eol_truth(5)
    path = write(tmp_path / "eol.csv", eol_lines(truth, extra=("operator", "A7")))
    f = read_data(path, "bias_ply")
    assert isinstance(f, EOLFile)
    assert [r.tyre_id for r in f.records] == list(truth)
    assert [r.line for r in f.records] == [2, 3, 4, 5, 6]
    assert f.unused_columns == ("operator",)
    for r in f.records:
        assert r.speed_kmh == 6.0
        for (fam, k), (pp, ph) in truth[r.tyre_id].items():
            col = (r.runout_m if fam == "RR" else r.rfv_N)[k]
            assert col.pp == pytest.approx(pp * (1e-3 if fam == "RR" else 1.0), rel=1e-12)
            assert col.phase_rad == pytest.approx(math.radians(ph), abs=1e-12)


def test_eol_one_tyre_without_id_and_amplitudes_only(tmp_path):
    truth = eol_truth(1, orders=(1, 2))
    path = write(tmp_path / "one.csv", eol_lines(truth, with_id=False, phases=False))
    (r,) = read_data(path, "bias_ply").records
    assert r.tyre_id == "" and set(r.runout_m) == {1, 2} and r.runout_m[1].phase_rad is None
    assert r.rfv_N[2] == Column(truth["T0000"][("RFV", 2)][0], None)


def test_high_point_angle_maps_to_the_phase():
    # a machine's angle of the high point theta_k is where (pp/2) sin(k phi + phase_k) is largest
    for k in (1, 2, 3, 4):
        for theta in (0.0, 17.0, 95.0, 300.0):
            ph = phase_from_high_point(theta, k)
            phi = np.radians(np.arange(0.0, 360.0, 0.01))
            top = phi[np.argmax(np.sin(k * phi + ph))]
            period = 360.0 / k
            assert (math.degrees(top) - theta) % period == pytest.approx(0.0, abs=0.02) or \
                (math.degrees(top) - theta) % period == pytest.approx(period, abs=0.02)


def test_cli_prints_what_it_did_not_use(tmp_path, capsys, monkeypatch):
    # the fit and the report are stood in for: this is about what the CLI says of the input
    import types
    from nu_exudyn.diagnose import cli, diagnosis, report
    summary = {"cause": "none", "verdict": "none", "gain": {"residual_reduction": 0.0}, "wall_s": 0.0}
    monkeypatch.setattr(diagnosis, "diagnose", lambda data, tyre: types.SimpleNamespace(summary=summary))
    monkeypatch.setattr(report, "write_outputs", lambda d, out: {"diagnosis.json": "j", "diagnosis.html": "h"})
    path = write(tmp_path / "ts.csv", time_series_lines(lead=(359.904,), extra=("temp_C", 21.5)))
    assert cli.main([str(path), "--tyre", "bias_ply", "--out", str(tmp_path / "out")]) == 0
    out = capsys.readouterr().out.splitlines()
    assert "diagnose: not used: temp_C" in out
    assert any(l.startswith("diagnose: dropped part revolutions") and "1 sample at 10 km/h" in l for l in out)


def test_hsu_with_phases_for_some_harmonics_only(tmp_path):
    lines = hsu_lines()
    j = lines[0].split(",").index("H1TFV_phase_deg")
    lines = [",".join(c for i, c in enumerate(l.split(",")) if i != j) for l in lines]
    t = read_data(write(tmp_path / "part.csv", lines))
    assert not t.has_phases
    assert t.speeds[0].harmonics[("TFV", 1)].phase_rad is None
    assert t.speeds[0].harmonics[("RFV", 1)].phase_rad == pytest.approx(math.radians(40.0))
