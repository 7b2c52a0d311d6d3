"""Kinematics & Compliance rig (thesis section 3.2, MTS method): chassis fixed, forces at the wheel pads.

The chassis is welded to the ground; each wheel (brake locked, steering wheel held) carries a force at
its contact patch and a moment about z. Every state is a static equilibrium (``SolveStatic``) about the
design position, where the pads carry the axle's static sprung load and the strut preload balances it.
The five tests of section 3.2, each as a pair of load cases symmetric about the design state:

- bounce: equal vertical pad forces left and right;
- roll: opposite vertical pad forces (total load constant);
- lateral compliance: equal and opposite lateral forces at the patches, both inwards (steering stiffness
  then drops out, as in the thesis);
- longitudinal compliance: equal braking forces (rearwards) at both patches;
- turning compliance: equal moments about z at both patches, steering wheel held.

Conventions (see ``vehicle.corner``): toe-in and camber-out positive; wheel-centre displacements in the
ISO frame. Rates are secant slopes over the symmetric pair, so a linear suspension gives its exact rate.
"""
from dataclasses import dataclass
import math

import numpy as np

from ..vehicle.axle_fixture import AXLES, AxleFixture  # noqa: F401 - AXLES: rigs/kc_rig.py imports it here
from ..vehicle.strut import LEFT, RIGHT

TESTS = ("bounce", "roll", "lateral", "longitudinal", "turning")
#: the lateral compliance steer each axle reports, in the direction the thesis wants (p. 27)
LATERAL_TOE = {"front": "toe-out per lateral force", "rear": "toe-in per lateral force"}


@dataclass(frozen=True)
class KCLoads:
    """Test sizes: each test is solved at +step and -step about the design state."""

    vertical_N: float = 200.0
    lateral_N: float = 1000.0
    longitudinal_N: float = 1000.0
    moment_Nm: float = 500.0


class KCRig(AxleFixture):
    """One axle of the vehicle on the K&C rig: the fixture plus the five tests."""

    # ---- the five tests ----
    def pair(self, test, step):
        """The load cases (+step, -step) of one test."""
        if test == "bounce":
            f = lambda a: ({LEFT: (0, 0, a), RIGHT: (0, 0, a)}, {})
        elif test == "roll":
            f = lambda a: ({LEFT: (0, 0, a), RIGHT: (0, 0, -a)}, {})
        elif test == "lateral":      # inwards on both sides
            f = lambda a: ({LEFT: (0, -a, 0), RIGHT: (0, a, 0)}, {})
        elif test == "longitudinal":  # braking: rearwards at both patches
            f = lambda a: ({LEFT: (-a, 0, 0), RIGHT: (-a, 0, 0)}, {})
        elif test == "turning":       # same direction on both wheels
            f = lambda a: ({}, {LEFT: a, RIGHT: a})
        else:
            raise ValueError(f"unknown K&C test {test!r}; known: {', '.join(TESTS)}")
        return f(step), f(-step)

    def rates(self, loads: KCLoads = KCLoads()) -> list:
        """The Table 3.1/3.2 quantities: (test, quantity, value, unit) rows."""
        rows = []

        def run(test, step):
            (fp, mp), (fm, mm) = self.pair(test, step)
            return self.solve(fp, mp), self.solve(fm, mm)

        def mean(p, m, key, sign=(1, 1)):
            """(p - m) averaged over the sides, side-sign weighted."""
            return 0.5 * sum(sg * (p[s][key] - m[s][key]) for s, sg in zip((LEFT, RIGHT), sign))

        p, m = run("bounce", loads.vertical_N)
        dz = mean(p, m, "z_m")
        rows.append(("bounce", "bounce stiffness", 2 * loads.vertical_N / dz / 1e3, "N/mm"))
        # kinematics at the design position (Figs. 3.9/3.15 have no numbers: reported, no target)
        rows.append(("bounce", "toe-in per bounce travel", math.degrees(mean(p, m, "toe_in_rad")) / dz, "deg/m"))
        rows.append(("bounce", "camber per bounce travel", math.degrees(mean(p, m, "camber_rad")) / dz, "deg/m"))
        rows.append(("bounce", "longitudinal per bounce travel", mean(p, m, "x_m") / dz, "m/m"))
        p, m = run("roll", loads.vertical_N)
        rows.append(("roll", "roll stiffness", 2 * loads.vertical_N / mean(p, m, "z_m", (1, -1)) / 1e3, "N/mm"))
        F = loads.lateral_N
        p, m = run("lateral", F)
        inward = mean(p, m, "y_m", (-1, 1))           # inward wheel-centre motion per 2F
        rows.append(("lateral", "lateral stiffness", 2 * F / inward / 1e6, "kN/mm"))
        # wanted (p. 27): toe-out at the front, toe-in at the rear, for an inward force
        sign = -1 if self.axle_name == "front" else 1
        rows.append(("lateral", LATERAL_TOE[self.axle_name],
                     sign * math.degrees(mean(p, m, "toe_in_rad")) / (2 * F / 1e3), "deg/kN"))
        F = loads.longitudinal_N
        p, m = run("longitudinal", F)
        rows.append(("longitudinal", "longitudinal stiffness", 2 * F / -mean(p, m, "x_m") / 1e6, "kN/mm"))
        rows.append(("longitudinal", "toe-in per braking force", math.degrees(mean(p, m, "toe_in_rad")) / (2 * F / 1e3),
                     "deg/kN"))
        M = loads.moment_Nm
        p, m = run("turning", M)
        rows.append(("turning", "steering compliance under Mz", math.degrees(mean(p, m, "steer_rad")) / (2 * M / 1e3),
                     "deg/kNm"))
        return rows

    def curve(self, test, steps) -> list:
        """K&C curves (Figs. 3.9, 3.10): per load step the left wheel's measures (x, y, z, toe, camber)."""
        out = []
        for a in steps:
            (f, mz), _ = self.pair(test, a)
            r = self.solve(f, mz)[LEFT]
            d = self.design[LEFT]
            out.append({"test": test, "load": a, **{k: r[k] - d[k] for k in r}})
        return out


# ---- Ackermann (Fig. 3.6) ------------------------------------------------------------------------

#: rack travels [m] of the Ackermann curve (steering to the left: the left wheel is the inner one)
ACKERMANN_RACK_M = (0.01, 0.02, 0.03, 0.04, 0.05, 0.06)


def ideal_inner_angle(outer_rad, wheelbase_m, track_m):
    """Inner-wheel angle of complete Ackermann steering for a given outer-wheel angle [rad]: both wheels'
    normals meet on the rear-axle line, cot(outer) - cot(inner) = track / wheelbase (section 3.2: the
    line from the rear-axle centre to the front contact points)."""
    return math.atan(wheelbase_m / (wheelbase_m / math.tan(outer_rad) - track_m))


def ackermann_share(outer_rad, inner_rad, wheelbase_m, track_m) -> float:
    """Share of Ackermann [-]: the inner wheel's excess over the outer one, as a fraction of the excess
    complete Ackermann would give (0 parallel steering, 1 complete Ackermann)."""
    ideal = ideal_inner_angle(outer_rad, wheelbase_m, track_m)
    return (inner_rad - outer_rad) / (ideal - outer_rad)


def ackermann_curve(vehicle=None, rack_m=ACKERMANN_RACK_M):
    """The front axle on the K&C rig (static pad loads), steered to the left through the steering wheel:
    per rack travel the steering-wheel angle, both wheels' steer angles, the ideal inner angle and the
    share. Columns: rack_travel_mm, steering_wheel_deg, outer_deg, inner_deg, ideal_inner_deg,
    ackermann_share, steering_ratio."""
    import pandas as pd
    rig = KCRig(vehicle, axle="front")
    car, rack = rig.vehicle, rig.axle.rack
    L, track = car.global_.wheelbase_m, car.global_.track_front_m
    rows = []
    for r in rack_m:
        rack.hold_at(r / rack.pinion_radius_m)
        m = rig.solve(from_last=True)                  # walked out from the previous rack travel
        # from the design state: the static load already toes the wheels a little (K&C curves exclude
        # static settings, Fig. 3.9), and that offset is of the order of the Ackermann excess
        inner = m[LEFT]["steer_rad"] - rig.design[LEFT]["steer_rad"]
        outer = m[RIGHT]["steer_rad"] - rig.design[RIGHT]["steer_rad"]
        sw = rack.steering_wheel_angle_rad()
        rows.append({"rack_travel_mm": 1e3 * rack.rack_travel_m(rig.builder), "steering_wheel_deg": math.degrees(sw),
                     "outer_deg": math.degrees(outer), "inner_deg": math.degrees(inner),
                     "ideal_inner_deg": math.degrees(ideal_inner_angle(outer, L, track)),
                     "ackermann_share": ackermann_share(outer, inner, L, track),
                     "steering_ratio": sw / (0.5 * (inner + outer))})
    return pd.DataFrame(rows)


def pinion_radius_for_steer_ratio(vehicle, ratio=None, rack_m=0.002) -> float:
    """The pinion radius [m/rad] that gives the front axle the overall steering ratio ``ratio`` (default:
    the vehicle's Table A.2 value) at small steer angles. The road-wheel angle depends on the rack
    travel only, and the rack travel is the pinion radius times the steering-wheel angle, so the ratio
    is inversely proportional to the radius: one rig measurement at ``rack_m`` of travel fixes it."""
    ratio = vehicle.global_.steer_ratio if ratio is None else float(ratio)
    measured = float(ackermann_curve(vehicle, rack_m=(rack_m,))["steering_ratio"].iloc[0])
    return vehicle.steering.pinion_radius_m * measured / ratio


def curve_share(curve) -> float:
    """One share for the whole curve [-]: the least-squares ratio of the inner wheel's excess over the
    outer one to the excess complete Ackermann would give (the large angles, where it matters, weigh most)."""
    a = np.radians(curve["inner_deg"] - curve["outer_deg"])
    b = np.radians(curve["ideal_inner_deg"] - curve["outer_deg"])
    return float((a * b).sum() / (b * b).sum())


def _ackermann_rows(vehicle):
    c = ackermann_curve(vehicle)
    rows = []
    for _, p in c.iterrows():
        at = f"at rack {p['rack_travel_mm']:.0f} mm"
        rows += [("ackermann", f"outer wheel steer angle {at}", p["outer_deg"], "deg"),
                 ("ackermann", f"inner wheel steer angle {at}", p["inner_deg"], "deg"),
                 ("ackermann", f"ideal inner wheel steer angle {at}", p["ideal_inner_deg"], "deg")]
    rows.append(("ackermann", "Ackermann share", 100.0 * curve_share(c), "%"))
    rows.append(("ackermann", "overall steering ratio", c["steering_ratio"].iloc[0], "-"))
    return rows


# ---- the kc-front / kc-rear study -----------------------------------------------------------------

#: Table 3.1 / 3.2 rows of vehicle/thesis_reference.csv, by (axle, quantity)
REFERENCE_IDS = {
    "bounce stiffness": "bounce_stiffness", "roll stiffness": "roll_stiffness",
    "lateral stiffness": "lateral_stiffness", "toe-out per lateral force": "toe_lateral",
    "toe-in per lateral force": "toe_lateral", "longitudinal stiffness": "longitudinal_stiffness",
    "toe-in per braking force": "toe_longitudinal", "steering compliance under Mz": "steering_stiffness"}
#: rows answered by the vehicle data rather than a thesis result: quantity -> (value of the data, source)
DATA_TARGETS = {"overall steering ratio": (lambda car: car.global_.steer_ratio, "p. 72, Table A.2 (steer ratio)")}
TABLE = {"front": "tab3_1", "rear": "tab3_2"}
#: front-axle quantities answering reference rows outside Table 3.1
FRONT_REFERENCE = {"Ackermann share": "fig3_6_ackermann_share"}
COLUMNS = ["test", "quantity", "value", "unit", "target", "target_source"]
CURVE_STEPS = {"bounce": 1500.0, "roll": 1000.0, "lateral": 2000.0, "longitudinal": 2000.0, "turning": 1000.0}


def kc_quantities(vehicle, axle) -> dict:
    """quantity -> value: the rig's Table 3.1/3.2 rates and kinematic gradients, and for the front axle
    the Ackermann share [%] (what the tuning works on)."""
    out = {q: v for _, q, v, _ in KCRig(vehicle, axle=axle).rates()}
    if axle == "front":
        out["Ackermann share"] = 100.0 * curve_share(ackermann_curve(vehicle))
    return out


def reference_id(axle, quantity):
    """The vehicle/thesis_reference.csv row a K&C quantity of ``axle`` answers, or None."""
    if quantity in FRONT_REFERENCE:
        return FRONT_REFERENCE[quantity] if axle == "front" else None
    return f"{TABLE[axle]}_{REFERENCE_IDS[quantity]}" if quantity in REFERENCE_IDS else None


def tuning_targets(axle) -> dict:
    """quantity -> thesis value of every reference row the axle's K&C answers."""
    ref = _reference()
    quantities = [q for q in REFERENCE_IDS if q not in LATERAL_TOE.values() or q == LATERAL_TOE[axle]]
    quantities += list(FRONT_REFERENCE) if axle == "front" else []
    return {q: float(ref.loc[reference_id(axle, q), "value"]) for q in quantities
            if reference_id(axle, q) in ref.index}


def _reference():
    import pandas as pd
    from ..paths import vehicle_dir
    return pd.read_csv(vehicle_dir() / "thesis_reference.csv").set_index("id")


#: eigen-analysis rows (full car, rolling): mode -> thesis reference id (chapter 5's quarter car)
MODE_REFERENCE = {"body bounce": "ch5_bounce_freq", "body pitch": None, "body roll": None,
                  "front wheel hop": "ch5_wheel_hop_freq", "rear wheel hop": "ch5_wheel_hop_freq"}


def run_kc(axle="front", quick=False, vehicle=None):
    """The Table 3.1 (front) / 3.2 (rear) quantities beside the thesis's values, one row per entry, the
    kinematic gradients of the bounce test, for the front the Ackermann curve (test ``ackermann``: both
    wheels' and the ideal inner steer angle per rack travel), the Ackermann share (Fig. 3.6) and the
    overall steering ratio (Table A.2), and the full car's body and this axle's wheel-hop
    eigenfrequencies (``quick`` changes nothing: the whole study takes a few seconds)."""
    import pandas as pd
    from ..vehicle.assembly import FullVehicle
    from ..vehicle.eigen import modes
    rig = KCRig(vehicle, axle=axle)
    ref = _reference()
    rows = []
    produced = rig.rates() + (_ackermann_rows(rig.vehicle) if axle == "front" else [])
    for test, quantity, value, unit in produced:
        rid = reference_id(axle, quantity)
        if rid in ref.index:
            target, source = float(ref.loc[rid, "value"]), str(ref.loc[rid, "source"])
        elif quantity in DATA_TARGETS:
            target, source = float(DATA_TARGETS[quantity][0](rig.vehicle)), DATA_TARGETS[quantity][1]
        else:
            target, source = float("nan"), ""
        rows.append((test, quantity, float(value), unit, target, source))
    car = FullVehicle(rig.vehicle, rolling=True)
    car.static_equilibrium()
    for mode, f in modes(car).items():
        if mode.endswith("wheel hop") and not mode.startswith(axle):
            continue
        rid = MODE_REFERENCE[mode]
        target, source = (float(ref.loc[rid, "value"]), f"{ref.loc[rid, 'source']} (quarter car)") \
            if rid in ref.index else (float("nan"), "")
        rows.append(("eigen", f"{mode} frequency", f, "Hz", target, source))
    return pd.DataFrame(rows, columns=COLUMNS)


def kc_curves(axle="front", quick=False, vehicle=None):
    """The K&C curves (Figs. 3.9/3.10 front, 3.15/3.16 rear), left wheel, changes from the design state:
    columns test, load (N or N m at each pad), x_mm, y_mm, z_mm, toe_in_deg, camber_deg, steer_deg."""
    import pandas as pd
    rig = KCRig(vehicle, axle=axle)
    n = 5 if quick else 21
    out = []
    for test in TESTS:
        for r in rig.curve(test, np.linspace(-CURVE_STEPS[test], CURVE_STEPS[test], n)):
            out.append({"test": test, "load": r["load"], "x_mm": 1e3 * r["x_m"], "y_mm": 1e3 * r["y_m"],
                        "z_mm": 1e3 * r["z_m"], "toe_in_deg": math.degrees(r["toe_in_rad"]),
                        "camber_deg": math.degrees(r["camber_rad"]), "steer_deg": math.degrees(r["steer_rad"])})
    return pd.DataFrame(out)
