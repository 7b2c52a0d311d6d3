"""K&C tuning, done the way the thesis recommends (p. 71: tune kinematics and compliance together) but
with an optimiser: bounded least squares on log(value / target) over all Table 3.1 (3.2) entries at once.

The free parameters are few and named (``FREE[axle]``): rates (bushing, anti-roll, rack or link mounts;
the rear also its spring) within ``RATE_BOUND[axle]`` x their tabled values and a few hardpoint
coordinates moved within +-30 mm of Tables
A.5/A.6 (the thesis itself moved the steering linkage and the bushing for the compliance steer, p. 27).
A steep extra penalty beyond +-10 % makes the largest miss count, one-sided penalties keep the
kinematic aims of section 3.2 that have no numbers, and a weak pull towards the tabled values keeps the
solution near the data where the targets do not decide. The result goes into ``vehicle/bmw_e39.toml``
as ``[front.tuned]`` / ``[rear.tuned]``, marked as tuned, with the targets it serves
(``python rigs/kc_rig.py --axle front --tune`` prints it).
"""
from dataclasses import dataclass, replace
import math

import numpy as np
from scipy.optimize import least_squares

from ..params.vehicle import Hardpoints

HARDPOINT_BOUND_M = 0.03
RATE_BOUND = {"front": 4.0, "rear": 20.0}   # the rear's link-mount rates of Table A.7 look far off
PRIOR_WEIGHT = 0.05
HINGE_START = 0.10
HINGE_WEIGHT = 10.0


@dataclass(frozen=True)
class Free:
    name: str          # a rate name (see apply) or "hardpoint.axis"
    kind: str          # rate | point


def _points(*names):
    return tuple(Free(n, "point") for n in names)


# The bushing's z rate was free in a first run and stayed at its tabled value (no K&C quantity depends
# on it), so it is not tuned. The anti-roll rate is free because its reading is uncertain (see
# arb_rate_N_per_m in the data file) and geometry hardly moves the roll/bounce ratio.
FREE = {
    "front": (Free("bushing_kx", "rate"), Free("bushing_ky", "rate"), Free("rack_rate", "rate"),
              Free("arb_rate", "rate"))
             + _points("tierod_outer.x", "tierod_outer.z", "tierod_inner.z", "tierod_inner.y", "lca_inner.z",
                       "lca_front.x", "lca_front.y", "lca_rear.x"),
    "rear": (Free("bushing_kx", "rate"), Free("bushing_ky", "rate"), Free("arb_rate", "rate"),
             Free("spring_rate", "rate"), Free("rear_link_ky", "rate"), Free("leading_link_ky", "rate"))
            + _points("rear_link_inner.x", "rear_link_outer.x", "leading_link_inner.x", "leading_link_outer.x",
                      "leading_link_inner.z", "lca_rear_inner.x", "lca_rear_inner.y", "strut.y"),
}
FRONT_FREE = FREE["front"]
# grouped hardpoints: "lca_inner.z" moves both inner arm joints (the front stays 5 mm above the rear, as
# the thesis placed it, p. 27); "strut.y" moves the rear strut sideways as a whole
_GROUPS = {"lca_inner": ("lca_front", "lca_rear"), "strut": ("damper_top", "damper_lower")}

#: kinematic aims of section 3.2 without numbers, as one-sided penalties: quantity -> (sign, scale);
#: value * sign should be >= 0 (front: toe-out, i.e. a toe-in gradient <= 0, during bounce)
AIMS = {"front": {"toe-in per bounce travel": (-1.0, 10.0)}, "rear": {}}


def _scale_mount(mount, axis, f):
    k = list(mount.stiffness_N_per_m)
    k[mount.axes.index(axis)] *= f
    return replace(mount, stiffness_N_per_m=tuple(k))


def apply(car, free, u, axle="front"):
    """The vehicle with the free parameters of ``axle`` at u (log-rate factors; hardpoint offsets in m)."""
    sus = car.front if axle == "front" else car.rear
    steering = car.steering
    K = np.array(sus.bushing.stiffness)
    springs = sus.springs
    mounts = {}
    hp = sus.hardpoints
    coords = [list(c) for c in hp.coords]
    for f, x in zip(free, u):
        n = f.name
        if f.kind == "point":
            point, ax = n.split(".")
            for p in _GROUPS.get(point, (point,)):
                coords[hp.names.index(p)]["xyz".index(ax)] += x
        elif n.startswith("bushing_k"):
            i = "xyz".index(n[-1])
            K[i, i] *= math.exp(x)
        elif n == "arb_rate":
            springs = replace(springs, arb_rate_N_per_m=springs.arb_rate_N_per_m * math.exp(x))
        elif n == "spring_rate":
            springs = replace(springs, spring_rate_N_per_m=springs.spring_rate_N_per_m * math.exp(x))
        elif n == "rack_rate":
            steering = replace(steering, compliance_rate_rack_N_per_m=steering.compliance_rate_rack_N_per_m * math.exp(x))
        elif n.endswith("_link_ky"):
            key = f"{n[:-3]}_mount"
            mounts[key] = _scale_mount(getattr(sus, key), "y", math.exp(x))
        else:
            raise ValueError(f"unknown free parameter {n!r}")
    sus = replace(sus, bushing=replace(sus.bushing, stiffness=tuple(map(tuple, K))), springs=springs,
                  hardpoints=Hardpoints(hp.names, tuple(tuple(c) for c in coords)), **mounts)
    return replace(car, steering=steering, **{axle: sus})


def tune(car, targets: dict, rates_of, axle="front", max_nfev=200):
    """Minimise the misses of ``targets`` (quantity -> value) over ``FREE[axle]``.

    ``rates_of(car)``: quantity -> value (the K&C rig). Returns (u, rates at u, the least-squares result)."""
    free, aims = FREE[axle], AIMS[axle]
    bounds = np.array([(-math.log(RATE_BOUND[axle]), math.log(RATE_BOUND[axle])) if f.kind == "rate"
                       else (-HARDPOINT_BOUND_M, HARDPOINT_BOUND_M) for f in free]).T
    scale = np.array([1.0 if f.kind == "rate" else HARDPOINT_BOUND_M for f in free])

    def residual(u):
        try:
            r = rates_of(apply(car, free, u, axle))
        except RuntimeError:          # a static solve that fails: a bad corner of the box
            return np.full(len(targets) * 2 + len(aims) + len(free), 10.0)
        miss = np.array([math.log(abs(r[q]) / t) if r[q] * t > 0 else 10.0 for q, t in targets.items()])
        band = HINGE_WEIGHT * np.maximum(0.0, np.abs(miss) - HINGE_START)
        aim = [max(0.0, -sign * r[q]) / sc for q, (sign, sc) in aims.items()]
        return np.concatenate([miss, band, aim, PRIOR_WEIGHT * u / scale])

    sol = least_squares(residual, np.zeros(len(free)), bounds=bounds, x_scale=scale, diff_step=1e-3,
                        max_nfev=max_nfev)
    return sol.x, rates_of(apply(car, free, sol.x, axle)), sol
