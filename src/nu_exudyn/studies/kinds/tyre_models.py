"""Kind ``fixed_axle_tyre_models``: the fixed axle with each tyre body over speed (beyond the thesis)."""
from functools import partial

import pandas as pd

from ...models.contact import ContactLaw
from ...rigs.fixed_axle import steady_rolling
from ..resonances import ring_resonances, summary_of
from .base import KMH, StudyKind, inertia_of


def _tyre_model_point(law, Iw, point):
    tyre_model, speed_kmh = point
    return steady_rolling(law, Iw, speed_kmh * KMH, tyre_model=tyre_model)


class FixedAxleTyreModels(StudyKind):
    name = "fixed_axle_tyre_models"
    report_part = "fixed-axle"
    figure = "fixed_axle_tyre_models"

    def grid(self, study, quick):
        speeds = super().grid(study, quick)
        return [(m, v) for m in study.tyre_models for v in speeds]

    def run(self, study, params, ctx):
        law = ContactLaw(params, study.nonuniformity)
        Iw = inertia_of(params, study.inertia)
        grid = self.grid(study, ctx.quick)
        df = pd.DataFrame(ctx.points(partial(_tyre_model_point, law, Iw), grid, study.name))
        df.insert(0, "speed_kmh", [v for _, v in grid])
        df.insert(0, "tyre_model", [m for m, _ in grid])
        return df

    def summary(self, study, df, params):
        # the figure marks where wheel orders meet the ring's modes up to the study's top speed
        return {**summary_of(ring_resonances(params, inertia_of(params, study.inertia))),
                "v_max_kmh": float(max(study.speeds_kmh))}
