"""Diagnosis of measured uniformity data (issues 9, 16): what the runout-only baseline gets wrong, which
causes explain it, how sure that is, and how much the extended model gains. Every format (time series,
HSU table, end-of-line record) goes through one cause catalogue (causes, selection); a time series is
reduced to its order harmonics first (diagnosis) and its gain re-simulated in the Exudyn rig (confirm).

Core modules import neither matplotlib nor jinja2; ``report`` and ``cli`` are the edge.
"""
from .data import load_measurement, harmonics_of
from .diagnosis import Diagnosis, diagnose

__all__ = ["load_measurement", "harmonics_of", "Diagnosis", "diagnose"]
