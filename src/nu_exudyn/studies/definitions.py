"""The catalogue of studies, each naming the thesis figure it redoes.

A study is data: its kind selects the runner, its grids are tuples, and its hash (with the parameter
files' contents and the code version) is its cache key.
"""
from dataclasses import dataclass, field

from ..errors import InputError
from ..models.nonuniformity import Nonuniformity
from ..params.tyre import tyre_files
from .kinds.base import grid_range as _grid
from .manoeuvres import manoeuvre_specs


@dataclass(frozen=True)
class Study:
    name: str
    figure: str                   # thesis figure(s) it redoes
    title: str
    kind: str                     # a key of kinds.KINDS: the code that runs it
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
    models: tuple = ()                      # chapter 5: vehicle models compared (fixed_axle, quarter_car, ...)
    nonuniformity_names: tuple = ()         # chapter 5: names from vehicle/nonuniformity/catalogue.toml
    phases_rad: tuple = (None,)             # chapter 5: stiffness-variation phases theta (None: as catalogued)
    axle: str = ""                          # kc: front | rear
    depends_on: tuple = ()                  # studies whose tables this one reads (conclusions)
    radius_offsets_mm: tuple = ()           # tyre_beat: the front-right tyre's free-radius offsets
    quick_radius_offsets_mm: tuple = ()

    def grid(self, quick: bool):
        """The operating points; the kind (``kinds.kind_of``) says what they are."""
        from .kinds import kind_of
        return kind_of(self).grid(self, quick)

    def parameter_files(self, tyre=None) -> tuple:
        """The data files this study reads; their contents are part of its cache key.

        ``tyre`` is the override the runner was given. A study that reads more (vehicle data, a
        measured profile) must list those files here (or its kind's ``files``), or editing them would
        not rerun it.
        """
        from .kinds import kind_of
        files = list(tyre_files(tyre or self.tyre))      # a TOML and the .tir it is based on
        if self.nonuniformity_names:
            from ..params.nonuniformity_data import catalogue, catalogue_dir
            files.append(catalogue_dir() / "catalogue.toml")
            cat = catalogue()
            for name in {p.strip() for n in self.nonuniformity_names for p in n.split("+")}:
                for key in ("file", "tir"):          # a profile; the Magic Formula file a lateral runout reads
                    if key in cat.get(name, {}):
                        files.append(catalogue_dir() / cat[name][key])
        if "full_vehicle" in self.models:
            from ..paths import vehicle_dir
            files += [vehicle_dir() / "bmw_e39.toml", vehicle_dir() / "dampers" / "front_mcpherson.csv",
                      vehicle_dir() / "dampers" / "rear_multilink.csv"]
        if "quarter_car" in self.models:
            from ..paths import vehicle_dir
            import tomllib
            qc = vehicle_dir() / "quarter_car.toml"
            files.append(qc)
            damper = tomllib.loads(qc.read_text()).get("values", {}).get("damper")
            if isinstance(damper, str):
                files.append(vehicle_dir() / "dampers" / f"{damper}.csv")
        kind = kind_of(self)
        files += kind.files(self)
        for name in kind.depends_on(self):
            files += STUDIES[name].parameter_files(tyre)
        return tuple(dict.fromkeys(files))


_SPEEDS = _grid(1.0, 150.0, 1.0)   # V = 0 does not roll: the sweep starts at 1 km/h
# chapter 5: 1 km/h steps where body bounce lives (~9 km/h), 5 km/h above
_CH5_SPEEDS = _grid(1.0, 20.0, 1.0) + _grid(25.0, 150.0, 5.0)
# the studies that compare non-uniformity types: 2 km/h steps suffice below 20 km/h
_CH5_SPEEDS_COARSE = _grid(2.0, 20.0, 2.0) + _grid(25.0, 150.0, 5.0)
_CH5_QUICK = (30.0, 80.0, 140.0)
_CH5_MODELS = ("fixed_axle", "quarter_car", "full_vehicle")
_TYRE_MODELS = ("single_point", "rigid_ring")


# the phase study (thesis section 5.5, p. 65: "Only the full vehicle model has been used for the following
# simulations") runs the full car as the thesis did, and the fixed axle for what a uniformity machine
# measures of the combination; the quarter car, which the thesis did not run there, is left out (it was
# 40 % of the study's CPU: 576 of its 712 points were the in-plane rigs')
_CH5_PHASE_MODELS = ("fixed_axle", "full_vehicle")
#: why a chapter-5 study runs fewer models than the chapter's (the figure's caption says it)
SCOPE_NOTES = {"ch5-phase": "the quarter car is not run in this study: the thesis's section 5.5 (p. 65) used "
                            "only the full vehicle; the fixed axle is kept for what a uniformity machine "
                            "measures of the combination"}


def _ch5(name, figure, title, names, phases=(None,), speeds=_CH5_SPEEDS_COARSE, models=_CH5_MODELS):
    return Study(name=name, figure=figure, title=title, kind="chapter5", tyre="radial_vehicle",
                 models=models, tyre_models=_TYRE_MODELS, nonuniformity_names=names, phases_rad=phases,
                 speeds_kmh=speeds, quick_speeds_kmh=_CH5_QUICK)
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
    Study(name="fixed-axle-lateral", figure="beyond the thesis (its section 6.2 asks for lateral non-uniformities)",
          title="Fixed axle, both rotation directions: conicity, ply-steer and lateral force variation (radial vehicle tyre)",
          kind="fixed_axle_lateral", tyre="radial_vehicle", nonuniformity_names=("conicity+ply_steer+lfv",),
          speeds_kmh=_grid(5.0, 150.0, 5.0), quick_speeds_kmh=(10.0, 80.0, 150.0)),
    Study(name="tyre-beat", figure="beyond the thesis (its p. 1: 'only a single non-uniform tyre')",
          title="Two front tyres with radial runout 0.9 mm, free radii dr apart: the beat of the steering and the hub",
          kind="tyre_beat", tyre="radial_vehicle", models=("full_vehicle",), nonuniformity_names=("runout",),
          speeds_kmh=(100.0,), radius_offsets_mm=(2.0, 4.0, 8.0),
          quick_speeds_kmh=(150.0,), quick_radius_offsets_mm=(10.0,)),
    Study(name="steering-wheel", figure="beyond the thesis (its p. 1: one non-uniform tyre, in-plane only; section 6.2)",
          title="Full car: rack force and steering-wheel shake against speed, each effect on the front-left tyre",
          kind="steering_wheel", tyre="radial_vehicle", models=("full_vehicle",),
          nonuniformity_names=("runout", "stiffness", "unbalance", "re_variation", "conicity", "ply_steer", "lfv",
                               "lateral_runout"),
          speeds_kmh=_grid(5.0, 150.0, 5.0), quick_speeds_kmh=(20.0, 60.0, 80.0, 100.0, 120.0, 150.0)),
    Study(name="kc-front", figure="Table 3.1, Figs. 3.9, 3.10, 3.6",
          title="K&C rig, McPherson front: five tests and the full car eigenmodes",
          kind="kc", tyre="radial_vehicle", axle="front"),
    Study(name="kc-rear", figure="Table 3.2, Figs. 3.15, 3.16",
          title="K&C rig, integral multilink rear: five tests, tuned to Table 3.2 (see the data file)",
          kind="kc", tyre="radial_vehicle", axle="rear"),
    _ch5("ch5-runout", "Fig. 5.4", "Radial runout 0.9 mm: force variations at the wheel-hub joint", ("runout",),
         speeds=_CH5_SPEEDS),
    _ch5("ch5-stiffness", "Fig. 5.6", "Radial stiffness variation tuned to 180 N fixed-axle amplitude",
         ("stiffness",)),
    _ch5("ch5-peak", "Fig. 5.9", "Measured 'peak' profile (stand-in) scaled to 180 N", ("peak",)),
    _ch5("ch5-harmonic", "Fig. 5.12", "Measured 'harmonic' profile (stand-in) scaled to 180 N", ("harmonic",)),
    _ch5("ch5-phase", "Fig. 5.14", "Runout 0.9 mm + stiffness variation (180 N) at phase theta",
         ("runout+stiffness",), phases=(0.0, 1.5707963267948966, 3.141592653589793, 4.71238898038469),
         models=_CH5_PHASE_MODELS),
    Study(name="ch5-accelerations", figure="Figs. 5.5, 5.7, 5.10, 5.13, 5.15",
          title="Full car: chassis and steering-rack accelerations, ISO 2631-1 weighted comfort values",
          kind="ch5_accelerations", tyre="radial_vehicle", models=("full_vehicle",),
          depends_on=("ch5-runout", "ch5-stiffness", "ch5-peak", "ch5-harmonic", "ch5-phase")),
    Study(name="campbell", figure="beyond the thesis: wheel orders 1-4 against quarter-car and full-car eigenfrequencies",
          title="Wheel orders 1-4 against the quarter car's and the full car's eigenfrequencies",
          kind="vehicle_campbell", tyre="radial_vehicle", models=("quarter_car", "full_vehicle"),
          tyre_models=_TYRE_MODELS, speeds_kmh=(0.0, 150.0)),
    Study(name="conclusions", figure="sections 5.6 and 6.1: the thesis's conclusions checked",
          title="The claims of sections 5.6 and 6.1, computed from the chapter-5 studies, per model",
          kind="conclusions", tyre="radial_vehicle",
          depends_on=("ch5-runout", "ch5-stiffness", "ch5-peak", "ch5-harmonic", "ch5-phase", "campbell")),
    Study(name="thesis-variants", figure="beyond the thesis: variant runs testing each disagreement's cause",
          title="Variant runs: what changes a number that differs from the thesis (cheap models)",
          kind="thesis_variants", tyre="radial_vehicle",
          nonuniformity_names=("runout", "stiffness", "harmonic", "re_variation")),
    Study(name="production-batch",
          figure="beyond the thesis: its first research question (ch. 1, 6 km/h at the factory, 80-120 km/h at the "
                 "customer) and section 5.5 (combining non-uniformities to scrap fewer tyres)",
          title="A SYNTHETIC end-of-line batch through the car twin: factory against customer verdicts, match mounting",
          kind="production-batch", tyre="radial_vehicle"),
    Study(name="production-montecarlo",
          figure="beyond the thesis: its first research question (factory 6 km/h against customer 80-120 km/h)",
          title="A synthetic population: shares over the factory RFV limit and the customer vibration limit",
          kind="production_montecarlo", tyre="radial_vehicle"),
]}

STUDIES.update({name: Study(name=name, figure=figure, title=title, kind="manoeuvre", tyre="radial_vehicle")
                for name, (figure, title) in manoeuvre_specs().items()})


def get_study(name: str) -> Study:
    try:
        return STUDIES[name]
    except KeyError:
        raise InputError("study", name, f"unknown study; known: {', '.join(STUDIES)}") from None
