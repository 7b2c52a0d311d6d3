"""Parameter data: load and validate the files under ``vehicle/`` into frozen dataclasses."""
from .tyre import TyreParams, load_tyre, tyre_names

__all__ = ["TyreParams", "load_tyre", "tyre_names"]
