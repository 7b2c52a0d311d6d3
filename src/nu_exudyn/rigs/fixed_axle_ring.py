"""Fixed-axle rig with the rigid-ring tyre (MF-Swift structure), in Exudyn.

Coordinates (in-plane, relative to the fixed rim centre; x forward, z up):
    q = [theta_w, x_r, z_r, theta_r]   rim spin angle, ring translation, ring spin angle   (ODE2)
    u                                  the contact's longitudinal tread deflection         (ODE1)
The sidewalls are the linear stiffness/damping matrices of one ``ObjectGenericODE2``; the contact force
and moment on the ring come from its force user function (the shared law with residual stiffnesses), and
the tread state u is a ``NodeGenericODE1`` whose right-hand side is the law's du/dt. The unbalance's
centrifugal force acts on the ring. Forces on the rim (what the axle measures) are the sidewall forces.
Solved with Exudyn's explicit DOPRI5 (no joints; adaptive steps).
"""
import math

import exudyn as exu
from exudyn.itemInterface import (NodeGenericODE1, NodeGenericODE2, ObjectGenericODE1, ObjectGenericODE2,
                                  SensorNode)
import numpy as np

from ..models.nonuniformity import Nonuniformity
from ..models.tyre_body import ring_contact_law, ring_of
from ..params.tyre import TyreParams
from ..results import Result
from ._solve import solve_dopri5

RING_SETTLE_CYCLES = math.log(100.0)


def sidewall_matrices(ring, rim_inertia):
    """Mass, stiffness and damping matrices of q = [theta_w, x_r, z_r, theta_r] on a fixed rim centre."""
    M = np.diag([rim_inertia, ring.ring_mass_kg, ring.ring_mass_kg, ring.ring_Iyy_kgm2])

    def couple(kx, kz, krot):
        K = np.zeros((4, 4))
        K[1, 1], K[2, 2] = kx, kz
        K[0, 0] = K[3, 3] = krot
        K[0, 3] = K[3, 0] = -krot
        return K
    K = couple(ring.sidewall_kx_N_per_m, ring.sidewall_kz_N_per_m, ring.sidewall_krot_Nm_per_rad)
    D = couple(ring.sidewall_cx_Ns_per_m, ring.sidewall_cz_Ns_per_m, ring.sidewall_crot_Nms_per_rad)
    return M, K, D


class RingFixedAxleRig:
    """Rigid-ring tyre on a fixed axle at the set's axle height, forward speed V, free wheel spin."""

    def __init__(self, tyre: TyreParams, nonuniformity: Nonuniformity, Iw_kgm2: float, speed_mps: float,
                 solver=None):
        from .fixed_axle import SolverSettings
        self.tyre = tyre
        self.ring = ring_of(tyre)
        self.law = ring_contact_law(tyre, nonuniformity)
        self.nonuniformity = self.law.nonuniformity
        self.Iw = float(Iw_kgm2)
        self.V = float(speed_mps)
        self.solver = solver or SolverSettings()
        self.r_axle = tyre.axle_height_m
        self.M, self.K, self.D = sidewall_matrices(self.ring, self.Iw - self.ring.ring_Iyy_kgm2)

    def start(self):
        """Static ring position under Fz0, free-rolling spin; settle over the slowest tyre modes."""
        Om0 = self.V / self.law.re0_m
        z0 = self.tyre.Fz0_N / self.ring.sidewall_kz_N_per_m
        x0 = [0.0, 0.0, z0, 0.0, Om0, 0.0, 0.0, Om0, 0.0]
        # decay: the ring modes (damping c/2m) and the wheel-tread mode (V / 2 sigma of the whole tyre)
        rates = [self.ring.sidewall_cx_Ns_per_m / (2 * self.ring.ring_mass_kg),
                 self.ring.sidewall_crot_Nms_per_rad / (2 * self.ring.ring_Iyy_kgm2),
                 self.V / (2 * self.tyre.sigma_kappa_m)]
        return x0, RING_SETTLE_CYCLES / min(rates), Om0

    def _build(self, x0, with_contact=True):
        law, V, r_axle, nonuni = self.law, self.V, self.r_axle, self.nonuniformity
        SC = exu.SystemContainer()
        mbs = SC.AddSystem()
        n2 = mbs.AddNode(NodeGenericODE2(referenceCoordinates=[0.0] * 4, initialCoordinates=list(x0[:4]),
                                         initialCoordinates_t=list(x0[4:8]), numberOfODE2Coordinates=4))
        n1 = (mbs.AddNode(NodeGenericODE1(referenceCoordinates=[0.0], initialCoordinates=[x0[8]],
                                          numberOfODE1Coordinates=1)) if with_contact else None)
        coords, coords_t = exu.OutputVariableType.Coordinates, exu.OutputVariableType.Coordinates_t

        def ring_force(mbs, t, itemNumber, q, q_t):
            u = float(mbs.GetNodeOutput(n1, coords))   # a 1-coordinate node returns a float
            Fx, Fz, _, My = law(q[3], q_t[3], V + q_t[1], r_axle + q[2], u)
            if nonuni.loads_body:
                ux, uz = nonuni.body_load(q[3], q_t[3])
                Fx, Fz = Fx + ux, Fz + uz
            return [0.0, Fx, Fz, My]

        def tread_rate(mbs, t, itemNumber, u):
            q = mbs.GetNodeOutput(n2, coords)
            q_t = mbs.GetNodeOutput(n2, coords_t)
            return [law(q[3], q_t[3], V + q_t[1], r_axle + q[2], u[0])[2]]

        mbs.AddObject(ObjectGenericODE2(nodeNumbers=[n2], massMatrix=self.M, stiffnessMatrix=self.K,
                                        dampingMatrix=self.D,
                                        forceUserFunction=ring_force if with_contact else 0))
        if with_contact:
            mbs.AddObject(ObjectGenericODE1(nodeNumbers=[n1], rhsUserFunction=tread_rate))
        sensors = [mbs.AddSensor(SensorNode(nodeNumber=n, outputVariableType=v, storeInternal=True,
                                            writeToFile=False))
                   for n, v in ((n2, coords), (n2, coords_t), (n1, coords)) if n is not None]
        mbs.Assemble()
        return mbs, sensors

    def run(self, t_end: float, x0, period_s: float) -> Result:
        mbs, (s_q, s_v, s_u) = self._build(x0)
        s = self.solver
        # the step is capped like the single-point rig's; the adaptive control resolves the ring modes
        solve_dopri5(mbs, t_end, min(s.max_step_s, period_s / s.steps_per_period_max), s,
                     f"rigid ring, V = {self.V:.3f} m/s")
        q, v, u = (mbs.GetSensorStoredData(x) for x in (s_q, s_v, s_u))
        t = q[:, 0]
        x_r, z_r, th_r = q[:, 2], q[:, 3], q[:, 4]
        xd, zd, Om_r = v[:, 2], v[:, 3], v[:, 4]
        states = {"phi": th_r, "Omega": Om_r, "u": u[:, 1], "x_ring": x_r, "z_ring": z_r,
                  "xd_ring": xd, "zd_ring": zd}
        Fx_rim, Fz_rim = self.rim_forces(states)
        contact = self.law.evaluate(th_r, Om_r, self.V + xd, self.r_axle + z_r, u[:, 1])
        final = list(q[-1, 1:5]) + list(v[-1, 1:5]) + [u[-1, 1]]
        return Result(
            channels={"time": t, **states, "Fx": Fx_rim, "Fz": Fz_rim,
                      "Fx_contact": contact["Fx_N"], "Fz_contact": contact["Fz_N"]},
            units={"time": "s", "phi": "rad", "Omega": "rad/s", "u": "m", "x_ring": "m", "z_ring": "m",
                   "xd_ring": "m/s", "zd_ring": "m/s", "Fx": "N", "Fz": "N", "Fx_contact": "N",
                   "Fz_contact": "N"},
            meta={"rig": "fixed_axle", "tyre_model": "rigid_ring", "tyre": self.tyre.name,
                  "tyre_hash": self.tyre.content_hash, "speed_mps": self.V, "Iw_kgm2": self.Iw,
                  "solver": s.as_dict(), "exudyn": exu.__version__, "steps": int(len(t) - 1),
                  "final_state": [float(x) for x in final]})

    state_channels = ("phi", "Omega", "u", "x_ring", "z_ring", "xd_ring", "zd_ring")
    output_units = {"Fx": "N", "Fz": "N"}

    def output_channels(self, states: dict) -> dict:
        return dict(zip(("Fx", "Fz"), self.rim_forces(states)))

    def contact_fz(self, states: dict):
        return self.law.evaluate(states["phi"], states["Omega"], self.V + states["xd_ring"],
                                 self.r_axle + states["z_ring"], states["u"])["Fz_N"]

    def rim_forces(self, states: dict):
        """Forces on the rim (what the axle measures): the sidewall spring and damper forces."""
        ring = self.ring
        return (ring.sidewall_kx_N_per_m * states["x_ring"] + ring.sidewall_cx_Ns_per_m * states["xd_ring"],
                ring.sidewall_kz_N_per_m * states["z_ring"] + ring.sidewall_cz_Ns_per_m * states["zd_ring"])

    def ring_frequencies_fixed_rim_hz(self) -> np.ndarray:
        """In-plane natural frequencies of the ring on a fixed (non-rotating) rim, no road contact,
        from Exudyn's ODE2 eigenvalue analysis (rim spin coordinate constrained)."""
        mbs, _ = self._build([0.0] * 9, with_contact=False)
        values, _ = mbs.ComputeODE2Eigenvalues(constrainedCoordinates=[0], convert2Frequencies=True)
        return np.sort(np.asarray(values))
