"""Steady-state Magic Formula tyre, PAC2002 (MF-Tyre 5.2 family) and MF 6.1 / 6.2, with first-order slip
relaxation.

Pure functions of the slips, the load and the camber, read from a ``.tir`` property file
(:func:`nu_exudyn.params.tir.load_tir`); no Exudyn, no plotting. :class:`MagicFormulaTyre` is the front
door: ``MagicFormulaTyre.from_file(path).forces(kappa, alpha, gamma, Fz, Vx) -> (Fx, Fy, Mz)``.

Sign conventions (ISO 8855 / TYDEX W axis, the axes PAC2002 property files are written in)
-----------------------------------------------------------------------------------------
* Axes at the contact point: x forward along the wheel heading in the road plane, z up (road normal),
  y to the left. Forces and moments act from the road on the tyre.
* Longitudinal slip ``kappa = (Omega*re - Vx)/|Vx|``: positive when driving; Fx > 0 then.
* Slip angle ``alpha = atan(Vsy/|Vx|)``, Vsy the lateral velocity of the contact point (positive to the
  left): a positive slip angle gives a negative Fy (PKY1 < 0 in the file) and a positive, aligning Mz.
* Camber ``gamma``: rotation about +x, positive when the top of the wheel leans to the right.
* ``Fz`` > 0 is the load pressing the tyre on the road; Fz <= 0 (lift-off) gives zero forces.
* Units SI: N, N m, rad, m, s. Forward running (Vx >= 0) only; see "left out".

PAC2002 equations implemented (Pacejka, *Tyre and Vehicle Dynamics*, 2002, chapter 4, in the
MF-Tyre 5.2 form of ADAMS PAC2002; Fz0' = FNOMIN*LFZO, dfz = (Fz - Fz0')/Fz0')
---------------------------------------------------------------------------------------------
* Pure longitudinal Fx0: SHx, SVx, Cx, mux (with PDX3 camber term), Dx, Ex <= 1 with PEX4*sgn(kappa_x),
  Kx = Fz(PKX1 + PKX2 dfz) exp(PKX3 dfz) LKX, Bx = Kx/(Cx Dx).
* Pure lateral Fy0: SHy (PHY3 camber), SVy (PVY3/PVY4 camber), Cy, muy = (PDY1 + PDY2 dfz)
  (1 - PDY3 gamma_y^2) LMUY, Ey <= 1 with (PEY3 + PEY4 gamma_y) sgn(alpha_y),
  Ky = PKY1 Fz0' sin(2 atan(Fz/(PKY2 Fz0'))) (1 - PKY3 |gamma_y|) LKY, By = Ky/(Cy Dy).
* Aligning moment: pneumatic trail t (SHt, Bt, Ct, Dt = Fz(QDZ1 + QDZ2 dfz)(1 + QDZ3 gz + QDZ4 gz^2)
  (R0/Fz0') LTR, Et <= 1) times cos(alpha), residual moment Mzr (SHf = SHy + SVy/Ky, Br with QBZ9 and
  QBZ10, Dr with QDZ6-QDZ9), Mz0 = -t Fy0 + Mzr.
* Combined slip: Fx = G_xa Fx0 (RBX1, RBX2, RCX1, REX1, REX2, RHX1); Fy = G_yk Fy0 + SVyk (RBY1-RBY3,
  RCY1, REY1, REY2, RHY1, RHY2, RVY1-RVY6); Mz = -t(alpha_t,eq) Fy' + Mzr(alpha_r,eq) + s Fx with the
  equivalent slip angles alpha_eq = atan(sqrt(tan^2 alpha + (Kx/Ky)^2 kappa^2)), Fy' = Fy - SVyk and the
  arm s = R0 (SSZ1 + SSZ2 Fy/Fz0' + (SSZ3 + SSZ4 dfz) gamma) LS.
* Overturning moment Mx = R0 Fz (QSX1 LVMX - QSX2 gamma + QSX3 Fy/Fz0') LMX and rolling resistance
  My = -sgn(Vx) R0 Fz (QSY1 + QSY2 Fx/FNOMIN + QSY3 |Vx/LONGVL| + QSY4 (Vx/LONGVL)^4) LMY.
* Relaxation lengths sigma_kappa = Fz (PTX1 + PTX2 dfz) exp(-PTX3 dfz) (R0/FNOMIN) LSGKP and
  sigma_alpha = PTY1 sin(2 atan(Fz/(PTY2 Fz0'))) (1 - PKY3 |gamma_y|) R0 LFZO LSGAL, and the first-order
  lag of the slips along the travelled distance: d kappa'/dt = |Vx| (kappa - kappa')/sigma_kappa,
  d alpha'/dt = |Vx| (alpha - alpha')/sigma_alpha (:meth:`MagicFormulaTyre.slip_rates`); evaluating
  the forces at (kappa', alpha') gives the relaxed tyre. Near standstill use the velocity form
  (|Vx| kappa = -Vsx, |Vx| tan alpha = Vsy, small angles), which has no 1/Vx
  (:meth:`MagicFormulaTyre.slip_rates_from_velocities`).
* Mounting side: a tyre built with ``side`` opposite to the file's TYRESIDE is the mirror image,
  (Fx, Fy, Mz, Mx)(kappa, alpha, gamma) = (Fx, -Fy, -Mz, -Mx)(kappa, -alpha, -gamma) of the measured one.
* Every scale factor L.. of the file multiplies where PAC2002 puts it; an absent one is 1.
* Inputs are limited to the file's valid ranges (KPUMIN/KPUMAX, ALPMIN/ALPMAX, CAMMIN/CAMMAX, Fz <= FZMAX),
  as MF-Tyre does; absent ranges do not limit.

MF 6.1 / MF 6.2 (files with FITTYP = 61 or 62, whatever their PROPERTY_FILE_FORMAT says, e.g. 'USER')
------------------------------------------------------------------------------------------------------
The same functions evaluate them, with the MF 6.1 terms (Pacejka 2012, eqs. 4.E1-4.E47, 4.E60-4.E78)
whose defaults make them vanish for a PAC2002 file (so PAC2002 results are bit-identical):

* inflation pressure dpi = (INFLPRES - NOMPRES)/NOMPRES (0 when either is absent): PPX1-PPX4 in Kx and
  mux, PPY1-PPY5 in Ky, muy and the camber stiffness, PPZ1 in the trail, PPZ2 in the residual torque;
* Ky = PKY1 Fz0' (1 + PPY1 dpi)(1 - PKY3 |gamma|) sin(PKY4 atan(Fz/((PKY2 + PKY5 gamma^2)(1 + PPY2 dpi) Fz0')))
  LKY (PKY4 = 2, PKY5 = 0 is PAC2002's);
* the camber shift from the camber stiffness: Kyg0 = Fz (PKY6 + PKY7 dfz)(1 + PPY5 dpi) LKYC,
  SVyg = Fz (PVY3 + PVY4 dfz) gamma LKYC LMUY', SHy = (PHY1 + PHY2 dfz) LHY + (Kyg0 gamma - SVyg)/Ky,
  SVy = Fz (PVY1 + PVY2 dfz) LVY LMUY' + SVyg (instead of PAC2002's PHY3 and LGAY); LMU' = 10 LMU/(1 + 9 LMU);
* Ey with PEY5 gamma^2; Dr with ((QDZ8 + QDZ9 dfz)(1 + PPZ2 dpi) + (QDZ10 + QDZ11 dfz)|gamma|) gamma LKZC;
  combined slip with RBX3 gamma^2 and RBY4 gamma^2 in Bxa and Byk;
* the trail multiplies the side force at zero camber, Mz' = -t Fy0(alpha, gamma = 0) Gyk (4.E32, 4.E74);
* relaxation lengths sigma_kappa = Kx/CFx and sigma_alpha = |Ky|/CFy with the carcass stiffnesses of
  [STRUCTURAL], CFx = LONGITUDINAL_STIFFNESS (1 + PCFX1 dfz + PCFX2 dfz^2)(1 + PCFX3 dpi) (CFy alike with
  PCFY1-3), scaled by LSGKP/LSGAL; a file without them uses the PTX/PTY form above.

Where the book and the TNO solver differ, this follows the solver as MFeval (M. Marco Gutierrez; its
Julia port matheusft/MFeval_julia documents each departure) reproduces it: Bt keeps (1 + QBZ4 gamma +
QBZ5 |gamma|) (no QBZ6), Dt keeps (1 + QDZ3 gamma + QDZ4 gamma^2), and the equivalent slip angles keep
the atan(sqrt(tan^2 + ...)) form -- i.e. the PAC2002 forms above. MF 6.2 files (FITTYP 62) are evaluated
with the same steady-state equations: the MF 6.2 changes are outside Fx/Fy/Mz (loaded and effective
rolling radius, contact model), as MFeval also treats them. Not checked against published outputs of a
real MF 6.x file (none with reference numbers was available): the tests write the MF 6.1 equations out
independently and check the limits (zero slip, peak = mu Fz, BCD = cornering stiffness, dFy/dgamma = Kyg0).
MF 6.x left out: turn slip (all zeta = 1), speed-dependent friction (LMUV != 0 is refused), the
low-speed epsilons (Ky = 0 divides), the MF 6.x Mx/My extensions (QSX4-QSX14, QSY5-QSY8), the LFZO
factor MFeval applies to the trail under combined slip.

Left out
--------
* Turn slip, the MF 6.1 Mx/My extensions, gyroscopic torque
  (QTZ1, MBELT), the vertical model (the rigid-ring/single-point builders own Fz), effective rolling
  radius (BREFF, DREFF, FREFF), contact-patch enveloping, USE_MODE switching (always combined slip),
  the low-speed damping of VXLOW, reverse running (Vx < 0: slips and forces are not mirrored).

Where implementations of "PAC2002" differ, this one follows Pacejka's book / the ADAMS equations:
muy has (1 - PDY3 gamma_y^2), Ky is scaled by LKY, sigma_kappa has exp(-PTX3 dfz) and R0/FNOMIN
(the MF-Tyre 5.2 equation manual, as several open implementations quote it), the equivalent slip
angles take sgn of alpha_t/alpha_r (here dropped: t and Mzr are even in them). Project Chrono's
ChPac02Tire, for one, uses (1 + PDY3 gamma^2), LMUY in Ky and exp(+PTX3 dfz) with R0/Fz0'.

Defaults for coefficients a PAC2002 file may omit (``Sedan_Pac02Tire.tir`` omits all but the P and Q
pure-slip sets and PTX/PTY)
------------------------------------------------------------------------------------------------------
* PDX3, QBZ10, SSZ1-SSZ4, QSX1-QSX3, QSY1-QSY4: 0 (the term is absent).
* Combined slip (each absent R.. takes its default): RBX1 = 12.35, RBX2 = -10.77, RCX1 = 1.092,
  RBY1 = 6.461, RBY2 = 4.196, RCY1 = 1.081 -- stand-ins of passenger-car magnitude, after the example
  tyre of Pacejka's book, NOT fitted to the file's tyre -- and every shift and curvature (RHX1, REX1,
  REX2, RBY3, REY1, REY2, RHY1, RHY2) and the kappa-induced side force (RVY1-RVY6) 0, so that combining
  only reduces the forces and keeps the symmetry of the pure-slip curves. With all R.. = 0 instead,
  G_xa = G_yk = 1: no combined-slip reduction at all, which a vehicle model must not have.
* Relaxation (each absent one): PTX1 = 1, PTX2 = PTX3 = 0 (sigma_kappa = R0 Fz/FNOMIN) and PTY1 = 1.25,
  PTY2 = 2 (sigma_alpha = R0 LFZO at Fz = Fz0'): both R0 LFZO at the scaled nominal load.
* LONGVL = 16.7 m/s (only scales the QSY3/QSY4 speed terms).
Missing pure-slip coefficients (the REQUIRED list) are an InputError naming the file and the key.
"""
from dataclasses import make_dataclass
import math
from types import SimpleNamespace

import numpy as np

from ..errors import InputError
from ..paths import vehicle_dir
from ..params.tir import TirParams, load_tir

FORMATS = ("PAC2002", "MF_05")
# FITTYP of the MF 6.x coefficient sets; their files say PROPERTY_FILE_FORMAT = 'USER' or 'MF-TYRE' or similar
MF6_FITTYPS = (61, 62)

REQUIRED = (
    "FNOMIN", "UNLOADED_RADIUS",
    "PCX1", "PDX1", "PDX2", "PEX1", "PEX2", "PEX3", "PEX4", "PKX1", "PKX2", "PKX3", "PHX1", "PHX2",
    "PVX1", "PVX2",
    "PCY1", "PDY1", "PDY2", "PDY3", "PEY1", "PEY2", "PEY3", "PEY4", "PKY1", "PKY2", "PKY3",
    "PHY1", "PHY2", "PHY3", "PVY1", "PVY2", "PVY3", "PVY4",
    "QBZ1", "QBZ2", "QBZ3", "QBZ4", "QBZ5", "QBZ9", "QCZ1", "QDZ1", "QDZ2", "QDZ3", "QDZ4",
    "QDZ6", "QDZ7", "QDZ8", "QDZ9", "QEZ1", "QEZ2", "QEZ3", "QEZ4", "QEZ5", "QHZ1", "QHZ2", "QHZ3", "QHZ4",
)
SCALE_FACTORS = (
    "LFZO", "LCX", "LMUX", "LEX", "LKX", "LHX", "LVX", "LGAX", "LCY", "LMUY", "LEY", "LKY", "LHY", "LVY",
    "LGAY", "LTR", "LRES", "LGAZ", "LXAL", "LYKA", "LVYKA", "LS", "LSGKP", "LSGAL", "LMX", "LVMX", "LMY",
)
ABSENT_TERMS = ("PDX3", "QBZ10", "SSZ1", "SSZ2", "SSZ3", "SSZ4", "QSX1", "QSX2", "QSX3",
                "QSY1", "QSY2", "QSY3", "QSY4")
COMBINED_DEFAULTS = {
    "RBX1": 12.35, "RBX2": -10.77, "RCX1": 1.092, "REX1": 0.0, "REX2": 0.0, "RHX1": 0.0,
    "RBY1": 6.461, "RBY2": 4.196, "RBY3": 0.0, "RCY1": 1.081, "REY1": 0.0, "REY2": 0.0,
    "RHY1": 0.0, "RHY2": 0.0, "RVY1": 0.0, "RVY2": 0.0, "RVY3": 0.0, "RVY4": 0.0, "RVY5": 0.0, "RVY6": 0.0,
}
RELAXATION_DEFAULTS = {"PTX1": 1.0, "PTX2": 0.0, "PTX3": 0.0, "PTY1": 1.25, "PTY2": 2.0}
# MF 6.1/6.2 coefficients (absent from PAC2002: their defaults make every term vanish, PKY4 = 2 gives
# PAC2002's 2 atan in Ky); inflation pressure (PP..), camber stiffness (PKY6, PKY7), curvature with camber
# (PEY5), residual torque with |camber| (QDZ10, QDZ11), combined slip with camber (RBX3, RBY4), load and
# pressure dependence of the carcass stiffnesses (PCFX.., PCFY..), the camber scale factors LKYC/LKZC
MF6_DEFAULTS = {
    "PPX1": 0.0, "PPX2": 0.0, "PPX3": 0.0, "PPX4": 0.0, "PPY1": 0.0, "PPY2": 0.0, "PPY3": 0.0, "PPY4": 0.0,
    "PPY5": 0.0, "PPZ1": 0.0, "PPZ2": 0.0, "PKY4": 2.0, "PKY5": 0.0, "PKY6": 0.0, "PKY7": 0.0, "PEY5": 0.0,
    "QDZ10": 0.0, "QDZ11": 0.0, "RBX3": 0.0, "RBY4": 0.0, "LKYC": 1.0, "LKZC": 1.0, "LMUV": 0.0,
    "PCFX1": 0.0, "PCFX2": 0.0, "PCFX3": 0.0, "PCFY1": 0.0, "PCFY2": 0.0, "PCFY3": 0.0,
    "LONGITUDINAL_STIFFNESS": 0.0, "LATERAL_STIFFNESS": 0.0,
}
# each family ignores the other's terms (a PAC2002 file has no PKY4; an MF 6.x file no PHY3): value used
_PAC2002_ONLY = {"PHY3": 0.0, "LGAX": 1.0, "LGAY": 1.0, "LGAZ": 1.0}
_MF6_ONLY = dict(MF6_DEFAULTS)
# MF 6.x: the friction scale factor of the vertical shifts, lambda' = A lambda / (1 + (A - 1) lambda)
_A_MU = 10.0
RANGES = {"KPUMIN": -math.inf, "KPUMAX": math.inf, "ALPMIN": -math.inf, "ALPMAX": math.inf,
          "CAMMIN": -math.inf, "CAMMAX": math.inf, "FZMAX": math.inf}
# a lag with sigma -> 0 (wheel unloading) would be infinitely stiff; below this length it is held
SIGMA_FLOOR_M = 0.01

_DEFAULTS = {**{k: 1.0 for k in SCALE_FACTORS}, **{k: 0.0 for k in ABSENT_TERMS}, **COMBINED_DEFAULTS,
             **RELAXATION_DEFAULTS, **RANGES, "LONGVL": 16.7}
_DEFAULTS.update(MF6_DEFAULTS)
_NAMES = REQUIRED + tuple(_DEFAULTS)
# an MF 6.x file carries no PHY3 (its camber shift comes from the camber stiffness PKY6/PKY7)
REQUIRED_MF6 = tuple(n for n in REQUIRED if n != "PHY3")
_DERIVED = ("Fz0p", "R0", "dpi", "LMUXp", "LMUYp", "MF6")

Pac2002Coefficients = make_dataclass(
    "Pac2002Coefficients", [(n, float) for n in _NAMES] + [(n, float) for n in _DERIVED],
    frozen=True, slots=True)
Pac2002Coefficients.__doc__ = ("The Magic Formula coefficients in SI, under their .tir names, plus the scaled "
                               "nominal load Fz0p = FNOMIN*LFZO [N], R0 = UNLOADED_RADIUS [m], the relative "
                               "inflation pressure dpi, the vertical-shift friction factors LMUXp/LMUYp and "
                               "MF6 = 1.0 for an MF 6.1/6.2 set (0.0 for PAC2002).")


def _sign(x):
    return 1.0 if x > 0.0 else -1.0 if x < 0.0 else 0.0


def _clip(x, lo, hi):
    return lo if x < lo else hi if x > hi else x


# one set of equations, two backends: math for the scalar call inside Exudyn user functions, numpy for
# arrays
_MATH = SimpleNamespace(sin=math.sin, cos=math.cos, tan=math.tan, atan=math.atan, exp=math.exp,
                        sqrt=math.sqrt, abs=abs, sign=_sign, minimum=min, clip=_clip)
_NP = SimpleNamespace(sin=np.sin, cos=np.cos, tan=np.tan, atan=np.arctan, exp=np.exp, sqrt=np.sqrt,
                      abs=np.abs, sign=np.sign, minimum=np.minimum, clip=np.clip)


def family(tir: TirParams) -> str:
    """'MF6' for an MF 6.1/6.2 file (FITTYP 61/62), 'PAC2002' for the MF 5.2 family, else InputError."""
    if "FITTYP" in tir.numbers:
        fittyp = tir.number("FITTYP")
        if fittyp in MF6_FITTYPS:
            return "MF6"
    fmt = tir.string("PROPERTY_FILE_FORMAT", "").strip().upper()
    if fmt in FORMATS:
        return "PAC2002"
    fittyp = tir.numbers.get("FITTYP")
    got = f"PROPERTY_FILE_FORMAT {fmt!r}" + ("" if fittyp is None else f", FITTYP {fittyp:g}")
    raise InputError(tir.source_file, "FITTYP", f"expected FITTYP 61 or 62 (MF 6.1/6.2) or PROPERTY_FILE_FORMAT "
                     f"one of {', '.join(FORMATS)} (MF 5.2 family), got {got}")


def coefficients_from_tir(tir: TirParams):
    """The model's coefficients from a parsed file; InputError for a missing or impossible one."""
    mf6 = family(tir) == "MF6"
    values = {n: tir.number(n) for n in (REQUIRED_MF6 if mf6 else REQUIRED)}
    values.update({n: tir.number(n, d) for n, d in _DEFAULTS.items()})
    # the other family's terms take the value that removes them (see _PAC2002_ONLY / _MF6_ONLY)
    values.update(_PAC2002_ONLY if mf6 else _MF6_ONLY)
    if values["LMUV"] != 0.0:
        raise InputError(tir.source_file, "LMUV", "speed-dependent friction (LMUV != 0) is not implemented")
    dpi = _relative_pressure(tir) if mf6 else 0.0
    for key in ("FNOMIN", "UNLOADED_RADIUS", "LFZO", "LMUX", "LMUY", "LONGVL"):
        if values[key] <= 0.0:
            raise InputError(tir.source_file, key, f"must be > 0, got {values[key]!r}")
    if values["PKY2"] == 0.0:
        raise InputError(tir.source_file, "PKY2", "must not be 0 (it divides the load in Ky)")
    for lo, hi in (("KPUMIN", "KPUMAX"), ("ALPMIN", "ALPMAX"), ("CAMMIN", "CAMMAX")):
        if not values[lo] < values[hi]:
            raise InputError(tir.source_file, lo, f"must be < {hi} ({values[lo]!r} >= {values[hi]!r})")
    # PAC2002 scales the vertical shifts with LMU itself, MF 6.x with lambda' (A_mu = 10)
    primed = {f"{k}p": (_A_MU * values[k] / (1.0 + (_A_MU - 1.0) * values[k]) if mf6 else values[k])
              for k in ("LMUX", "LMUY")}
    return Pac2002Coefficients(**values, Fz0p=values["FNOMIN"] * values["LFZO"], R0=values["UNLOADED_RADIUS"],
                               dpi=dpi, MF6=1.0 if mf6 else 0.0, **primed)


def _relative_pressure(tir):
    """dpi = (INFLPRES - NOMPRES)/NOMPRES of an MF 6.x file; 0 (nominal pressure) when either is absent."""
    if "INFLPRES" not in tir or "NOMPRES" not in tir:
        return 0.0
    nominal = tir.number("NOMPRES")
    if nominal <= 0.0:
        raise InputError(tir.source_file, "NOMPRES", f"must be > 0, got {nominal!r}")
    return (tir.number("INFLPRES") - nominal) / nominal


def _mf_sin(m, B, C, D, E, x):
    Bx = B * x
    return D * m.sin(C * m.atan(Bx - E * (Bx - m.atan(Bx))))


def _mf_cos(m, B, C, E, x):
    Bx = B * x
    return m.cos(C * m.atan(Bx - E * (Bx - m.atan(Bx))))


def _kx(m, c, Fz, dfz):
    """Longitudinal slip stiffness Kx = dFx0/dkappa at kappa_x = 0 [N] (MF 6.x: with PPX1/PPX2)."""
    return (Fz * (c.PKX1 + c.PKX2 * dfz) * m.exp(c.PKX3 * dfz) * (1.0 + c.PPX1 * c.dpi + c.PPX2 * c.dpi ** 2)
            * c.LKX)


def _fx0(m, c, kappa, Fz, gamma, dfz):
    kx = kappa + (c.PHX1 + c.PHX2 * dfz) * c.LHX
    gx = gamma * c.LGAX
    Cx = c.PCX1 * c.LCX
    Dx = ((c.PDX1 + c.PDX2 * dfz) * (1.0 + c.PPX3 * c.dpi + c.PPX4 * c.dpi ** 2) * (1.0 - c.PDX3 * gx * gx)
          * c.LMUX * Fz)
    Ex = m.minimum((c.PEX1 + c.PEX2 * dfz + c.PEX3 * dfz * dfz) * (1.0 - c.PEX4 * m.sign(kx)) * c.LEX, 1.0)
    Kx = _kx(m, c, Fz, dfz)
    SVx = Fz * (c.PVX1 + c.PVX2 * dfz) * c.LVX * c.LMUXp
    return _mf_sin(m, Kx / (Cx * Dx), Cx, Dx, Ex, kx) + SVx, Kx


def _ky(m, c, Fz, gy):
    """Cornering stiffness; PKY4 = 2, PKY5 = PPY1 = PPY2 = 0 give the PAC2002 form."""
    load = Fz / ((c.PKY2 + c.PKY5 * gy * gy) * (1.0 + c.PPY2 * c.dpi) * c.Fz0p)
    return (c.PKY1 * c.Fz0p * (1.0 + c.PPY1 * c.dpi) * m.sin(c.PKY4 * m.atan(load))
            * (1.0 - c.PKY3 * m.abs(gy)) * c.LKY)


def _fy0(m, c, alpha, Fz, gamma, dfz):
    """Fy0 and the intermediates the combined and Mz equations reuse: (Ky, By, Cy, muy, SHy, SVy)."""
    gy = gamma * c.LGAY
    Ky = _ky(m, c, Fz, gy)
    if c.MF6:
        # MF 6.x: the camber shift follows from the camber stiffness Kyg0 and the camber-induced SVyg
        SVyg = Fz * (c.PVY3 + c.PVY4 * dfz) * gy * c.LKYC * c.LMUYp
        Kyg0 = Fz * (c.PKY6 + c.PKY7 * dfz) * (1.0 + c.PPY5 * c.dpi) * c.LKYC
        SHy = (c.PHY1 + c.PHY2 * dfz) * c.LHY + (Kyg0 * gy - SVyg) / Ky
        SVy = Fz * (c.PVY1 + c.PVY2 * dfz) * c.LVY * c.LMUYp + SVyg
    else:
        SHy = (c.PHY1 + c.PHY2 * dfz) * c.LHY + c.PHY3 * gy
        SVy = Fz * ((c.PVY1 + c.PVY2 * dfz) * c.LVY + (c.PVY3 + c.PVY4 * dfz) * gy) * c.LMUY
    ay = alpha + SHy
    Cy = c.PCY1 * c.LCY
    muy = (c.PDY1 + c.PDY2 * dfz) * (1.0 + c.PPY3 * c.dpi + c.PPY4 * c.dpi ** 2) * (1.0 - c.PDY3 * gy * gy) * c.LMUY
    Dy = muy * Fz
    Ey = m.minimum((c.PEY1 + c.PEY2 * dfz) * (1.0 + c.PEY5 * gy * gy - (c.PEY3 + c.PEY4 * gy) * m.sign(ay))
                   * c.LEY, 1.0)
    By = Ky / (Cy * Dy)
    return _mf_sin(m, By, Cy, Dy, Ey, ay) + SVy, (Ky, By, Cy, muy, SHy, SVy)


def _gxa(m, c, kappa, alpha, gamma, dfz):
    Bxa = (c.RBX1 + c.RBX3 * gamma * gamma) * m.cos(m.atan(c.RBX2 * kappa)) * c.LXAL
    Exa = m.minimum(c.REX1 + c.REX2 * dfz, 1.0)
    return _mf_cos(m, Bxa, c.RCX1, Exa, alpha + c.RHX1) / _mf_cos(m, Bxa, c.RCX1, Exa, c.RHX1)


def _gyk_svyk(m, c, kappa, alpha, gamma, Fz, dfz, muy):
    Byk = (c.RBY1 + c.RBY4 * gamma * gamma) * m.cos(m.atan(c.RBY2 * (alpha - c.RBY3))) * c.LYKA
    Eyk = m.minimum(c.REY1 + c.REY2 * dfz, 1.0)
    SHyk = c.RHY1 + c.RHY2 * dfz
    Gyk = _mf_cos(m, Byk, c.RCY1, Eyk, kappa + SHyk) / _mf_cos(m, Byk, c.RCY1, Eyk, SHyk)
    DVyk = muy * Fz * (c.RVY1 + c.RVY2 * dfz + c.RVY3 * gamma) * m.cos(m.atan(c.RVY4 * alpha))
    return Gyk, DVyk * m.sin(c.RVY5 * m.atan(c.RVY6 * kappa)) * c.LVYKA


def _mz(m, c, kappa, alpha, gamma, Fz, dfz, Fx, Fy, Fy_prime, Kx, lateral):
    Ky, By, Cy, _, SHy, SVy = lateral
    gz = gamma * c.LGAZ
    at = alpha + c.QHZ1 + c.QHZ2 * dfz + (c.QHZ3 + c.QHZ4 * dfz) * gz
    Bt = ((c.QBZ1 + c.QBZ2 * dfz + c.QBZ3 * dfz * dfz) * (1.0 + c.QBZ4 * gz + c.QBZ5 * m.abs(gz))
          * c.LKY / c.LMUY)
    Ct = c.QCZ1
    Dt = (Fz * (c.QDZ1 + c.QDZ2 * dfz) * (1.0 - c.PPZ1 * c.dpi) * (1.0 + c.QDZ3 * gz + c.QDZ4 * gz * gz)
          * (c.R0 / c.Fz0p) * c.LTR)
    Et = m.minimum((c.QEZ1 + c.QEZ2 * dfz + c.QEZ3 * dfz * dfz)
                   * (1.0 + (c.QEZ4 + c.QEZ5 * gz) * (2.0 / math.pi) * m.atan(Bt * Ct * at)), 1.0)
    ar = alpha + SHy + SVy / Ky
    Br = c.QBZ9 * c.LKY / c.LMUY + c.QBZ10 * By * Cy
    camber = ((c.QDZ8 + c.QDZ9 * dfz) * (1.0 + c.PPZ2 * c.dpi) + (c.QDZ10 + c.QDZ11 * dfz) * m.abs(gz)) * gz
    Dr = Fz * ((c.QDZ6 + c.QDZ7 * dfz) * c.LRES + camber * c.LKZC) * c.R0 * c.LMUY
    k2 = (Kx / Ky * kappa) ** 2
    # the sgn(alpha) factor of alpha_eq is left off: t and Mzr are even in alpha_eq (Et uses alpha_t)
    at_eq = m.atan(m.sqrt(m.tan(at) ** 2 + k2))
    ar_eq = m.atan(m.sqrt(m.tan(ar) ** 2 + k2))
    ca = m.cos(alpha)
    t = Dt * _mf_cos(m, Bt, Ct, Et, at_eq) * ca
    Mzr = Dr * m.cos(m.atan(Br * ar_eq)) * ca
    s = c.R0 * (c.SSZ1 + c.SSZ2 * Fy / c.Fz0p + (c.SSZ3 + c.SSZ4 * dfz) * gamma) * c.LS
    return -t * Fy_prime + Mzr + s * Fx


def _limit(m, c, kappa, alpha, gamma, Fz):
    return (m.clip(kappa, c.KPUMIN, c.KPUMAX), m.clip(alpha, c.ALPMIN, c.ALPMAX),
            m.clip(gamma, c.CAMMIN, c.CAMMAX), m.minimum(Fz, c.FZMAX))


def _combined(m, c, kappa, alpha, gamma, Fz):
    """(Fx, Fy, Mz) under combined slip, for Fz > 0 and inputs already limited."""
    dfz = (Fz - c.Fz0p) / c.Fz0p
    Fx0, Kx = _fx0(m, c, kappa, Fz, gamma, dfz)
    Fy0, lateral = _fy0(m, c, alpha, Fz, gamma, dfz)
    Fx = _gxa(m, c, kappa, alpha, gamma, dfz) * Fx0
    Gyk, SVyk = _gyk_svyk(m, c, kappa, alpha, gamma, Fz, dfz, lateral[3])
    Fy_prime = Gyk * Fy0
    Fy = Fy_prime + SVyk
    return Fx, Fy, _mz(m, c, kappa, alpha, gamma, Fz, dfz, Fx, Fy, Gyk * _trail_force(m, c, alpha, Fz, gamma, dfz, Fy0),
                       Kx, lateral)


def _combined_fx(m, c, kappa, alpha, gamma, Fz):
    """Fx of :func:`_combined` alone (the same operations, so the same number), for Fz > 0 and limited inputs."""
    dfz = (Fz - c.Fz0p) / c.Fz0p
    return _gxa(m, c, kappa, alpha, gamma, dfz) * _fx0(m, c, kappa, Fz, gamma, dfz)[0]


def _trail_force(m, c, alpha, Fz, gamma, dfz, Fy0):
    """The pure side force the pneumatic trail multiplies: Fy0 itself (PAC2002); for MF 6.x Fy0 at zero
    camber (eq. 4.E32 of Pacejka 2012, Mz0' = -t Fy0(gamma = 0), kept under combined slip as MFeval does)."""
    return _fy0(m, c, alpha, Fz, 0.0 * gamma, dfz)[0] if c.MF6 else Fy0


def _moments(m, c, Fx, Fy, gamma, Fz, Vx):
    """(Mx, My): overturning moment and rolling resistance."""
    Mx = c.R0 * Fz * (c.QSX1 * c.LVMX - c.QSX2 * gamma + c.QSX3 * Fy / c.Fz0p) * c.LMX
    v = Vx / c.LONGVL
    My = (-m.sign(Vx) * c.R0 * Fz * c.LMY
          * (c.QSY1 + c.QSY2 * Fx / c.FNOMIN + c.QSY3 * m.abs(v) + c.QSY4 * v ** 4))
    return Mx, My


def _sigmas(m, c, Fz, gamma):
    dfz = (Fz - c.Fz0p) / c.Fz0p
    if c.MF6 and c.LONGITUDINAL_STIFFNESS > 0.0 and c.LATERAL_STIFFNESS > 0.0:
        # MF 6.x: relaxation length = slip stiffness / carcass stiffness (the thesis's sigma = CFkappa/CFx)
        cfx = (c.LONGITUDINAL_STIFFNESS * (1.0 + c.PCFX1 * dfz + c.PCFX2 * dfz * dfz)
               * (1.0 + c.PCFX3 * c.dpi))
        cfy = c.LATERAL_STIFFNESS * (1.0 + c.PCFY1 * dfz + c.PCFY2 * dfz * dfz) * (1.0 + c.PCFY3 * c.dpi)
        sk = _kx(m, c, Fz, dfz) / cfx * c.LSGKP
        sa = m.abs(_ky(m, c, Fz, gamma * c.LGAY)) / cfy * c.LSGAL
        return _floor(m, sk, sa)
    # R0/FNOMIN, not R0/Fz0': so the MF-Tyre 5.2 equation manual normalises sigma_kappa
    sk = Fz * (c.PTX1 + c.PTX2 * dfz) * m.exp(-c.PTX3 * dfz) * (c.R0 / c.FNOMIN) * c.LSGKP
    sa = (c.PTY1 * m.sin(2.0 * m.atan(Fz / (c.PTY2 * c.Fz0p))) * (1.0 - c.PKY3 * m.abs(gamma * c.LGAY))
          * c.R0 * c.LFZO * c.LSGAL)
    return _floor(m, sk, sa)


def _floor(m, sk, sa):
    floor = SIGMA_FLOOR_M
    if m is _MATH:
        return max(sk, floor), max(sa, floor)
    return np.maximum(sk, floor), np.maximum(sa, floor)


def _is_scalar(*xs):
    return all(isinstance(x, (int, float)) for x in xs)


class MagicFormulaTyre:
    """A PAC2002 tyre read from a ``.tir`` file. Scalar methods use ``math``; ``evaluate`` takes arrays.

    >>> tyre = MagicFormulaTyre.from_file()          # vehicle/tyres/Sedan_Pac02Tire.tir
    >>> Fx, Fy, Mz = tyre.forces(kappa=0.02, alpha=0.03, gamma=0.0, Fz=4000.0, Vx=20.0)
    """

    DEFAULT_FILE = "Sedan_Pac02Tire.tir"

    def __init__(self, tir: TirParams, side=None):
        """``side`` 'left' or 'right': where the tyre is mounted; None (default) = the file's TYRESIDE,
        i.e. the measured tyre as is. The opposite side gives the mirror image."""
        self.tir = tir
        self.coefficients = coefficients_from_tir(tir)
        measured = tir.string("TYRESIDE", "LEFT").strip().upper()
        if measured not in ("LEFT", "RIGHT", "UNKNOWN"):
            raise InputError(tir.source_file, "TYRESIDE", f"expected 'LEFT' or 'RIGHT', got {measured!r}")
        if side is not None and str(side).upper() not in ("LEFT", "RIGHT"):
            raise InputError("MagicFormulaTyre", "side", f"expected 'left', 'right' or None, got {side!r}")
        measured = "LEFT" if measured == "UNKNOWN" else measured
        self.side = measured if side is None else str(side).upper()
        self._mirror = 1.0 if self.side == measured else -1.0

    @classmethod
    def from_file(cls, path=None, side=None):
        return cls(load_tir(path if path is not None else vehicle_dir() / "tyres" / cls.DEFAULT_FILE), side)

    @property
    def nominal_load_N(self) -> float:
        """The scaled nominal load Fz0' = FNOMIN*LFZO."""
        return self.coefficients.Fz0p

    def forces(self, kappa, alpha, gamma, Fz, Vx=0.0):
        """(Fx [N], Fy [N], Mz [N m]) for scalar inputs, combined slip. Vx is unused by PAC2002's
        steady-state forces (it is taken for the signature shared with :meth:`forces_and_moments`)."""
        c = self.coefficients
        if Fz <= 0.0:
            return 0.0, 0.0, 0.0
        s = self._mirror
        Fx, Fy, Mz = _combined(_MATH, c, *_limit(_MATH, c, kappa, s * alpha, s * gamma, Fz))
        return Fx, s * Fy, s * Mz

    def longitudinal_force(self, kappa, alpha, gamma, Fz) -> float:
        """Fx [N] of :meth:`forces` alone (scalars): a third of the work, for a slope dFx/dkappa."""
        c = self.coefficients
        if Fz <= 0.0:
            return 0.0
        s = self._mirror
        return _combined_fx(_MATH, c, *_limit(_MATH, c, kappa, s * alpha, s * gamma, Fz))

    def forces_and_moments(self, kappa, alpha, gamma, Fz, Vx=0.0):
        """(Fx, Fy, Mz, Mx, My) for scalar inputs; My needs Vx [m/s]."""
        c = self.coefficients
        if Fz <= 0.0:
            return 0.0, 0.0, 0.0, 0.0, 0.0
        s = self._mirror
        kappa, alpha, gamma, Fz = _limit(_MATH, c, kappa, s * alpha, s * gamma, Fz)
        Fx, Fy, Mz = _combined(_MATH, c, kappa, alpha, gamma, Fz)
        Mx, My = _moments(_MATH, c, Fx, Fy, gamma, Fz, Vx)
        return Fx, s * Fy, s * Mz, s * Mx, My

    def evaluate(self, kappa, alpha, gamma, Fz, Vx=0.0) -> dict:
        """Array version of :meth:`forces_and_moments` (inputs broadcast): dict of arrays
        ``Fx_N, Fy_N, Mz_Nm, Mx_Nm, My_Nm``."""
        c = self.coefficients
        kappa, alpha, gamma, Fz, Vx = np.broadcast_arrays(*(np.asarray(v, dtype=float)
                                                            for v in (kappa, alpha, gamma, Fz, Vx)))
        loaded = Fz > 0.0
        s = self._mirror
        # evaluate the unloaded points at Fz0' (finite everywhere) and zero them afterwards
        kappa, alpha, gamma, Fz_l = _limit(_NP, c, kappa, s * alpha, s * gamma, np.where(loaded, Fz, c.Fz0p))
        Fx, Fy, Mz = _combined(_NP, c, kappa, alpha, gamma, Fz_l)
        Mx, My = _moments(_NP, c, Fx, Fy, gamma, Fz_l, Vx)
        names = ("Fx_N", "Fy_N", "Mz_Nm", "Mx_Nm", "My_Nm")
        return {n: np.where(loaded, v, 0.0) for n, v in zip(names, (Fx, s * Fy, s * Mz, s * Mx, My))}

    def _pure(self, which, slip, Fz, gamma):
        c = self.coefficients
        m = _MATH if _is_scalar(slip, Fz, gamma) else _NP
        if m is _NP:
            slip, Fz, gamma = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (slip, Fz, gamma)))
        s = self._mirror
        if which == "x":
            return self._pure_measured(m, c, which, slip, Fz, s * gamma)
        return s * self._pure_measured(m, c, which, s * slip, Fz, s * gamma)

    @staticmethod
    def _pure_measured(m, c, which, slip, Fz, gamma):
        lo, hi = ("KPUMIN", "KPUMAX") if which == "x" else ("ALPMIN", "ALPMAX")
        slip = m.clip(slip, getattr(c, lo), getattr(c, hi))
        gamma = m.clip(gamma, c.CAMMIN, c.CAMMAX)
        Fz = m.minimum(Fz, c.FZMAX)
        dfz = (Fz - c.Fz0p) / c.Fz0p
        if which == "x":
            return _fx0(m, c, slip, Fz, gamma, dfz)[0]
        Fy0, lateral = _fy0(m, c, slip, Fz, gamma, dfz)
        if which == "y":
            return Fy0
        return _mz(m, c, 0.0, slip, gamma, Fz, dfz, 0.0, Fy0, _trail_force(m, c, slip, Fz, gamma, dfz, Fy0), 0.0,
                   lateral)

    def fx_pure(self, kappa, Fz, gamma=0.0):
        """Pure longitudinal force Fx0(kappa, Fz, gamma) [N] (alpha = 0); scalars or arrays, Fz > 0."""
        return self._pure("x", kappa, Fz, gamma)

    def fy_pure(self, alpha, Fz, gamma=0.0):
        """Pure lateral force Fy0(alpha, Fz, gamma) [N] (kappa = 0); scalars or arrays, Fz > 0."""
        return self._pure("y", alpha, Fz, gamma)

    def mz_pure(self, alpha, Fz, gamma=0.0):
        """Pure aligning moment Mz0 = -t Fy0 + Mzr [N m] (kappa = 0); scalars or arrays, Fz > 0."""
        return self._pure("z", alpha, Fz, gamma)

    def slip_stiffness(self, Fz):
        """Kx = dFx0/dkappa at kappa_x = 0 [N]."""
        c = self.coefficients
        m = _MATH if _is_scalar(Fz) else _NP
        return _kx(m, c, Fz, (Fz - c.Fz0p) / c.Fz0p)

    def cornering_stiffness(self, Fz, gamma=0.0):
        """Ky = dFy0/dalpha at alpha_y = 0 [N/rad] (negative: ISO signs; |Ky| is even in camber)."""
        m = _MATH if _is_scalar(Fz, gamma) else _NP
        return _ky(m, self.coefficients, Fz, gamma * self.coefficients.LGAY)

    def relaxation_lengths(self, Fz, gamma=0.0):
        """(sigma_kappa [m], sigma_alpha [m]) at load Fz, held >= SIGMA_FLOOR_M."""
        m = _MATH if _is_scalar(Fz, gamma) else _NP
        return _sigmas(m, self.coefficients, Fz, gamma)

    def slip_rates(self, kappa, alpha, kappa_lag, alpha_lag, Vx, Fz, gamma=0.0):
        """(d kappa'/dt, d alpha'/dt) [1/s, rad/s] of the lagged slips (the ODE1 right-hand side):
        first-order lag over the travelled distance with the relaxation lengths at Fz."""
        m = _MATH if _is_scalar(kappa, alpha, kappa_lag, alpha_lag, Vx, Fz, gamma) else _NP
        sk, sa = _sigmas(m, self.coefficients, Fz, gamma)
        v = m.abs(Vx)
        return v * (kappa - kappa_lag) / sk, v * (alpha - alpha_lag) / sa

    def slip_rates_from_velocities(self, Vsx, Vsy, kappa_lag, alpha_lag, Vx, Fz, gamma=0.0):
        """:meth:`slip_rates` written with the slip velocities of the contact point, finite at Vx = 0:
        Vsx = Vx - Omega*re [m/s] (so |Vx| kappa = -Vsx) and Vsy [m/s] (|Vx| tan alpha = Vsy, taken
        as |Vx| alpha: small slip angles)."""
        m = _MATH if _is_scalar(Vsx, Vsy, kappa_lag, alpha_lag, Vx, Fz, gamma) else _NP
        sk, sa = _sigmas(m, self.coefficients, Fz, gamma)
        v = m.abs(Vx)
        return (-Vsx - v * kappa_lag) / sk, (Vsy - v * alpha_lag) / sa
