"""The random-steer study point (studies/manoeuvre_tests.point_random_steer) on a linear stand-in for the
car: a bicycle model (and a 2nd-order roll) driven by the input the point builds, so the analysis it
does (which samples, which segments, which lines) is checked against the model's own frequency
response in a second, for the full run and the quick one."""
import math
from dataclasses import replace

import numpy as np
import pytest
from scipy import signal

from nu_exudyn.driver import load_manoeuvre
from nu_exudyn.errors import InputError
from nu_exudyn.models.bicycle import BicycleModel
from nu_exudyn.studies import manoeuvre_tests as mt
from nu_exudyn.studies import manoeuvres as ms

BIKE = BicycleModel(1600.0, 2500.0, 1.2, 1.6, 90000.0, 110000.0, steering_ratio=18.0)
ROLL = signal.TransferFunction([math.radians(0.4) * (2 * math.pi * 1.5) ** 2],
                               [1.0, 2 * 0.3 * 2 * math.pi * 1.5, (2 * math.pi * 1.5) ** 2])


@pytest.fixture
def linear_car(monkeypatch):
    seen = {}

    def drive(car, man, t_end_s):
        t = np.round(np.arange(0.0, t_end_s + 0.5 * mt.RECORD_S, mt.RECORD_S), 9)
        sw = man.inputs.steering_wheel_rad
        r = BIKE.simulate(man.speed_mps, t, sw)
        _, roll, _ = signal.lsim(ROLL, r["ay_mps2"], t)
        seen["signal"] = sw
        return {"time": t, "delta_sw_rad": sw.sample(t), "yaw_rate_radps": r["yaw_rate_radps"],
                "ay_body_mps2": r["ay_mps2"], "roll_rad": roll, "v_body_mps": np.full(t.size, man.speed_mps)}

    monkeypatch.setattr(mt, "_car", lambda load_state: None)
    monkeypatch.setattr(mt, "_drive", drive)
    return seen


def _curve(out, quantity):
    rows = [(x, y) for q, x, y, *_ in out["rows"] if q == quantity]
    return np.array([x for x, _ in rows]), np.array([y for _, y in rows])


@pytest.mark.parametrize("quick", [False, True])
def test_the_point_reads_h1_at_the_multisine_lines_over_whole_periods(linear_car, quick):
    spec = ms._TESTS["iso7401-random-steer"]
    man = load_manoeuvre("iso7401-random-steer")
    if not quick:      # the study's full run is the file's: its input from t_start to the file's end
        assert (spec.timing.settle_s, spec.timing.duration_s) == (man.inputs.steering_wheel_rad.t_start_s,
                                                                   man.duration_s)
    out = mt.point_random_steer("unloaded", spec.quick_timing if quick else spec.timing)
    sig = linear_car["signal"]
    if quick:
        assert sig.duration_s == pytest.approx(spec.quick_timing.duration_s - spec.quick_timing.settle_s)
    f, gain = _curve(out, "yaw_rate_per_steer_gain_1_per_s")
    assert f == pytest.approx(sig.frequencies_hz()[sig.frequencies_hz() <= 4.0 + 1e-9])
    truth = BIKE.frf(man.speed_mps, f)
    # full: exact but for the model's input being linear between the 100 Hz samples (0.5 % at 4 Hz);
    # quick (a smoke test): its 0.67 s lead-in leaves some of the fade-in's transient in (3.5 % on roll)
    tol = 0.1 if quick else 0.01
    assert gain == pytest.approx(np.abs(truth["yaw_rate_per_steer"]), rel=tol)
    _, ay_gain = _curve(out, "ay_per_steer_gain_mps2_per_deg")
    assert ay_gain == pytest.approx(np.abs(truth["ay_per_steer"]) * math.pi / 180, rel=tol)
    _, roll_gain = _curve(out, "roll_per_ay_gain_deg_per_mps2")
    _, roll_true = signal.freqresp(ROLL, 2 * math.pi * f)
    assert roll_gain == pytest.approx(np.degrees(np.abs(roll_true)), rel=tol)
    metrics = {n: v for n, v, _ in out["metrics"]}
    if not quick:
        for name in ("yaw_rate_per_steer", "ay_per_steer", "roll_per_ay"):
            assert metrics[f"{name}_min_coherence_0.2_3hz"] > 0.999
    assert metrics["yaw_rate_gain_low_frequency"] == pytest.approx(gain[0])


def test_a_bad_count_of_analysed_periods_names_the_file_and_key(linear_car, monkeypatch):
    man = load_manoeuvre("iso7401-random-steer")
    for count in (2.5, 0.0, 3.0):     # 3 periods of 20 s do not fit after the fade-in of the 45 s input
        bad = replace(man, conditions=tuple((k, count if k == "analysed_periods_count" else v)
                                            for k, v in man.conditions))
        monkeypatch.setattr(mt, "load_manoeuvre", lambda name, bad=bad: bad)
        with pytest.raises(InputError) as err:
            mt.point_random_steer("unloaded", ms._TESTS["iso7401-random-steer"].timing)
        assert err.value.source == man.file and err.value.field == "conditions.analysed_periods_count"
        assert "\n" not in str(err.value)
