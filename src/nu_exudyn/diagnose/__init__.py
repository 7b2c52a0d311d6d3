"""Diagnosis of measured uniformity data (issue 9): what the runout-only baseline gets wrong, which
physical effect explains it, and how much the extended model gains, confirmed in the Exudyn rig.

Core modules (data, fit, judge, confirm, diagnosis) import neither matplotlib nor jinja2; ``report``
and ``cli`` are the edge.
"""
from .data import load_measurement, harmonics_of
from .diagnosis import Diagnosis, diagnose

__all__ = ["load_measurement", "harmonics_of", "Diagnosis", "diagnose"]
