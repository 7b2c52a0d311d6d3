"""Kind ``conclusions``: the thesis's claims of sections 5.6 and 6.1, from the chapter-5 and Campbell tables."""
from ..conclusions import conclusions_summary, evaluate
from .base import FromTables


class Conclusions(FromTables):
    name = "conclusions"
    report_part = "conclusions"
    figure = "conclusions"
    caption = "conclusions"

    def compute(self, tables):
        return evaluate(tables)

    def summary(self, study, df, params):
        return conclusions_summary(df)
