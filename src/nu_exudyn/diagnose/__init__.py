"""Diagnosis of measured uniformity data (issues 9, 16): what the runout-only baseline gets wrong, which
causes explain it, how sure that is, and how much the extended model gains. Every format (time series,
HSU table, end-of-line record) goes through one cause catalogue (causes, selection); a time series is
reduced to its order harmonics first (diagnosis) and its gain re-simulated in the Exudyn rig (confirm).

Core modules import neither matplotlib nor jinja2; ``report`` and ``cli`` are the edge.
"""
import importlib

# on first use, not at import: the fitting engine pulls in scipy.optimize and scipy.stats (~2.5 s), and a
# module that only needs one of this package's constants (production's verdicts) must not pay for it
_LAZY = {"load_measurement": ".data", "harmonics_of": ".data", "Diagnosis": ".diagnosis", "diagnose": ".diagnosis"}
__all__ = list(_LAZY)


def __getattr__(name):
    if name not in _LAZY:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(importlib.import_module(_LAZY[name], __name__), name)
