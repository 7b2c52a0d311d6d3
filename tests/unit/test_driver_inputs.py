"""Driver input signals and manoeuvre files: values against closed forms, strict file errors."""
import math

import numpy as np
import pytest

from nu_exudyn.driver import (BandLimitedRandom, Constant, DriverInputs, Ramp, Sine, Step, Sum, Tabulated,
                              load_manoeuvre, manoeuvre_from_dict, manoeuvre_names)
from nu_exudyn.errors import InputError


def _scalar_matches_sample(sig, t):
    assert np.allclose([sig(float(x)) for x in t], sig.sample(t), atol=1e-12)


def test_step_ramp_sine_closed_forms():
    t = np.linspace(-1.0, 5.0, 601)
    st = Step(2.0, t_start_s=1.0, ramp_time_s=0.5, offset=0.1)
    assert st(0.99) == 0.1 and st(1.25) == pytest.approx(1.1) and st(3.0) == pytest.approx(2.1)
    ideal = Step(1.0, t_start_s=1.0)
    assert ideal(0.999) == 0.0 and ideal(1.0) == 1.0
    rp = Ramp(0.5, t_start_s=1.0, duration_s=2.0)
    assert rp(0.0) == 0.0 and rp(2.0) == pytest.approx(0.5) and rp(10.0) == pytest.approx(1.0)
    sn = Sine(3.0, 0.5, t_start_s=1.0, periods=1)
    assert sn(1.5) == pytest.approx(3.0 * math.sin(math.pi / 2)) and sn(3.5) == 0.0 and sn(0.5) == 0.0
    for sig in (st, ideal, rp, sn, Ramp(1.0), Sine(1.0, 2.0), Constant(0.3)):
        _scalar_matches_sample(sig, t)


def test_sums_are_hashable_values():
    a = Step(1.0, 1.0, 0.2) + Sine(0.5, 1.0, 2.0, periods=1) + Constant(0.25)
    assert isinstance(a, Sum) and len(a.terms) == 3
    b = Step(1.0, 1.0, 0.2) + (Sine(0.5, 1.0, 2.0, periods=1) + Constant(0.25))
    assert a == b and hash(a) == hash(b)
    assert a(2.25) == pytest.approx(1.0 + 0.5 + 0.25)
    _scalar_matches_sample(a, np.linspace(0.0, 4.0, 81))
    assert len({a, b, Step(1.0, 1.0, 0.3)}) == 2
    d = DriverInputs(steering_wheel_rad=a)
    assert d(2.25) == (a(2.25), 0.0, 0.0) and hash(d) == hash(DriverInputs(steering_wheel_rad=b))


def test_band_limited_random_spectrum_scaling_and_seed():
    T, fl, fh = 40.0, 0.2, 3.0
    sig = BandLimitedRandom(fl, fh, T, seed=3, rms=0.1)
    fs = 100.0
    t = np.arange(0.0, T, 1.0 / fs)
    x = sig.sample(t)
    assert np.sqrt(np.mean(x ** 2)) == pytest.approx(0.1, rel=1e-2)
    spec = np.abs(np.fft.rfft(x)) / len(x)
    f = np.fft.rfftfreq(len(x), 1.0 / fs)
    inside = (f >= fl - 1e-9) & (f <= fh + 1e-9) & (f > 0)
    # flat inside the band, (nearly) nothing outside: only interpolation residue
    assert np.ptp(spec[inside]) / np.mean(spec[inside]) < 0.02
    assert np.sum(spec[~inside] ** 2) < 1e-4 * np.sum(spec[inside] ** 2)
    assert np.allclose(f[inside], sig.frequencies_hz())
    same = BandLimitedRandom(fl, fh, T, seed=3, rms=0.1)
    assert same == sig and hash(same) == hash(sig) and np.array_equal(same.sample(t), x)
    assert not np.allclose(BandLimitedRandom(fl, fh, T, seed=4, rms=0.1).sample(t), x)
    pk = BandLimitedRandom(fl, fh, T, seed=3, peak=0.5, t_start_s=2.0, fade_s=1.0)
    tt = np.linspace(0.0, 45.0, 90001)
    y = pk.sample(tt)
    assert np.max(np.abs(y)) == pytest.approx(0.5, rel=5e-3)
    assert pk(1.0) == 0.0 and abs(pk(2.001)) < 1e-3 and pk(43.0) == 0.0
    _scalar_matches_sample(pk, np.linspace(0.0, 45.0, 333))


@pytest.mark.parametrize("kwargs, field", [
    (dict(rms=0.1, peak=0.2), "rms"), (dict(), "rms"), (dict(rms=-1.0), "rms"),
    (dict(rms=0.1, fade_s=30.0), "fade_s"), (dict(rms=0.1, period_s=50.0), "period_s"),
    (dict(rms=0.1, period_s=0.0), "period_s"), (dict(rms=0.1, period_s=0.4), "period_s"),
    (dict(rms=0.1, fade_out_s=-1.0), "fade_out_s"), (dict(rms=0.1, fade_s=25.0, fade_out_s=20.0), "fade_s")])
def test_band_limited_random_rejects(kwargs, field):
    with pytest.raises(InputError) as err:
        BandLimitedRandom(0.1, 2.0, 40.0, seed=1, **kwargs)
    assert err.value.field == field


def test_band_limited_random_repeats_its_period():
    """``period_s`` < ``duration_s``: the multisine of that period, repeated; lines at k / period; the
    fade-in alone with ``fade_out_s = 0``; the steady window is the last whole periods."""
    P, fs = 8.0, 100.0
    sig = BandLimitedRandom(0.25, 3.0, 3.5 * P, seed=3, peak=0.5, t_start_s=1.0, fade_s=2.0, period_s=P,
                            fade_out_s=0.0)
    assert sig.period() == P and sig.frequencies_hz() == pytest.approx(np.arange(2, 25) / P)
    t = np.arange(1.0 + 2.0, 1.0 + 2.5 * P, 1.0 / fs)
    assert sig.sample(t + P) == pytest.approx(sig.sample(t), abs=1e-12)
    last = np.arange(1.0 + 1.5 * P, 1.0 + 3.5 * P, 1.0 / fs)[:int(2 * P * fs)]   # two whole periods
    spec = np.abs(np.fft.rfft(sig.sample(last))) / last.size
    f = np.fft.rfftfreq(last.size, 1.0 / fs)
    lines = np.isin(np.round(f * P, 9), np.round(sig.frequencies_hz() * P, 9))
    assert np.ptp(spec[lines]) / np.mean(spec[lines]) < 0.02
    assert np.sum(spec[~lines] ** 2) < 1e-4 * np.sum(spec[lines] ** 2)
    assert np.max(np.abs(sig.sample(np.linspace(3.0, 29.0, 26001)))) == pytest.approx(0.5, rel=5e-3)
    assert sig(1.0 + 3.5 * P) == pytest.approx(sig(1.0 + 2.5 * P)) and sig(1.0 + 3.5 * P + 0.01) == 0.0
    assert sig.steady_window_s(3) == pytest.approx((1.0 + 0.5 * P, 1.0 + 3.5 * P))
    _scalar_matches_sample(sig, np.linspace(0.0, 31.0, 457))
    with pytest.raises(InputError) as err:
        sig.steady_window_s(4)                    # would reach into the fade-in
    assert err.value.field == "periods"
    # no period given: one period over the whole duration, as before
    assert BandLimitedRandom(0.25, 3.0, 8.0, seed=3, peak=0.5) == BandLimitedRandom(
        0.25, 3.0, 8.0, seed=3, peak=0.5) and BandLimitedRandom(0.25, 3.0, 8.0, seed=3, peak=0.5).period() == 8.0


def _write(tmp_path, text, name="steer.csv"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_tabulated_reads_and_interpolates(tmp_path):
    p = _write(tmp_path, "time_s,steer_deg,other\n0,0,9\n1,10,9\n3,-10,9\n")
    sig = Tabulated.from_csv(p, column="steer_deg", scale=math.pi / 180)
    assert sig(0.5) == pytest.approx(math.radians(5.0)) and sig(2.0) == pytest.approx(0.0, abs=1e-15)
    assert sig(-1.0) == 0.0 and sig(10.0) == pytest.approx(math.radians(-10.0))
    assert Tabulated.from_csv(p) == Tabulated.from_csv(p, column="steer_deg")
    _scalar_matches_sample(sig, np.linspace(-1, 4, 51))


@pytest.mark.parametrize("text, column, where", [
    ("time_s,steer_deg\n0,0\n1,nan\n", None, "row 3, steer_deg"),
    ("time_s,steer_deg\n0,0\n1,1\n1,2\n", None, "row 4, time_s"),
    ("time_s,steer_deg\n0,0\n2,1\n1,2\n", None, "row 4, time_s"),
    ("time_s,steer_deg\n0,0\n1,abc\n", None, "row 3, steer_deg"),
    ("time_s,steer_deg\n0,0\n1\n", None, "row 3, steer_deg"),
    ("time_s,steer_deg\n0,0\n1,1\n", "brake_Nm", "brake_Nm"),
    ("t,steer_deg\n0,0\n1,1\n", None, "time_s"),
    ("time_s,steer_deg\n0,0\n", None, "steer_deg"),
    ("", None, ""),
])
def test_tabulated_bad_files_give_one_line_errors(tmp_path, text, column, where):
    p = _write(tmp_path, text)
    with pytest.raises(InputError) as err:
        Tabulated.from_csv(p, column=column)
    msg = str(err.value)
    assert "\n" not in msg and str(p) in msg and where in msg


def test_all_manoeuvre_files_load_and_hash():
    names = manoeuvre_names()
    for expected in ("iso4138-steady-circular", "iso7401-random-steer", "iso3888-lane-change",
                     "iso7401-j-turn", "braking-straight", "iso7975-brake-in-turn", "iso7975-power-off",
                     "iso12021-crosswind", "fig3-5-steering-step"):
        assert expected in names
    ms = [load_manoeuvre(n) for n in names]
    assert len({m.digest() for m in ms}) == len(ms) and len(set(ms)) == len(ms)
    assert load_manoeuvre("iso7401-j-turn").digest() == load_manoeuvre("iso7401-j-turn").digest()


def test_manoeuvre_units_are_converted():
    circ = load_manoeuvre("iso4138-steady-circular")
    steps = circ.condition("lateral_acceleration_steps_mps2")
    assert circ.speeds_mps() == pytest.approx([math.sqrt(a * 100.0) for a in steps])
    assert max(steps) == pytest.approx(8.0) and circ.path.radius_m == 100.0
    rnd = load_manoeuvre("iso7401-random-steer")
    assert rnd.speed_mps == pytest.approx(100.0 / 3.6)
    assert isinstance(rnd.inputs.steering_wheel_rad, BandLimitedRandom)
    assert rnd.inputs.steering_wheel_rad.peak == pytest.approx(math.radians(32.0))
    assert rnd.inputs.steering_wheel_rad.period() == 20.0 and rnd.inputs.steering_wheel_rad.fade_out_s == 0.0
    bit = load_manoeuvre("iso7975-brake-in-turn")
    assert bit.speeds_mps() == pytest.approx((20.0,)) and bit.condition("event_s") == 8.0
    wind = load_manoeuvre("iso12021-crosswind")
    assert wind.condition("wind_zone_length_m") == 28.3 and wind.condition("wind_speed_mps") == 18.0


def _base(**over):
    d = {"name": "x", "title": "x", "standard": "x", "source": "x", "duration_s": 1.0,
         "steering_wheel": {"unit": "deg", "kind": "step", "amplitude": 10.0}}
    d.update(over)
    return d


def test_manoeuvre_dict_conversions(tmp_path):
    (tmp_path / "m.csv").write_text("time_s,steer_deg\n0,0\n1,90\n")
    m = manoeuvre_from_dict(_base(
        conditions={"speed_kmh": 36.0, "yaw_deg_per_s": 180.0, "angle_deg": 90.0},
        steering_wheel={"unit": "deg", "kind": "sum", "terms": [
            {"kind": "step", "amplitude": 90.0, "t_start_s": 1.0},
            {"kind": "sine", "amplitude": 180.0, "frequency_hz": 1.0, "phase_deg": 90.0, "periods": 1},
            {"kind": "table", "file": "m.csv"}]}), source=tmp_path / "m.toml")
    assert m.speed_mps == pytest.approx(10.0)
    assert m.condition("yaw_rad_per_s") == pytest.approx(math.pi)
    assert m.condition("angle_rad") == pytest.approx(math.pi / 2)
    sw = m.inputs.steering_wheel_rad
    assert sw(0.5) == pytest.approx(math.pi * math.sin(math.pi + math.pi / 2) + math.pi / 4)


@pytest.mark.parametrize("over, where", [
    (dict(colour="red"), "colour"),
    (dict(conditions={"speed": 1.0}), "conditions.speed"),
    (dict(conditions={"speed_kmh": float("nan")}), "conditions.speed_kmh"),
    (dict(steering_wheel={"unit": "grad", "kind": "step", "amplitude": 1.0}), "steering_wheel.unit"),
    (dict(steering_wheel={"unit": "deg", "kind": "step"}), "steering_wheel.amplitude"),
    (dict(steering_wheel={"unit": "deg", "kind": "step", "amplitude": 1.0, "ramp_s": 1.0}),
     "steering_wheel.ramp_s"),
    (dict(steering_wheel={"unit": "deg", "kind": "step", "amplitude": 1.0, "ramp_time_s": -1.0}),
     "steering_wheel.ramp_time_s"),
    (dict(steering_wheel={"unit": "deg", "kind": "chirp"}), "steering_wheel.kind"),
    (dict(steering_mode="path"), "path"),
    (dict(duration_s=-1.0), "duration_s"),
    (dict(cruise_control="yes"), "cruise_control"),
    (dict(steering_wheel={"unit": "deg", "kind": "random", "f_low_hz": 0.1, "f_high_hz": 2.0, "duration_s": 40.0,
                          "seed": 1, "peak": 1.0, "period_s": 60.0}), "steering_wheel.period_s"),
    (dict(steering_wheel={"unit": "deg", "kind": "random", "f_low_hz": 0.1, "f_high_hz": 2.0, "duration_s": 40.0,
                          "seed": 1, "peak": 1.0, "period_s": "20"}), "steering_wheel.period_s"),
    (dict(steering_wheel={"unit": "deg", "kind": "random", "f_low_hz": 0.1, "f_high_hz": 2.0, "duration_s": 40.0,
                          "seed": 1, "peak": 1.0, "fade_out_s": -2.0}), "steering_wheel.fade_out_s"),
])
def test_manoeuvre_dict_errors_name_the_key(over, where):
    with pytest.raises(InputError) as err:
        manoeuvre_from_dict(_base(**over), source="m.toml")
    assert err.value.source == "m.toml" and err.value.field == where and "\n" not in str(err.value)


def test_unknown_manoeuvre_name():
    with pytest.raises(InputError, match="unknown manoeuvre"):
        load_manoeuvre("no-such-test")
