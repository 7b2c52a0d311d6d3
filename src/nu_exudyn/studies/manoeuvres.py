"""The validation manoeuvres of thesis section 3.4 and Appendix B as studies (issue 7), unloaded and loaded.

One study per test, all of kind ``manoeuvre``. Each operating point (test x load state, or finer: a
lateral-acceleration step, a deceleration step, a variant) is one grid point, so the points run in
parallel and a failure is reported for its point. The table is tidy and long: ``load_state``,
``variant``, then ``status``/``error``, then ``quantity, x, y, unit, x_name, x_unit`` (curves) and the
scalar metrics as rows with ``x`` empty and ``thesis_value`` where the thesis states one (the
summary carries the same scalars as ``metric_unit@load_state[,variant]``; ids of
``vehicle/thesis_reference.csv`` as keys where a metric answers a thesis number).

A run that is not a valid test is ``failed`` with the reason and keeps its rows (for data.csv; the
figures draw it dashed, the fits and thesis comparisons leave it out): an ISO 4138 step off its circle
(path radius > 10 % from R) or spun (also when the solver then gave up on the spinning car: the step is
past the car's grip limit), or whose solver gave up on a car still on its circle (numerical: the held
step below it is then only a lower bound of the limit); an ISO 3888 lane change whose body leaves a cone
lane. The summary says per run ``run_status@load_state[,variant]``: ``ok`` or ``failed: reason``.
"""
import math
from typing import NamedTuple

import numpy as np
import pandas as pd

from . import manoeuvre_tests as mt

LOAD_STATES = ("unloaded", "loaded")
KIND = "manoeuvre"
#: ISO 4138 asks for steps of at most 0.5 m/s^2 (the manoeuvre file lists them); 1 m/s^2 steps halve
#: the study's wall time (~50 s a point) and keep two points below 1 m/s^2 for the Ackermann limit
_ISO4138_STEPS = (0.5, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0)



class _Test(NamedTuple):
    """One manoeuvre study. Grids: tuples of point arguments after the load state; durations are
    simulated seconds."""
    point: object
    grid: list
    quick_grid: list
    timing: object
    quick_timing: object
    file: str
    figure: str
    title: str


_TESTS = {
    "iso4138-steady-circular": _Test(
        mt.point_steady_circular, [(ls, a) for ls in LOAD_STATES for a in _ISO4138_STEPS],
        [(ls, 2.0) for ls in LOAD_STATES], mt.Timing(4.5, 7.5),
        mt.Timing(3.0, 4.0),     # quick: still long enough to settle on the circle (the 10 % radius rule)
        "iso4138-steady-circular", "Figs. 3.18, 3.20",
        "Steady-state circular test, R = 100 m: steering-wheel angle, side slip and roll against a_y"),
    "iso7401-random-steer": _Test(
        # the file's run: 2 s straight, then the input (5 s lead-in + 2 analysed periods of 20 s)
        mt.point_random_steer, [(ls,) for ls in LOAD_STATES], [("unloaded",)], mt.Timing(2.0, 47.0),
        mt.Timing(0.5, 6.5), "iso7401-random-steer", "Figs. 3.19, 3.21",
        "Random steer at 100 km/h: yaw rate / steer, a_y / steer, roll / a_y (H1, coherence), 0-4 Hz"),
    "iso3888-lane-change": _Test(
        mt.point_lane_change, [(ls,) for ls in LOAD_STATES], [("unloaded",)], mt.Timing(1.0, 7.8),
        mt.Timing(1.0, 7.8),     # quick: the whole track (a run that stops half-way is not a valid ISO 3888 run)
        "iso3888-lane-change", "Appendix B: lane change",
        "Double lane change (ISO 3888-1) at 80 km/h, path-following driver (thesis Fig. B.1)"),
    "iso7401-j-turn": _Test(
        mt.point_j_turn, [(ls,) for ls in LOAD_STATES], [("unloaded",)], mt.Timing(1.0, 5.0),
        mt.Timing(0.5, 2.0), "iso7401-j-turn", "Fig. B.2",
        "Step steer (J-turn) at 100 km/h: overshoot and response times of yaw rate and a_y"),
    "braking-straight": _Test(
        mt.point_braking, [(ls, 100.0) for ls in LOAD_STATES], [("unloaded", 100.0)], mt.Timing(1.5, 6.5),
        mt.Timing(0.3, 4.2), "braking-straight", "Table B.1",
        "Straight-line braking from 100 km/h: stopping distance, time, mean deceleration"),
    "iso7975-brake-in-turn": _Test(
        mt.point_brake_in_turn, [(ls, a) for ls in LOAD_STATES for a in (2.0, 4.0, 6.0)], [("unloaded", 4.0)],
        mt.Timing(6.0, 8.0), mt.Timing(1.0, 2.2), "iso7975-brake-in-turn", "Fig. B.3",
        "Brake in a turn, R = 100 m, a_y0 = 4 m/s^2: values 1 s after the brake onset"),
    "iso7975-power-off": _Test(
        mt.point_power_off, [(ls,) for ls in LOAD_STATES], [("unloaded",)], mt.Timing(6.0, 8.0),
        mt.Timing(1.0, 2.2), "iso7975-power-off", "Fig. B.4",
        "Power-off in a turn, R = 100 m, a_y0 = 4 m/s^2: values 1 s after the throttle release"),
    "iso12021-crosswind": _Test(
        mt.point_crosswind, [("unloaded", "front_to_rear"), ("loaded", "front_to_rear"), ("unloaded", "at_cog")],
        [("unloaded", "front_to_rear")], mt.Timing(1.44, 3.5), mt.Timing(0.3, 1.8), "iso12021-crosswind",
        "Fig. B.5", "Crosswind 18 m/s over 28.3 m, steering held: applied front to rear, and at the CoG"),
    "fig3-5-steering-step": _Test(
        mt.point_steering_step, [(ls, c) for ls in LOAD_STATES for c in ("compliant", "rigid")],
        [("unloaded", "compliant"), ("unloaded", "rigid")], mt.Timing(1.0, 4.0), mt.Timing(0.5, 1.5),
        "fig3-5-steering-step", "Fig. 3.5",
        "Steering-wheel step at 50 km/h with and without steering compliance"),
}

#: our metric -> thesis_reference.csv ids it answers (the thesis ran Appendix B with the unloaded car)
THESIS_KEYS = {
    ("braking-straight", "stopping_distance"): ("tabB1_brake_distance_meas", "tabB1_brake_distance_sim"),
    ("braking-straight", "stopping_time"): ("tabB1_brake_time_meas", "tabB1_brake_time_sim"),
    ("braking-straight", "mean_deceleration"): ("tabB1_decel_meas", "tabB1_decel_sim"),
    ("iso7975-power-off", "mean_deceleration_to_1s"): ("appB_power_off_decel",),
    ("iso4138-steady-circular", "max_ay_on_circle"): ("sec34_steady_ay_max",),
}


def manoeuvre_specs() -> dict:
    """study name -> (figure, title): the catalogue (definitions.py) makes a ``manoeuvre`` study of each."""
    return {name: (spec.figure, spec.title) for name, spec in _TESTS.items()}


def manoeuvre_grid(study, quick: bool) -> list:
    spec = _TESTS[study.name]
    return list(spec.quick_grid if quick else spec.grid)


def manoeuvre_files(study) -> list:
    from ..paths import vehicle_dir
    d = vehicle_dir()
    files = [d / "bmw_e39.toml", d / "dampers" / "front_mcpherson.csv", d / "dampers" / "rear_multilink.csv",
             d / "tyres" / "radial_vehicle.toml"]
    from ..models.magic_formula import MagicFormulaTyre
    files.append(d / "tyres" / MagicFormulaTyre.DEFAULT_FILE)
    if _TESTS[study.name].file:
        files.append(d / "manoeuvres" / f"{_TESTS[study.name].file}.toml")
    return files


class _Point:
    """Picklable callable of one study's points (for the process pool)."""

    def __init__(self, name, quick):
        self.name, self.quick = name, quick

    def __call__(self, point):
        spec = _TESTS[self.name]
        return spec.point(*point, timing=spec.quick_timing if self.quick else spec.timing)


def _variant(point) -> str:
    rest = point[1:]
    if not rest:
        return ""
    v = rest[0]
    return f"{v:g}" if isinstance(v, float) else str(v)


def run_manoeuvre_study(study, ctx) -> pd.DataFrame:
    """The study's long table; ``ctx`` (kinds.RunContext) runs the points."""
    grid = manoeuvre_grid(study, ctx.quick)
    results = ctx.points(_Point(study.name, ctx.quick), grid, study.name)
    records = []
    for point, r in zip(grid, results):
        base = {"load_state": point[0], "variant": _variant(point), "status": r["status"], "error": r["error"]}
        if r["status"] != "ok" and not r.get("rows"):
            records.append({**base, "quantity": "", "x": math.nan, "y": math.nan, "unit": "", "x_name": "",
                            "x_unit": "", "thesis_value": math.nan})
            continue
        for q, x, y, unit, xn, xu in r["rows"]:
            records.append({**base, "quantity": q, "x": x, "y": y, "unit": unit, "x_name": xn, "x_unit": xu,
                            "thesis_value": math.nan})
        for q, y, unit in r["metrics"]:
            records.append({**base, "quantity": q, "x": math.nan, "y": y, "unit": unit, "x_name": "", "x_unit": "",
                            "thesis_value": _thesis_value(study.name, q, point[0], base["variant"])})
    df = pd.DataFrame.from_records(records)
    extra = _derived_rows(study, df)
    if extra:
        df = pd.concat([df, pd.DataFrame.from_records(extra)], ignore_index=True)
    return df


def _comparable(study_name, variant) -> bool:
    """Table B.1 is a stop from 100 km/h: a quick run's slower stop answers nothing."""
    return study_name != "braking-straight" or variant == "100"


def _thesis_value(study_name, quantity, load_state, variant):
    ids = THESIS_KEYS.get((study_name, quantity))
    if not ids or load_state != "unloaded" or not _comparable(study_name, variant):
        return math.nan
    from .thesis_reference import load_reference
    rows = {r["id"]: r for r in load_reference()}
    return float(rows[ids[0]]["value"]) if ids[0] in rows else math.nan


def tidy(df):
    """The table as the figures and summaries read it: ``variant`` a string ("" for none) also after a
    round trip through CSV (which reads "" as NaN and "100" as 100.0)."""
    def text(v):
        if isinstance(v, str):
            return v
        return "" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:g}"
    return df.assign(variant=[text(v) for v in df["variant"]])


def _metric_rows(df):
    return df[(df["status"] == "ok") & df["x"].isna() & (df["quantity"] != "")]


def _curve(df, load_state, quantity):
    sub = df[(df["status"] == "ok") & (df["load_state"] == load_state) & (df["quantity"] == quantity) & df["x"].notna()]
    return sub.sort_values("x")


def _derived_rows(study, df) -> list:
    """Study-level results computed from the points: the ISO 4138 gradients and the bicycle-model
    side slip (section 3.4) per load state."""
    if study.name != "iso4138-steady-circular" or not len(df):
        return []
    from ..analysis import handling
    from ..models.bicycle import bicycle_from_vehicle
    from ..params.vehicle import load_vehicle
    car = load_vehicle()
    g = car.global_
    R = 100.0
    out = []
    for ls in LOAD_STATES:
        sw = _curve(df, ls, "steering_wheel_angle")
        pts = sw[["x", "y"]].rename(columns={"y": "sw"})
        for q, col in (("sideslip_angle", "beta"), ("roll_angle", "roll"), ("holds_circle", "holds"),
                       ("steering_wheel_spread_in_window", "spread")):
            pts = pts.merge(_curve(df, ls, q)[["x", "y"]].rename(columns={"y": col}), on="x")
        base = {"load_state": ls, "variant": "", "status": "ok", "error": "", "x_name": "", "x_unit": "",
                "thesis_value": math.nan}

        def metric(q, y, unit, thesis=math.nan):
            out.append({**base, "quantity": q, "x": math.nan, "y": float(y), "unit": unit, "thesis_value": thesis})
        held = pts[pts["holds"] > 0.5]
        if len(held):
            # the steps by name (a held step's measured a_y sits a little below its nominal one)
            holds = _curve(df, ls, "holds_circle")
            limit = circle_limit(df, ls, float(holds.loc[holds["y"] > 0.5, "variant"].astype(float).max()))
            metric("max_ay_on_circle", held["x"].max(), "m/s^2", 8.0 if ls == "unloaded" else math.nan)
            if limit:
                # the highest held step is a lower bound, not the car's limit: not comparable
                out[-1].update(status="failed", error=limit)
        fit = held[held["x"] <= 4.0]
        if len(fit):
            metric("max_steering_wheel_spread_in_fit", fit["spread"].max(), "deg")
        if len(fit) >= 2:
            grad = handling.steady_state_gradients(
                fit["x"].to_numpy(), np.radians(fit["sw"].to_numpy()), g.steer_ratio,
                beta_rad=np.radians(fit["beta"].to_numpy()), roll_rad=np.radians(fit["roll"].to_numpy()),
                wheelbase_m=g.wheelbase_m, radius_m=R)
            for k, unit in (("understeer_gradient_deg_per_mps2", "deg/(m/s^2)"),
                            ("steering_wheel_angle_gradient_deg_per_mps2", "deg/(m/s^2)"),
                            ("steering_wheel_angle_at_zero_ay_deg", "deg"), ("ackermann_steering_wheel_angle_deg", "deg"),
                            ("sideslip_gradient_deg_per_mps2", "deg/(m/s^2)"), ("sideslip_at_zero_ay_deg", "deg"),
                            ("roll_gradient_deg_per_mps2", "deg/(m/s^2)")):
                metric(k.rsplit("_deg", 1)[0], grad[k], unit)
        # the bicycle-model side slip the thesis quotes, with the car's own data (rear axle C2 from the
        # Magic Formula at the rear corner loads), over the a_y range of the points: ISO sign (+ left)
        ref = bicycle_from_vehicle(ls, car)
        # over the held steps only: a step where the car left the circle has no meaningful a_y
        ay = np.linspace(0.0, max(8.0, float(held["x"].max()) if len(held) else 8.0), 17)
        b = handling.bicycle_sideslip(ref.a_m, ref.b_m, ref.mass_kg, np.sqrt(ay * R), R,
                                      ref.rear_cornering_stiffness_N_per_rad)
        for x, y in zip(ay, np.degrees(b["beta_rad"])):
            out.append({**base, "quantity": "sideslip_angle_bicycle_model", "x": float(x), "y": float(y), "unit": "deg",
                        "x_name": "lateral_acceleration", "x_unit": "m/s^2"})
        ack = g.steer_ratio * g.wheelbase_m / R * 180.0 / math.pi
        for x in (0.0, float(ay[-1])):
            out.append({**base, "quantity": "ackermann_steering_wheel_angle", "x": x, "y": ack, "unit": "deg",
                        "x_name": "lateral_acceleration", "x_unit": "m/s^2"})
        metric("bicycle_sideslip_gradient", -ref.mass_kg * ref.a_m / (ref.rear_cornering_stiffness_N_per_rad
                                                                       * ref.wheelbase_m) * 180 / math.pi,
               "deg/(m/s^2)")
        metric("bicycle_understeer_gradient", ref.understeer_gradient_deg_per_mps2, "deg/(m/s^2)")
    return out


def circle_limit(df, load_state, max_held_ay) -> str:
    """Why the highest held ISO 4138 step (``max_held_ay``, its nominal a_y) is not the car's limit ("" if it is): the
    next step up did not leave the circle but failed for a numerical reason (the solver), so where the
    car would leave the circle is not known."""
    pts = df[(df["load_state"] == load_state)].drop_duplicates(["variant"])
    above = [(float(v), st, err) for v, st, err in zip(pts["variant"], pts["status"], pts["error"])
             if v not in ("", None) and float(v) > max_held_ay + 1e-9]
    if not above:
        return ""
    v, st, err = min(above)
    if st == "ok" or "left the circle" in str(err) or "spun" in str(err):
        return ""
    return (f"the step above, {v:g} m/s^2, failed for a numerical reason ({err}), not by leaving the circle: "
            f"{max_held_ay:g} m/s^2 is a lower bound of the limit")


def _key(quantity, unit):
    suffix = {"m": "m", "s": "s", "m/s": "mps", "m/s^2": "mps2", "deg": "deg", "deg/s": "deg_per_s", "km/h": "kmh", "1/s": "1_per_s",
              "Hz": "hz", "N": "N", "N m": "Nm", "%": "percent", "deg/(m/s^2)": "deg_per_mps2", "-": ""}.get(unit, "")
    return f"{quantity}_{suffix}" if suffix and not quantity.endswith("_" + suffix) else quantity


def manoeuvre_summary(study, df) -> dict:
    """Scalars per load state (``KEY@load_state[,variant]``), the thesis-id keys for the reference table,
    and for ISO 4138 the sentence comparing the load states."""
    df = tidy(df)
    # the study-level rows of ISO 4138 (gradients, limits: variant "") are not runs
    runs = df[df["variant"] != ""] if study.name == "iso4138-steady-circular" else df
    points = runs.drop_duplicates(["load_state", "variant"])
    # a point is a (load state, variant) of the grid, not a row of the long table
    out = {"points": int(len(points)), "failed_points": int((points["status"] != "ok").sum())}
    for _, p in points.iterrows():
        # one line per run: ok, or failed with the reason (the table's rows of a run are its samples)
        label = p["load_state"] + (f",{p['variant']}" if p["variant"] else "")
        out[f"run_status@{label}"] = "ok" if p["status"] == "ok" else f"failed: {p['error']}"
    study_rows = df[~df.index.isin(runs.index)]
    for _, r in study_rows[(study_rows["status"] != "ok") & (study_rows["quantity"] != "")].iterrows():
        # a study-level metric that is not a result (e.g. a limit not found): its reason
        label = r["load_state"] + (f",{r['variant']}" if r["variant"] else "")
        out[f"{_key(r['quantity'], r['unit'])}_status@{label}"] = f"failed: {r['error']}"
    if study.name == "braking-straight":
        text = braking_drift_note(df)
        if text:
            out["finding"] = text
    for _, r in _metric_rows(df).iterrows():
        label = r["load_state"] + (f",{r['variant']}" if r["variant"] else "")
        out[f"{_key(r['quantity'], r['unit'])}@{label}"] = float(r["y"])
        for ref in THESIS_KEYS.get((study.name, r["quantity"]), ()):
            if r["load_state"] == "unloaded" and _comparable(study.name, r["variant"]):
                out[f"{ref}@unloaded car"] = float(r["y"])
    if study.name == "iso4138-steady-circular":
        text = loaded_vs_unloaded(out)
        if text:
            out["finding"] = text
    return out


def braking_drift_note(df) -> str:
    """The straight stop's lateral drift and its cause, per load state, from the table's metrics."""
    m = _metric_rows(df)
    parts = []
    for ls in LOAD_STATES:
        sub = m[m["load_state"] == ls].set_index("quantity")["y"]
        if "lateral_drift" not in sub or "cog_lateral_offset" not in sub:
            continue
        parts.append(f"{ls}: {sub['lateral_drift']:+.2f} m with the body CoG {1000 * sub['cog_lateral_offset']:+.0f} mm "
                     "off the centre line")
    if not parts:
        return ""
    return ("lateral drift in the straight stop (" + "; ".join(parts) + "): under the ABS each wheel brakes at "
            "its own friction limit, so a CoG off the centre line (implied by the tabled corner weights) loads "
            "and brakes one side more; the same car with its CoG on the centre line stops on its line "
            "(tests/integration/test_manoeuvres.py). The record ends at standstill")


def loaded_vs_unloaded(summary) -> str:
    """The loaded car against the unloaded one, in words, as the ISO 4138 numbers say; beside it the
    thesis's remark (p. 38) on its loaded side slip."""
    try:
        eta = {ls: summary[f"understeer_gradient_deg_per_mps2@{ls}"] for ls in LOAD_STATES}
        beta = {ls: summary[f"sideslip_gradient_deg_per_mps2@{ls}"] for ls in LOAD_STATES}
    except KeyError:
        return ""
    spread = {ls: summary.get(f"max_steering_wheel_spread_in_fit_deg@{ls}", 0.0) for ls in LOAD_STATES}
    unsteady = [ls for ls in LOAD_STATES if spread[ls] > 10.0]
    caveat = "" if not unsteady else (
        "; but the " + " and ".join(unsteady) + " car's points are not steady (the steering wheel swings by up "
        f"to {max(spread[ls] for ls in unsteady):.0f} deg within the averaging window), so the comparison is rough")
    more = "more" if eta["loaded"] > eta["unloaded"] else "less"
    # beta falls (ISO sign, left turn) with a_y: a more negative gradient is a larger side slip
    larger = "larger" if abs(beta["loaded"]) > abs(beta["unloaded"]) else "smaller"
    return (f"the loaded car is {more} understeered than the unloaded one (understeer gradient "
            f"{eta['loaded']:.3g} against {eta['unloaded']:.3g} deg/(m/s^2)) and its side-slip angle grows "
            f"{larger} with lateral acceleration ({beta['loaded']:.3g} against {beta['unloaded']:.3g} deg/(m/s^2)); "
            "the thesis found its loaded side slip too high against the measurement and put it down to the "
            "rear cornering stiffness C2 in the second term of beta = -b/R + a m V^2/(C2 l R) (p. 38)" + caveat)
