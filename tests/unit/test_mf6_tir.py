"""MF 6.1 / 6.2 property files (FITTYP 61/62): read, [UNITS] honoured, steady-state Fx/Fy/Mz checked
against the MF 6.1 equations written out below (Pacejka, Tyre and Vehicle Dynamics, 3rd ed. 2012,
eqs. 4.E1-4.E47, no turn slip, LMUV = 0), and against limits that do not depend on any implementation:
Fx(0) = 0 without shifts, the peak D = mu Fz, the slope BCD = the cornering stiffness, dFy/dgamma = the
camber stiffness Kyg0.

The fixture ``data/synthetic_mf61.tir`` is the PAC2002 file of Project Chrono (BSD-3-Clause) turned into
an MF 6.1 set with illustrative MF 6.1 terms; it is NOT a measured tyre, and no public MF 6.x file with
published reference outputs was available to check against (see the module docstring of
nu_exudyn.models.magic_formula). The Mz forms follow the TNO solver where it departs from the book, as
MFeval documents: Bt with QBZ4 gamma + QBZ5 |gamma|, Dt with QDZ3 gamma, Mz0' = -t Fy0(gamma = 0).
"""
import math
from pathlib import Path
import re

import numpy as np
import pytest

from nu_exudyn.errors import InputError
from nu_exudyn.models.magic_formula import MagicFormulaTyre
from nu_exudyn.params.tir import load_tir
from test_tir import set_entries, write_tir

MF61_PATH = Path(__file__).resolve().parent / "data" / "synthetic_mf61.tir"
MF61_TEXT = MF61_PATH.read_text()
CENTRED = {k: "0" for k in ("PHX1", "PHX2", "PVX1", "PVX2", "PHY1", "PHY2", "PVY1", "PVY2", "PEX4", "PEY3")}


def tyre_of(tmp_path, text, name="mf.tir"):
    return MagicFormulaTyre(load_tir(write_tir(tmp_path, text, name)))


@pytest.fixture(scope="module")
def mf61():
    return MagicFormulaTyre.from_file(MF61_PATH)


@pytest.fixture(scope="module")
def p():
    return dict(load_tir(MF61_PATH).numbers)


def _sgn(x):
    return (x > 0) - (x < 0)


def _mf(B, C, D, E, x):
    return D * math.sin(C * math.atan(B * x - E * (B * x - math.atan(B * x))))


def _prime(lam):
    return 10.0 * lam / (1.0 + 9.0 * lam)            # lambda' with A_mu = 10 (4.E8)


def ref_pure(p, Fz, kappa, alpha, gamma):
    """(Fx0, Fy0, Mz0, Kx, Kya, Kyg0) of MF 6.1, written out here."""
    Fz0 = p["FNOMIN"] * p["LFZO"]
    dfz = (Fz - Fz0) / Fz0
    dpi = (p["INFLPRES"] - p["NOMPRES"]) / p["NOMPRES"]
    # Fx0 (4.E9-4.E18)
    kx = kappa + (p["PHX1"] + p["PHX2"] * dfz) * p["LHX"]
    Cx = p["PCX1"] * p["LCX"]
    mux = ((p["PDX1"] + p["PDX2"] * dfz) * (1 + p["PPX3"] * dpi + p["PPX4"] * dpi ** 2)
           * (1 - p["PDX3"] * gamma ** 2) * p["LMUX"])
    Dx = mux * Fz
    Ex = min((p["PEX1"] + p["PEX2"] * dfz + p["PEX3"] * dfz ** 2) * (1 - p["PEX4"] * _sgn(kx)) * p["LEX"], 1.0)
    Kx = Fz * (p["PKX1"] + p["PKX2"] * dfz) * math.exp(p["PKX3"] * dfz) * (1 + p["PPX1"] * dpi + p["PPX2"] * dpi ** 2) * p["LKX"]
    SVx = Fz * (p["PVX1"] + p["PVX2"] * dfz) * p["LVX"] * _prime(p["LMUX"])
    Fx0 = _mf(Kx / (Cx * Dx), Cx, Dx, Ex, kx) + SVx

    # Fy0 (4.E19-4.E30)
    def fy0(g):
        Kya = (p["PKY1"] * Fz0 * (1 + p["PPY1"] * dpi) * (1 - p["PKY3"] * abs(g))
               * math.sin(p["PKY4"] * math.atan(Fz / Fz0 / ((p["PKY2"] + p["PKY5"] * g ** 2) * (1 + p["PPY2"] * dpi))))
               * p["LKY"])
        SVyg = Fz * (p["PVY3"] + p["PVY4"] * dfz) * g * p["LKYC"] * _prime(p["LMUY"])
        Kyg0 = Fz * (p["PKY6"] + p["PKY7"] * dfz) * (1 + p["PPY5"] * dpi) * p["LKYC"]
        SHy = (p["PHY1"] + p["PHY2"] * dfz) * p["LHY"] + (Kyg0 * g - SVyg) / Kya
        SVy = Fz * (p["PVY1"] + p["PVY2"] * dfz) * p["LVY"] * _prime(p["LMUY"]) + SVyg
        ay = alpha + SHy
        Cy = p["PCY1"] * p["LCY"]
        muy = ((p["PDY1"] + p["PDY2"] * dfz) * (1 + p["PPY3"] * dpi + p["PPY4"] * dpi ** 2)
               * (1 - p["PDY3"] * g ** 2) * p["LMUY"])
        Dy = muy * Fz
        Ey = min((p["PEY1"] + p["PEY2"] * dfz) * (1 + p["PEY5"] * g ** 2 - (p["PEY3"] + p["PEY4"] * g) * _sgn(ay))
                 * p["LEY"], 1.0)
        By = Kya / (Cy * Dy)
        return _mf(By, Cy, Dy, Ey, ay) + SVy, Kya, Kyg0, SHy, SVy, By, Cy

    Fy0, Kya, Kyg0, SHy, SVy, By, Cy = fy0(gamma)
    Fy0_g0 = fy0(0.0)[0]
    # Mz0 (4.E31-4.E47, TNO forms for Bt and Dt, see the module docstring)
    at = alpha + p["QHZ1"] + p["QHZ2"] * dfz + (p["QHZ3"] + p["QHZ4"] * dfz) * gamma
    Bt = ((p["QBZ1"] + p["QBZ2"] * dfz + p["QBZ3"] * dfz ** 2) * (1 + p["QBZ4"] * gamma + p["QBZ5"] * abs(gamma))
          * p["LKY"] / p["LMUY"])
    Ct = p["QCZ1"]
    Dt = (Fz * (p["UNLOADED_RADIUS"] / Fz0) * (p["QDZ1"] + p["QDZ2"] * dfz) * (1 - p["PPZ1"] * dpi)
          * (1 + p["QDZ3"] * gamma + p["QDZ4"] * gamma ** 2) * p["LTR"])
    Et = min((p["QEZ1"] + p["QEZ2"] * dfz + p["QEZ3"] * dfz ** 2)
             * (1 + (p["QEZ4"] + p["QEZ5"] * gamma) * (2 / math.pi) * math.atan(Bt * Ct * at)), 1.0)
    t = Dt * math.cos(Ct * math.atan(Bt * at - Et * (Bt * at - math.atan(Bt * at)))) * math.cos(alpha)
    ar = alpha + SHy + SVy / Kya
    Br = p["QBZ9"] * p["LKY"] / p["LMUY"] + p["QBZ10"] * By * Cy
    Dr = (Fz * p["UNLOADED_RADIUS"] * ((p["QDZ6"] + p["QDZ7"] * dfz) * p["LRES"]
          + ((p["QDZ8"] + p["QDZ9"] * dfz) * (1 + p["PPZ2"] * dpi) + (p["QDZ10"] + p["QDZ11"] * dfz) * abs(gamma))
          * gamma * p["LKZC"]) * p["LMUY"] * math.cos(alpha))
    Mz0 = -t * Fy0_g0 + Dr * math.cos(math.atan(Br * ar))
    return Fx0, Fy0, Mz0, Kx, Kya, Kyg0


def test_mf61_file_is_read_as_mf6_with_its_pressure(mf61, p):
    c = mf61.coefficients
    assert c.MF6 == 1.0 and p["FITTYP"] == 61
    assert c.dpi == pytest.approx((242000 - 220000) / 220000)
    assert "PHY3" not in p                               # MF 6.1 has none; the model does not need it


@pytest.mark.parametrize("Fz, kappa, alpha, gamma", [
    (5000.0, 0.03, 0.05, 0.0), (5000.0, -0.08, -0.04, 0.03), (2500.0, 0.12, 0.12, -0.05), (7000.0, 0.01, 0.01, 0.06),
])
def test_pure_slip_matches_the_mf61_equations_written_out(mf61, p, Fz, kappa, alpha, gamma):
    Fx0, Fy0, Mz0, Kx, Kya, _ = ref_pure(p, Fz, kappa, alpha, gamma)
    assert mf61.fx_pure(kappa, Fz, gamma) == pytest.approx(Fx0, rel=1e-12)
    assert mf61.fy_pure(alpha, Fz, gamma) == pytest.approx(Fy0, rel=1e-12)
    assert mf61.mz_pure(alpha, Fz, gamma) == pytest.approx(Mz0, rel=1e-12)
    assert mf61.slip_stiffness(Fz) == pytest.approx(Kx, rel=1e-12)
    assert mf61.cornering_stiffness(Fz, gamma) == pytest.approx(Kya, rel=1e-12)


def test_scaled_friction_enters_the_vertical_shift_as_lambda_prime(tmp_path):
    text = set_entries(MF61_TEXT, LMUY="0.9", LMUX="0.8", _section="SCALING_COEFFICIENTS")
    tyre = tyre_of(tmp_path, text)
    p = dict(tyre.tir.numbers)
    Fx0, Fy0, Mz0, *_ = ref_pure(p, 4500.0, 0.02, 0.03, 0.02)
    assert tyre.fy_pure(0.03, 4500.0, 0.02) == pytest.approx(Fy0, rel=1e-12)
    assert tyre.fx_pure(0.02, 4500.0, 0.02) == pytest.approx(Fx0, rel=1e-12)


def _centred(tmp_path, Fz):
    """The fixture without shifts, its numbers, Fz0', dfz and dpi at load Fz."""
    tyre = tyre_of(tmp_path, set_entries(MF61_TEXT, **CENTRED))
    p = dict(tyre.tir.numbers)
    Fz0 = p["FNOMIN"] * p["LFZO"]
    return tyre, p, Fz0, (Fz - Fz0) / Fz0, (p["INFLPRES"] - p["NOMPRES"]) / p["NOMPRES"]


def test_limits_zero_slip_peak_and_slope(tmp_path):
    Fz = 5000.0
    tyre, p, Fz0, dfz, dpi = _centred(tmp_path, Fz)
    assert tyre.fx_pure(0.0, Fz, 0.0) == 0.0 and tyre.fy_pure(0.0, Fz, 0.0) == 0.0
    # the peak of D sin(C atan(.)) is D = mu Fz (C > 1, E <= 1)
    mux = (p["PDX1"] + p["PDX2"] * dfz) * (1 + p["PPX3"] * dpi + p["PPX4"] * dpi ** 2)
    muy = (p["PDY1"] + p["PDY2"] * dfz) * (1 + p["PPY3"] * dpi + p["PPY4"] * dpi ** 2)
    assert np.max(tyre.fx_pure(np.linspace(0, 1, 20001), Fz)) == pytest.approx(mux * Fz, rel=1e-6)
    assert np.max(np.abs(tyre.fy_pure(np.linspace(0, 1.5, 30001), Fz))) == pytest.approx(abs(muy) * Fz, rel=1e-6)
    # slope at zero slip: BCD = the slip / cornering stiffness with the pressure terms
    h = 1e-7
    Kx = Fz * (p["PKX1"] + p["PKX2"] * dfz) * math.exp(p["PKX3"] * dfz) * (1 + p["PPX1"] * dpi + p["PPX2"] * dpi ** 2)
    Ky = p["PKY1"] * Fz0 * (1 + p["PPY1"] * dpi) * math.sin(2 * math.atan(Fz / (p["PKY2"] * (1 + p["PPY2"] * dpi) * Fz0)))
    assert (tyre.fx_pure(h, Fz) - tyre.fx_pure(-h, Fz)) / (2 * h) == pytest.approx(Kx, rel=1e-6)
    assert (tyre.fy_pure(h, Fz) - tyre.fy_pure(-h, Fz)) / (2 * h) == pytest.approx(Ky, rel=1e-6)


def test_camber_slope_is_the_camber_stiffness(tmp_path):
    # MF 6.1 builds SHy so that dFy/dgamma at zero slip is Kyg0 whatever PVY3/PVY4 are
    Fz = 4200.0
    tyre, p, _, dfz, dpi = _centred(tmp_path, Fz)
    kyg0 = Fz * (p["PKY6"] + p["PKY7"] * dfz) * (1 + p["PPY5"] * dpi)
    h = 1e-7
    slope = (tyre.fy_pure(0.0, Fz, h) - tyre.fy_pure(0.0, Fz, -h)) / (2 * h)
    assert p["PVY3"] != 0 and slope == pytest.approx(kyg0, rel=1e-5)


def test_relaxation_lengths_are_slip_stiffness_over_carcass_stiffness(mf61, p):
    Fz = 6000.0
    Fz0 = p["FNOMIN"] * p["LFZO"]
    dfz, dpi = (Fz - Fz0) / Fz0, (p["INFLPRES"] - p["NOMPRES"]) / p["NOMPRES"]
    _, _, _, Kx, Kya, _ = ref_pure(p, Fz, 0.0, 0.0, 0.0)
    cfx = p["LONGITUDINAL_STIFFNESS"] * (1 + p["PCFX1"] * dfz + p["PCFX2"] * dfz ** 2) * (1 + p["PCFX3"] * dpi)
    cfy = p["LATERAL_STIFFNESS"] * (1 + p["PCFY1"] * dfz + p["PCFY2"] * dfz ** 2) * (1 + p["PCFY3"] * dpi)
    sk, sa = mf61.relaxation_lengths(Fz)
    assert sk == pytest.approx(Kx / cfx, rel=1e-12) and sa == pytest.approx(abs(Kya) / cfy, rel=1e-12)


def test_combined_slip_reduces_and_array_path_agrees(mf61):
    Fx, Fy, Mz = mf61.forces(0.05, 0.05, 0.02, 4000.0)
    assert abs(Fx) < abs(mf61.fx_pure(0.05, 4000.0, 0.02)) and abs(Fy) < abs(mf61.fy_pure(0.05, 4000.0, 0.02))
    out = mf61.evaluate(np.array([0.05, -0.1]), np.array([0.05, 0.02]), 0.02, 4000.0)
    assert out["Fx_N"][0] == pytest.approx(Fx, rel=1e-12) and out["Mz_Nm"][0] == pytest.approx(Mz, rel=1e-12)
    assert mf61.forces(*(-0.1, 0.02, 0.02, 4000.0))[1] == pytest.approx(out["Fy_N"][1], rel=1e-12)


def test_fittyp_62_uses_the_same_steady_state_equations(tmp_path, mf61):
    tyre = tyre_of(tmp_path, MF61_TEXT.replace("FITTYP                   = 61", "FITTYP                   = 62"))
    assert tyre.tir.number("FITTYP") == 62
    assert tyre.forces(0.03, -0.04, 0.02, 4500.0) == mf61.forces(0.03, -0.04, 0.02, 4500.0)


def _in_mm_kn(text):
    """The fixture rewritten in mm, kN and kg mm^2 (every dimensional entry it holds, converted here)."""
    scale = {"UNLOADED_RADIUS": 1e3, "WIDTH": 1e3, "RIM_RADIUS": 1e3, "RIM_WIDTH": 1e3, "LONGVL": 1e3, "VXLOW": 1e3,
             "FNOMIN": 1e-3, "FZMIN": 1e-3, "FZMAX": 1e-3, "VERTICAL_STIFFNESS": 1e-6, "VERTICAL_DAMPING": 1e-6,
             "LONGITUDINAL_STIFFNESS": 1e-6, "LATERAL_STIFFNESS": 1e-6, "INFLPRES": 1e-9, "NOMPRES": 1e-9,
             "IXX": 1e6, "IYY": 1e6}
    for key, f in scale.items():
        m = re.search(rf"^{key}\s*=\s*([-+0-9.eE]+)", text, re.MULTILINE)
        text = text[:m.start(1)] + repr(float(m.group(1)) * f) + text[m.end(1):]
    return (text.replace("LENGTH                   ='meter'", "LENGTH = 'mm'")
            .replace("FORCE                    ='newton'", "FORCE = 'kN'"))


def test_a_file_in_mm_and_kn_gives_the_same_si_forces(tmp_path, mf61):
    tyre = tyre_of(tmp_path, _in_mm_kn(MF61_TEXT))
    assert tyre.tir.units["LENGTH"] == "mm"
    for args in ((0.03, -0.04, 0.02, 4500.0), (-0.2, 0.1, 0.0, 6000.0)):
        assert tyre.forces(*args) == pytest.approx(mf61.forces(*args), rel=1e-12)
    assert tyre.relaxation_lengths(5000.0) == pytest.approx(mf61.relaxation_lengths(5000.0), rel=1e-12)


@pytest.mark.parametrize("edit, key", [
    (lambda s: s.replace("FITTYP                   = 61", "FITTYP                   = 52"), "FITTYP"),
    (lambda s: s.replace("FITTYP                   = 61", ""), "FITTYP"),
    (lambda s: set_entries(s, LMUV="0.1", _section="SCALING_COEFFICIENTS"), "LMUV"),
    (lambda s: s.replace("NOMPRES                  = 220000", "NOMPRES                  = 0"), "NOMPRES"),
    (lambda s: s.replace("LENGTH                   ='meter'", "LENGTH = 'cubit'"), "LENGTH"),
])
def test_mf6_files_the_model_cannot_use(tmp_path, edit, key):
    path = write_tir(tmp_path, edit(MF61_TEXT))
    with pytest.raises(InputError) as err:
        MagicFormulaTyre(load_tir(path))
    msg = str(err.value)
    assert "\n" not in msg and str(path) in msg and key in msg


def test_units_and_inertia_sections_may_share_a_name(p):
    # [UNITS] MASS = 'kg' and [INERTIA] MASS = 10.2 are different entries in every MF 6.x file
    tir = load_tir(MF61_PATH)
    assert tir.units["MASS"] == "kg" and p["MASS"] == 10.2
