"""Kind ``kc``: the K&C rig's five tests on one axle (thesis Tables 3.1, 3.2)."""
from ...paths import vehicle_dir
from .base import StudyKind


class KC(StudyKind):
    name = "kc"
    report_part = "kc"
    figure = "kc"

    def grid(self, study, quick):
        return []

    def files(self, study):
        return [vehicle_dir() / "bmw_e39.toml", vehicle_dir() / "dampers" / "front_mcpherson.csv",
                vehicle_dir() / "dampers" / "rear_multilink.csv"]

    def run(self, study, params, ctx):
        from ...rigs.kc import run_kc
        df = run_kc(study.axle, ctx.quick)
        df.insert(0, "error", "")
        df.insert(0, "status", "ok")
        return df
