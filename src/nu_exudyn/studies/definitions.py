"""The catalogue of studies, each naming the thesis figure it redoes.

A study is data: its kind selects the runner, its grids are tuples, and its hash (with the parameter
files' contents and the code version) is its cache key.
"""
from dataclasses import dataclass, field

from ..errors import InputError
from ..models.nonuniformity import Nonuniformity
from ..params.tyre import resolve_tyre_path


def _grid(start, stop, step):
    n = int(round((stop - start) / step))
    return tuple(round(start + i * step, 9) for i in range(n + 1))


@dataclass(frozen=True)
class Study:
    name: str
    figure: str                   # thesis figure(s) it redoes
    title: str
    kind: str                     # fixed_axle_sweep | frf_axle_height | frf_runout
    tyre: str
    nonuniformity: Nonuniformity = field(default_factory=Nonuniformity)
    inertia: str = "nonuniformity"          # which Iw of the tyre set: nonuniformity | axle_height
    speeds_kmh: tuple = ()
    quick_speeds_kmh: tuple = ()
    speeds_mps: tuple = ()                  # frf_axle_height: the forward speeds
    freqs_hz: tuple = ()
    quick_freqs_hz: tuple = ()
    z0_m: float = 1e-4                      # frf_axle_height: axle-height amplitude
    tyre_models: tuple = ("single_point",)  # tyre bodies compared (models.tyre_body.TYRE_MODELS)

    def grid(self, quick: bool):
        if self.kind == "frf_axle_height":
            freqs = self.quick_freqs_hz if quick else self.freqs_hz
            return [(v, f) for v in self.speeds_mps for f in freqs]
        speeds = list(self.quick_speeds_kmh if quick else self.speeds_kmh)
        if self.kind == "fixed_axle_tyre_models":
            return [(m, v) for m in self.tyre_models for v in speeds]
        return speeds

    def parameter_files(self, tyre=None) -> tuple:
        """The data files this study reads; their contents are part of its cache key.

        ``tyre`` is the override the runner was given. A study that reads more (vehicle data, a
        measured profile) must list those files here too, or editing them would not rerun it.
        """
        return (resolve_tyre_path(tyre or self.tyre),)


_SPEEDS = _grid(1.0, 150.0, 1.0)   # V = 0 does not roll: the sweep starts at 1 km/h
_QUICK_SPEEDS = (5.0, 10.0, 20.0, 30.0, 40.0, 60.0, 80.0, 100.0, 120.0, 150.0)

STUDIES = {s.name: s for s in [
    Study(name="fixed-axle-runout", figure="Fig. 4.9",
          title="Fixed axle: force variations from radial runout rc = 2.5 mm (bias-ply tyre)",
          kind="fixed_axle_sweep", tyre="bias_ply",
          nonuniformity=Nonuniformity.first_harmonic_runout(2.5e-3),
          speeds_kmh=_SPEEDS, quick_speeds_kmh=_QUICK_SPEEDS),
    Study(name="fixed-axle-stiffness", figure="Fig. 4.10",
          title="Fixed axle: force variations from radial-stiffness variation CFza = 30082 N/m, theta = 0",
          kind="fixed_axle_sweep", tyre="bias_ply",
          nonuniformity=Nonuniformity.stiffness_variation(30082.0, 0.0),
          speeds_kmh=_SPEEDS, quick_speeds_kmh=_QUICK_SPEEDS),
    Study(name="frf-axle-height", figure="Figs. 4.11, 4.12",
          title="Fx response to axle-height variation at 10 and 40 m/s (eq. 4.26 beside the nonlinear rig)",
          kind="frf_axle_height", tyre="bias_ply", inertia="axle_height",
          speeds_mps=(10.0, 40.0), freqs_hz=_grid(1.0, 150.0, 1.0),
          quick_freqs_hz=(1.0, 5.0, 10.0, 20.0, 40.0, 50.0, 56.0, 60.0, 80.0, 100.0, 150.0)),
    Study(name="frf-runout", figure="Fig. 4.13",
          title="|Fx/rc| against wheel speed for radial runout (eq. 4.27 beside the nonlinear rig)",
          kind="frf_runout", tyre="bias_ply",
          nonuniformity=Nonuniformity.first_harmonic_runout(2.5e-3),
          speeds_kmh=_SPEEDS, quick_speeds_kmh=_QUICK_SPEEDS),
    Study(name="fixed-axle-tyre-models", figure="beyond the thesis (cf. Fig. 5.4)",
          title="Fixed axle: single-point against rigid-ring tyre, radial runout 0.9 mm (radial vehicle tyre)",
          kind="fixed_axle_tyre_models", tyre="radial_vehicle",
          nonuniformity=Nonuniformity.first_harmonic_runout(0.9e-3),
          tyre_models=("single_point", "rigid_ring"),
          speeds_kmh=_grid(2.0, 150.0, 2.0), quick_speeds_kmh=(10.0, 40.0, 80.0, 120.0, 150.0)),
]}


def get_study(name: str) -> Study:
    try:
        return STUDIES[name]
    except KeyError:
        raise InputError("study", name, f"unknown study; known: {', '.join(STUDIES)}") from None
