"""Kind ``tyre_beat``: two non-uniform front tyres a radius offset apart, straight ahead on the full
car — the envelope of the steering (rack) acceleration, the hub force and the body's vertical
acceleration, and the beat period against the kinematic prediction (rigs/tyre_beat).

The table is long (``variant``, ``status``/``error``, ``quantity, x, y, unit, x_name, x_unit``, as the
manoeuvres'): the envelopes as histories over time, the radii and periods as metrics (``x`` empty).
One operating point is (speed, free-radius offset); the quick form runs one point at a larger offset
and a higher speed (a short beat) for a bit more than one beat period.
"""
from functools import partial
import math

import numpy as np
import pandas as pd

from ...models.catalogue import named_nonuniformity
from ...rigs.tyre_beat import beat_run
from .base import StudyKind

#: beat periods in a run: a bit more than one (the fit's model is exact for two sinusoids: one period
#: determines it; the slow test runs two); the full form's longest (2 mm at 100 km/h) is ~15 s simulated
BEATS, QUICK_BEATS = 1.3, 1.15
#: the acceptance: the steering acceleration's beat period within this of the kinematic one
PERIOD_TOLERANCE_PCT = 5.0
COLUMNS = ["variant", "speed_kmh", "free_radius_offset_mm", "status", "error", "quantity", "x", "y", "unit",
           "x_name", "x_unit"]


def variant(point) -> str:
    speed, dr_mm = point
    return f"{dr_mm:g} mm at {speed:g} km/h"


def _point(params, nonuniformity, beats, point):
    speed, dr_mm = point
    out = beat_run(params, nonuniformity, dr_mm * 1e-3, speed, beats=beats)
    err = abs(out["metrics"]["beat_period_rack_acceleration_error_pct"][0])
    if not err <= PERIOD_TOLERANCE_PCT:
        # the point's own check: the steering's beat missed the kinematic period (kept, marked failed)
        out["error"] = f"rack beat period {err:.3g} % from the kinematic one (tolerance {PERIOD_TOLERANCE_PCT:g} %)"
    return {"result": out}


class TyreBeat(StudyKind):
    name = "tyre_beat"
    report_part = "full-vehicle"
    figure = "tyre_beat"
    caption = "tyre_beat"

    def grid(self, study, quick):
        speeds = study.quick_speeds_kmh if quick else study.speeds_kmh
        offsets = study.quick_radius_offsets_mm if quick else study.radius_offsets_mm
        return [(float(v), float(d)) for v in speeds for d in offsets]

    def run(self, study, params, ctx):
        nu = named_nonuniformity("+".join(study.nonuniformity_names), params)
        grid = self.grid(study, ctx.quick)
        fn = partial(_point, params, nu, QUICK_BEATS if ctx.quick else BEATS)
        records = []
        for point, r in zip(grid, ctx.points(fn, grid, study.name)):
            base = {"variant": variant(point), "speed_kmh": point[0], "free_radius_offset_mm": point[1],
                    "status": r["status"], "error": r["error"]}
            out = r.get("result")
            if out is None:
                records.append({**base, "quantity": "", "x": math.nan, "y": math.nan, "unit": "", "x_name": "",
                                "x_unit": ""})
                continue
            if out.get("error"):
                base.update(status="failed", error=out["error"])
            for q, (value, unit) in out["metrics"].items():
                records.append({**base, "quantity": q, "x": math.nan, "y": float(value), "unit": unit,
                                "x_name": "", "x_unit": ""})
            for q, (t, y, unit) in out["histories"].items():
                records += [{**base, "quantity": q, "x": float(ti), "y": float(yi), "unit": unit, "x_name": "time",
                             "x_unit": "s"} for ti, yi in zip(t, y)]
        return pd.DataFrame.from_records(records, columns=COLUMNS)

    def summary(self, study, df, params):
        metrics = df[df["x"].isna() & (df["quantity"] != "")]
        out = {"points": int(df["variant"].nunique())}
        for _, r in metrics.iterrows():
            out[f"{r['quantity']}@{r['variant']}"] = float(r["y"])
        for v, g in df.groupby("variant"):
            out[f"run_status@{v}"] = "ok" if (g["status"] == "ok").all() else f"failed: {g['error'].iloc[0]}"
        err = metrics[metrics["quantity"] == "beat_period_rack_acceleration_error_pct"]["y"]
        if len(err):
            out["beat_period_rack_acceleration_max_abs_error_pct"] = float(np.max(np.abs(err)))
        return out
