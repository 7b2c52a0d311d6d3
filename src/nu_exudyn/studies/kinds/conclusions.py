"""Kind ``conclusions``: the thesis's claims of sections 5.6 and 6.1, from the chapter-5 and Campbell tables."""
from ..conclusions import conclusions_summary, evaluate
from .base import StudyKind


class Conclusions(StudyKind):
    name = "conclusions"
    report_part = "conclusions"
    figure = "conclusions"
    caption = "conclusions"

    def grid(self, study, quick):
        return list(study.models or study.depends_on)

    def run(self, study, params, ctx):
        return evaluate({n: ctx.inputs[n] for n in self.depends_on(study)})

    def summary(self, study, df, params):
        return conclusions_summary(df)
