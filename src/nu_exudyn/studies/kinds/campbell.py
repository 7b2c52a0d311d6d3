"""Kind ``vehicle_campbell``: wheel orders against the quarter car's and the full car's eigenfrequencies."""
from ..campbell import campbell_summary, run_campbell
from .base import FromTables


class VehicleCampbell(FromTables):
    """Its grid names the models it analyses (as a table-of-tables names its sources); it runs their
    eigen-analyses itself."""
    name = "vehicle_campbell"
    report_part = "full-vehicle"
    figure = "vehicle_campbell"
    caption = "vehicle_campbell"

    def run(self, study, params, ctx):
        return run_campbell(study, params, ctx.tyre)

    def summary(self, study, df, params):
        return campbell_summary(df)
