"""Pure functions of results: per-revolution resampling, peak-to-peak, harmonics, sine fits."""
from .periodic import (revolutions, peak_to_peak, harmonics, periodicity_error, sine_fit)

__all__ = ["revolutions", "peak_to_peak", "harmonics", "periodicity_error", "sine_fit"]
