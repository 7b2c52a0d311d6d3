"""An axle on a fixture: chassis points welded to the ground, a force pad under each wheel.

This is the static half of the K&C rig (``rigs.kc.KCRig`` adds the tests): the full car takes its kerb
strut preloads from it (``vehicle.assembly``), so it lives below the rigs. Every state is a static
equilibrium (``SolveStatic``) about the design position, where the pads carry the axle's static sprung
load and the strut preload balances it.
"""
import exudyn as exu

from ..params.vehicle import load_vehicle
from .build import Builder
from .corner import wheel_attitude
from .mcpherson import McPhersonAxle
from .multilink import MultilinkAxle
from .solver import static_settings
from .strut import LEFT, RIGHT

G = 9.81
AXLES = {"front": McPhersonAxle, "rear": MultilinkAxle}


class AxleFixture:
    """One axle of the vehicle welded to the ground at its chassis points, wheels on force pads, the
    strut preloads calibrated so that the static pad load holds the wheels at the design height."""

    def __init__(self, vehicle=None, axle="front", case="unloaded"):
        if axle not in AXLES:
            raise ValueError(f"unknown axle {axle!r}; known: {', '.join(AXLES)}")
        self.vehicle = vehicle if vehicle is not None else load_vehicle()
        self.axle_name = axle
        self.SC = exu.SystemContainer()
        self.mbs = self.SC.AddSystem()
        self.builder = Builder(self.mbs)
        self.axle = AXLES[axle](self.builder, self.builder.ground, self.vehicle)
        self.corners = self.axle.corners
        b = self.builder
        self.pad = {s: b.force(c.wheel, c.contact_point) for s, c in self.corners.items()}
        self.moment = {s: b.torque(c.wheel) for s, c in self.corners.items()}
        self.static_load_N = self._static_sprung_load(case)
        self.mbs.Assemble()
        self.ss = static_settings()
        self._calibrate_preload()
        self.design = self.solve()

    def _static_sprung_load(self, case) -> float:
        """Pad force at the design position: the axle's mean corner mass less the unsprung mass, times g
        (the rig has no gravity; the unsprung weight goes straight to the pad in the car)."""
        m = self.vehicle.mass_case(case)
        cm = m.corner_masses_kg
        if self.axle_name == "front":
            return G * (0.5 * (cm["fl"] + cm["fr"]) - m.unsprung_mass_front_kg)
        return G * (0.5 * (cm["rl"] + cm["rr"]) - m.unsprung_mass_rear_kg)

    def degrees_of_freedom(self) -> dict:
        return exu.solver.ComputeSystemDegreeOfFreedom(self.mbs, simulationSettings=self.ss)

    # ---- solving ----
    def solve(self, force=None, moment=None, from_last=False) -> dict:
        """Static equilibrium under extra pad forces {side: (Fx, Fy, Fz)} [N] and moments {side: Mz} [N m]
        on top of the static load; returns the measures per side (see :meth:`measure`). ``from_last``:
        start from the previous solution instead of the design state (large steps, walked out)."""
        force = force or {}
        moment = moment or {}
        for s in (LEFT, RIGHT):
            fx, fy, fz = force.get(s, (0.0, 0.0, 0.0))
            self.mbs.SetLoadParameter(self.pad[s], "loadVector", [fx, fy, self.static_load_N + fz])
            self.mbs.SetLoadParameter(self.moment[s], "loadVector", [0.0, 0.0, moment.get(s, 0.0)])
        try:
            ok = self.mbs.SolveStatic(self.ss, updateInitialValues=from_last)
        except exu.SolverError:
            ok = False
        if not ok:
            raise RuntimeError(f"K&C {self.axle_name}: static solve failed for pad loads {force}, {moment}")
        return self.measure()

    def measure(self) -> dict:
        b = self.builder
        out = {}
        for s, c in self.corners.items():
            d = b.position(c.hub, c.wheel_centre) - c.wheel_centre
            att = wheel_attitude(b, c)
            out[s] = {"x_m": d[0], "y_m": d[1], "z_m": d[2], "toe_in_rad": att["toe_in_rad"],
                      "camber_rad": att["camber_rad"], "steer_rad": att["steer_rad"],
                      "strut_extension_m": self.axle.struts.extension_m(s)}
        return out

    def _calibrate_preload(self):
        """Strut preload that holds the wheel at the design height under the static pad load.

        A small load without preload gives the motion ratio ds/dz and the wheel rate; the preload follows
        from virtual work (pad load x wheel travel = strut force x strut travel) and one Newton-like
        correction takes up what the bushing and the geometry change."""
        struts = self.axle.struts
        probe = 0.05 * self.static_load_N
        saved = self.static_load_N
        self.static_load_N = probe
        m = self.solve()
        self.static_load_N = saved
        z = 0.5 * (m[LEFT]["z_m"] + m[RIGHT]["z_m"])
        s = -0.5 * (m[LEFT]["strut_extension_m"] + m[RIGHT]["strut_extension_m"])
        ratio, wheel_rate = s / z, probe / z
        for side in (LEFT, RIGHT):
            struts.preload_N[side] = saved / ratio
        for _ in range(3):
            m = self.solve()
            z = 0.5 * (m[LEFT]["z_m"] + m[RIGHT]["z_m"])
            if abs(z) < 1e-7:
                break
            for side in (LEFT, RIGHT):
                struts.preload_N[side] += wheel_rate * z / ratio
