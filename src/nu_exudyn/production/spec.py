"""The Monte Carlo population file (``nu-report montecarlo SPEC.toml``): what is drawn and what it is judged by.

Layout (every key below is checked; anything else is refused, naming the file and the key)::

    synthetic = true                     # optional: the file is made up (the report says so)
    description = "..."                  # optional
    [population]
    tyre = "radial_vehicle"              # a tyre set (vehicle/tyres/NAME.toml or a path)
    case = "unloaded"                    # the twin's load case (rigs.full_vehicle_twin.linear_car)
    n = 100000                           # tyres drawn (--n overrides)
    seed = 1                             # --seed overrides
    chunk = 10000                        # tyres per chunk: chunk i is drawn from seed (seed, i) alone
    [speeds]
    factory_kmh = 6.0                    # the end-of-line machine's speed
    customer_kmh = [80.0, 100.0, 120.0]
    [limits.factory]                     # any of rfv_pp_N, rfv_h1_N .. rfv_h4_N: scrapped above any
    rfv_pp_N = 100.0
    [limits.customer]                    # any of hub_Fx_N, hub_Fz_N, hub_Fy_N, rack_ay_rel_mps2: the largest
    rack_ay_rel_mps2 = 0.06              # order amplitude over the customer speeds; shakes above any
    source = "..."                       # optional: where the limits come from
    [draw.runout.h1]                     # runout (orders 1-4, mm), stiffness (orders 1-4, N/m),
    distribution = "rayleigh"            # unbalance (order 1 only, g m: it is a centrifugal load)
    scale_mm = 0.2
    angle = "uniform"                    # uniform | fixed (angle_deg) | von_mises (angle_mean_deg, angle_kappa)
    angle_relative_to = "stiffness.h1"   # optional: the angle is drawn about that variable's angle
    [[correlation]]
    variables = ["runout.h1", "stiffness.h1"]
    rho = 0.4

Amplitude distributions (the unit is the variable's: ``_mm``, ``_N_per_m``, ``_gm``): ``rayleigh``
(``scale_*``: the amplitude of a circular Gaussian phasor with that sd per component), ``lognormal``
(``median_*``, ``sigma_ln``), ``halfnormal`` (``scale_*``), ``constant`` (``value_*``). Correlations are
between the amplitudes' normal scores (a Gaussian copula): amplitude = F^-1(Phi(z)), z jointly normal with
the given correlation matrix, which must be positive definite.
Angles are each effect's own phase (the catalogue's runout ``phase_deg``, stiffness ``theta_deg``, unbalance
``angle_deg``; see models/effects).
"""
from dataclasses import dataclass
import math
import re

import numpy as np

from ..errors import InputError
from ..params._toml import read_toml, take_number, take_number_list

#: spec cause -> (unit suffix of its keys, factor to SI, diagnose's cause name, orders it may have)
CAUSES = {"runout": ("mm", 1e-3, "runout", (1, 2, 3, 4)),
          "stiffness": ("N_per_m", 1.0, "radial_stiffness_variation", (1, 2, 3, 4)),
          "unbalance": ("gm", 1e-3, "mass_unbalance", (1,))}
#: distribution -> its parameter keys (``{u}`` is the variable's unit suffix)
DISTRIBUTIONS = {"rayleigh": ("scale_{u}",), "lognormal": ("median_{u}", "sigma_ln"),
                 "halfnormal": ("scale_{u}",), "constant": ("value_{u}",)}
ANGLES = {"uniform": (), "fixed": ("angle_deg",), "von_mises": ("angle_mean_deg", "angle_kappa")}
FACTORY_KEYS = ("rfv_pp_N",) + tuple(f"rfv_h{k}_N" for k in (1, 2, 3, 4))
#: customer limit key -> (twin output stem, unit)
CUSTOMER_KEYS = {"hub_Fx_N": ("Fx", "N"), "hub_Fz_N": ("Fz", "N"), "hub_Fy_N": ("Fy", "N"),
                 "rack_ay_rel_mps2": ("rack_ay_rel", "mps2")}
_TOP = ("synthetic", "description", "population", "speeds", "limits", "draw", "correlation")
_VAR = re.compile(r"^h([1-9])$")


@dataclass(frozen=True)
class Variable:
    """One drawn non-uniformity term: ``name`` like ``runout.h1``; amplitudes in SI."""
    name: str
    cause: str                 # diagnose's cause name (causes.unit_nonuniformity)
    order: int
    distribution: str
    params: tuple              # SI (sigma_ln as is)
    angle: str
    angle_params: tuple        # rad (kappa as is)
    relative_to: str | None


@dataclass(frozen=True)
class PopulationSpec:
    source: str
    tyre: str
    case: str
    n: int
    seed: int
    chunk: int
    factory_kmh: float
    customer_kmh: tuple
    factory_limits: dict       # key -> N
    customer_limits: dict      # key -> value in its unit
    limits_source: str
    variables: tuple
    correlation: np.ndarray    # of the amplitudes' normal scores, in ``variables`` order
    synthetic: bool
    description: str

    @property
    def terms(self) -> tuple:
        return tuple((v.cause, v.order) for v in self.variables)

    @property
    def orders(self) -> tuple:
        return tuple(sorted({v.order for v in self.variables}))

    def with_run(self, n=None, seed=None) -> "PopulationSpec":
        from dataclasses import replace
        return replace(self, n=self.n if n is None else int(n), seed=self.seed if seed is None else int(seed))


def _table(path, raw, key) -> dict:
    value = raw.get(key, {})
    if not isinstance(value, dict):
        raise InputError(path, key, f"expected a table, got {type(value).__name__}")
    return value


def _unknown(path, prefix, table, allowed):
    for k in table:
        if k not in allowed:
            raise InputError(path, f"{prefix}{k}", f"unknown key (allowed: {', '.join(allowed)})")


def _whole(path, key, value, lo) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < lo:
        raise InputError(path, key, f"expected a whole number >= {lo}, got {value!r}")
    return value


def _text(path, key, value, allowed=None) -> str:
    if not isinstance(value, str) or not value:
        raise InputError(path, key, f"expected a text, got {value!r}")
    if allowed is not None and value not in allowed:
        raise InputError(path, key, f"{value!r} is not one of {', '.join(allowed)}")
    return value


def _variable(path, cause, hk, t) -> Variable:
    name = f"{cause}.{hk}"
    pre = f"draw.{name}."
    if not isinstance(t, dict):
        raise InputError(path, f"draw.{name}", "expected a table")
    unit, si, fit_cause, orders = CAUSES[cause]
    m = _VAR.match(hk)
    if not m or int(m.group(1)) not in orders:
        raise InputError(path, f"draw.{name}", f"{cause} takes the orders {', '.join(f'h{k}' for k in orders)}"
                         + (" (an unbalance is a once-per-revolution load)" if cause == "unbalance" else ""))
    dist = _text(path, pre + "distribution", t.get("distribution"), DISTRIBUTIONS)
    keys = tuple(k.format(u=unit) for k in DISTRIBUTIONS[dist])
    angle = _text(path, pre + "angle", t.get("angle", "uniform"), ANGLES)
    _unknown(path, pre, t, ("distribution", "angle", "angle_relative_to") + keys + ANGLES[angle])
    params = []
    for k in keys:
        if k not in t:
            raise InputError(path, pre + k, f"missing: a {dist} distribution needs {', '.join(keys)}")
        value = take_number(path, pre + k, t[k], non_negative=True)
        params.append(value if k == "sigma_ln" else value * si)
    angle_params = []
    for k in ANGLES[angle]:
        if k not in t:
            raise InputError(path, pre + k, f"missing: angle {angle!r} needs {', '.join(ANGLES[angle])}")
        value = take_number(path, pre + k, t[k], non_negative=k == "angle_kappa")
        angle_params.append(value if k == "angle_kappa" else math.radians(value))
    rel = t.get("angle_relative_to")
    if rel is not None:
        rel = _text(path, pre + "angle_relative_to", rel)
    return Variable(name, fit_cause, int(m.group(1)), dist, tuple(params), angle, tuple(angle_params), rel)


def _correlation(path, raw, names) -> np.ndarray:
    C = np.eye(len(names))
    entries = raw.get("correlation", [])
    if not isinstance(entries, list):
        raise InputError(path, "correlation", "expected [[correlation]] entries")
    for i, e in enumerate(entries):
        key = f"correlation[{i}]"
        if not isinstance(e, dict):
            raise InputError(path, key, "expected a table with variables and rho")
        _unknown(path, key + ".", e, ("variables", "rho"))
        pair = e.get("variables")
        if not (isinstance(pair, list) and len(pair) == 2 and all(p in names for p in pair) and pair[0] != pair[1]):
            raise InputError(path, key + ".variables", f"expected two different drawn variables of {', '.join(names)}, "
                             f"got {pair!r}")
        rho = take_number(path, key + ".rho", e.get("rho"))
        if not -1.0 < rho < 1.0:
            raise InputError(path, key + ".rho", f"a correlation lies strictly between -1 and 1, got {rho!r}")
        a, b = names.index(pair[0]), names.index(pair[1])
        C[a, b] = C[b, a] = rho
    if len(names) and np.linalg.eigvalsh(C).min() <= 1e-9:
        raise InputError(path, "correlation", "the correlations together are not a positive definite matrix")
    return C


def load_spec(path) -> PopulationSpec:
    raw = read_toml(path)
    _unknown(path, "", raw, _TOP)
    pop = _table(path, raw, "population")
    _unknown(path, "population.", pop, ("tyre", "case", "n", "seed", "chunk"))
    speeds = _table(path, raw, "speeds")
    _unknown(path, "speeds.", speeds, ("factory_kmh", "customer_kmh"))
    limits = _table(path, raw, "limits")
    _unknown(path, "limits.", limits, ("factory", "customer"))
    factory = _table(path, limits, "factory")
    customer = _table(path, limits, "customer")
    _unknown(path, "limits.factory.", factory, FACTORY_KEYS)
    _unknown(path, "limits.customer.", customer, tuple(CUSTOMER_KEYS) + ("source",))
    f_lim = {k: take_number(path, f"limits.factory.{k}", v, positive=True) for k, v in factory.items()}
    c_lim = {k: take_number(path, f"limits.customer.{k}", v, positive=True) for k, v in customer.items() if k != "source"}
    if not f_lim:
        raise InputError(path, "limits.factory", f"needs at least one of {', '.join(FACTORY_KEYS)}")
    if not c_lim:
        raise InputError(path, "limits.customer", f"needs at least one of {', '.join(CUSTOMER_KEYS)}")
    draw = _table(path, raw, "draw")
    _unknown(path, "draw.", draw, tuple(CAUSES))
    variables = []
    for cause, per in draw.items():
        if not isinstance(per, dict):
            raise InputError(path, f"draw.{cause}", "expected tables like [draw.runout.h1]")
        variables += [_variable(path, cause, hk, t) for hk, t in per.items()]
    if not variables:
        raise InputError(path, "draw", "nothing drawn: give at least one [draw.CAUSE.hK] table")
    names = [v.name for v in variables]
    for v in variables:
        if v.relative_to is None:
            continue
        ref = next((w for w in variables if w.name == v.relative_to), None)
        if ref is None or ref is v or ref.relative_to is not None:
            raise InputError(path, f"draw.{v.name}.angle_relative_to", f"{v.relative_to!r} must be another drawn "
                             f"variable whose own angle is not relative ({', '.join(names)})")
    if "tyre" not in pop:
        raise InputError(path, "population.tyre", "missing: the tyre set the population is of")
    if "customer_kmh" not in speeds:
        raise InputError(path, "speeds.customer_kmh", "missing: the speeds the customer drives (e.g. 80-120 km/h)")
    customer_kmh = take_number_list(path, "speeds.customer_kmh", speeds["customer_kmh"])
    if min(customer_kmh) <= 0:
        raise InputError(path, "speeds.customer_kmh", f"speeds must be > 0 (the wheel rolls), got {min(customer_kmh)!r}")
    if not isinstance(raw.get("synthetic", False), bool):
        raise InputError(path, "synthetic", f"expected true or false, got {raw['synthetic']!r}")
    for key, value in (("description", raw.get("description", "")), ("limits.customer.source", customer.get("source", ""))):
        if not isinstance(value, str):
            raise InputError(path, key, f"expected a text, got {value!r}")
    return PopulationSpec(
        source=str(path), tyre=_text(path, "population.tyre", pop["tyre"]),
        case=_text(path, "population.case", pop.get("case", "unloaded"), ("unloaded", "loaded")),
        n=_whole(path, "population.n", pop.get("n", 10000), 1),
        seed=_whole(path, "population.seed", pop.get("seed", 0), 0),
        chunk=_whole(path, "population.chunk", pop.get("chunk", 10000), 1),
        factory_kmh=take_number(path, "speeds.factory_kmh", speeds.get("factory_kmh", 6.0), positive=True),
        customer_kmh=customer_kmh,
        factory_limits=f_lim, customer_limits=c_lim,
        limits_source=str(customer.get("source", "")), variables=tuple(variables),
        correlation=_correlation(path, raw, names),
        synthetic=bool(raw.get("synthetic", False)), description=str(raw.get("description", "")))
