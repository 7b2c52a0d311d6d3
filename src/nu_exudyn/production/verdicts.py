"""The factory's verdict and the customer's on one tyre, and the table that sets them side by side.

Factory: the end-of-line machine's radial force variation at its low speed, the peak-to-peak of the
signal made of the file's harmonics (with their phases), against the RFV limit (the file's
``RFV_limit_N`` column or ``--rfv-limit-N``). Customer: the vibration the car twin predicts at
80-120 km/h against limits on named metrics (``vehicle/production/customer_limits.toml``, each with its
source); a tyre "would shake" when any metric is over its limit. The headline is the confusion table:
scrapped but fine, passed but would shake.

Metric names: ``{output}_pp_{unit}`` is the peak-to-peak over a wheel revolution of the signal made of
all predicted orders, ``{output}_h{k}_pp_{unit}`` that of order k alone (2 |Y_k|); both are the largest
over the customer speeds. ``output`` is one of :data:`OUTPUT_UNITS` (the twin's hub forces of the
non-uniform wheel and the steering rack's lateral acceleration relative to the chassis).
"""
from dataclasses import dataclass
import math
import re
import tomllib

import numpy as np

from ..diagnose.car_prediction import REPORTED
from ..errors import InputError
from ..paths import vehicle_dir
from ..vehicle.linear_car import OUTPUTS

#: metric output -> (index in the twin's OUTPUTS, unit)
OUTPUT_UNITS = {key: (list(OUTPUTS).index(stem), OUTPUTS[stem]) for stem, key in REPORTED.items()}
_METRIC = re.compile(r"^(?P<out>" + "|".join(OUTPUT_UNITS) + r")_(?:h(?P<k>[1-9]\d*)_)?pp_(?P<unit>\w+)$")
SYNTH_POINTS = 128          # per revolution: orders <= 4 resolved to 0.5 % of their peak-to-peak
#: the four cells of the confusion table: (factory passes, customer fine) -> name
CELLS = {(True, True): "passed_and_fine", (True, False): "passed_but_would_shake",
         (False, True): "scrapped_but_fine", (False, False): "scrapped_and_would_shake"}


@dataclass(frozen=True)
class Limit:
    metric: str
    limit: float
    source: str


def metric_parts(metric: str, where="--customer-limit") -> tuple:
    """(output index in OUTPUTS, order or None for all orders) of a metric name; InputError otherwise."""
    m = _METRIC.match(metric)
    if not m or OUTPUT_UNITS[m["out"]][1] != m["unit"]:
        known = ", ".join(f"{o}_pp_{u}, {o}_h1_pp_{u}" for o, (_, u) in OUTPUT_UNITS.items())
        raise InputError(where, metric, f"not a customer metric; known: {known} (h1..h4: one order)")
    return OUTPUT_UNITS[m["out"]][0], (int(m["k"]) if m["k"] else None)


def customer_limits_file():
    return vehicle_dir() / "production" / "customer_limits.toml"


def load_customer_limits(path=None) -> dict:
    """{metric: Limit} of the limits file (the defaults, each with its source)."""
    path = path or customer_limits_file()
    try:
        raw = tomllib.loads(path.read_text())
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise InputError(path, None, f"cannot read: {exc}") from None
    out = {}
    for metric, entry in raw.items():
        metric_parts(metric, path)
        value = entry.get("limit") if isinstance(entry, dict) else None
        if not isinstance(value, (int, float)) or not value > 0:
            raise InputError(path, f"{metric}.limit", "a positive number is needed")
        if not str(entry.get("source", "")).strip():
            raise InputError(path, f"{metric}.source", "a limit needs its source")
        out[metric] = Limit(metric, float(value), " ".join(entry["source"].split()))
    return out


def parse_limit(text: str) -> Limit:
    """``METRIC=VALUE`` of the command line."""
    metric, sep, value = text.partition("=")
    metric = metric.strip()
    try:
        v = float(value)
    except ValueError:
        v = math.nan
    if not sep or not (math.isfinite(v) and v > 0):
        raise InputError("--customer-limit", text, "expected METRIC=VALUE with a positive number, e.g. hub_Fz_pp_N=150")
    metric_parts(metric)
    return Limit(metric, v, "command line (--customer-limit)")


def customer_limits(overrides=(), path=None) -> dict:
    """The file's limits with the command line's ``METRIC=VALUE`` replacing or adding."""
    limits = load_customer_limits(path)
    for text in overrides:
        lim = parse_limit(text)
        limits[lim.metric] = lim
    return limits


def synthesised_pp(Y: np.ndarray, orders, n_grid: int = SYNTH_POINTS) -> np.ndarray:
    """Peak-to-peak over a revolution of x(phi) = sum_k Im(Y_k e^{i k phi}), Y (..., order)."""
    phi = np.arange(n_grid) * 2 * np.pi / n_grid
    E = np.exp(1j * np.outer(np.asarray(orders), phi))
    x = np.imag(np.nan_to_num(Y) @ E)
    return np.ptp(x, axis=-1)


def metric_values(Y: np.ndarray, orders, metrics) -> dict:
    """{metric: (largest value over speed, index of that speed)} of car phasors Y (..., speed, order,
    output), each (...)."""
    orders = list(orders)
    out = {}
    for metric in metrics:
        i, k = metric_parts(metric)
        y = Y[..., i]
        if k is None:
            v = synthesised_pp(y, orders)
        elif k in orders:
            v = 2.0 * np.abs(y[..., orders.index(k)])
        else:
            v = np.zeros(y.shape[:-1])
        out[metric] = (v.max(axis=-1), v.argmax(axis=-1))
    return out


def severity(values: dict, limits: dict) -> np.ndarray:
    """The largest value / limit over the metrics: above 1 the tyre would shake."""
    return np.max(np.stack([values[m][0] / lim.limit for m, lim in limits.items()]), axis=0)


def confusion(factory_pass, customer_fine) -> dict:
    """Counts of the four cells (:data:`CELLS`)."""
    f, c = np.asarray(factory_pass, bool), np.asarray(customer_fine, bool)
    return {name: int(np.sum((f == fp) & (c == cf))) for (fp, cf), name in CELLS.items()}


def cell_of(factory_pass: bool, customer_fine: bool) -> str:
    return CELLS[(bool(factory_pass), bool(customer_fine))]
