"""The full vehicle: chassis (Table A.2 / A.4 inertia), McPherson front, integral multilink rear, steering.

Frame: ISO 8855, origin at road level under the front-axle centre, x forward, y left, z up; gravity -z.
The data's coordinates are the kerb (design) position, so the strut preloads are set such that the
unloaded car sits there: each axle's preload comes from its K&C rig under the static sprung load
(``vehicle.axle_fixture.AxleFixture``, the static half of the K&C rig), and each tyre carries its corner weight at the tabled loaded radius. The loaded
car (Table A.4) then settles from that set-up: its corner loads and ride heights are results.

Tyres here are point springs at the contact patches (vertical CFz of the tyre set, horizontal stand-in
``HORIZONTAL_TYRE_RATE_N_PER_M``) for static equilibrium and eigen-analysis; the rolling tyres
(single-point / rigid-ring contact law, Magic Formula) replace them for driving.
"""
import exudyn as exu
import numpy as np

from ..params.damper import load_damper
from ..params.tyre import load_tyre
from ..params.vehicle import load_vehicle
from .build import Builder
from .mcpherson import McPhersonAxle
from .multilink import MultilinkAxle
from .strut import LEFT, RIGHT

G = 9.81
#: horizontal rate of the point-spring tyre of the ROLLING car (eigen-analysis): weak on purpose, it only
#: holds the car in the ground plane. A rolling tyre's horizontal forces come from slip, not from a
#: spring; a stiff one would resist the contact patch's lateral travel with camber and stiffen the body
#: bounce (+20 %). The STANDING car (static equilibrium) uses the tyre set's tread stiffness CFx.
HORIZONTAL_TYRE_RATE_N_PER_M = 1.0e4
TYRE_DAMPING_RATIO_S = 1e-3   # tyre damping = rate * this [s] (light, as a tyre)
CORNERS = ("fl", "fr", "rl", "rr")


def _corner_name(axle, side):
    return ("f" if axle == "front" else "r") + ("l" if side == LEFT else "r")


class FullVehicle:
    """The assembled car on four point-spring tyres; ``rolling``: weak horizontal tyre springs (modes of
    the moving car), else the standing car's tread stiffness (static equilibrium)."""

    def __init__(self, vehicle=None, case="unloaded", tyre="radial_vehicle", preload=None, rolling=False,
                 point_tyres=True, tyre_free_radius_m=None):
        """``point_tyres=False`` leaves the wheels without tyres (the rolling tyres of
        :mod:`.rolling` are added instead). ``tyre_free_radius_m``: set the point springs' offset so
        that their force is CFz (rf0 - r), the vertical law of the rolling tyre, instead of carrying the
        design load at the design position (so the standing car settles where the rolling one would)."""
        from .axle_fixture import AxleFixture   # the strut preloads of the kerb position
        self.vehicle = car = vehicle if vehicle is not None else load_vehicle()
        self.case = case
        m = car.mass_case(case)
        self.tyre = load_tyre(tyre)
        self.SC = exu.SystemContainer()
        self.mbs = self.SC.AddSystem()
        b = self.builder = Builder(self.mbs, gravity=(0.0, 0.0, -G))
        self.chassis = b.body("chassis", m.body_mass_kg, m.body_inertia_kgm2, m.body_cog_m)
        self.axles = {"front": McPhersonAxle(b, self.chassis, car, load_damper(car.front.springs.damper)),
                      "rear": MultilinkAxle(b, self.chassis, car, load_damper(car.rear.springs.damper))}
        self.corners = {_corner_name(a, s): c for a, axle in self.axles.items() for s, c in axle.corners.items()}
        self.preload_N = preload if preload is not None else {
            a: AxleFixture(car, axle=a, case="unloaded").axle.struts.preload_N[LEFT] for a in self.axles}
        for a, axle in self.axles.items():
            for s in (LEFT, RIGHT):
                axle.struts.preload_N[s] = self.preload_N[a]
        kz = self.tyre.CFz_N_per_m
        kh = HORIZONTAL_TYRE_RATE_N_PER_M if rolling else self.tyre.CFx_N_per_m
        design_load = self._design_tyre_loads()
        offset = {n: (design_load[n] / kz if tyre_free_radius_m is None
                      else tyre_free_radius_m - c.wheel_centre[2] + c.contact_point[2])
                  for n, c in self.corners.items()}
        self.tyres = {}
        for name, c in (self.corners.items() if point_tyres else ()):
            k = np.array([kh, kh, kz])
            self.tyres[name] = self.mbs.CreateCartesianSpringDamper(
                itemNumbers=[b.ground, c.wheel], localPosition0=list(map(float, c.contact_point)),
                localPosition1=b.local(c.wheel, c.contact_point), stiffness=list(k),
                damping=list(k * TYRE_DAMPING_RATIO_S), offset=[0.0, 0.0, offset[name]], show=False)
        self.mbs.Assemble()

    def _design_tyre_loads(self) -> dict:
        """Tyre loads [N] of the unloaded car at the kerb position: axle means of Table A.2 corners."""
        cm = self.vehicle.unloaded.corner_masses_kg
        front, rear = 0.5 * (cm["fl"] + cm["fr"]), 0.5 * (cm["rl"] + cm["rr"])
        return {"fl": G * front, "fr": G * front, "rl": G * rear, "rr": G * rear}

    def static_equilibrium(self) -> dict:
        """Settle onto the tyres (wheels braked); corner loads [N] and ride-height changes [m]."""
        from .solver import static_settings
        ss = static_settings()
        if not self.mbs.SolveStatic(ss):
            raise RuntimeError("full vehicle: static equilibrium not found")
        b = self.builder
        out = {}
        for name, c in self.corners.items():
            f = np.array(self.mbs.GetObjectOutput(self.tyres[name], exu.OutputVariableType.Force))
            out[f"{name}_load_N"] = -float(f[2])
            out[f"{name}_wheel_centre_dz_m"] = float(b.position(c.hub, c.wheel_centre)[2] - c.wheel_centre[2])
        for a, x in (("front", 0.0), ("rear", -self.vehicle.global_.wheelbase_m)):
            p = np.array([x, 0.0, 0.3])
            out[f"{a}_body_dz_m"] = float(b.position(self.chassis, p)[2] - p[2])
        return out

    def degrees_of_freedom(self) -> dict:
        from .solver import static_settings
        return exu.solver.ComputeSystemDegreeOfFreedom(self.mbs, simulationSettings=static_settings())

    def free_vibration(self, t_end_s=2.0, step_s=1e-3, body_velocity_mps=(0.0, 0.0, 0.1), sparse=True):
        """From the static equilibrium, give the body a velocity and integrate (generalized-alpha, wheels
        braked on their point-spring tyres). Returns a Result: body position/acceleration, struts."""
        import time as _time
        from exudyn.itemInterface import SensorBody
        from ..results import Result
        from .solver import static_settings
        mbs = self.mbs
        sensors = {q: mbs.AddSensor(SensorBody(bodyNumber=self.chassis, outputVariableType=t,
                                               storeInternal=True, writeToFile=False))
                   for q, t in (("body_position", exu.OutputVariableType.Position),
                                ("body_acceleration", exu.OutputVariableType.Acceleration))}
        mbs.Assemble()      # before the static solve: assembling resets the initial state
        if not mbs.SolveStatic(static_settings(), updateInitialValues=True):
            raise RuntimeError("full vehicle: static equilibrium not found")
        i0 = mbs.GetNodeODE2Index(self.builder.node(self.chassis))
        v = np.zeros(len(mbs.systemData.GetODE2Coordinates_t(exu.ConfigurationType.Initial)))
        v[i0:i0 + 3] = body_velocity_mps
        mbs.systemData.SetODE2Coordinates_t(v, exu.ConfigurationType.Initial)
        ss = exu.SimulationSettings()
        ti = ss.timeIntegration
        ti.endTime = t_end_s
        ti.numberOfSteps = int(round(t_end_s / step_s))
        ti.verboseMode = 0
        ti.generalizedAlpha.spectralRadius = 0.8
        ti.newton.useModifiedNewton = True
        ss.solution.file.write = False
        ss.solution.sensors.writePeriod = 0.0
        ss.linearSolver.solverType = exu.LinearSolverType.EigenSparse if sparse else exu.LinearSolverType.EXUdense
        wall = _time.perf_counter()
        if not mbs.SolveDynamic(ss):
            raise RuntimeError("full vehicle: time integration failed")
        wall = _time.perf_counter() - wall
        data = {q: mbs.GetSensorStoredData(s) for q, s in sensors.items()}
        t = data["body_position"][:, 0]
        ch = {"time": t}
        for q, d in data.items():
            for i, ax in enumerate("xyz"):
                ch[f"{q}_{ax}"] = d[:, 1 + i]
        units = {k: ("s" if k == "time" else "m" if "position" in k else "m/s^2") for k in ch}
        return Result(channels=ch, units=units,
                      meta={"rig": "full_vehicle_free_vibration", "case": self.case, "step_s": step_s,
                            "wall_s": wall, "sim_per_wall": t_end_s / wall, "sparse": sparse,
                            "vehicle_hash": self.vehicle.content_hash, "exudyn": exu.__version__})
