"""Quarter-car parameters (``vehicle/quarter_car.toml``), strict like the tyre sets."""
from dataclasses import dataclass, fields

from ..errors import InputError
from ..paths import vehicle_dir
from ._toml import read_toml, take_number
from .damper import DamperCurve, load_damper


@dataclass(frozen=True)
class QuarterCarParams:
    corner_mass_kg: float
    unsprung_mass_kg: float
    rim_mass_kg: float
    tyre_mass_kg: float
    spring_N_per_m: float
    gravity_mps2: float
    damper: DamperCurve
    source_file: str

    @property
    def sprung_mass_kg(self) -> float:
        return self.corner_mass_kg - self.unsprung_mass_kg

    @property
    def wheel_mass_kg(self) -> float:
        return self.rim_mass_kg + self.tyre_mass_kg

    @property
    def hub_mass_kg(self) -> float:
        return self.unsprung_mass_kg - self.wheel_mass_kg


_NUMBERS = [f.name for f in fields(QuarterCarParams) if f.name not in ("damper", "source_file")]


def load_quarter_car(path=None) -> QuarterCarParams:
    path = path or vehicle_dir() / "quarter_car.toml"
    raw = read_toml(path)
    values = raw.get("values")
    if not isinstance(values, dict):
        raise InputError(path, "values", "missing [values] table")
    for key in values:
        if key not in _NUMBERS + ["damper"]:
            raise InputError(path, key, "unknown key")
    out = {}
    for key in _NUMBERS:
        if key not in values:
            raise InputError(path, key, "missing key")
        out[key] = take_number(path, key, values[key], positive=True)
    if "damper" not in values or not isinstance(values["damper"], str):
        raise InputError(path, "damper", "expected the name of a curve in vehicle/dampers/")
    if out["unsprung_mass_kg"] <= out["rim_mass_kg"] + out["tyre_mass_kg"]:
        raise InputError(path, "unsprung_mass_kg", "must exceed rim + tyre mass (the hub has mass too)")
    if out["corner_mass_kg"] <= out["unsprung_mass_kg"]:
        raise InputError(path, "corner_mass_kg", "must exceed the unsprung mass")
    return QuarterCarParams(damper=load_damper(values["damper"]), source_file=str(path), **out)
