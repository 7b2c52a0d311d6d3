"""Full-vehicle parameter data (thesis Appendix A, Tables A.1-A.7) as frozen dataclasses.

The file is ``vehicle/bmw_e39.toml``. Frame: ISO 8855, origin at road level under the front-axle centre,
x forward, y left, z up; hardpoints are given for the left side and mirrored (y -> -y) for the right.

Loading is strict: an unknown or missing key, a wrong type, a non-finite number, a non-positive mass or
rate, a missing hardpoint or a bushing matrix that is not symmetric positive semi-definite is an
:class:`~nu_exudyn.errors.InputError` naming the file and the dotted key (``front.hardpoints_m.strut_top``).
Each dataclass field says in its metadata how it is validated; the reader below walks those fields, so
adding a parameter is one line here and one line in the data file.
"""
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
import hashlib

import numpy as np

from ..errors import InputError
from ..paths import vehicle_dir
from ._toml import read_toml, take_number

#: hardpoints every template needs (left side); the builders use exactly these names
FRONT_HARDPOINTS = ("strut_top", "lca_front", "lca_rear", "ball_joint", "strut_lower",
                    "tierod_outer", "tierod_inner", "wheel_centre")
REAR_HARDPOINTS = ("lca_front_inner", "lca_rear_inner", "lca_outer_front", "lca_outer_rear",
                   "integral_link_upper", "rear_link_inner", "rear_link_outer", "leading_link_inner",
                   "leading_link_outer", "damper_top", "damper_lower", "wheel_centre")
_AXES = ("x", "y", "z")
_PSD_RTOL = 1e-9


def _f(kind, **extra):
    """A dataclass field validated as ``kind``: pos | nonneg | num | share | vec3 | vec3pos | str | table."""
    return field(metadata={"kind": kind, **extra})


@dataclass(frozen=True)
class Hardpoints:
    """Left-side points [m]; ``right(name)`` is the mirror image y -> -y (Appendix A)."""

    names: tuple
    coords: tuple

    def left(self, name) -> np.ndarray:
        return np.array(self.coords[self.names.index(name)], float)

    def right(self, name) -> np.ndarray:
        return self.left(name) * np.array([1.0, -1.0, 1.0])

    def side(self, name, side: int) -> np.ndarray:
        """side = +1 left, -1 right."""
        return self.left(name) if side > 0 else self.right(name)


@dataclass(frozen=True)
class Bushing:
    """6x6 stiffness and damping of a rubber bushing, rows [x, y, z, rx, ry, rz] in world axes."""

    stiffness: tuple = _f("matrix6")
    damping: tuple = _f("matrix6")

    def stiffness_matrix(self) -> np.ndarray:
        return np.array(self.stiffness, float)

    def damping_matrix(self) -> np.ndarray:
        return np.array(self.damping, float)


@dataclass(frozen=True)
class AxisMount:
    """Compliant translational DOFs of a link's chassis end (Table A.7); unlisted axes are rigid."""

    axes: tuple = _f("axes")
    stiffness_N_per_m: tuple = _f("rates")
    damping_Ns_per_m: tuple = _f("rates", non_negative=True)

    def compliance_matrix(self) -> np.ndarray:
        """3x3 world compliance [m/N]; zero on the rigid axes."""
        c = np.zeros((3, 3))
        for ax, k in zip(self.axes, self.stiffness_N_per_m):
            i = _AXES.index(ax)
            c[i, i] = 1.0 / k
        return c

    def damping_matrix(self) -> np.ndarray:
        d = np.zeros((3, 3))
        for ax, c in zip(self.axes, self.damping_Ns_per_m):
            i = _AXES.index(ax)
            d[i, i] = c
        return d


@dataclass(frozen=True)
class GlobalData:
    gross_vehicle_mass_kg: float = _f("pos")
    max_vehicle_mass_kg: float = _f("pos")
    length_m: float = _f("pos")
    width_m: float = _f("pos")
    height_m: float = _f("pos")
    wheelbase_m: float = _f("pos")
    track_front_m: float = _f("pos")
    track_rear_m: float = _f("pos")
    engine_power_W: float = _f("pos")
    engine_power_speed_rpm: float = _f("pos")
    engine_torque_Nm: float = _f("pos")
    engine_torque_speed_rpm: float = _f("pos")
    first_gear_ratio: float = _f("pos")
    top_gear_ratio: float = _f("pos")
    max_brake_torque_Nm: float = _f("pos")
    brake_front_share: float = _f("share")
    steer_ratio: float = _f("pos")


@dataclass(frozen=True)
class WheelData:
    rim_mass_kg: float = _f("pos")
    rim_Ixx_kgm2: float = _f("pos")
    rim_Iyy_kgm2: float = _f("pos")
    tyre_mass_kg: float = _f("nonneg")
    loaded_radius_m: float = _f("pos")
    tyre_width_m: float = _f("pos")

    @property
    def mass_kg(self) -> float:
        return self.rim_mass_kg + self.tyre_mass_kg


@dataclass(frozen=True)
class MassCase:
    """One load case (Table A.2 unloaded, Table A.4 loaded); body inertia about its CoG, world axes."""

    corner_mass_fl_kg: float = _f("pos")
    corner_mass_fr_kg: float = _f("pos")
    corner_mass_rl_kg: float = _f("pos")
    corner_mass_rr_kg: float = _f("pos")
    total_mass_kg: float = _f("pos")
    unsprung_mass_front_kg: float = _f("pos")
    unsprung_mass_rear_kg: float = _f("pos")
    body_mass_kg: float = _f("pos")
    body_inertia_kgm2: tuple = _f("vec3pos")
    body_cog_m: tuple = _f("vec3")

    @property
    def corner_masses_kg(self) -> dict:
        return {"fl": self.corner_mass_fl_kg, "fr": self.corner_mass_fr_kg,
                "rl": self.corner_mass_rl_kg, "rr": self.corner_mass_rr_kg}


@dataclass(frozen=True)
class FrontAlignment:
    axle_centre_m: tuple = _f("vec3")
    track_m: float = _f("pos")
    kingpin_inclination_deg: float = _f("num")
    caster_deg: float = _f("num")
    camber_deg: float = _f("num")
    toe_deg: float = _f("num")
    scrub_radius_m: float = _f("num")
    mechanical_trail_m: float = _f("num")
    wheel_centre_offset_m: float = _f("num")
    roll_centre_height_m: float = _f("num")


@dataclass(frozen=True)
class RearAlignment:
    axle_centre_m: tuple = _f("vec3")
    track_m: float = _f("pos")
    camber_deg: float = _f("num")
    toe_deg: float = _f("num")


@dataclass(frozen=True)
class FrontBodies:
    subframe_mass_kg: float = _f("pos")
    subframe_cog_m: tuple = _f("vec3")
    hub_mass_kg: float = _f("pos")
    hub_inertia_kgm2: tuple = _f("vec3pos")
    link_mass_kg: float = _f("pos")
    link_inertia_kgm2: tuple = _f("vec3pos")


@dataclass(frozen=True)
class RearBodies:
    subframe_mass_kg: float = _f("pos")
    subframe_cog_m: tuple = _f("vec3")
    lca_mass_kg: float = _f("pos")
    hub_mass_kg: float = _f("pos")
    hub_inertia_kgm2: tuple = _f("vec3pos")
    link_mass_kg: float = _f("pos")
    link_inertia_kgm2: tuple = _f("vec3pos")


@dataclass(frozen=True)
class Springs:
    spring_rate_N_per_m: float = _f("pos")
    arb_rate_N_per_m: float = _f("nonneg")
    damper: str = _f("str")


def _tuning_class(axle, names):
    @dataclass(frozen=True)
    class Tuning:
        """Values found by the K&C tuning (``nu_exudyn.vehicle.tuning``), replacing the tabled ones when
        the vehicle is loaded with ``tuned=True``; a field left out keeps its tabled value."""

        targets: tuple = _f("names")
        bushing_diag_N_per_m: tuple = _f("vec3pos", optional=True)
        spring_rate_N_per_m: float = _f("pos", optional=True)
        arb_rate_N_per_m: float = _f("nonneg", optional=True)
        steering_compliance_rate_rack_N_per_m: float = _f("pos", optional=True)   # front only
        pinion_radius_m: float = _f("pos", optional=True)                         # front only
        rear_link_stiffness_N_per_m: tuple = _f("rates", optional=True)           # rear only
        leading_link_stiffness_N_per_m: tuple = _f("rates", optional=True)        # rear only
        hardpoints: Hardpoints = _f("points", names=names, key="hardpoints_m", partial=True, optional=True)

    Tuning.__name__ = Tuning.__qualname__ = f"{axle}Tuning"
    return Tuning


FrontTuning = _tuning_class("Front", FRONT_HARDPOINTS)
RearTuning = _tuning_class("Rear", REAR_HARDPOINTS)


@dataclass(frozen=True)
class McPhersonParams:
    alignment: FrontAlignment = _f("table", cls=FrontAlignment)
    hardpoints: Hardpoints = _f("points", names=FRONT_HARDPOINTS, key="hardpoints_m")
    bodies: FrontBodies = _f("table", cls=FrontBodies)
    springs: Springs = _f("table", cls=Springs)
    bushing: Bushing = _f("table", cls=Bushing, key="bushing_lca_front")
    tuned: FrontTuning = _f("table", cls=FrontTuning, optional=True)


@dataclass(frozen=True)
class MultilinkParams:
    alignment: RearAlignment = _f("table", cls=RearAlignment)
    hardpoints: Hardpoints = _f("points", names=REAR_HARDPOINTS, key="hardpoints_m")
    bodies: RearBodies = _f("table", cls=RearBodies)
    springs: Springs = _f("table", cls=Springs)
    bushing: Bushing = _f("table", cls=Bushing, key="bushing_lca")
    rear_link_mount: AxisMount = _f("table", cls=AxisMount)
    leading_link_mount: AxisMount = _f("table", cls=AxisMount)
    tuned: RearTuning = _f("table", cls=RearTuning, optional=True)


@dataclass(frozen=True)
class SteeringParams:
    rack_centre_m: tuple = _f("vec3")
    rack_mass_kg: float = _f("pos")
    rack_inertia_kgm2: tuple = _f("vec3pos")
    steering_wheel_inertia_kgm2: float = _f("pos")
    pinion_radius_m: float = _f("pos")
    compliance_rate_rack_N_per_m: float = _f("pos")
    compliance_damping_rack_Ns_per_m: float = _f("nonneg")

    @property
    def steering_wheel_mass_at_rack_kg(self) -> float:
        """J_sw / r_p^2: the steering wheel's inertia seen at the rack (eq. 3.1 divided by r_p)."""
        return self.steering_wheel_inertia_kgm2 / self.pinion_radius_m ** 2


@dataclass(frozen=True)
class VehicleParams:
    """The whole vehicle data set; see ``vehicle/bmw_e39.toml`` for the table each value cites."""

    name: str
    source_file: str
    description: str
    content_hash: str
    global_: GlobalData
    wheel: WheelData
    unloaded: MassCase
    loaded: MassCase
    front: McPhersonParams
    rear: MultilinkParams
    steering: SteeringParams

    def mass_case(self, case: str) -> MassCase:
        if case not in ("unloaded", "loaded"):
            raise InputError("vehicle", "case", f"unknown load case {case!r} (unloaded | loaded)")
        return getattr(self, case)


# ---- reading --------------------------------------------------------------------------------------

_TOP = {"description": "str", "source": "str", "global": GlobalData, "wheel": WheelData,
        "unloaded": MassCase, "loaded": MassCase, "front": McPhersonParams,
        "rear": MultilinkParams, "steering": SteeringParams}


def vehicle_names() -> list[str]:
    return sorted(p.stem for p in vehicle_dir().glob("*.toml"))


def vehicle_file(name_or_path="bmw_e39") -> Path:
    """The file of a vehicle set by name (``vehicle/NAME.toml``) or by path, unread (cache keys name it)."""
    p = Path(name_or_path)
    if not (p.suffix == ".toml" or p.exists()):
        p = vehicle_dir() / f"{name_or_path}.toml"
        if not p.exists():
            raise InputError("vehicle", name_or_path,
                             f"unknown vehicle set; known: {', '.join(vehicle_names())}")
    return p


def load_vehicle(name_or_path="bmw_e39", tuned=True) -> VehicleParams:
    """Load a vehicle set by name (``vehicle/NAME.toml``) or by path.

    ``tuned``: apply the ``[front.tuned]`` values (marked as tuned in the file) over the tabled ones."""
    p = vehicle_file(name_or_path)
    raw = read_toml(p)
    _check_keys(p, "", raw, _TOP)
    out = {}
    for key, kind in _TOP.items():
        if kind == "str":
            if not isinstance(raw[key], str):
                raise InputError(p, key, "expected a string")
        else:
            out["global_" if key == "global" else key] = _read_table(p, key, raw[key], kind)
    digest = hashlib.sha256(p.read_bytes()).hexdigest()[:16]
    car = VehicleParams(name=p.stem, source_file=str(p), description=raw["description"],
                        content_hash=digest, **out)
    return _apply_tuning(car) if tuned else car


def _apply_tuning(car):
    return replace(car, front=_tuned(car.front), rear=_tuned(car.rear),
                   steering=_tuned_steering(car.steering, car.front.tuned))


def _tuned(sus):
    t = sus.tuned
    if t is None:
        return sus
    changes = {}
    if t.bushing_diag_N_per_m is not None:
        K = [list(r) for r in sus.bushing.stiffness]
        for i, k in enumerate(t.bushing_diag_N_per_m):
            K[i][i] = k
        changes["bushing"] = replace(sus.bushing, stiffness=tuple(map(tuple, K)))
    springs = {k: getattr(t, k) for k in ("spring_rate_N_per_m", "arb_rate_N_per_m") if getattr(t, k) is not None}
    if springs:
        changes["springs"] = replace(sus.springs, **springs)
    for mount in ("rear_link", "leading_link"):
        k = getattr(t, f"{mount}_stiffness_N_per_m", None)
        if k is not None:
            changes[f"{mount}_mount"] = replace(getattr(sus, f"{mount}_mount"), stiffness_N_per_m=k)
    if t.hardpoints is not None:
        hp, th = sus.hardpoints, t.hardpoints
        coords = tuple(th.coords[th.names.index(n)] if n in th.names else c for n, c in zip(hp.names, hp.coords))
        changes["hardpoints"] = Hardpoints(hp.names, coords)
    return replace(sus, **changes)


def _tuned_steering(steering, t):
    if t is None:
        return steering
    changes = {"compliance_rate_rack_N_per_m": t.steering_compliance_rate_rack_N_per_m,
               "pinion_radius_m": t.pinion_radius_m}
    return replace(steering, **{k: v for k, v in changes.items() if v is not None})


def _check_keys(path, prefix, table, expected, optional=()):
    if not isinstance(table, dict):
        raise InputError(path, prefix.rstrip("."), "expected a table")
    for key in table:
        if key not in expected:
            raise InputError(path, f"{prefix}{key}", "unknown key")
    for key in expected:
        if key not in table and key not in optional:
            raise InputError(path, f"{prefix}{key}", "missing key")


def _read_table(path, dotted, table, cls):
    keys = {f.metadata.get("key", f.name): f for f in fields(cls)}
    optional = {k for k, f in keys.items() if f.metadata.get("optional")}
    _check_keys(path, f"{dotted}.", table, keys, optional)
    values = {f.name: (_read_value(path, f"{dotted}.{k}", table[k], f.metadata) if k in table else None)
              for k, f in keys.items()}
    return cls(**values)


def _read_value(path, key, value, meta):
    kind = meta["kind"]
    if kind in ("pos", "nonneg", "num"):
        return take_number(path, key, value, positive=kind == "pos", non_negative=kind == "nonneg")
    if kind == "share":
        v = take_number(path, key, value)
        if not 0.0 <= v <= 1.0:
            raise InputError(path, key, f"must be a share in [0, 1], got {v!r}")
        return v
    if kind == "str":
        if not isinstance(value, str) or not value:
            raise InputError(path, key, "expected a non-empty string")
        return value
    if kind in ("vec3", "vec3pos"):
        return _vector(path, key, value, 3, positive=kind == "vec3pos")
    if kind == "table":
        return _read_table(path, key, value, meta["cls"])
    if kind == "points":
        return _hardpoints(path, key, value, meta["names"], partial=bool(meta.get("partial")))
    if kind == "names":
        if not isinstance(value, list) or not all(isinstance(v, str) and v for v in value):
            raise InputError(path, key, "expected a list of names")
        return tuple(value)
    if kind == "matrix6":
        return _psd_matrix(path, key, value)
    if kind == "axes":
        if (not isinstance(value, list) or not value or len(set(value)) != len(value)
                or any(a not in _AXES for a in value)):
            raise InputError(path, key, "expected a list of distinct axes out of 'x', 'y', 'z'")
        return tuple(value)
    if kind == "rates":
        rates = _vector(path, key, value, None, positive=not meta.get("non_negative"),
                        non_negative=bool(meta.get("non_negative")))
        return rates
    raise AssertionError(kind)   # a programming error in the field table, not bad input


def _vector(path, key, value, n, *, positive=False, non_negative=False):
    if not isinstance(value, list) or (n is not None and len(value) != n) or not value:
        raise InputError(path, key, f"expected a list of {n or 'some'} numbers")
    return tuple(take_number(path, f"{key}[{i}]", v, positive=positive, non_negative=non_negative)
                 for i, v in enumerate(value))


def _hardpoints(path, key, table, names, partial=False):
    """All of ``names`` (or, ``partial``, a subset of them: tuned overrides)."""
    if not isinstance(table, dict):
        raise InputError(path, key, "expected a table of hardpoints")
    for name in names:
        if name not in table and not partial:
            raise InputError(path, f"{key}.{name}", "missing hardpoint")
    for name in table:
        if name not in names:
            raise InputError(path, f"{key}.{name}", f"unknown hardpoint (known: {', '.join(names)})")
    names = [n for n in names if n in table]
    coords = tuple(_vector(path, f"{key}.{n}", table[n], 3) for n in names)
    for n, c in zip(names, coords):
        # left-side data: a point on the right half would mirror onto the wrong side
        if c[1] < 0.0:
            raise InputError(path, f"{key}.{n}", f"left-side hardpoint has y = {c[1]} < 0")
    return Hardpoints(names=tuple(names), coords=coords)


def _psd_matrix(path, key, value):
    if (not isinstance(value, list) or len(value) != 6
            or any(not isinstance(r, list) or len(r) != 6 for r in value)):
        raise InputError(path, key, "expected a 6x6 matrix (6 rows of 6 numbers)")
    rows = tuple(tuple(take_number(path, f"{key}[{i}][{j}]", v) for j, v in enumerate(r))
                 for i, r in enumerate(value))
    m = np.array(rows)
    scale = max(float(np.abs(m).max()), 1.0)
    if not np.allclose(m, m.T, rtol=0.0, atol=_PSD_RTOL * scale):
        raise InputError(path, key, "matrix is not symmetric")
    lam = float(np.linalg.eigvalsh(m).min())
    if lam < -_PSD_RTOL * scale:
        raise InputError(path, key, f"matrix is not positive semi-definite (smallest eigenvalue {lam:.4g})")
    return rows
