"""Reading TOML parameter files with errors that name the file and the key; every number is checked
against the physical band of the unit its key names (:mod:`nu_exudyn.params.plausibility`)."""
import math
import tomllib
from pathlib import Path

from ..errors import InputError
from .plausibility import check_band


def read_toml(path: Path) -> dict:
    try:
        with open(path, "rb") as fh:
            return tomllib.load(fh)
    except FileNotFoundError:
        raise InputError(path, None, "file not found") from None
    except tomllib.TOMLDecodeError as exc:
        raise InputError(path, None, f"malformed TOML ({exc})") from None


def take_number(path, key, value, *, positive=False, non_negative=False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(path, key, f"expected a number, got {type(value).__name__} {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise InputError(path, key, f"must be finite, got {value!r}")
    if positive and value <= 0.0:
        raise InputError(path, key, f"must be > 0, got {value!r}")
    if non_negative and value < 0.0:
        raise InputError(path, key, f"must be >= 0, got {value!r}")
    # the unit in the key's name gives a physical band (params.plausibility): a slipped unit stops here
    check_band(path, key, value)
    return value


def take_number_list(path, key, value) -> tuple:
    if not isinstance(value, list) or not value:
        raise InputError(path, key, "expected a non-empty list of numbers")
    return tuple(take_number(path, f"{key}[{i}]", v) for i, v in enumerate(value))
