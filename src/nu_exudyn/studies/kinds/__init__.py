"""The registry of study kinds: one module per kind, one class each (see ``base.StudyKind``)."""
from ...errors import InputError
from .base import RunContext, StudyKind
from .campbell import VehicleCampbell
from .ch5_accelerations import Ch5Accelerations
from .chapter5 import Chapter5
from .conclusions import Conclusions
from .fixed_axle_lateral import FixedAxleLateral
from .fixed_axle_sweep import FixedAxleSweep
from .frf_axle_height import FrfAxleHeight
from .frf_runout import FrfRunout
from .kc import KC
from .manoeuvre import Manoeuvre
from .production_batch import ProductionBatch
from .tyre_beat import TyreBeat
from .steering_wheel import SteeringWheel
from .production_montecarlo import ProductionMonteCarlo
from .tyre_models import FixedAxleTyreModels
from .variants import ThesisVariants

KINDS: dict[str, StudyKind] = {k.name: k for k in (
    FixedAxleSweep(), FrfRunout(), FrfAxleHeight(), FixedAxleTyreModels(), KC(), Chapter5(), Ch5Accelerations(),
    VehicleCampbell(), Conclusions(), Manoeuvre(), FixedAxleLateral(), ThesisVariants(),
    ProductionBatch(), TyreBeat(), SteeringWheel(), ProductionMonteCarlo())}


def kind_of(study) -> StudyKind:
    try:
        return KINDS[study.kind]
    except KeyError:
        raise InputError("study", study.name, f"unknown kind {study.kind!r}; known: {', '.join(KINDS)}") from None


__all__ = ["KINDS", "kind_of", "RunContext", "StudyKind"]
