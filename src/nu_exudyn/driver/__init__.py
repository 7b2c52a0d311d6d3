"""Driver: open-loop inputs as data, manoeuvre files, cruise control and path following (no Exudyn)."""
from .inputs import (Signal, Constant, Step, Ramp, Sine, BandLimitedRandom, Tabulated, Sum, DriverInputs)
from .paths import Circle, Polyline, iso3888_1_path, iso3888_1_gates
from .controllers import CruisePID, PIDState, PurePursuit, PathFollower, SteerCommand
from .crosswind import CrosswindZone, side_force_N
from .manoeuvres import Manoeuvre, load_manoeuvre, manoeuvre_names, manoeuvre_from_dict
from .bicycle_run import run_on_bicycle, path_follower_for, crosswind_zone_for

__all__ = ["Signal", "Constant", "Step", "Ramp", "Sine", "BandLimitedRandom", "Tabulated", "Sum",
           "DriverInputs", "Circle", "Polyline", "iso3888_1_path", "iso3888_1_gates", "CruisePID",
           "PIDState", "PurePursuit", "PathFollower", "SteerCommand", "CrosswindZone", "side_force_N", "Manoeuvre",
           "load_manoeuvre", "manoeuvre_names", "manoeuvre_from_dict", "run_on_bicycle", "path_follower_for",
           "crosswind_zone_for"]
