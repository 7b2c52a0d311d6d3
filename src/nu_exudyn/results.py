"""Typed simulation results: channels with units, plus metadata for provenance."""
from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Result:
    """Time histories of one operating point. ``channels[name]`` is an array, ``units[name]`` its unit."""

    channels: dict
    units: dict
    meta: dict = field(default_factory=dict)

    def __getitem__(self, name) -> np.ndarray:
        return self.channels[name]
