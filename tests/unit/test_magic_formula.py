"""PAC2002 Magic Formula: symmetry, limits, hand-computed values, combined slip and relaxation.

Every reference value is computed here from the file's coefficients with the PAC2002 formulae written
out in the test, not taken from the implementation.
"""
import math
from pathlib import Path
import re

import numpy as np
import pytest

from nu_exudyn.errors import InputError
from nu_exudyn.models.magic_formula import MagicFormulaTyre, SIGMA_FLOOR_M
from nu_exudyn.params.tir import load_tir
from test_tir import TIR_PATH, TIR_TEXT, assert_edit_fails, set_entries, write_tir

# coefficients that shift the curves off the origin or make them depend on the sign of the slip
SHIFTS = ("PHX1", "PHX2", "PVX1", "PVX2", "PEX4", "PHY1", "PHY2", "PHY3", "PVY1", "PVY2", "PVY3", "PVY4",
          "PEY3", "PEY4", "QHZ1", "QHZ2", "QHZ3", "QHZ4", "QDZ6", "QDZ7", "QDZ8", "QDZ9", "QEZ4", "QEZ5")


@pytest.fixture(scope="module")
def tyre():
    return MagicFormulaTyre.from_file(TIR_PATH)


@pytest.fixture(scope="module")
def p():
    """The file's numbers, to write the formulae out with."""
    return dict(load_tir(TIR_PATH).numbers)


def tyre_from_text(tmp_path, text, name="t.tir"):
    return MagicFormulaTyre(load_tir(write_tir(tmp_path, text, name)))


@pytest.fixture
def centred(tmp_path):
    """The shipped tyre with every shift and sign-dependent coefficient set to zero."""
    return tyre_from_text(tmp_path, set_entries(TIR_TEXT, **{k: "0" for k in SHIFTS}), "centred.tir")


def fz0p(p):
    return p["FNOMIN"] * p["LFZO"]


def dfz(p, Fz):
    return (Fz - fz0p(p)) / fz0p(p)


def test_default_file_and_iso_signs(tyre):
    assert MagicFormulaTyre.from_file().coefficients == tyre.coefficients
    Fx, Fy, Mz = tyre.forces(0.05, 0.0, 0.0, 4000.0, 20.0)
    assert Fx > 1000.0                                  # driving slip -> forward force
    Fx, Fy, Mz = tyre.forces(0.0, 0.05, 0.0, 4000.0, 20.0)
    assert Fy < -1000.0 and Mz > 0.0                    # ISO slip angle: side force to the right, aligning
    assert tyre.forces(0.0, -0.05, 0.0, 4000.0, 20.0)[1] > 1000.0
    assert tyre.cornering_stiffness(4000.0) < 0.0 < tyre.slip_stiffness(4000.0)


def test_curves_are_odd_when_shifts_are_zeroed(centred):
    s = np.linspace(0.0, 1.2, 241)
    Fz = 4500.0
    for f in (centred.fx_pure, centred.fy_pure, centred.mz_pure):
        np.testing.assert_allclose(f(-s, Fz), -f(s, Fz), rtol=1e-12, atol=1e-9)
    out_p = centred.evaluate(0.03, s, 0.0, Fz)
    out_n = centred.evaluate(0.03, -s, 0.0, Fz)
    np.testing.assert_allclose(out_n["Fy_N"], -out_p["Fy_N"], rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(out_n["Fx_N"], out_p["Fx_N"], rtol=1e-12, atol=1e-9)


def test_real_file_is_odd_about_its_own_shifts(tmp_path, p):
    """With the sign-dependent curvature terms off, Fy0 - SVy is odd about alpha = -SHy (shifts kept)."""
    tyre = tyre_from_text(tmp_path, set_entries(TIR_TEXT, PEY3="0", PEY4="0"))
    Fz, gamma = 5200.0, 0.02
    d = dfz(p, Fz)
    gy = gamma * p["LGAY"]
    SHy = (p["PHY1"] + p["PHY2"] * d) * p["LHY"] + p["PHY3"] * gy
    SVy = Fz * ((p["PVY1"] + p["PVY2"] * d) * p["LVY"] + (p["PVY3"] + p["PVY4"] * d) * gy) * p["LMUY"]
    x = np.linspace(0.0, 0.6, 61)
    up = tyre.fy_pure(-SHy + x, Fz, gamma) - SVy
    down = tyre.fy_pure(-SHy - x, Fz, gamma) - SVy
    np.testing.assert_allclose(down, -up, rtol=1e-10, atol=1e-7)


def test_zero_slip_gives_zero_forces_when_shifts_are_zeroed(centred):
    for Fz in (1000.0, 4850.0, 9000.0):
        assert centred.forces(0.0, 0.0, 0.0, Fz, 20.0) == pytest.approx((0.0, 0.0, 0.0), abs=1e-9)


def test_peak_forces_equal_mu_times_load(centred, p):
    a = np.linspace(0.0, 1.5, 150001)
    for Fz in (2000.0, 4850.0, 8000.0):
        d = dfz(p, Fz)
        muy = (p["PDY1"] + p["PDY2"] * d) * p["LMUY"]
        mux = (p["PDX1"] + p["PDX2"] * d) * p["LMUX"]
        assert np.max(np.abs(centred.fy_pure(a, Fz))) == pytest.approx(muy * Fz, rel=1e-6)
        assert np.max(np.abs(centred.fx_pure(a, Fz))) == pytest.approx(mux * Fz, rel=1e-6)


def test_saturation_beyond_the_peak(centred, p):
    Fz = 4850.0
    d = dfz(p, Fz)
    D = (p["PDY1"] + p["PDY2"] * d) * p["LMUY"] * Fz
    a = np.linspace(0.0, p["ALPMAX"], 20001)
    F = np.abs(centred.fy_pure(a, Fz))
    i = int(np.argmax(F))
    assert 0 < i < len(a) - 1
    assert np.all(np.diff(F[i:]) <= 1e-9)              # falls off monotonically past the peak ...
    # ... towards the asymptote D sin(C pi/2) of the Magic Formula (B alpha -> infinity), never below it
    assert F[-1] >= D * math.sin(p["PCY1"] * math.pi / 2) - 1e-9
    assert F[-1] < D
    # beyond the file's valid range the slip is held at the limit
    assert centred.fy_pure(3.0, Fz) == centred.fy_pure(p["ALPMAX"], Fz)


def test_cornering_stiffness_matches_hand_formula(tmp_path, p):
    """dFy/dalpha at alpha_y = 0 equals PKY1 Fz0' sin(2 atan(Fz/(PKY2 Fz0'))) (1 - PKY3|gamma|) LKY,
    for the file's scale factors and for a copy with other LFZO/LKY."""
    for lfzo, lky in ((p["LFZO"], p["LKY"]), (0.93, 1.3)):
        text = set_entries(TIR_TEXT, LFZO=str(lfzo), LKY=str(lky))
        tyre = tyre_from_text(tmp_path, text, f"k{lfzo}.tir")
        F0 = p["FNOMIN"] * lfzo
        for Fz, gamma in ((3000.0, 0.0), (4850.0, 0.0), (7000.0, 0.03)):
            d = (Fz - F0) / F0
            hand = p["PKY1"] * F0 * math.sin(2 * math.atan(Fz / (p["PKY2"] * F0))) \
                * (1 - p["PKY3"] * abs(gamma * p["LGAY"])) * lky
            SHy = (p["PHY1"] + p["PHY2"] * d) * p["LHY"] + p["PHY3"] * gamma * p["LGAY"]
            h = 1e-6
            slope = (tyre.fy_pure(-SHy + h, Fz, gamma) - tyre.fy_pure(-SHy - h, Fz, gamma)) / (2 * h)
            assert slope == pytest.approx(hand, rel=1e-6)
            assert tyre.cornering_stiffness(Fz, gamma) == pytest.approx(hand, rel=1e-12)


# non-unit scale factors, so that the hand computations check where each one enters
SCALED = {"LFZO": "0.9", "LCX": "1.05", "LMUX": "0.9", "LEX": "0.8", "LKX": "1.1", "LHX": "1.3", "LVX": "0.7",
          "LGAX": "1.2", "LCY": "0.95", "LMUY": "0.85", "LEY": "1.2", "LKY": "1.15", "LHY": "0.8",
          "LVY": "1.25", "LGAY": "0.9", "LTR": "1.1", "LRES": "0.75", "LGAZ": "1.3"}


@pytest.fixture(params=["file", "scaled"])
def tyre_and_p(request, tmp_path, tyre, p):
    if request.param == "file":
        return tyre, p
    path = write_tir(tmp_path, set_entries(TIR_TEXT, **SCALED), "scaled.tir")
    return MagicFormulaTyre.from_file(path), dict(load_tir(path).numbers)


def test_fx_hand_computed(tyre_and_p):
    tyre, p = tyre_and_p
    kappa, Fz = 0.08, 5600.0
    d = dfz(p, Fz)
    SHx = (p["PHX1"] + p["PHX2"] * d) * p["LHX"]
    kx = kappa + SHx
    C = p["PCX1"] * p["LCX"]
    D = (p["PDX1"] + p["PDX2"] * d) * p["LMUX"] * Fz
    E = (p["PEX1"] + p["PEX2"] * d + p["PEX3"] * d ** 2) * (1 - p["PEX4"]) * p["LEX"]   # sgn(kx) = +1
    K = Fz * (p["PKX1"] + p["PKX2"] * d) * math.exp(p["PKX3"] * d) * p["LKX"]
    B = K / (C * D)
    SVx = Fz * (p["PVX1"] + p["PVX2"] * d) * p["LVX"] * p["LMUX"]
    hand = D * math.sin(C * math.atan(B * kx - E * (B * kx - math.atan(B * kx)))) + SVx
    assert E < 1.0 and kx > 0
    assert tyre.fx_pure(kappa, Fz) == pytest.approx(hand, rel=1e-12)
    assert tyre.forces(kappa, 0.0, 0.0, Fz, 20.0)[0] == pytest.approx(hand, rel=1e-12)  # G_xa(alpha=0) = 1
    assert tyre.slip_stiffness(Fz) == pytest.approx(K, rel=1e-12)


def test_fy_and_mz_hand_computed_with_camber(tyre_and_p):
    tyre, p = tyre_and_p
    alpha, Fz, gamma = 0.04, 3900.0, -0.02
    R0, F0 = p["UNLOADED_RADIUS"], fz0p(p)
    d = dfz(p, Fz)
    gy = gamma * p["LGAY"]
    SHy = (p["PHY1"] + p["PHY2"] * d) * p["LHY"] + p["PHY3"] * gy
    ay = alpha + SHy
    Cy = p["PCY1"] * p["LCY"]
    Dy = (p["PDY1"] + p["PDY2"] * d) * (1 - p["PDY3"] * gy ** 2) * p["LMUY"] * Fz
    Ey = (p["PEY1"] + p["PEY2"] * d) * (1 - (p["PEY3"] + p["PEY4"] * gy)) * p["LEY"]     # sgn(ay) = +1
    Ky = p["PKY1"] * F0 * math.sin(2 * math.atan(Fz / (p["PKY2"] * F0))) \
        * (1 - p["PKY3"] * abs(gy)) * p["LKY"]
    By = Ky / (Cy * Dy)
    SVy = Fz * ((p["PVY1"] + p["PVY2"] * d) * p["LVY"] + (p["PVY3"] + p["PVY4"] * d) * gy) * p["LMUY"]
    Fy0 = Dy * math.sin(Cy * math.atan(By * ay - Ey * (By * ay - math.atan(By * ay)))) + SVy
    assert ay > 0 and Ey < 1
    assert tyre.fy_pure(alpha, Fz, gamma) == pytest.approx(Fy0, rel=1e-12)

    gz = gamma * p["LGAZ"]
    at = alpha + p["QHZ1"] + p["QHZ2"] * d + (p["QHZ3"] + p["QHZ4"] * d) * gz
    Bt = (p["QBZ1"] + p["QBZ2"] * d + p["QBZ3"] * d ** 2) * (1 + p["QBZ4"] * gz + p["QBZ5"] * abs(gz)) \
        * p["LKY"] / p["LMUY"]
    Ct = p["QCZ1"]
    Dt = Fz * (p["QDZ1"] + p["QDZ2"] * d) * (1 + p["QDZ3"] * gz + p["QDZ4"] * gz ** 2) * R0 / F0 * p["LTR"]
    Et = (p["QEZ1"] + p["QEZ2"] * d + p["QEZ3"] * d ** 2) \
        * (1 + (p["QEZ4"] + p["QEZ5"] * gz) * 2 / math.pi * math.atan(Bt * Ct * at))
    t = Dt * math.cos(Ct * math.atan(Bt * at - Et * (Bt * at - math.atan(Bt * at)))) * math.cos(alpha)
    ar = alpha + SHy + SVy / Ky
    Br = p["QBZ9"] * p["LKY"] / p["LMUY"]                                                  # QBZ10 absent
    Dr = Fz * ((p["QDZ6"] + p["QDZ7"] * d) * p["LRES"] + (p["QDZ8"] + p["QDZ9"] * d) * gz) * R0 * p["LMUY"]
    Mzr = Dr * math.cos(math.atan(Br * ar)) * math.cos(alpha)
    assert Et < 1
    assert tyre.mz_pure(alpha, Fz, gamma) == pytest.approx(-t * Fy0 + Mzr, rel=1e-12)


def test_aligning_stiffness_is_trail_times_cornering_stiffness(centred, p):
    Fz = 4200.0
    d = dfz(p, Fz)
    Dt = Fz * (p["QDZ1"] + p["QDZ2"] * d) * p["UNLOADED_RADIUS"] / fz0p(p) * p["LTR"]
    h = 1e-6
    slope = (centred.mz_pure(h, Fz) - centred.mz_pure(-h, Fz)) / (2 * h)
    assert slope == pytest.approx(-Dt * centred.cornering_stiffness(Fz), rel=1e-6)


def test_combined_slip_reduces_forces(tyre):
    kappas = np.array([0.0, 0.02, 0.05, 0.1, 0.2, 0.5])
    Fy = tyre.evaluate(kappas, 0.06, 0.0, 4850.0)["Fy_N"]
    assert np.all(np.diff(np.abs(Fy)) < 0.0)
    alphas = np.array([0.0, 0.02, 0.05, 0.1, 0.2, 0.5])
    Fx = tyre.evaluate(0.08, alphas, 0.0, 4850.0)["Fx_N"]
    assert np.all(np.diff(np.abs(Fx)) < 0.0)


def test_combined_weighting_functions_hand_computed(tmp_path, tyre):
    """With the file's own R.. coefficients the weights are the PAC2002 cosines written out here."""
    R = dict(RBX1="9.0", RBX2="7.5", RCX1="1.05", REX1="0", REX2="0", RHX1="0",
             RBY1="8.0", RBY2="5.0", RBY3="0.01", RCY1="1.1", REY1="0", REY2="0", RHY1="0", RHY2="0")
    t = tyre_from_text(tmp_path, set_entries(TIR_TEXT, **R), "r.tir")
    kappa, alpha, Fz = 0.06, 0.05, 4850.0
    Gxa = math.cos(1.05 * math.atan(9.0 * math.cos(math.atan(7.5 * kappa)) * alpha))
    Gyk = math.cos(1.1 * math.atan(8.0 * math.cos(math.atan(5.0 * (alpha - 0.01))) * kappa))
    Fx, Fy, _ = t.forces(kappa, alpha, 0.0, Fz, 20.0)
    assert Fx == pytest.approx(Gxa * tyre.fx_pure(kappa, Fz), rel=1e-12)
    assert Fy == pytest.approx(Gyk * tyre.fy_pure(alpha, Fz), rel=1e-12)
    # Fx alone (the slope of the car's tyre step): the same weighted pure force, on either side
    assert t.longitudinal_force(kappa, alpha, 0.0, Fz) == pytest.approx(Gxa * tyre.fx_pure(kappa, Fz), rel=1e-12)
    right = MagicFormulaTyre(t.tir, side="right")
    assert right.longitudinal_force(kappa, -alpha, 0.0, Fz) == pytest.approx(Gxa * tyre.fx_pure(kappa, Fz), rel=1e-12)


def test_scale_factor_lmuy_scales_the_peak_not_the_stiffness(tmp_path, centred, p):
    half = tyre_from_text(tmp_path, set_entries(TIR_TEXT, LMUY="0.5", **{k: "0" for k in SHIFTS}), "h.tir")
    a = np.linspace(0.0, 1.0, 100001)
    Fz = 4850.0
    assert np.max(np.abs(half.fy_pure(a, Fz))) == pytest.approx(0.5 * np.max(np.abs(centred.fy_pure(a, Fz))),
                                                                 rel=1e-6)
    h = 1e-7
    assert (half.fy_pure(h, Fz) - half.fy_pure(-h, Fz)) / (2 * h) == pytest.approx(
        centred.cornering_stiffness(Fz), rel=1e-6)


def test_units_do_not_change_the_forces(tmp_path, tyre):
    text = set_entries(TIR_TEXT, LENGTH="'mm'", FORCE="'kN'", UNLOADED_RADIUS="344", FNOMIN="4.85",
                       FZMIN="0.225", FZMAX="10.125")
    other = tyre_from_text(tmp_path, text, "mm.tir")
    for args in ((0.03, 0.02, 0.01, 5000.0), (-0.1, -0.2, 0.0, 2500.0)):
        np.testing.assert_allclose(other.forces(*args), tyre.forces(*args), rtol=1e-12)


def test_scalar_and_array_paths_agree(tyre):
    rng = np.random.default_rng(3)
    k, a, g = rng.uniform(-0.3, 0.3, 50), rng.uniform(-0.3, 0.3, 50), rng.uniform(-0.05, 0.05, 50)
    Fz, Vx = rng.uniform(500.0, 9000.0, 50), rng.uniform(1.0, 40.0, 50)
    out = tyre.evaluate(k, a, g, Fz, Vx)
    for i in range(50):
        ref = tyre.forces_and_moments(k[i], a[i], g[i], Fz[i], Vx[i])
        got = [out[n][i] for n in ("Fx_N", "Fy_N", "Mz_Nm", "Mx_Nm", "My_Nm")]
        np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-9)


def test_unloaded_tyre_gives_no_force(tyre):
    assert tyre.forces(0.1, 0.1, 0.0, 0.0, 20.0) == (0.0, 0.0, 0.0)
    assert tyre.forces(0.1, 0.1, 0.0, -50.0, 20.0) == (0.0, 0.0, 0.0)
    assert tyre.longitudinal_force(0.1, 0.1, 0.0, 0.0) == 0.0
    out = tyre.evaluate([0.1, 0.1], 0.1, 0.0, [-50.0, 0.0])
    assert all(np.all(v == 0.0) for v in out.values())


def test_rolling_resistance_and_overturning_from_coefficients(tmp_path, p):
    text = set_entries(TIR_TEXT, QSY1="0.012", QSY3="0.001", QSX3="0.02", _section="ALIGNING_COEFFICIENTS")
    t = tyre_from_text(tmp_path, text, "rr.tir")
    Fz, Vx = 4000.0, 33.2
    Fx, Fy, Mz, Mx, My = t.forces_and_moments(0.0, 0.03, 0.0, Fz, Vx)
    R0 = p["UNLOADED_RADIUS"]
    assert My == pytest.approx(-R0 * Fz * (0.012 + 0.001 * Vx / p["LONGVL"]), rel=1e-12)   # QSY2 = 0
    assert Mx == pytest.approx(R0 * Fz * 0.02 * Fy / fz0p(p), rel=1e-12)


def test_relaxation_lengths_hand_computed(tyre, p, tmp_path):
    R0, F0 = p["UNLOADED_RADIUS"], fz0p(p)
    Fz, gamma = 5100.0, 0.02
    d = dfz(p, Fz)
    sk = Fz * (p["PTX1"] + p["PTX2"] * d) * math.exp(-p["PTX3"] * d) * R0 / p["FNOMIN"] * p["LSGKP"]
    sa = p["PTY1"] * math.sin(2 * math.atan(Fz / (p["PTY2"] * F0))) * (1 - p["PKY3"] * abs(gamma)) \
        * R0 * p["LFZO"] * p["LSGAL"]
    assert tyre.relaxation_lengths(Fz, gamma) == pytest.approx((sk, sa), rel=1e-12)
    # a file without PTX/PTY: the documented defaults, one unloaded radius at nominal load
    text = "\n".join(line for line in TIR_TEXT.splitlines() if not line.startswith(("PTX", "PTY")))
    bare = tyre_from_text(tmp_path, text + "\n", "bare.tir")
    assert bare.relaxation_lengths(F0) == pytest.approx((R0 * p["LFZO"], R0 * p["LFZO"]), rel=1e-12)
    assert tyre.relaxation_lengths(0.0) == (SIGMA_FLOOR_M, SIGMA_FLOOR_M)


def test_lag_reaches_63_percent_of_a_step_in_one_relaxation_length(tyre):
    Fz, Vx, dt = 4850.0, 25.0, 2e-5
    sk, sa = tyre.relaxation_lengths(Fz)
    step_k, step_a = 0.05, 0.03
    k_lag = a_lag = 0.0
    s = 0.0
    s_k = s_a = None
    while s_k is None or s_a is None:
        # Heun's method on the lag; the distance at which 1 - 1/e of the step is reached is recorded
        dk1, da1 = tyre.slip_rates(step_k, step_a, k_lag, a_lag, Vx, Fz)
        dk2, da2 = tyre.slip_rates(step_k, step_a, k_lag + dt * dk1, a_lag + dt * da1, Vx, Fz)
        k_lag += 0.5 * dt * (dk1 + dk2)
        a_lag += 0.5 * dt * (da1 + da2)
        s += Vx * dt
        if s_k is None and k_lag >= (1 - math.exp(-1)) * step_k:
            s_k = s
        if s_a is None and a_lag >= (1 - math.exp(-1)) * step_a:
            s_a = s
    assert s_k == pytest.approx(sk, abs=2 * Vx * dt)
    assert s_a == pytest.approx(sa, abs=2 * Vx * dt)
    # reversing the direction of travel does not reverse the lag
    assert tyre.slip_rates(step_k, 0.0, 0.0, 0.0, -Vx, Fz)[0] > 0.0


@pytest.mark.parametrize("edit, key", [
    (lambda s: re.sub(r"^PKY1 .*\n", "", s, flags=re.MULTILINE), "PKY1"),
    (lambda s: s.replace("QDZ1                     = 0.093509", "QDZ1 = 'big'"), "QDZ1"),
    (lambda s: s.replace("'PAC2002'", "'MF_61'"), "PROPERTY_FILE_FORMAT"),
    (lambda s: s.replace("PROPERTY_FILE_FORMAT     ='PAC2002'\n", ""), "PROPERTY_FILE_FORMAT"),
    (lambda s: s.replace("FNOMIN                   = 4850", "FNOMIN = 0"), "FNOMIN"),
    (lambda s: s.replace("LMUY                     = 1", "LMUY = -1"), "LMUY"),
    (lambda s: s.replace("KPUMAX                   = 1.5", "KPUMAX = -2"), "KPUMIN"),
])
def test_files_the_model_cannot_use_give_one_line_errors(tmp_path, edit, key):
    assert_edit_fails(tmp_path, edit, key, MagicFormulaTyre.from_file)


def test_tyre_on_the_other_side_is_the_mirror_image(tyre):
    right = MagicFormulaTyre.from_file(TIR_PATH, side="right")
    assert tyre.side == "LEFT" and right.side == "RIGHT"
    assert MagicFormulaTyre.from_file(TIR_PATH, side="left").forces(0.02, 0.03, 0.01, 4000.0) == \
        tyre.forces(0.02, 0.03, 0.01, 4000.0)
    for k, a, g in ((0.02, 0.03, 0.01), (-0.1, -0.05, 0.02), (0.0, 0.0, 0.0)):
        Fx, Fy, Mz, Mx, My = tyre.forces_and_moments(k, -a, -g, 4000.0, 20.0)
        assert right.forces_and_moments(k, a, g, 4000.0, 20.0) == pytest.approx((Fx, -Fy, -Mz, -Mx, My),
                                                                                 rel=1e-14, abs=1e-12)
        assert right.fy_pure(a, 4000.0, g) == pytest.approx(-tyre.fy_pure(-a, 4000.0, -g), rel=1e-14)
        assert right.mz_pure(a, 4000.0, g) == pytest.approx(-tyre.mz_pure(-a, 4000.0, -g), rel=1e-14)
        assert right.fx_pure(k, 4000.0, g) == pytest.approx(tyre.fx_pure(k, 4000.0, -g), rel=1e-14)
    out = right.evaluate([0.02, -0.1], [0.03, -0.05], [0.01, 0.02], 4000.0)
    assert out["Fy_N"][1] == pytest.approx(right.forces(-0.1, -0.05, 0.02, 4000.0)[1], rel=1e-12)
    with pytest.raises(InputError, match="side"):
        MagicFormulaTyre.from_file(TIR_PATH, side="middle")


def test_velocity_form_of_the_lag_matches_the_slip_form(tyre):
    Vx, Fz = 15.0, 4000.0
    Vsx, Vsy = -0.6, 0.3                       # kappa = 0.04, tan(alpha) = 0.02
    kappa, alpha = -Vsx / Vx, Vsy / Vx
    np.testing.assert_allclose(tyre.slip_rates_from_velocities(Vsx, Vsy, 0.01, 0.005, Vx, Fz),
                               tyre.slip_rates(kappa, alpha, 0.01, 0.005, Vx, Fz), rtol=1e-12)
    # at standstill the lag still follows a slip velocity, with no division by Vx
    dk, da = tyre.slip_rates_from_velocities(-0.1, 0.05, 0.0, 0.0, 0.0, Fz)
    sk, sa = tyre.relaxation_lengths(Fz)
    assert (dk, da) == pytest.approx((0.1 / sk, 0.05 / sa), rel=1e-12)


def test_model_and_parser_import_neither_exudyn_nor_plotting():
    import ast
    import nu_exudyn.models.magic_formula as mf
    import nu_exudyn.params.tir as tir
    for module in (mf, tir):
        tree = ast.parse(Path(module.__file__).read_text())
        names = {a.name.split(".")[0] for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}
        names |= {n.module.split(".")[0] for n in ast.walk(tree)
                  if isinstance(n, ast.ImportFrom) and n.module and n.level == 0}
        assert not names & {"exudyn", "matplotlib", "jinja2"}, module.__name__
