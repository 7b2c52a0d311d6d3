"""Kind ``steering_wheel``: the steering wheel's shake and the rack force against speed for each in-plane
and lateral effect on the front-left tyre (issue 17 item 3; rigs/steering_wheel).

Points ``(model, steering, effect, speed_kmh)``: the frequency-domain twin (in-plane effects: it has no
lateral input) with the steering wheel released (hands off) at every speed of the grid, quick form
included, and held (full form); the nonlinear car with the wheel released, every effect (the lateral
ones only here) at :data:`CAR_SPEEDS_KMH`, full form only (a car point costs minutes: the quick form
stays within its time aim).
"""
from functools import partial

import numpy as np
import pandas as pd

from ...models.catalogue import named_nonuniformity
from ...models.lateral_contact import LateralLaw
from ...rigs.steering_wheel import car_point, twin_rows
from .base import StudyKind

TWIN, CAR = "full_vehicle_twin", "full_vehicle"
#: the nonlinear car's speeds (full form): below, in and above the steering wheel's own mode's order-1 band
CAR_SPEEDS_KMH = (40.0, 80.0, 120.0)
LEAD = ("model", "effect", "speed_kmh", "steering", "rack_force_pp_N", "rack_force_h1_N", "sw_acc_pp_radps2",
        "sw_acc_h1_radps2", "sw_rim_rms_mps2", "sw_rim_Wh_rms_mps2", "rack_force_mean_N", "delta_sw_mean_rad",
        "yaw_rate_mean_radps", "Fy_h1_N")


def is_lateral(nonuniformity) -> bool:
    return not LateralLaw(nonuniformity).is_zero


def _point(tyre, params, point):
    model, steering, name, v = point
    nu = named_nonuniformity(name, params)
    if model == TWIN:
        return twin_rows(tyre, nu, [v], steering)[0]
    return car_point(tyre, nu, v, steering)


class SteeringWheel(StudyKind):
    name = "steering_wheel"
    report_part = "full-vehicle"
    figure = "steering_wheel"
    caption = "steering_wheel"

    def grid(self, study, quick):
        from ...params.tyre import load_tyre
        params = load_tyre(study.tyre)
        speeds = super().grid(study, quick)
        names = list(study.nonuniformity_names)
        in_plane = [n for n in names if not is_lateral(named_nonuniformity(n, params))]
        pts = [(TWIN, "free", n, float(v)) for n in in_plane for v in speeds]
        if not quick:
            pts += [(TWIN, "held", n, float(v)) for n in in_plane for v in speeds]
            pts += [(CAR, "free", n, v) for n in names for v in CAR_SPEEDS_KMH]
        return pts

    def run(self, study, params, ctx):
        tyre = ctx.tyre or study.tyre
        grid = self.grid(study, ctx.quick)
        rows = ctx.points(partial(_point, tyre, params), grid, study.name)
        df = pd.DataFrame(rows)
        for col, vals in (("speed_kmh", [p[3] for p in grid]), ("effect", [p[2] for p in grid]),
                          ("steering", [p[1] for p in grid]), ("model", [p[0] for p in grid])):
            if col in df:
                df = df.drop(columns=col)
            df.insert(0, col, vals)
        if "status" not in df:
            df["status"] = "ok"
        df["status"] = df["status"].fillna("ok")
        if "error" not in df:
            df["error"] = ""
        df["error"] = df["error"].fillna("")
        lead = [c for c in LEAD if c in df]
        return df[[c for c in df if c in ("status", "error")] + lead
                  + [c for c in df if c not in lead and c not in ("status", "error")]]

    def summary(self, study, df, params):
        """Per model, steering and effect (``{model}-{steering}.{effect}.*``): the largest rack force
        peak-to-peak and the largest Wh-weighted rim acceleration of the released wheel, with their speeds;
        for the twin (in-plane effects only) the lateral leakage: the first-order hub Fy against the in-plane hub
        force (the larger of Fx and Fz) at the speed where that is largest."""
        ok = df[df["status"] == "ok"]
        out = {}
        for (model, steering, effect), g in ok.groupby(["model", "steering", "effect"]):
            key = f"{model}-{steering}.{effect}"
            if "rack_force_pp_N" in g and g["rack_force_pp_N"].notna().any():
                i = g["rack_force_pp_N"].idxmax()
                out[f"{key}.rack_force_pp_max_N"] = float(g.loc[i, "rack_force_pp_N"])
                out[f"{key}.rack_force_pp_max_speed_kmh"] = float(g.loc[i, "speed_kmh"])
            if steering == "free" and "sw_rim_Wh_rms_mps2" in g and g["sw_rim_Wh_rms_mps2"].notna().any():
                i = g["sw_rim_Wh_rms_mps2"].idxmax()
                out[f"{key}.sw_rim_Wh_rms_max_mps2"] = float(g.loc[i, "sw_rim_Wh_rms_mps2"])
                out[f"{key}.sw_rim_Wh_rms_max_speed_kmh"] = float(g.loc[i, "speed_kmh"])
            if model == TWIN and {"Fx_h1_N", "Fy_h1_N", "Fz_h1_N"} <= set(g):
                # the lateral leakage: order-1 hub Fy against the in-plane hub force (the larger of Fx
                # and Fz: an effective-radius variation drives Fx, a runout Fz), where that is largest
                in_plane = g[["Fx_h1_N", "Fz_h1_N"]].max(axis=1)
                if (in_plane > 0).any():
                    i = in_plane.idxmax()
                    out[f"{key}.hub_Fy_to_in_plane_h1"] = float(g.loc[i, "Fy_h1_N"] / in_plane[i])
                    out[f"{key}.hub_Fy_to_in_plane_h1_speed_kmh"] = float(g.loc[i, "speed_kmh"])
        return out
