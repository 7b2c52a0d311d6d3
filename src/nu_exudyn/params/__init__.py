"""Parameter data: load and validate the files under ``vehicle/`` into frozen dataclasses."""
from .tyre import TyreParams, load_tyre, tyre_names
from .tir import TirParams, load_tir

__all__ = ["TyreParams", "load_tyre", "tyre_names", "TirParams", "load_tir"]
