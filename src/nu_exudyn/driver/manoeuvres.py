"""Manoeuvres as data: ``vehicle/manoeuvres/NAME.toml`` -> a frozen, hashable :class:`Manoeuvre`.

A file holds the test's identity (``name``, ``title``, ``standard``, ``source``), how it is driven
(``steering_mode``, ``cruise_control``, ``duration_s``), a ``[conditions]``
table of the standard's numbers and up to three input channels ``[steering_wheel]``, ``[drive_torque]``,
``[brake_torque]``, plus a ``[path]`` for closed-loop steering.

How the channels combine (what a rig should do):

* ``steering_mode``: ``open_loop`` drives the steering wheel with the ``steering_wheel`` signal;
  ``path`` steers with the path follower on ``[path]`` throughout; ``path_then_hold`` follows the path
  until ``conditions.event_s`` and then holds the steering wheel where it was (ISO 7975, ISO 9816).
* ``cruise_control = true``: a speed PID holds ``speed_mps`` (or the step's speed) by setting the drive
  torque, until ``conditions.event_s`` if there is one; the ``drive_torque`` signal applies when the
  cruise control is off (from ``event_s`` on, or throughout with ``cruise_control = false``).
* ``brake_torque``: the total brake moment (all wheels), always applied.

Every condition key ends in its unit; ``_kmh`` and ``_deg`` (``_deg_per_s``) are converted to SI on
reading (``speed_kmh = 100`` becomes ``speed_mps``), the SI suffixes are kept. A channel table has a
``unit`` (``deg`` | ``rad`` for the steering wheel, ``Nm`` | ``kNm`` for torques) and a signal: ``kind`` =
constant | step | ramp | sine | random | table | sum (``terms`` = a list of signal tables). Values in the
channel's unit: ``value``, ``amplitude``, ``offset``, ``rate_per_s``, ``rms``, ``peak``; times in s,
frequencies in Hz, ``phase_deg``; ``table`` reads ``file`` (relative to the TOML; columns ``time_s``
and ``column``, in the channel's unit). Anything unknown, missing, mistyped or non-finite is an
:class:`~nu_exudyn.errors.InputError` naming the file and the dotted key.
"""
import hashlib
import math
from dataclasses import dataclass, replace
from pathlib import Path

from ..errors import InputError
from ..params._toml import read_toml, take_number
from ..paths import vehicle_dir
from .inputs import (BandLimitedRandom, Constant, DriverInputs, Ramp, Sine, Step, Sum, Tabulated)
from .paths import Circle, iso3888_1_path

CHANNELS = {"steering_wheel": ("steering_wheel_rad", {"deg": math.pi / 180.0, "rad": 1.0}),
            "drive_torque": ("drive_torque_Nm", {"Nm": 1.0, "kNm": 1000.0}),
            "brake_torque": ("brake_torque_Nm", {"Nm": 1.0, "kNm": 1000.0})}

#: condition-key suffix -> (SI suffix, factor); suffixes not listed here are refused
_CONVERT = {"_kmh": ("_mps", 1.0 / 3.6), "_deg_per_s": ("_rad_per_s", math.pi / 180.0),
            "_deg": ("_rad", math.pi / 180.0)}
_SI_SUFFIXES = ("_m", "_s", "_mps", "_mps2", "_rad", "_rad_per_s", "_Nm", "_N", "_hz", "_kg", "_m2",
                "_kg_per_m3", "_count", "_ratio", "_rad_per_m_s")

STEERING_MODES = ("open_loop", "path", "path_then_hold")
_VALUE_FIELDS = {"value", "amplitude", "offset", "rate_per_s", "rms", "peak"}
_KINDS = {
    "constant": (Constant, {"value"}, set()),
    "step": (Step, {"amplitude"}, {"t_start_s", "ramp_time_s", "offset"}),
    "ramp": (Ramp, {"rate_per_s"}, {"t_start_s", "duration_s", "offset"}),
    "sine": (Sine, {"amplitude", "frequency_hz"}, {"t_start_s", "periods", "phase_deg", "offset"}),
    "random": (BandLimitedRandom, {"f_low_hz", "f_high_hz", "duration_s", "seed"},
               {"rms", "peak", "t_start_s", "fade_s", "period_s", "fade_out_s"}),
}
_TOP = {"name", "title", "standard", "source", "steering_mode", "cruise_control", "duration_s",
        "conditions", "path", "description", *CHANNELS}


@dataclass(frozen=True)
class Manoeuvre:
    name: str
    title: str
    standard: str
    source: str
    steering_mode: str          # "open_loop" | "path" | "path_then_hold" (see the module docstring)
    cruise_control: bool
    duration_s: float
    conditions: tuple           # ((key, value), ...) in SI; value a float or a tuple of floats
    inputs: DriverInputs
    path: object = None         # Circle | Polyline | None
    description: str = ""
    file: str = ""

    def condition(self, key, default=KeyError):
        for k, v in self.conditions:
            if k == key:
                return v
        if default is KeyError:
            raise InputError(self.file or self.name, f"conditions.{key}", "missing")
        return default

    @property
    def speed_mps(self):
        """The test speed (``conditions.speed_kmh``), None where the speeds are stepped."""
        return self.condition("speed_mps", None)

    def speeds_mps(self) -> tuple:
        """Speeds of a constant-radius test, sqrt(a_y R) for each a_y step
        (``lateral_acceleration_steps_mps2``) or for its one ``lateral_acceleration_mps2``; else (speed,)."""
        steps = self.condition("lateral_acceleration_steps_mps2", None)
        if steps is None:
            single = self.condition("lateral_acceleration_mps2", None)
            if single is None:
                return (self.speed_mps,)
            steps = (single,)
        radius = self.condition("radius_m")
        return tuple(math.sqrt(a * radius) for a in steps)

    def digest(self) -> str:
        """A content hash (sha256 of the repr: every field, signals and path included) for cache keys."""
        return hashlib.sha256(repr(self).encode()).hexdigest()[:16]

    def with_inputs(self, **channels) -> "Manoeuvre":
        """A copy with some channels replaced, e.g. ``brake_torque_Nm=Step(3000.0, 2.0, 0.2)``."""
        return replace(self, inputs=replace(self.inputs, **channels))


def manoeuvre_dir() -> Path:
    return vehicle_dir() / "manoeuvres"


def manoeuvre_names() -> list:
    return sorted(p.stem for p in manoeuvre_dir().glob("*.toml"))


def load_manoeuvre(name_or_path) -> Manoeuvre:
    """A manoeuvre by catalogue name (``vehicle/manoeuvres/NAME.toml``) or by path."""
    p = Path(name_or_path)
    if p.suffix != ".toml":
        p = manoeuvre_dir() / f"{name_or_path}.toml"
        if not p.exists():
            raise InputError(name_or_path, "manoeuvre", f"unknown manoeuvre; known: {', '.join(manoeuvre_names())}")
    return manoeuvre_from_dict(read_toml(p), source=p)


def _text(src, data, key, default=None):
    v = data.get(key, default)
    if v is None:
        raise InputError(src, key, "missing")
    if not isinstance(v, str):
        raise InputError(src, key, f"expected a string, got {type(v).__name__}")
    return v


def manoeuvre_from_dict(data: dict, source="manoeuvre") -> Manoeuvre:
    src = str(source)
    for key in data:
        if key not in _TOP:
            raise InputError(src, key, f"unknown key; expected one of {', '.join(sorted(_TOP))}")
    mode = _text(src, data, "steering_mode", "open_loop")
    if mode not in STEERING_MODES:
        raise InputError(src, "steering_mode", f"must be one of {', '.join(STEERING_MODES)}, got {mode!r}")
    cruise = data.get("cruise_control", False)
    if not isinstance(cruise, bool):
        raise InputError(src, "cruise_control", f"expected true or false, got {cruise!r}")
    conditions = _conditions(src, data.get("conditions", {}))
    base = Path(source).parent if isinstance(source, Path) else Path(".")
    channels = {}
    for table, (field_name, units) in CHANNELS.items():
        if table in data:
            channels[field_name] = _channel(src, table, data[table], units, base)
    path = _path(src, data["path"]) if "path" in data else None
    if mode != "open_loop" and path is None:
        raise InputError(src, "path", f"steering_mode = {mode!r} needs a [path] table")
    if mode == "path_then_hold" and not any(k == "event_s" for k, _ in conditions):
        raise InputError(src, "conditions.event_s", "steering_mode = 'path_then_hold' needs the event time")
    if mode == "open_loop" and "steering_wheel" not in data:
        raise InputError(src, "steering_wheel", "steering_mode = 'open_loop' needs a [steering_wheel] table")
    return Manoeuvre(name=_text(src, data, "name"), title=_text(src, data, "title"),
                     standard=_text(src, data, "standard"), source=_text(src, data, "source"),
                     steering_mode=mode, cruise_control=cruise,
                     duration_s=take_number(src, "duration_s", data.get("duration_s"), positive=True),
                     conditions=conditions, inputs=DriverInputs(**channels), path=path,
                     description=_text(src, data, "description", ""), file=src)


def _conditions(src, table) -> tuple:
    if not isinstance(table, dict):
        raise InputError(src, "conditions", "expected a table")
    out = []
    for key, value in table.items():
        where = f"conditions.{key}"
        si_key, factor = _si_key(src, where, key)
        if isinstance(value, list):
            if not value:
                raise InputError(src, where, "empty list")
            out.append((si_key, tuple(take_number(src, f"{where}[{i}]", v) * factor for i, v in enumerate(value))))
        else:
            out.append((si_key, take_number(src, where, value) * factor))
    return tuple(out)


def _si_key(src, where, key):
    for suffix, (si, factor) in _CONVERT.items():
        if key.endswith(suffix):
            return key[: -len(suffix)] + si, factor
    if key.endswith(_SI_SUFFIXES):
        return key, 1.0
    raise InputError(src, where, "key must end in its unit (" + ", ".join(_SI_SUFFIXES + tuple(_CONVERT)) + ")")


def _channel(src, name, table, units, base):
    if not isinstance(table, dict):
        raise InputError(src, name, "expected a table")
    unit = table.get("unit")
    if unit not in units:
        raise InputError(src, f"{name}.unit", f"must be one of {', '.join(units)}, got {unit!r}")
    body = {k: v for k, v in table.items() if k != "unit"}
    return _signal(src, name, body, units[unit], base)


def _signal(src, where, table, scale, base):
    if not isinstance(table, dict):
        raise InputError(src, where, "expected a table")
    kind = table.get("kind")
    if kind == "sum":
        _only(src, where, table, {"kind", "terms"})
        terms = table.get("terms")
        if not isinstance(terms, list) or not terms:
            raise InputError(src, f"{where}.terms", "expected a non-empty list of signal tables")
        return Sum(tuple(_signal(src, f"{where}.terms[{i}]", t, scale, base) for i, t in enumerate(terms)))
    if kind == "table":
        _only(src, where, table, {"kind", "file", "column", "time_column"})
        file = _text(src, table, "file")
        return Tabulated.from_csv(base / file, column=table.get("column"),
                                  time_column=table.get("time_column", "time_s"), scale=scale)
    if kind not in _KINDS:
        raise InputError(src, f"{where}.kind", f"must be one of {', '.join(sorted([*_KINDS, 'sum', 'table']))}, "
                         f"got {kind!r}")
    cls, required, optional = _KINDS[kind]
    _only(src, where, table, {"kind"} | required | optional)
    kwargs = {}
    for key in required | optional:
        if key not in table:
            if key in required:
                raise InputError(src, f"{where}.{key}", "missing")
            continue
        value = table[key]
        if key == "seed":
            if isinstance(value, bool) or not isinstance(value, int):
                raise InputError(src, f"{where}.seed", f"expected an integer, got {value!r}")
            kwargs["seed"] = value
            continue
        number = take_number(src, f"{where}.{key}", value)
        if key == "phase_deg":
            kwargs["phase_rad"] = math.radians(number)
        else:
            kwargs[key] = number * scale if key in _VALUE_FIELDS else number
    try:
        return cls(**kwargs)
    except InputError as exc:
        raise InputError(src, f"{where}.{exc.field}", exc.message) from None


def _only(src, where, table, allowed):
    for key in table:
        if key not in allowed:
            raise InputError(src, f"{where}.{key}", f"unknown key; expected one of {', '.join(sorted(allowed))}")


def _path(src, table):
    if not isinstance(table, dict):
        raise InputError(src, "path", "expected a table")
    kind = table.get("kind")
    if kind == "circle":
        _only(src, "path", table, {"kind", "radius_m", "direction"})
        direction = table.get("direction", 1)
        if direction not in (1, -1) or isinstance(direction, bool):
            raise InputError(src, "path.direction", f"must be 1 (left) or -1 (right), got {direction!r}")
        return Circle.through_origin(take_number(src, "path.radius_m", table.get("radius_m"), positive=True),
                                     direction)
    if kind == "iso3888_1":
        _only(src, "path", table, {"kind", "vehicle_width_m", "lateral_offset_m", "run_in_m"})
        return iso3888_1_path(
            take_number(src, "path.vehicle_width_m", table.get("vehicle_width_m"), positive=True),
            lateral_offset_m=take_number(src, "path.lateral_offset_m", table.get("lateral_offset_m", 3.5)),
            run_in_m=take_number(src, "path.run_in_m", table.get("run_in_m", 50.0), non_negative=True))
    raise InputError(src, "path.kind", f"must be 'circle' or 'iso3888_1', got {kind!r}")
