"""Reading TYDEX/ADAMS ``.tir`` tyre property files (Magic Formula data) into a read-only, SI object.

Format accepted (the ADAMS/MF-Tyre "TeimOrbit" layout):

* ``[SECTION]`` headers; every key belongs to the section above it;
* ``KEY = value $comment`` lines, the value a number (``1.5``, ``-3.7e-005``, Fortran ``1.0D-3``) or a
  quoted string (``'PAC2002'`` or ``"..."``); keys are case-insensitive and stored upper-case;
* whole-line comments starting with ``$`` or ``!``, blank lines;
* tables: a ``{col1 col2 ...}`` header inside a section followed by rows of numbers (e.g. ``[SHAPE]``).

Strict: anything else on a line, a duplicate section or key, a non-finite number, a missing
``[UNITS]`` entry or an unknown unit is an :class:`~nu_exudyn.errors.InputError` naming the file and the
key (or ``line N`` when the line has no readable key).

Units: the ``[UNITS]`` section (LENGTH, FORCE, ANGLE, MASS, TIME) states the units of the dimensional
entries, which are converted to SI on reading (list in ``_DIMENSIONS``). The Magic Formula coefficients
(P.., Q.., R.., S.., scale factors L..) are dimensionless by definition of the formulae (angles in
radians, loads relative to FNOMIN, lengths relative to UNLOADED_RADIUS) and are taken as written, as
MF-Tyre does. Table rows are kept as written (``[SHAPE]`` is dimensionless). MF 6.1/6.2 files
(FITTYP 61/62) read the same way; their extra dimensional entries -- inflation pressures (force/length^2),
the carcass stiffnesses of ``[STRUCTURAL]``, the belt mass, gravity and the ``FREQ_*`` frequencies -- are
in ``_DIMENSIONS`` too, so that a file written in mm / kN / kg comes out SI.
"""
from dataclasses import dataclass
import hashlib
import math
from pathlib import Path
import re
from types import MappingProxyType
from typing import Mapping

from ..errors import InputError

# factor to SI for each unit name (upper-case) of each [UNITS] entry
_UNIT_FACTORS = {
    "LENGTH": {"METER": 1.0, "METRE": 1.0, "M": 1.0, "MM": 1e-3, "MILLIMETER": 1e-3, "MILLIMETRE": 1e-3,
               "CM": 1e-2, "CENTIMETER": 1e-2, "KM": 1e3, "KILOMETER": 1e3, "IN": 0.0254, "INCH": 0.0254,
               "FOOT": 0.3048, "FT": 0.3048, "MILE": 1609.344},
    "FORCE": {"NEWTON": 1.0, "N": 1.0, "KN": 1e3, "KNEWTON": 1e3, "KILONEWTON": 1e3,
              "POUND_FORCE": 4.4482216152605, "LBF": 4.4482216152605, "KPOUND_FORCE": 4448.2216152605,
              "KG_FORCE": 9.80665, "KGF": 9.80665, "DYNE": 1e-5, "OUNCE_FORCE": 0.27801385095378},
    "ANGLE": {"RADIAN": 1.0, "RADIANS": 1.0, "RAD": 1.0, "DEGREE": math.pi / 180, "DEGREES": math.pi / 180,
              "DEG": math.pi / 180},
    "MASS": {"KG": 1.0, "KILOGRAM": 1.0, "GRAM": 1e-3, "G": 1e-3, "TONNE": 1e3, "POUND_MASS": 0.45359237,
             "LBM": 0.45359237, "KPOUND_MASS": 453.59237, "SLUG": 14.593902937, "OUNCE_MASS": 0.028349523125},
    "TIME": {"SECOND": 1.0, "SECONDS": 1.0, "SEC": 1.0, "S": 1.0, "MILLISECOND": 1e-3, "MILLI": 1e-3,
             "MS": 1e-3, "MINUTE": 60.0, "MIN": 60.0, "HOUR": 3600.0},
}

# exponents (length, force, angle, mass, time) of the dimensional entries; every other number is
# dimensionless
_DIMENSIONS = {
    "UNLOADED_RADIUS": (1, 0, 0, 0, 0), "WIDTH": (1, 0, 0, 0, 0), "RIM_RADIUS": (1, 0, 0, 0, 0),
    "RIM_WIDTH": (1, 0, 0, 0, 0), "BOTTOM_OFFST": (1, 0, 0, 0, 0),
    "LONGVL": (1, 0, 0, 0, -1), "VXLOW": (1, 0, 0, 0, -1),
    "FNOMIN": (0, 1, 0, 0, 0), "FZMIN": (0, 1, 0, 0, 0), "FZMAX": (0, 1, 0, 0, 0),
    "VERTICAL_STIFFNESS": (-1, 1, 0, 0, 0), "BOTTOM_STIFF": (-1, 1, 0, 0, 0),
    "VERTICAL_DAMPING": (-1, 1, 0, 0, 1),
    "ALPMIN": (0, 0, 1, 0, 0), "ALPMAX": (0, 0, 1, 0, 0),
    "CAMMIN": (0, 0, 1, 0, 0), "CAMMAX": (0, 0, 1, 0, 0),
    "MBELT": (0, 0, 0, 1, 0), "MASS": (0, 0, 0, 1, 0),
    "IXX": (2, 0, 0, 1, 0), "IYY": (2, 0, 0, 1, 0), "BELT_IXX": (2, 0, 0, 1, 0), "BELT_IYY": (2, 0, 0, 1, 0),
    # MF 6.1/6.2 entries: pressures, carcass (structural) stiffnesses, belt mass, gravity, frequencies
    "INFLPRES": (-2, 1, 0, 0, 0), "NOMPRES": (-2, 1, 0, 0, 0), "PRESMIN": (-2, 1, 0, 0, 0),
    "PRESMAX": (-2, 1, 0, 0, 0),
    "LONGITUDINAL_STIFFNESS": (-1, 1, 0, 0, 0), "LATERAL_STIFFNESS": (-1, 1, 0, 0, 0),
    "YAW_STIFFNESS": (1, 1, -1, 0, 0), "BELT_MASS": (0, 0, 0, 1, 0), "GRAVITY": (1, 0, 0, 0, -2),
    "FREQ_LONG": (0, 0, 0, 0, -1), "FREQ_LAT": (0, 0, 0, 0, -1), "FREQ_YAW": (0, 0, 0, 0, -1),
    "FREQ_WINDUP": (0, 0, 0, 0, -1), "BOTTOM_TRNSF": (1, 0, 0, 0, 0), "ELLIPS_MAX_STEP": (1, 0, 0, 0, 0),
}
_UNIT_ORDER = ("LENGTH", "FORCE", "ANGLE", "MASS", "TIME")

_SECTION = re.compile(r"^\[([A-Za-z0-9_]+)\]\s*(?:[$!].*)?$")
_KEY_VALUE = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)\s*=\s*(.*)$")
_NUMBER = re.compile(r"^[+-]?(?:\d+\.?\d*|\.\d+)(?:[eEdD][+-]?\d+)?$")


@dataclass(frozen=True)
class TirTable:
    """A ``{col ...}`` table of a section: column names and rows of numbers, as written in the file."""

    columns: tuple
    rows: tuple


@dataclass(frozen=True)
class TirParams:
    """A parsed ``.tir`` file. ``numbers`` are SI (see the module docstring); all mappings read-only."""

    source_file: str
    numbers: Mapping[str, float]
    strings: Mapping[str, str]
    sections: Mapping[str, tuple]
    tables: Mapping[str, TirTable]
    units: Mapping[str, str]
    content_hash: str

    def __contains__(self, key) -> bool:
        return key.upper() in self.numbers or key.upper() in self.strings

    def number(self, key, default=None) -> float:
        """The SI value of ``key``; ``default`` if absent, or an InputError if no default is given."""
        value = self.numbers.get(key.upper())
        if value is not None:
            return value
        if key.upper() in self.strings:
            raise InputError(self.source_file, key, f"expected a number, got {self.strings[key.upper()]!r}")
        if default is None:
            raise InputError(self.source_file, key, "missing coefficient")
        return float(default)

    def string(self, key, default=None) -> str:
        value = self.strings.get(key.upper())
        if value is not None:
            return value
        if key.upper() in self.numbers:
            raise InputError(self.source_file, key, "expected a quoted string, got a number")
        if default is None:
            raise InputError(self.source_file, key, "missing entry")
        return default


def load_tir(path) -> TirParams:
    """Parse the ``.tir`` file at ``path`` (see the module docstring for the rules)."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8", errors="strict")
    except FileNotFoundError:
        raise InputError(path, None, "file not found") from None
    except (UnicodeDecodeError, IsADirectoryError) as exc:
        raise InputError(path, None, f"not a readable text file ({exc.__class__.__name__})") from None
    raw_numbers, strings, sections, tables, unit_entries = _parse(path, text)
    units = _read_units(path, unit_entries, sections)
    numbers = {k: _to_si(units, k, v) for k, v in raw_numbers.items()}
    digest = hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]
    return TirParams(source_file=str(path), numbers=MappingProxyType(numbers),
                     strings=MappingProxyType(strings), sections=MappingProxyType(sections),
                     tables=MappingProxyType(tables),
                     units=MappingProxyType({k: unit_entries[k] for k in _UNIT_ORDER}), content_hash=digest)


def _parse(path, text):
    numbers, strings, sections, tables = {}, {}, {}, {}
    # [UNITS] has its own names: MF 6.x files have MASS there (a unit) and in [INERTIA] (a number)
    unit_entries = {}
    section = None
    table_cols = None
    table_rows = []

    def close_table():
        if table_cols is not None:
            if not table_rows:
                raise InputError(path, section, "table header without rows")
            tables[section] = TirTable(columns=table_cols, rows=tuple(table_rows))

    for lineno, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line or line[0] in "$!":
            continue
        where = f"line {lineno}"
        m = _SECTION.match(line)
        if m:
            close_table()
            table_cols, table_rows = None, []
            section = m.group(1).upper()
            if section in sections:
                raise InputError(path, section, f"{where}: section appears twice")
            sections[section] = ()
            continue
        if section is None:
            raise InputError(path, where, f"entry before the first [SECTION]: {line!r}")
        if line.startswith("{"):
            if not line.endswith("}") or table_cols is not None or sections[section]:
                raise InputError(path, where, f"malformed table header in [{section}]: {line!r}")
            table_cols = tuple(line[1:-1].split())
            if not table_cols:
                raise InputError(path, where, f"empty table header in [{section}]")
            continue
        if table_cols is not None:
            table_rows.append(_table_row(path, where, section, table_cols, line))
            continue
        m = _KEY_VALUE.match(line)
        if not m:
            raise InputError(path, where, f"malformed line in [{section}]: {line!r}")
        key = m.group(1).upper()
        seen = key in unit_entries if section == "UNITS" else key in numbers or key in strings
        if seen:
            raise InputError(path, key, f"{where}: key appears twice")
        value = _value(path, key, m.group(2))
        if section == "UNITS":
            unit_entries[key] = value
        else:
            (strings if isinstance(value, str) else numbers)[key] = value
        sections[section] = sections[section] + (key,)
    close_table()
    return numbers, strings, sections, tables, unit_entries


def _value(path, key, text):
    text = text.strip()
    if text[:1] in ("'", '"'):
        end = text.find(text[0], 1)
        if end < 0:
            raise InputError(path, key, f"unterminated quoted string {text!r}")
        _only_comment_after(path, key, text[end + 1:])
        return text[1:end]
    cut = min((i for i in (text.find("$"), text.find("!")) if i >= 0), default=len(text))
    token, rest = text[:cut].strip(), text[cut:]
    if len(token.split()) > 1:
        raise InputError(path, key, f"unexpected text after the value: {token!r}")
    if not token:
        raise InputError(path, key, "missing value")
    lowered = token.lower()
    if lowered.lstrip("+-") in ("nan", "inf", "infinity"):
        raise InputError(path, key, f"must be finite, got {token!r}")
    if not _NUMBER.match(token):
        raise InputError(path, key, f"expected a number or a quoted string, got {token!r}")
    value = float(token.replace("d", "e").replace("D", "e"))
    if not math.isfinite(value):
        raise InputError(path, key, f"must be finite, got {token!r}")
    return value


def _only_comment_after(path, key, rest):
    rest = rest.strip()
    if rest and rest[0] not in "$!":
        raise InputError(path, key, f"unexpected text after the value: {rest!r}")


def _table_row(path, where, section, cols, line):
    tokens = line.split()
    if len(tokens) != len(cols) or not all(_NUMBER.match(t) for t in tokens):
        raise InputError(path, where, f"[{section}] table row must hold {len(cols)} numbers: {line!r}")
    return tuple(float(t.replace("d", "e").replace("D", "e")) for t in tokens)


def _read_units(path, strings, sections):
    if "UNITS" not in sections:
        raise InputError(path, "UNITS", "missing [UNITS] section")
    factors = {}
    for name in _UNIT_ORDER:
        if name not in sections["UNITS"]:
            raise InputError(path, name, "missing in [UNITS] (a quoted unit name)")
        if not isinstance(strings.get(name), str):
            raise InputError(path, name, "unit must be a quoted name, e.g. 'meter'")
        unit = strings[name].strip().upper()
        if unit not in _UNIT_FACTORS[name]:
            known = ", ".join(sorted(_UNIT_FACTORS[name]))
            raise InputError(path, name, f"unknown unit {strings[name]!r} (known: {known})")
        factors[name] = _UNIT_FACTORS[name][unit]
    return factors


def _to_si(factors, key, value):
    exponents = _DIMENSIONS.get(key)
    if exponents is None:
        return value
    scale = 1.0
    for name, power in zip(_UNIT_ORDER, exponents):
        scale *= factors[name] ** power
    return value * scale
