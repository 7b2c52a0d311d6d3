"""The catalogue of studies, each naming the thesis figure it redoes.

A study is data: its kind selects the runner, its grids are tuples, and its hash (with the parameter
files' contents and the code version) is its cache key.
"""
from dataclasses import dataclass, field

from ..errors import InputError
from ..models.nonuniformity import Nonuniformity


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

    def grid(self, quick: bool):
        if self.kind == "frf_axle_height":
            freqs = self.quick_freqs_hz if quick else self.freqs_hz
            return [(v, f) for v in self.speeds_mps for f in freqs]
        return list(self.quick_speeds_kmh if quick else self.speeds_kmh)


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
]}


def get_study(name: str) -> Study:
    try:
        return STUDIES[name]
    except KeyError:
        raise InputError("study", name, f"unknown study; known: {', '.join(STUDIES)}") from None
