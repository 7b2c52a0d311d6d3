"""Tyre parameter sets (thesis Appendix C) as frozen dataclasses.

Files live in ``vehicle/tyres/NAME.toml`` with a ``[values]`` table whose keys carry their SI unit.
Loading is strict: an unknown key, a missing key, a wrong type or a non-positive stiffness is an
:class:`~nu_exudyn.errors.InputError` naming the file and the key; so is a value outside its physical
band (:mod:`nu_exudyn.params.plausibility`), checked before anything is simulated.

A Magic Formula property file can be the base of a set (:func:`tyre_values_from_tir`, mapping below and in
``vehicle/tyres/TIR_BASE.md``): either a TOML with ``base_tir = "FILE.tir"`` (path relative to the TOML)
whose ``[values]`` add what a ``.tir`` does not hold (the wheel's spin inertia) and may override any
mapped value, or the ``.tir`` path itself when its ``[INERTIA]`` gives IYY.
"""
from dataclasses import dataclass, fields
from pathlib import Path
import hashlib
import math

from ..errors import InputError
from ..paths import data_names, find_data
from ._toml import read_toml, take_number, take_number_list
from .plausibility import check_tyre


@dataclass(frozen=True)
class RigidRingParams:
    """The ``[rigid_ring]`` block: ring body and in-plane sidewall springs/dampers (SI)."""

    ring_mass_kg: float
    ring_Iyy_kgm2: float
    sidewall_kx_N_per_m: float
    sidewall_kz_N_per_m: float
    sidewall_krot_Nm_per_rad: float
    sidewall_cx_Ns_per_m: float
    sidewall_cz_Ns_per_m: float
    sidewall_crot_Nms_per_rad: float


@dataclass(frozen=True)
class TyreParams:
    """One tyre parameter set. All values SI; see the source file for the table each value cites."""

    name: str
    source_file: str
    description: str
    Fz0_N: float
    CFkappa_N: float
    CFx_N_per_m: float
    CFz_N_per_m: float
    Fr0_N: float
    Ar: float
    rf0_m: float
    r0_m: float
    re0_m: float | None
    eta: float | None
    re_table_rho_m: tuple | None
    re_table_re_m: tuple | None
    Iw_nonuniformity_kgm2: float
    Iw_axle_height_kgm2: float
    CFza_N_per_m: float
    rc_m: float
    content_hash: str
    rigid_ring: RigidRingParams | None = None

    @property
    def sigma_kappa_m(self) -> float:
        """Longitudinal relaxation length sigma_kappa = CFkappa / CFx (Table C.1)."""
        return self.CFkappa_N / self.CFx_N_per_m

    @property
    def rho0_m(self) -> float:
        """Nominal radial deflection rho0 = Fz0 / CFz (Table C.1)."""
        return self.Fz0_N / self.CFz_N_per_m

    @property
    def axle_height_m(self) -> float:
        """Loaded radius that gives the mean load Fz0: rf0 - rho0 (the choice documented in the files)."""
        return self.rf0_m - self.rho0_m

    @property
    def uses_re_table(self) -> bool:
        return self.re_table_rho_m is not None


_POSITIVE = {"Fz0_N", "CFkappa_N", "CFx_N_per_m", "CFz_N_per_m", "rf0_m", "r0_m",
             "Iw_nonuniformity_kgm2", "Iw_axle_height_kgm2"}
_NON_NEGATIVE = {"Fr0_N", "Ar", "CFza_N_per_m", "rc_m"}
_OPTIONAL = {"re0_m", "eta", "re_table_rho_m", "re_table_re_m"}
_META = {"name", "source_file", "description", "content_hash", "rigid_ring"}
_RING_KEYS = [f.name for f in fields(RigidRingParams)]
_VALUE_KEYS = {f.name for f in fields(TyreParams)} - _META


_TOP_KEYS = ("description", "source", "values", "rigid_ring", "base_tir")


def tyre_names() -> list[str]:
    return data_names("tyres", ".toml")


def resolve_tyre_path(name_or_path) -> Path:
    p = Path(name_or_path)
    if p.suffix in (".toml", ".tir") or p.exists():
        return p
    return find_data("tyres", str(name_or_path), ".toml", "tyre")


def tyre_files(name_or_path="bias_ply") -> tuple:
    """The files a tyre set reads: its TOML (or ``.tir``) and the ``base_tir`` it names, if any."""
    path = resolve_tyre_path(name_or_path)
    if path.suffix == ".tir":
        return (path,)
    base = read_toml(path).get("base_tir")
    return (path,) if not isinstance(base, str) else (path, path.parent / base)


def load_tyre(name_or_path="bias_ply") -> TyreParams:
    """Load a tyre set by name (``vehicle/tyres/NAME.toml``) or by path (a ``.toml`` or a ``.tir``); a
    loaded TyreParams is returned as it is (callers pass the tyre through, never its name to reload)."""
    if isinstance(name_or_path, TyreParams):
        return name_or_path
    path = resolve_tyre_path(name_or_path)
    if path.suffix == ".tir":
        values = tyre_values_from_tir(path, need_inertia=True)
        try:
            return _assemble(path, values, f"from {path.name}", None, path.read_bytes())
        except InputError as exc:
            # name the file's own entry beside the thesis parameter it maps to
            raise InputError(path, f"{_TIR_KEYS.get(exc.field, exc.field)} (as {exc.field})", exc.message) from None
    raw = read_toml(path)
    for top in raw:
        if top not in _TOP_KEYS:
            raise InputError(path, top, f"unknown top-level key (allowed: {', '.join(_TOP_KEYS)})")
    values = raw.get("values")
    if not isinstance(values, dict):
        raise InputError(path, "values", "missing [values] table")
    for key in values:
        if key not in _VALUE_KEYS:
            raise InputError(path, key, "unknown key")
    base, extra = {}, b""
    if "base_tir" in raw:
        if not isinstance(raw["base_tir"], str) or not raw["base_tir"]:
            raise InputError(path, "base_tir", "expected the path of a .tir file (relative to this file)")
        tir_path = path.parent / raw["base_tir"]
        base = tyre_values_from_tir(tir_path, need_inertia=False)
        extra = tir_path.read_bytes()
    for key in sorted(_VALUE_KEYS - _OPTIONAL):
        if key not in values and key not in base:
            raise InputError(path, key, "missing key" + (f" (not mapped from {raw['base_tir']})" if base else ""))
    out = dict(base) if base else {}
    for key in _VALUE_KEYS:
        if key not in values:
            out.setdefault(key, None)
        elif key.startswith("re_table"):
            out[key] = take_number_list(path, key, values[key])
        else:
            out[key] = take_number(path, key, values[key], positive=key in _POSITIVE or key == "re0_m",
                                   non_negative=key in _NON_NEGATIVE or key == "eta")
    description = raw.get("description", "")
    if not isinstance(description, str):
        raise InputError(path, "description", "expected a string")
    return _assemble(path, out, description, raw.get("rigid_ring"), path.read_bytes() + extra)


def _assemble(path, out, description, ring_block, content) -> TyreParams:
    _check_rolling_radius(path, out)
    check_tyre(path, out)
    ring = _load_ring(path, ring_block, out)
    digest = hashlib.sha256(content).hexdigest()[:16]
    return TyreParams(name=path.stem, source_file=str(path), description=description,
                      content_hash=digest, rigid_ring=ring, **out)


def tyre_values_from_tir(path, need_inertia=False) -> dict:
    """TyreParams values mapped from a Magic Formula ``.tir`` (PAC2002, MF 6.1, MF 6.2), SI.

    The mapping (one line each; ``Fz0`` the nominal load, all Magic Formula quantities at Fz = Fz0,
    zero slip and camber, the file's inflation pressure):

    * ``Fz0_N`` = FNOMIN * LFZO, the scaled nominal load the MF coefficients are normalised with;
    * ``rf0_m`` = UNLOADED_RADIUS, the free radius;
    * ``CFz_N_per_m`` = VERTICAL_STIFFNESS, the linear radial stiffness (MF 6.x's Q_FZ2 curvature and
      the bottoming are not carried: the thesis's contact is linear in the deflection, eq. 4.12);
    * ``r0_m`` = UNLOADED_RADIUS - Fz0/CFz, the loaded radius at Fz0 (documentation, as in the thesis sets);
    * ``CFkappa_N`` = Kx(Fz0), the longitudinal slip stiffness of the file;
    * ``CFx_N_per_m`` = Kx(Fz0)/sigma_kappa(Fz0), so that the thesis's relaxation length CFkappa/CFx is the
      file's: MF 6.x sigma_kappa = Kx/LONGITUDINAL_STIFFNESS (so CFx is the carcass stiffness itself),
      PAC2002 sigma_kappa from PTX1-PTX3;
    * ``re0_m``, ``eta``: the MF effective rolling radius re = R0 - rho_Fz0 (DREFF atan(BREFF rho/rho_Fz0)
      + FREFF rho/rho_Fz0), rho_Fz0 = Fz0/CFz, linearised at rho = rho_Fz0 for eq. 4.19: re0 =
      R0 - rho_Fz0 (DREFF atan(BREFF) + FREFF), eta = DREFF BREFF/(1 + BREFF^2) + FREFF;
    * ``Fr0_N`` = QSY1 * Fz0 and ``Ar`` = QSY1 (rolling resistance My = -R0 Fz QSY1; read, not used);
    * ``Iw_nonuniformity_kgm2`` = ``Iw_axle_height_kgm2`` = IYY of ``[INERTIA]`` when ``need_inertia``
      (a ``.tir`` loaded directly: the tyre's own spin inertia, without the rim; a TOML with
      ``base_tir`` gives the wheel's instead);
    * ``CFza_N_per_m`` = ``rc_m`` = 0: a property file describes a uniform tyre; the non-uniformity comes
      from the catalogue or the TOML.
    """
    # the one Magic Formula implementation gives Kx and sigma_kappa (imported here: models imports params)
    from ..models.magic_formula import MagicFormulaTyre
    from .tir import load_tir

    tir = load_tir(path)
    mf = MagicFormulaTyre(tir)
    fz0 = mf.nominal_load_N
    cfz = tir.number("VERTICAL_STIFFNESS")
    r0 = tir.number("UNLOADED_RADIUS")
    if cfz <= 0.0:
        raise InputError(tir.source_file, "VERTICAL_STIFFNESS", f"must be > 0, got {cfz!r}")
    kx = mf.slip_stiffness(fz0)
    sigma_kappa = mf.relaxation_lengths(fz0)[0]
    rho = fz0 / cfz
    b, d, f = (tir.number(k) for k in ("BREFF", "DREFF", "FREFF"))
    qsy1 = tir.number("QSY1", 0.0)
    out = {"Fz0_N": fz0, "rf0_m": r0, "CFz_N_per_m": cfz, "r0_m": r0 - rho, "CFkappa_N": kx,
           "CFx_N_per_m": kx / sigma_kappa, "re0_m": r0 - rho * (d * math.atan(b) + f),
           "eta": d * b / (1.0 + b * b) + f, "Fr0_N": qsy1 * fz0, "Ar": qsy1,
           "CFza_N_per_m": 0.0, "rc_m": 0.0, "re_table_rho_m": None, "re_table_re_m": None}
    if need_inertia:
        if "IYY" not in tir:
            raise InputError(tir.source_file, "IYY", "no wheel spin inertia in [INERTIA]: write a TOML with "
                             "base_tir = '<this file>' and Iw_nonuniformity_kgm2 / Iw_axle_height_kgm2 in [values]")
        out["Iw_nonuniformity_kgm2"] = out["Iw_axle_height_kgm2"] = tir.number("IYY")
    for key, value in out.items():
        if value is not None and not math.isfinite(value):
            raise InputError(tir.source_file, _TIR_KEYS.get(key, key), f"maps to {key} = {value!r}")
    return out


# the .tir entry each mapped value comes from, to name it in an error about a .tir loaded directly
_TIR_KEYS = {"Fz0_N": "FNOMIN", "rf0_m": "UNLOADED_RADIUS", "CFz_N_per_m": "VERTICAL_STIFFNESS",
             "CFkappa_N": "PKX1", "CFx_N_per_m": "LONGITUDINAL_STIFFNESS", "re0_m": "DREFF", "eta": "BREFF",
             "Iw_nonuniformity_kgm2": "IYY", "Iw_axle_height_kgm2": "IYY"}


def _load_ring(path, block, values):
    if block is None:
        return None
    if not isinstance(block, dict):
        raise InputError(path, "rigid_ring", "expected a table")
    for key in block:
        if key not in _RING_KEYS:
            raise InputError(path, f"rigid_ring.{key}", "unknown key")
    ring = {}
    for key in _RING_KEYS:
        if key not in block:
            raise InputError(path, f"rigid_ring.{key}", "missing key")
        ring[key] = take_number(path, f"rigid_ring.{key}", block[key], positive=True)
    ring = RigidRingParams(**ring)
    # the residual contact stiffness must stay positive: sidewalls stiffer than the whole tyre
    if ring.sidewall_kz_N_per_m <= values["CFz_N_per_m"]:
        raise InputError(path, "rigid_ring.sidewall_kz_N_per_m", "must exceed CFz_N_per_m (series stiffness)")
    if ring.sidewall_kx_N_per_m <= values["CFx_N_per_m"]:
        raise InputError(path, "rigid_ring.sidewall_kx_N_per_m", "must exceed CFx_N_per_m (series stiffness)")
    if ring.ring_Iyy_kgm2 >= min(values["Iw_nonuniformity_kgm2"], values["Iw_axle_height_kgm2"]):
        raise InputError(path, "rigid_ring.ring_Iyy_kgm2", "must be smaller than the wheel's Iw")
    return ring


def _check_rolling_radius(path, v):
    has_linear = v["re0_m"] is not None and v["eta"] is not None
    has_table = v["re_table_rho_m"] is not None or v["re_table_re_m"] is not None
    if not has_linear and not has_table:
        raise InputError(path, "re0_m", "need either re0_m and eta (eq. 4.19) or re_table_rho_m and re_table_re_m")
    if has_table:
        rho, re = v["re_table_rho_m"], v["re_table_re_m"]
        if rho is None or re is None:
            raise InputError(path, "re_table_re_m" if re is None else "re_table_rho_m",
                             "the re(rho) table needs both re_table_rho_m and re_table_re_m")
        if len(rho) != len(re) or len(rho) < 2:
            raise InputError(path, "re_table_re_m", "re_table_rho_m and re_table_re_m need the same length >= 2")
        if any(b <= a for a, b in zip(rho, rho[1:])):
            raise InputError(path, "re_table_rho_m", "deflections must increase strictly")
        if any(r <= 0 for r in re):
            raise InputError(path, "re_table_re_m", "radii must be > 0")
