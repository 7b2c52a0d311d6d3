"""Tyre parameter sets (thesis Appendix C) as frozen dataclasses.

Files live in ``vehicle/tyres/NAME.toml`` with a ``[values]`` table whose keys carry their SI unit.
Loading is strict: an unknown key, a missing key, a wrong type or a non-positive stiffness is an
:class:`~nu_exudyn.errors.InputError` naming the file and the key.
"""
from dataclasses import dataclass, fields
from pathlib import Path
import hashlib

from ..errors import InputError
from ..paths import data_names, find_data
from ._toml import read_toml, take_number, take_number_list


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


def tyre_names() -> list[str]:
    return data_names("tyres", ".toml")


def resolve_tyre_path(name_or_path) -> Path:
    p = Path(name_or_path)
    if p.suffix == ".toml" or p.exists():
        return p
    return find_data("tyres", str(name_or_path), ".toml", "tyre")


def load_tyre(name_or_path="bias_ply") -> TyreParams:
    """Load a tyre set by name (``vehicle/tyres/NAME.toml``) or by path."""
    path = resolve_tyre_path(name_or_path)
    raw = read_toml(path)
    for top in raw:
        if top not in {"description", "source", "values", "rigid_ring"}:
            raise InputError(path, top, "unknown top-level key (allowed: description, source, values, rigid_ring)")
    values = raw.get("values")
    if not isinstance(values, dict):
        raise InputError(path, "values", "missing [values] table")
    for key in values:
        if key not in _VALUE_KEYS:
            raise InputError(path, key, "unknown key")
    for key in sorted(_VALUE_KEYS - _OPTIONAL):
        if key not in values:
            raise InputError(path, key, "missing key")
    out = {}
    for key in _VALUE_KEYS:
        if key not in values:
            out[key] = None
        elif key.startswith("re_table"):
            out[key] = take_number_list(path, key, values[key])
        else:
            out[key] = take_number(path, key, values[key], positive=key in _POSITIVE or key == "re0_m",
                                   non_negative=key in _NON_NEGATIVE or key == "eta")
    _check_rolling_radius(path, out)
    description = raw.get("description", "")
    if not isinstance(description, str):
        raise InputError(path, "description", "expected a string")
    ring = _load_ring(path, raw.get("rigid_ring"), out)
    digest = hashlib.sha256(path.read_bytes()).hexdigest()[:16]
    return TyreParams(name=path.stem, source_file=str(path), description=description,
                      content_hash=digest, rigid_ring=ring, **out)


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
