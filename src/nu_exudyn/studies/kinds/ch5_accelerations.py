"""Kind ``ch5_accelerations``: the full car's accelerations from the chapter-5 tables (no simulation of
its own; thesis Figs. 5.5, 5.7, 5.10, 5.13, 5.15)."""
from ..accelerations import accelerations, accelerations_summary
from ..resonances import summary_of
from .base import FromTables


class Ch5Accelerations(FromTables):
    name = "ch5_accelerations"
    report_part = "chapter-5"
    figure = "ch5_accelerations"

    def compute(self, tables):
        return accelerations(tables)

    def summary(self, study, df, params):
        from ...rigs.full_vehicle import full_vehicle_resonances
        # the figure's dotted resonance speeds
        return {**accelerations_summary(df), **summary_of(full_vehicle_resonances(params.name))}
