"""Moved to :mod:`nu_exudyn.pipeline.executor`; kept so that study runners import it from here."""
from ..pipeline.executor import map_points, default_jobs, DaskBackend

__all__ = ["map_points", "default_jobs", "DaskBackend"]
