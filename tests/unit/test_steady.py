"""The one periodic steady state (rigs/steady.py) on a fake rig: pure numpy signals, no Exudyn run.

The fake rig's outputs are a known periodic part in the wheel angle plus a transient c e^{-t/tau}, so the
error the mechanism must reach, the run length it needs and the phasors are computed here independently.
"""
import math
from types import SimpleNamespace

import numpy as np
import pytest

from nu_exudyn.errors import InputError
from nu_exudyn.results import Result
from nu_exudyn.rigs.steady import Periodicity, steady_point, with_rule

OMEGA = 2 * math.pi * 5.0        # 5 rev/s
T = 2 * math.pi / OMEGA
A, P1 = 100.0, 0.7               # order-1 amplitude [N] and phase [rad] on the absolute angle
A2, P2 = 20.0, -1.1              # order 2
PHI0 = 1.234                     # the angle at t = 0: not a multiple of 2 pi


def _law(orders=()):
    series = [SimpleNamespace(order=k, amplitude=1e-3) for k in orders]
    return SimpleNamespace(nonuniformity=SimpleNamespace(terms=lambda channel: series if channel == "rc" else []))


class FakeRig:
    """phi = PHI0 + OMEGA t; Fx = periodic + c e^{-t/tau}; Fz = 1000 + 0.5 Fx. The state is the absolute
    time reached, so a run continues exactly where the last one ended (or restarts if ``restart``)."""

    state_channels = ("phi", "time_abs")
    output_units = {"Fx": "N", "Fz": "N"}

    def __init__(self, c=50.0, tau=0.4, settle=0.5, restart=False, drift=0.0, orders=()):
        self.c, self.tau, self.settle, self.restart, self.drift = c, tau, settle, restart, drift
        self.law = _law(orders)
        self.runs = []

    def start(self):
        return 0.0, self.settle, OMEGA

    def run(self, t_end, x0, period_s):
        self.runs.append((t_end, x0, period_s))
        t = np.linspace(0.0, t_end, int(t_end / 2e-4) + 1)
        t_abs = t + (0.0 if x0 is None else x0)
        return Result(channels={"time": t, "phi": PHI0 + OMEGA * t_abs, "time_abs": t_abs},
                      units={"time": "s", "phi": "rad", "time_abs": "s"},
                      meta={"steps": len(t) - 1, "final_state": None if self.restart else float(t_abs[-1])})

    def fx(self, phi, t_abs):
        return (A * np.sin(phi + P1) + A2 * np.sin(2 * phi + P2) + self.c * np.exp(-t_abs / self.tau)
                + self.drift * t_abs)

    def output_channels(self, st):
        fx = self.fx(st["phi"], st["time_abs"])
        return {"Fx": fx, "Fz": 1000.0 + 0.5 * fx}

    def contact_fz(self, st):
        return self.output_channels(st)["Fz"]


def expected_error(rig, t_end_abs):
    """max |rev_last - rev_before| / ptp(rev_last) of the transient alone at the end time t_end_abs:
    largest at the start of the two revolutions, c e^{-(t_end - 2T)/tau} (1 - e^{-T/tau}) over 2A-ish."""
    grid = np.linspace(0.0, 2 * math.pi, 20001)
    last = A * np.sin(grid + P1) + A2 * np.sin(2 * grid + P2)
    diff = rig.c * math.exp(-(t_end_abs - 2 * T) / rig.tau) * (1 - math.exp(-T / rig.tau))
    return diff / np.ptp(last)


def test_extends_until_the_tolerance_is_met_and_reports_the_error_reached():
    rig = FakeRig()
    st = steady_point(rig, Periodicity(tolerance=1e-3))
    assert st.converged and st.periodicity_error <= 1e-3
    assert st.extensions >= 1
    # the run continued from its end each time, doubling: total = t0 (1 + 2 + 4 ...)
    t0 = rig.settle + 2.05 * T
    assert [r[0] for r in rig.runs] == pytest.approx([t0 * 2 ** k for k in range(st.extensions + 1)])
    assert st.simulated_s == pytest.approx(t0 * (2 ** (st.extensions + 1) - 1))
    assert st.periodicity_error == pytest.approx(expected_error(rig, st.simulated_s), rel=0.05)
    # and the run before the last was really not periodic enough
    assert expected_error(rig, t0 * (2 ** st.extensions - 1)) > 1e-3
    assert st.scalars()["converged"] and st.scalars()["Fx_h1_N"] == pytest.approx(A, rel=1e-3)


def test_a_point_that_misses_its_tolerance_is_reported_not_converged():
    rig = FakeRig(c=500.0, tau=5.0)
    st = steady_point(rig, Periodicity(tolerance=1e-3, max_extensions=1))
    assert not st.converged and not st.scalars()["converged"]
    assert st.periodicity_error == pytest.approx(expected_error(rig, st.simulated_s), rel=0.05)
    assert st.periodicity_error > 1e-3 and len(rig.runs) == 2


def test_a_rig_that_cannot_continue_is_rerun_longer_from_its_start():
    rig = FakeRig(restart=True)
    st = steady_point(rig, Periodicity(tolerance=1e-3))
    assert st.converged and st.extensions >= 1
    assert all(x0 == 0.0 for _, x0, _ in rig.runs)              # always from the rig's own start
    t_last = rig.runs[-1][0]
    assert st.periodicity_error == pytest.approx(expected_error(rig, t_last), rel=0.05)


def test_aligned_blocks_give_phasors_on_the_absolute_angle():
    rig = FakeRig(c=0.0)
    st = steady_point(rig, Periodicity(aligned=True))
    np.testing.assert_allclose(st.phasors("Fx", (1, 2)), [A * np.exp(1j * P1), A2 * np.exp(1j * P2)], rtol=1e-4)
    # without the alignment the phase is counted from wherever the record ends: the test can fail
    loose = steady_point(FakeRig(c=0.0), Periodicity())
    assert abs(loose.phasors("Fx", (1,))[0] - A * np.exp(1j * P1)) > 1.0


def test_the_step_resolves_the_highest_significant_order():
    rig = FakeRig(c=0.0, orders=(1, 4))
    steady_point(rig)
    assert rig.runs[0][2] == pytest.approx(T / 4)


def test_averaged_blocks_with_trend_removal_over_a_minimum_window():
    rule = Periodicity(tolerance=0.05, min_window_s=2.0, detrend=True, max_extensions=0)
    drifting, still = FakeRig(c=0.0, drift=30.0), FakeRig(c=0.0)
    st, ref = steady_point(drifting, rule), steady_point(still, rule)
    n = math.ceil(2.0 / T)
    assert drifting.runs[0][0] == pytest.approx(drifting.settle + (n + 0.05) * T)
    # the quadratic fit is linear in the signal: a linear drift leaves exactly what the drift-free signal gives
    np.testing.assert_allclose(st.blocks["Fx"], ref.blocks["Fx"], atol=1e-9 * A)
    assert st.periodicity_error == pytest.approx(ref.periodicity_error, abs=1e-9)
    # the blocks are averages of n // 2 revolutions: without trend removal the rule sees the drift
    # between their centres, (n // 2) T apart
    plain = steady_point(FakeRig(c=0.0, drift=30.0), with_rule(drifting, min_window_s=2.0, max_extensions=0))
    grid = np.linspace(0.0, 2 * math.pi, 20001)
    ptp = np.ptp(A * np.sin(grid + P1) + A2 * np.sin(2 * grid + P2) + 30.0 * grid / OMEGA)   # ramp in a row
    assert plain.periodicity_error == pytest.approx(30.0 * (n // 2) * T / ptp, rel=0.01)
    # the mean keeps the drift (it is the level of the last block, not the wheel-periodic part)
    t_mid = drifting.runs[0][0] - n // 2 * T / 2
    assert st.means["Fx"] == pytest.approx(30.0 * t_mid, rel=1e-3)
    # known and left for issue 15 item 2: the fit also takes up part of the periodic signal, so the trend
    # removal itself leaves a block-to-block change of a few % over ~10 revolutions
    assert 1e-3 < ref.periodicity_error < 0.05


def test_periodic_in_time_for_an_excitation_period():
    rig = FakeRig(c=0.0)
    rig.fx = lambda phi, t_abs: 7.0 * np.sin(2 * math.pi * 13.0 * t_abs + 0.4)
    st = steady_point(rig, Periodicity(excitation_period_s=1 / 13.0, n_rev=8))
    assert rig.runs[0][0] * 13.0 == pytest.approx(round(rig.runs[0][0] * 13.0))     # whole periods
    assert st.phasors("Fx", (1,))[0] == pytest.approx(7.0 * np.exp(0.4j), rel=1e-3)


@pytest.mark.parametrize("bad", [dict(tolerance=0.0), dict(n_rev=1), dict(force_floor_N=-1.0),
                                 dict(max_extensions=-1), dict(checked=())])
def test_bad_settings_are_one_line_input_errors(bad):
    with pytest.raises(InputError, match="Periodicity"):
        Periodicity(**bad)
