"""K&C tuning, done the way the thesis recommends (p. 71: tune kinematics and compliance together) but
with an optimiser: bounded least squares on log(value / target) over all Table 3.1 (3.2) entries at once.

The free parameters are few and named (``FREE[axle]``): rates (bushing, anti-roll, rack or link mounts;
the springs) within ``RATE_BOUND[axle]`` x their tabled values and a few hardpoint coordinates moved
within ``HARDPOINT_BOUND_M[axle]`` of Tables A.5/A.6 (the thesis itself moved the steering linkage and
the bushing for the compliance steer, p. 27; its rear geometry is an estimate from photographs, p. 30,
hence the wider rear bound).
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

HARDPOINT_BOUND_M = {"front": 0.045, "rear": 0.05}
RATE_BOUND = {"front": 4.0, "rear": 5.0}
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
# arb_rate_N_per_m in the data file) and geometry hardly moves the roll/bounce ratio. The spring is free
# because the bounce rate is the spring through the motion ratio plus what the geometry strains.
# Rear: the bushing sits at the arm's front inner point (see vehicle/multilink.py), so its x rate acts
# along the arm's swing axis, which the rear pivot holds: only its y rate is free. The points: the ball
# joint's and the links' heights set the roll centre (the jacking that dominates the lateral compliance)
# and the bump toe, the strut top's y its tilt, the rear pivot's y and the links' x the compliance steer
# under braking. The ball joint's x and the strut's x (fore-aft, as a whole) set the lateral compliance
# steer at little cost in bump toe: moving the ball joint forwards and the leading link's outer point
# backwards brings the stiffness centre of the hub's lateral supports towards the contact patch, and
# their effects on the braking toe and the Mz steer nearly cancel. With them Table 3.2's small lateral
# toe-in comes out without a bump toe-in cancelling an elastic one through the jacking. The rear
# pivot's z and the integral link's lower end complete the arm, the leading link's outer y its lever.
FREE = {
    "front": (Free("bushing_kx", "rate"), Free("bushing_ky", "rate"), Free("rack_rate", "rate"),
              Free("arb_rate", "rate"), Free("spring_rate", "rate"))
             + _points("tierod_outer.x", "tierod_outer.z", "tierod_inner.z", "tierod_inner.y", "lca_inner.z",
                       "lca_front.x", "lca_front.y", "lca_rear.x", "tierod_outer.y", "tierod_inner.x"),
    "rear": (Free("bushing_ky", "rate"), Free("arb_rate", "rate"), Free("spring_rate", "rate"),
             Free("leading_link_ky", "rate"), Free("rear_link_ky", "rate"))
            + _points("lca_outer_rear.z", "damper_top.y", "leading_link_inner.z", "lca_rear_inner.y",
                      "leading_link_inner.x", "leading_link_outer.x", "lca_front_inner.z",
                      "leading_link_outer.z", "rear_link_inner.z", "rear_link_outer.x",
                      "lca_outer_rear.x", "strut.x", "lca_rear_inner.z", "leading_link_outer.y",
                      "lca_outer_front.z"),
}
FRONT_FREE = FREE["front"]
# grouped hardpoints: "lca_inner.z" moves both inner arm joints (the front stays 5 mm above the rear, as
# the thesis placed it, p. 27); "strut.x" moves the rear strut fore-aft as a whole
_GROUPS = {"lca_inner": ("lca_front", "lca_rear"), "strut": ("damper_top", "damper_lower")}

#: kinematic aims of section 3.2 without numbers, as one-sided penalties (quantity, sign, scale,
#: margin): value * sign should be >= margin, a miss costs (margin - value * sign) / scale. Front:
#: toe-out during bounce, a toe-in gradient of at most -1 deg/m (0.05 deg per 50 mm: clearly toe-out,
#: yet small). Rear: "small toe-change" (p. 26), within +-5 deg/m (0.25 deg per 50 mm, a typical
#: passenger-car rear), a steep penalty (0.05 deg/m beyond it costs as much as a 10 % miss): without it
#: the tuning lets the lateral force's jacking times a large bump toe-in cancel the elastic lateral
#: toe-in, and that roll steer leaves the full car's coupled yaw/roll mode (~1.1 Hz) nearly undamped
#: (see [rear.tuned] in the data file).
AIMS = {"front": (("toe-in per bounce travel", -1.0, 1.0, 1.0),),
        "rear": (("toe-in per bounce travel", -1.0, 0.5, -5.0), ("toe-in per bounce travel", 1.0, 0.5, -5.0))}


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


def u_of(tabled, tuned, axle="front") -> np.ndarray:
    """The free parameters of ``axle`` that turn the tabled vehicle into ``tuned`` (the inverse of
    :func:`apply`): a warm start from the values in the data file."""
    def rate(n, car):
        sus = getattr(car, axle)
        if n.startswith("bushing_k"):
            i = "xyz".index(n[-1])
            return sus.bushing.stiffness[i][i]
        if n == "arb_rate":
            return sus.springs.arb_rate_N_per_m
        if n == "spring_rate":
            return sus.springs.spring_rate_N_per_m
        if n == "rack_rate":
            return car.steering.compliance_rate_rack_N_per_m
        mount = getattr(sus, f"{n[:-3]}_mount")
        return mount.stiffness_N_per_m[mount.axes.index("y")]

    u = []
    for f in FREE[axle]:
        if f.kind == "rate":
            u.append(math.log(rate(f.name, tuned) / rate(f.name, tabled)))
        else:
            point, ax = f.name.split(".")
            p = _GROUPS.get(point, (point,))[0]
            i = "xyz".index(ax)
            u.append(getattr(tuned, axle).hardpoints.left(p)[i] - getattr(tabled, axle).hardpoints.left(p)[i])
    return np.array(u)


def tune(car, targets: dict, rates_of, axle="front", max_nfev=200, u0=None, reach=1.0):
    """Minimise the misses of ``targets`` (quantity -> value) over ``FREE[axle]``, from ``u0`` (default:
    the tabled values); ``reach`` < 1 keeps the first steps near a warm start (it scales the variables).

    ``rates_of(car)``: quantity -> value (the K&C rig). Returns (u, rates at u, the least-squares result)."""
    free, aims = FREE[axle], AIMS[axle]
    h = HARDPOINT_BOUND_M[axle]
    bounds = np.array([(-math.log(RATE_BOUND[axle]), math.log(RATE_BOUND[axle])) if f.kind == "rate"
                       else (-h, h) for f in free]).T
    scale = np.array([1.0 if f.kind == "rate" else h for f in free])

    def residual(u):
        try:
            r = rates_of(apply(car, free, u, axle))
        except RuntimeError:          # a static solve that fails: a bad corner of the box
            return np.full(len(targets) * 2 + len(aims) + len(free), 10.0)
        miss = np.array([math.log(abs(r[q]) / t) if r[q] * t > 0 else 10.0 for q, t in targets.items()])
        band = HINGE_WEIGHT * np.maximum(0.0, np.abs(miss) - HINGE_START)
        aim = [max(0.0, margin - sign * r[q]) / sc for q, sign, sc, margin in aims]
        return np.concatenate([miss, band, aim, PRIOR_WEIGHT * u / scale])

    start = np.zeros(len(free)) if u0 is None else np.clip(np.asarray(u0, float), bounds[0], bounds[1])
    sol = least_squares(residual, start, bounds=bounds, x_scale=reach * scale, diff_step=1e-3,
                        max_nfev=max_nfev)
    return sol.x, rates_of(apply(car, free, sol.x, axle)), sol
