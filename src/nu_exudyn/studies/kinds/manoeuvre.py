"""Kind ``manoeuvre``: the validation manoeuvres of thesis section 3.4 and Appendix B (studies/manoeuvres.py
holds the tests; this is how a study of them runs)."""
from .. import manoeuvres
from .base import StudyKind


class Manoeuvre(StudyKind):
    name = "manoeuvre"
    report_part = "validation"
    figure = "manoeuvre"
    caption = "manoeuvre"

    def grid(self, study, quick):
        return manoeuvres.manoeuvre_grid(study, quick)

    def files(self, study):
        return manoeuvres.manoeuvre_files(study)

    def run(self, study, params, ctx):
        return manoeuvres.run_manoeuvre_study(study, ctx)

    def summary(self, study, df, params):
        return manoeuvres.manoeuvre_summary(study, df)
