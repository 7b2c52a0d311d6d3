"""Kind ``fixed_axle_sweep``: the fixed-axle rig over speed, beside the linearised model (thesis Figs. 4.9, 4.10)."""
from functools import partial

import numpy as np
import pandas as pd

from ...models import linear
from ...models.contact import ContactLaw
from ...rigs.fixed_axle import steady_rolling
from .base import KMH, StudyKind, first_harmonic_runout, inertia_of


def _steady_point(law, Iw, speed_kmh):
    return steady_rolling(law, Iw, speed_kmh * KMH)


class FixedAxleSweep(StudyKind):
    name = "fixed_axle_sweep"
    report_part = "fixed-axle"
    figure = "fixed_axle_sweep"

    def run(self, study, params, ctx):
        law = ContactLaw(params, study.nonuniformity)
        Iw = inertia_of(params, study.inertia)
        grid = self.grid(study, ctx.quick)
        df = pd.DataFrame(ctx.points(partial(_steady_point, law, Iw), grid, study.name))
        df.insert(0, "speed_kmh", grid)
        self.linear_columns(df, law, params, Iw, grid)
        return df

    def linear_columns(self, df, law, params, Iw, grid):
        rc1 = first_harmonic_runout(law)
        lin = np.array([linear.fx_per_rc_eq427(law, v * KMH, Iw) for v in grid])
        df["Fx_h1_linear_N"] = np.abs(lin) * rc1
        df["Fz_pp_linear_N"] = [2 * abs(linear.order_phasors(linear.linearise_fixed_axle(law, v * KMH, Iw),
                                                              law.nonuniformity, (1,))[0, 1]) for v in grid]

    def summary(self, study, df, params):
        law = ContactLaw(params, study.nonuniformity)
        if not first_harmonic_runout(law):
            return {}
        Iw = inertia_of(params, study.inertia)
        return {"eq429_min_speed_kmh": linear.runout_minimum_speed_eq429(law, Iw) * 3.6,
                "eq428_low_speed_limit_N_per_m": abs(linear.fx_per_rc_low_speed_eq428(law))}
