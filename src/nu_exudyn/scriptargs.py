"""argparse types shared by the rig scripts (``rigs/*.py``): bad values are usage errors (exit 2).

Every numeric option is finite and inside a physical band; argparse then prints
``SCRIPT: error: argument --OPTION: MESSAGE`` and exits with code 2 before anything is simulated.

Bands (the same as the parameter files', :mod:`nu_exudyn.params.plausibility`):

* speed: 0 < v <= 400 km/h (a road tyre; the fastest passenger-tyre speed rating, Y, is 300 km/h);
* phase angles: -360 <= theta <= 360 deg (a value outside is a typing slip, e.g. radians x 100);
* runout amplitude: 0 <= rc <= 20 mm (a tyre whose radius varies by more than 2 cm is not a tyre);
* radial-stiffness variation CFza: 0 <= CFza <= 1e6 N/m (above the radial stiffness of a truck tyre);
* force amplitude: 0 < F <= 1e5 N.
"""
import argparse
import math

from .params.plausibility import BANDS


def bounded(lo, hi, *, lo_open=False, unit=""):
    """argparse type: a finite number in [lo, hi] (or (lo, hi] with lo_open)."""
    left = "(" if lo_open else "["
    where = f"in {left}{lo:g}, {hi:g}]{(' ' + unit) if unit else ''}"

    def parse(text):
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
        if not math.isfinite(v):
            raise argparse.ArgumentTypeError(f"must be a finite number {where}, got {text!r}")
        if v < lo or v > hi or (lo_open and v == lo):
            raise argparse.ArgumentTypeError(f"must be {where}, got {text!r}")
        return v
    return parse


speed_kmh = bounded(0.0, BANDS["kmh"][1], lo_open=True, unit="km/h")
angle_deg = bounded(-BANDS["deg"][1], BANDS["deg"][1], unit="deg")
runout_mm = bounded(0.0, 20.0, unit="mm")
stiffness_variation_N_per_m = bounded(0.0, 1e6, unit="N/m")
force_amplitude_N = bounded(0.0, 1e5, lo_open=True, unit="N")
