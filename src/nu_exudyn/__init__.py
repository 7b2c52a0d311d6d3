"""nu_exudyn: tyre non-uniformities on Exudyn.

The front door: rig scripts, the CLI and notebooks use only these names. Units: SI inside; every public
argument and column with a unit carries it in its name (speed_kmh, speed_mps, Fz_pp_N).
"""
from .errors import InputError
from .params import TyreParams, load_tyre, tyre_names
from .models.nonuniformity import Harmonic, RunoutProfile, Nonuniformity
from .models.effects import Effect, RadialRunout
from .models.contact import ContactLaw
from .models.tyre_body import TYRE_MODELS, check_tyre_model
from .params.nonuniformity_data import load_force_profile
from .models.effects import runout_from_force_profile
from .models.catalogue import named_nonuniformity
from .rigs.fixed_axle import (FixedAxleRig, SolverSettings, steady_rolling, steady_state, axle_excitation,
                              make_rig)
from .rigs.quarter_car import QuarterCarRig
from .params.vehicle import load_vehicle
from .models.magic_formula import MagicFormulaTyre
from .rigs.kc import KCRig, run_kc
from .vehicle.assembly import FullVehicle
from .studies import Study, STUDIES, get_study
from .pipeline.runner import simulate as run_study   # the studies' runner with the parallel executor
from .api import run, StudyResult, fixed_axle, FixedAxleResult, plot_fixed_axle   # the notebook surface

from ._version import __version__

__all__ = ["InputError", "TyreParams", "load_tyre", "tyre_names", "Harmonic", "RunoutProfile",
           "Nonuniformity", "Effect", "RadialRunout", "ContactLaw", "FixedAxleRig", "SolverSettings", "steady_rolling",
           "axle_excitation", "make_rig", "steady_state", "QuarterCarRig",
           "load_vehicle", "MagicFormulaTyre", "KCRig", "run_kc", "FullVehicle", "TYRE_MODELS", "check_tyre_model", "load_force_profile",
           "runout_from_force_profile", "named_nonuniformity", "Study", "STUDIES", "get_study", "run_study",
           "run", "StudyResult", "fixed_axle", "FixedAxleResult", "plot_fixed_axle", "__version__"]
