"""Quarter-car rig in Exudyn (thesis Fig. 5.2), with the single-point or the rigid-ring tyre.

A sprung mass free in z, pushed along x at constant speed V; a hub on one z-DOF below it through the
front spring and the lookup-table damper; the wheel on the hub through a revolute joint (spin DOF), and
the non-uniform tyre on the wheel. Coordinates are displacements from static equilibrium:
    single_point: q = [z_s, z_h, theta_w]
    rigid_ring:   q = [z_s, z_h, theta_w, x_r, z_r, theta_r]   (ring translation absolute, hub x fixed)
plus the tread state u (ODE1). Spring and sidewalls are the stiffness matrix of one ObjectGenericODE2;
the damper table, the tyre contact and the preloads (gravity balanced at q = 0) are its force user
function. Forces reported are those the wheel exerts on the hub at the revolute joint, obtained from the
hub's and wheel's equations of motion (algebraic in the states, so gravity and accelerations drop out):
    J_z = (m_hub F_rim,z - m_wheel F_susp)/(m_hub + m_wheel),   J_x = F_rim,x,
F_rim the tyre's force on the rim and F_susp the suspension's force on the hub (both upward positive).
"""
import math

import exudyn as exu
from exudyn.itemInterface import NodeGenericODE1, NodeGenericODE2, ObjectGenericODE1, ObjectGenericODE2, SensorNode
import numpy as np

from ..models.contact import ContactLaw, effective_radius_uniform
from ..models.nonuniformity import Nonuniformity
from ..models.tyre_body import check_tyre_model, ring_contact_law, ring_of
from ..params.quarter_car import QuarterCarParams, load_quarter_car
from ..params.tyre import TyreParams, load_tyre
from ..results import Result
from ._solve import solve_dopri5

SETTLE_FACTOR = math.log(1000.0)    # starts from static equilibrium: the full forced transient must die


class QuarterCarRig:
    """One quarter-car operating point: tyre set and body, non-uniformity, speed."""

    def __init__(self, tyre: TyreParams | None = None, nonuniformity: Nonuniformity | None = None,
                 speed_mps: float = 10.0, tyre_model: str = "single_point",
                 car: QuarterCarParams | None = None, solver=None):
        from .fixed_axle import SolverSettings
        self.tyre = tyre or load_tyre("radial_vehicle")
        self.car = car or load_quarter_car()
        self.tyre_model = check_tyre_model(tyre_model)
        self.ring = ring_of(self.tyre) if tyre_model == "rigid_ring" else None
        nonuniformity = nonuniformity or Nonuniformity()
        self.law = (ring_contact_law(self.tyre, nonuniformity) if self.ring
                    else ContactLaw(self.tyre, nonuniformity))
        self.nonuniformity = self.law.nonuniformity
        self.V = float(speed_mps)
        self.solver = solver or SolverSettings()
        c, g = self.car, self.car.gravity_mps2
        self.m_s, self.m_hub = c.sprung_mass_kg, c.hub_mass_kg
        m_ring = self.ring.ring_mass_kg if self.ring else 0.0
        I_ring = self.ring.ring_Iyy_kgm2 if self.ring else 0.0
        self.m_wheel = c.wheel_mass_kg - m_ring          # rim side of the tyre (plus rim)
        self.m_ring, self.I_ring = m_ring, I_ring
        self.I_wheel = self.tyre.Iw_nonuniformity_kgm2 - I_ring
        self.F_static = c.corner_mass_kg * g             # static tyre load
        self.preload_sidewall = (self.m_s + self.m_hub + self.m_wheel) * g
        k_contact = self.law.constants.CFz0
        self.r_contact0 = self.tyre.rf0_m - self.F_static / k_contact   # contact-body centre height at q = 0
        self.Omega0 = self.V / effective_radius_uniform(self.law.constants, self.F_static / self.tyre.CFz_N_per_m)
        self.M, self.K, self.D_lin = self._matrices()

    # ---- structure ---------------------------------------------------------------------------------
    def _matrices(self):
        k = self.car.spring_N_per_m
        c_lin = self.car.damper.linear_damping_Ns_per_m()
        if self.ring:
            r = self.ring
            M = np.diag([self.m_s, self.m_hub + self.m_wheel, self.I_wheel, self.m_ring, self.m_ring, self.I_ring])
            K, D = np.zeros((6, 6)), np.zeros((6, 6))
            for mat, (kz, kx, kr) in ((K, (r.sidewall_kz_N_per_m, r.sidewall_kx_N_per_m, r.sidewall_krot_Nm_per_rad)),
                                      (D, (r.sidewall_cz_Ns_per_m, r.sidewall_cx_Ns_per_m, r.sidewall_crot_Nms_per_rad))):
                _couple(mat, 1, 4, kz)
                _couple(mat, 2, 5, kr)
                mat[3, 3] += kx
        else:
            M = np.diag([self.m_s, self.m_hub + self.m_wheel, self.I_wheel])
            K, D = np.zeros((3, 3)), np.zeros((3, 3))
        _couple(K, 0, 1, k)
        D_lin = D.copy()
        _couple(D_lin, 0, 1, c_lin)
        self.D_sidewall = D
        return M, K, D_lin

    @property
    def n(self) -> int:
        return self.M.shape[0]

    def _contact(self, q, q_t, u):
        """Tyre forces on the contact body (wheel or ring): generalised forces for its coordinates."""
        law, V = self.law, self.V
        if self.ring:
            Fx, Fz, dudt, My = law(q[5], q_t[5], V + q_t[3], self.r_contact0 + q[4], u)
            phi, Om = q[5], q_t[5]
        else:
            Fx, Fz, dudt, My = law(q[2], q_t[2], V, self.r_contact0 + q[1], u)
            phi, Om = q[2], q_t[2]
        if self.nonuniformity.loads_body:
            ux, uz = self.nonuniformity.body_load(phi, Om)
            Fx, Fz = Fx + ux, Fz + uz
        return Fx, Fz, dudt, My

    def _forces(self, q, q_t, u, with_damper_table=True):
        f = [0.0] * self.n
        if with_damper_table:
            Fd = self.car.damper.force(q_t[0] - q_t[1])
            f[0] -= Fd
            f[1] += Fd
        Fx, Fz, _, My = self._contact(q, q_t, u)
        g = self.car.gravity_mps2
        if self.ring:
            f[3] += Fx
            f[4] += Fz - self.m_ring * g - self.preload_sidewall
            f[5] += My
            f[1] += self.preload_sidewall - (self.m_s + self.m_hub + self.m_wheel) * g
        else:
            f[1] += Fz - self.F_static
            f[2] += My
        return f

    def _build(self, x0, eigen=False):
        n = self.n
        SC = exu.SystemContainer()
        mbs = SC.AddSystem()
        n2 = mbs.AddNode(NodeGenericODE2(referenceCoordinates=[0.0] * n, initialCoordinates=list(x0[:n]),
                                         initialCoordinates_t=list(x0[n:2 * n]), numberOfODE2Coordinates=n))
        coords, coords_t = exu.OutputVariableType.Coordinates, exu.OutputVariableType.Coordinates_t
        if eigen:
            def force(mbs, t, i, q, q_t):
                return self._forces(q, q_t, 0.0, with_damper_table=False)
            mbs.AddObject(ObjectGenericODE2(nodeNumbers=[n2], massMatrix=self.M, stiffnessMatrix=self.K,
                                            dampingMatrix=self.D_lin, forceUserFunction=force))
            mbs.Assemble()
            return mbs, []
        n1 = mbs.AddNode(NodeGenericODE1(referenceCoordinates=[0.0], initialCoordinates=[x0[2 * n]],
                                         numberOfODE1Coordinates=1))

        def force(mbs, t, i, q, q_t):
            return self._forces(q, q_t, float(mbs.GetNodeOutput(n1, coords)))

        def tread(mbs, t, i, u):
            return [self._contact(mbs.GetNodeOutput(n2, coords), mbs.GetNodeOutput(n2, coords_t), u[0])[2]]

        mbs.AddObject(ObjectGenericODE2(nodeNumbers=[n2], massMatrix=self.M, stiffnessMatrix=self.K,
                                        dampingMatrix=self.D_sidewall, forceUserFunction=force))
        mbs.AddObject(ObjectGenericODE1(nodeNumbers=[n1], rhsUserFunction=tread))
        sensors = [mbs.AddSensor(SensorNode(nodeNumber=nd, outputVariableType=v, storeInternal=True, writeToFile=False))
                   for nd, v in ((n2, coords), (n2, coords_t), (n1, coords))]
        mbs.Assemble()
        return mbs, sensors

    # ---- the rig interface (see rigs.fixed_axle.steady_state) ---------------------------------------
    def start(self):
        n = self.n
        x0 = [0.0] * (2 * n + 1)
        x0[n + 2] = self.Omega0
        if self.ring:
            x0[n + 5] = self.Omega0
        modes = self.eigenmodes()
        rates = [m["damping_ratio"] * 2 * math.pi * m["freq_hz"] for m in modes if m["freq_hz"] > 0.1]
        rates.append(self.V / (2 * self.tyre.sigma_kappa_m))
        return x0, SETTLE_FACTOR / max(min(rates), 1e-3), self.Omega0

    def run(self, t_end: float, x0, period_s: float) -> Result:
        mbs, (s_q, s_v, s_u) = self._build(x0)
        s = self.solver
        solve_dopri5(mbs, t_end, min(s.max_step_s, period_s / s.steps_per_period_max), s,
                     f"quarter car ({self.tyre_model}), V = {self.V:.3f} m/s")
        q, v, u = (mbs.GetSensorStoredData(x)[:, 1:] for x in (s_q, s_v, s_u))
        t = mbs.GetSensorStoredData(s_q)[:, 0]
        states = {f"q{i}": q[:, i] for i in range(self.n)}
        states.update({f"v{i}": v[:, i] for i in range(self.n)})
        states["u"] = u[:, 0]
        states["phi"] = q[:, 5 if self.ring else 2]
        out = self.output_channels(states)
        final = list(q[-1]) + list(v[-1]) + [u[-1, 0]]
        return Result(channels={"time": t, **states, **out},
                      units={"time": "s", "phi": "rad", "u": "m", "Fx": "N", "Fz": "N", "az_body": "m/s^2"},
                      meta={"rig": "quarter_car", "tyre_model": self.tyre_model, "tyre": self.tyre.name,
                            "speed_mps": self.V, "solver": s.as_dict(), "exudyn": exu.__version__,
                            "steps": int(len(t) - 1), "final_state": [float(x) for x in final]})

    @property
    def state_channels(self):
        return tuple(f"q{i}" for i in range(self.n)) + tuple(f"v{i}" for i in range(self.n)) + ("u", "phi")

    output_units = {"Fx": "N", "Fz": "N", "az_body": "mps2"}

    def contact_fz(self, st: dict):
        """Road-on-tyre radial force: zero where the tyre has left the road."""
        n = self.n
        def fz(*a):
            q, v, u = a[:n], a[n:2 * n], a[2 * n]
            i, j = (5, 4) if self.ring else (2, 1)
            vx = self.V + (v[3] if self.ring else 0.0)
            return self.law(q[i], v[i], vx, self.r_contact0 + q[j], u)[1]
        return np.vectorize(fz)(*[st[f"q{i}"] for i in range(n)], *[st[f"v{i}"] for i in range(n)], st["u"])

    def output_channels(self, st: dict) -> dict:
        """Joint forces wheel -> hub and the body's vertical acceleration, from state arrays."""
        k = self.car.spring_N_per_m
        damper = np.vectorize(self.car.damper.force)(st["v0"] - st["v1"])
        F_susp_on_body = -k * (st["q0"] - st["q1"]) - damper          # deviation from the static preload
        F_susp_on_hub = -F_susp_on_body
        if self.ring:
            r = self.ring
            F_rim_z = r.sidewall_kz_N_per_m * (st["q4"] - st["q1"]) + r.sidewall_cz_Ns_per_m * (st["v4"] - st["v1"])
            F_rim_x = r.sidewall_kx_N_per_m * st["q3"] + r.sidewall_cx_Ns_per_m * st["v3"]
        else:
            contact = np.vectorize(lambda *a: self._contact(a[:3], a[3:6], a[6])[:2])
            F_rim_x, Fz = contact(st["q0"], st["q1"], st["q2"], st["v0"], st["v1"], st["v2"], st["u"])
            F_rim_z = Fz - self.F_static
        m_h, m_w = self.m_hub, self.m_wheel
        J_z = (m_h * F_rim_z - m_w * F_susp_on_hub) / (m_h + m_w)
        return {"Fx": F_rim_x, "Fz": J_z, "az_body": F_susp_on_body / self.m_s}

    # ---- eigen-analysis ----------------------------------------------------------------------------
    def eigenmodes(self) -> list:
        """Complex modes of the linearised quarter car (Exudyn ComputeODE2Eigenvalues with the damper's
        linear rate and the tyre's radial stiffness from the contact user function), sorted by frequency.
        Each: freq_hz (undamped, |lambda|/2pi), damped_freq_hz, damping_ratio, dominant coordinate."""
        mbs, _ = self._build([0.0] * (2 * self.n + 1), eigen=True)
        values, vectors = mbs.ComputeODE2Eigenvalues(computeComplexEigenvalues=True, useAbsoluteValues=False)
        names = ["body_z", "hub_z", "wheel_spin", "ring_x", "ring_z", "ring_rot"][:self.n]
        modes = []
        for lam, vec in zip(values, np.asarray(vectors).T):
            if lam.imag <= 1e-6:
                continue
            shape = np.abs(np.asarray(vec)[:self.n])
            modes.append({"freq_hz": abs(lam) / (2 * math.pi), "damped_freq_hz": lam.imag / (2 * math.pi),
                          "damping_ratio": -lam.real / abs(lam), "dominant": names[int(np.argmax(shape))]})
        return sorted(modes, key=lambda m: m["freq_hz"])


def _couple(mat, i, j, k):
    mat[i, i] += k
    mat[j, j] += k
    mat[i, j] -= k
    mat[j, i] -= k
