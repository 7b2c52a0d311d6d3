"""Studies: declarative, hashable values (model x non-uniformity x grid) and the code that runs them."""
from .definitions import Study, STUDIES, get_study
from .run import run_study

__all__ = ["Study", "STUDIES", "get_study", "run_study"]
