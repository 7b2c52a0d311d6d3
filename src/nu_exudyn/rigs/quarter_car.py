"""Quarter-car rig in Exudyn (thesis Fig. 5.2), with any tyre body.

A sprung mass free in z, pushed along x at constant speed V; a hub on one z-DOF below it through the
front spring and the lookup-table damper; the wheel on the hub through a revolute joint (spin DOF), and
the tyre body on the wheel (:mod:`~nu_exudyn.models.tyre_body`). Coordinates are displacements from
static equilibrium:
    q = [z_s, z_h, theta_w, <the body's own coordinates>]
        single point: none; rigid ring: [x_r, z_r, theta_r] (ring translation absolute, hub x fixed)
plus the tread state u (ODE1). Spring and the body's sidewalls are the stiffness matrix of one
ObjectGenericODE2; the damper table, the tyre contact and the preloads (gravity balanced at q = 0) are its
force user function. Forces reported are those the wheel exerts on the hub at the revolute joint, obtained
from the hub's and wheel's equations of motion (algebraic in the states, so gravity and accelerations drop
out):
    J_z = (m_hub F_rim,z - m_wheel F_susp)/(m_hub + m_wheel),   J_x = F_rim,x,
F_rim the tyre body's force on the rim (TyreBody.rim_force) and F_susp the suspension's force on the hub
(both upward positive).
"""
import math

import exudyn as exu
import numpy as np

from ..models.contact import effective_radius_uniform
from ..models.nonuniformity import Nonuniformity
from ..models.tyre_body import couple, tyre_body
from ..params.quarter_car import QuarterCarParams, load_quarter_car
from ..params.tyre import TyreParams, load_tyre
from ..results import Result
from ._inplane import CyclicState, InPlaneSystem, RevolutionMap, block_arrays, harmonic_balance_start, place
from .steady import Periodicity

SETTLE_FACTOR = math.log(1000.0)    # starts from static equilibrium: the full forced transient must die
# the periodic state is solved (rigs.steady's solve mode: reduced-rank extrapolation over the revolution
# map) from the linearised quarter car's periodic response (_inplane.harmonic_balance_start), so nothing
# is waited for; without that start, a tenth of the time the slowest mode needs to fall to 1/1000 (the
# jumps remove the rest). Measured on runout + stiffness at 2-150 km/h, both tyre bodies, against
# waiting 10x longer at a 0.1 % tolerance: 0.5-3 s simulated instead of 4.4-11.5 s, pp amplitudes within
# the 1 % tolerance
SOLVE_SETTLE_FRACTION = 0.1
SOLVE_EVERY = 4                     # revolutions per jump: removes the 3 slowest modes left (body, hop, slip)
CARRIER_ROWS = (None, 1, 2)         # the rim's x (held), z (the hub's) and spin in q


class QuarterCarRig(RevolutionMap):
    """One quarter-car operating point: tyre set and body, non-uniformity, speed."""

    #: the issue's stated tolerance (1 % of peak-to-peak, as the full car's). The fixed axle's 0.1 % is
    #: below what the measure resolves here: runout + stiffness at 140 km/h stays at 0.13 % after 137 s
    #: simulated (block-to-block scatter of the angle resampling, not a transient that waiting removes)
    periodicity = Periodicity(tolerance=0.01, solve_every=SOLVE_EVERY, max_revolutions=80, resampling="cubic")
    linear_start = True      # start on the linearised car's periodic response (else from static equilibrium)

    def __init__(self, tyre: TyreParams | None = None, nonuniformity: Nonuniformity | None = None,
                 speed_mps: float = 10.0, tyre_model: str = "single_point",
                 car: QuarterCarParams | None = None, solver=None):
        from .fixed_axle import SolverSettings
        self.tyre = tyre or load_tyre("radial_vehicle")
        self.car = car or load_quarter_car()
        self.body = tyre_body(tyre_model, self.tyre, nonuniformity or Nonuniformity())
        self.tyre_model = self.body.name
        self.law = self.body.law
        self.nonuniformity = self.law.nonuniformity
        self.V = float(speed_mps)
        self.solver = solver or SolverSettings()
        c, g = self.car, self.car.gravity_mps2
        self.m_s, self.m_hub = c.sprung_mass_kg, c.hub_mass_kg
        self.m_wheel = c.wheel_mass_kg - self.body.mass_kg           # rim side of the tyre (plus rim)
        self.I_wheel = self.tyre.Iw_nonuniformity_kgm2 - self.body.spin_inertia_kgm2
        self.F_static = c.corner_mass_kg * g             # static tyre load
        k_contact = self.law.constants.CFz0
        self.r_contact0 = self.tyre.rf0_m - self.F_static / k_contact   # contact-body centre height at q = 0
        self.Omega0 = self.V / effective_radius_uniform(self.law.constants, self.F_static / self.tyre.CFz_N_per_m)
        self.names = ("body_z", "hub_z", "wheel_spin") + self.body.coordinates
        self.M, self.K, self.D_lin = self._matrices()
        self.contact_rows = tuple(self.rows[i] for i in self.body.contact_slots)
        self.cyclic_state = CyclicState(self.n, (self.rows[2], self.contact_rows[2]), self.contact_rows[2])

    # ---- structure ---------------------------------------------------------------------------------
    def _matrices(self):
        n = len(self.names)
        M = np.zeros((n, n))
        M[0, 0], M[1, 1], M[2, 2] = self.m_s, self.m_hub + self.m_wheel, self.I_wheel
        K, D = np.zeros((n, n)), np.zeros((n, n))
        self.rows = place(self.body, M, K, D, CARRIER_ROWS, 3)
        couple(K, 0, 1, self.car.spring_N_per_m)
        D_lin = D.copy()
        couple(D_lin, 0, 1, self.car.damper.linear_damping_Ns_per_m())
        self.D_sidewall = D
        return M, K, D_lin

    @property
    def n(self) -> int:
        return self.M.shape[0]

    def _contact(self, q, q_t, u):
        """Tyre forces on the contact body (wheel or ring): Fx, Fz, du/dt, My."""
        ix, iz, ith = self.contact_rows
        vx = self.V + q_t[ix] if ix is not None else self.V
        return self.body.contact(q[ith], q_t[ith], vx, self.r_contact0 + q[iz], u)

    def _forces(self, q, q_t, u, with_damper_table=True):
        f = [0.0] * self.n
        if with_damper_table:
            Fd = self.car.damper.force(q_t[0] - q_t[1])
            f[0] -= Fd
            f[1] += Fd
        Fx, Fz, dudt, My = self._contact(q, q_t, u)
        ix, iz, ith = self.contact_rows
        if ix is not None:
            f[ix] += Fx
        # gravity and the spring/sidewall preloads balance the static tyre load at q = 0
        f[iz] += Fz - self.F_static
        f[ith] += My
        return f, dudt

    def _system(self, eigen=False):
        if eigen:
            return InPlaneSystem(self.M, self.K, self.D_lin,
                                 lambda t, q, q_t, u: self._forces(q, q_t, u, with_damper_table=False))
        return InPlaneSystem(self.M, self.K, self.D_sidewall, lambda t, q, q_t, u: self._forces(q, q_t, u))

    # ---- the rig interface (see rigs.fixed_axle.steady_state) ---------------------------------------
    def start(self):
        n = self.n
        _, v_own = self.body.static_state(self.F_static, self.Omega0)
        x0 = [0.0] * n + [0.0, 0.0, self.Omega0, *v_own] + [0.0]
        if self.linear_start and not self.nonuniformity.is_uniform:
            uniform = QuarterCarRig(self.tyre, Nonuniformity(), self.V, self.tyre_model, car=self.car,
                                    solver=self.solver)
            x0 = harmonic_balance_start(self._system(), uniform._system(), x0, self.Omega0)
        if self.periodicity.solve_every and self.linear_start:
            return x0, 0.0, self.Omega0              # on the periodic response: nothing to wait for
        modes = self.eigenmodes()
        rates = [m["damping_ratio"] * 2 * math.pi * m["freq_hz"] for m in modes if m["freq_hz"] > 0.1]
        rates.append(self.V / (2 * self.tyre.sigma_kappa_m))
        settle = SETTLE_FACTOR / max(min(rates), 1e-3)
        return x0, settle * (SOLVE_SETTLE_FRACTION if self.periodicity.solve_every else 1.0), self.Omega0

    def run(self, t_end: float, x0, period_s: float) -> Result:
        s = self.solver
        t, q, v, u = self._system().run(t_end, x0, s.max_step(period_s, 2 * math.pi / self.Omega0), s,
                                        f"quarter car ({self.tyre_model}), V = {self.V:.3f} m/s")
        states = {f"q{i}": q[i] for i in range(self.n)}
        states.update({f"v{i}": v[i] for i in range(self.n)})
        states["u"] = u
        states["phi"] = q[self.contact_rows[2]]
        out = self.output_channels(states)
        final = [float(x[-1]) for x in (*q, *v)] + [float(u[-1])]
        return Result(channels={"time": t, **states, **out},
                      units={"time": "s", "phi": "rad", "u": "m", "Fx": "N", "Fz": "N", "az_body": "m/s^2"},
                      meta={"rig": "quarter_car", "tyre_model": self.tyre_model, "tyre": self.tyre.name,
                            "speed_mps": self.V, "solver": s.as_dict(), "exudyn": exu.__version__,
                            "steps": int(len(t) - 1), "final_state": final})

    @property
    def state_channels(self):
        return tuple(f"q{i}" for i in range(self.n)) + tuple(f"v{i}" for i in range(self.n)) + ("u", "phi")

    output_units = {"Fx": "N", "Fz": "N", "az_body": "mps2"}

    def _contact_state(self, st):
        ix, iz, ith = self.contact_rows
        vx = self.V + (st[f"v{ix}"] if ix is not None else 0.0)
        return st[f"q{ith}"], st[f"v{ith}"], vx, self.r_contact0 + st[f"q{iz}"], st["u"]

    def contact_fz(self, st: dict):
        """Road-on-tyre radial force: zero where the tyre has left the road."""
        return self.law.evaluate(*self._contact_state(st))["Fz_N"]

    def output_channels(self, st: dict) -> dict:
        """Joint forces wheel -> hub and the body's vertical acceleration, from state arrays."""
        k = self.car.spring_N_per_m
        damper = np.vectorize(self.car.damper.force)(st["v0"] - st["v1"])
        F_susp_on_body = -k * (st["q0"] - st["q1"]) - damper          # deviation from the static preload
        F_susp_on_hub = -F_susp_on_body
        qb, vb = block_arrays(self.rows, [st[f"q{i}"] for i in range(self.n)], [st[f"v{i}"] for i in range(self.n)])
        Fx_c, Fz_c = self.body.contact_arrays(*self._contact_state(st))
        F_rim_x, F_rim_z = self.body.rim_force(qb, vb, Fx_c, Fz_c - self.F_static)
        m_h, m_w = self.m_hub, self.m_wheel
        J_z = (m_h * F_rim_z - m_w * F_susp_on_hub) / (m_h + m_w)
        return {"Fx": F_rim_x, "Fz": J_z, "az_body": F_susp_on_body / self.m_s}

    # ---- eigen-analysis ----------------------------------------------------------------------------
    def eigenmodes(self) -> list:
        """Complex modes of the linearised quarter car (Exudyn ComputeODE2Eigenvalues with the damper's
        linear rate and the tyre's radial stiffness from the contact user function), sorted by frequency.
        Each: freq_hz (undamped, |lambda|/2pi), damped_freq_hz, damping_ratio, dominant coordinate."""
        mbs, _ = self._system(eigen=True).build([0.0] * (2 * self.n + 1), frozen_tread=True)
        values, vectors = mbs.ComputeODE2Eigenvalues(computeComplexEigenvalues=True, useAbsoluteValues=False)
        names = self.names
        modes = []
        for lam, vec in zip(values, np.asarray(vectors).T):
            if lam.imag <= 1e-6:
                continue
            shape = np.abs(np.asarray(vec)[:self.n])
            modes.append({"freq_hz": abs(lam) / (2 * math.pi), "damped_freq_hz": lam.imag / (2 * math.pi),
                          "damping_ratio": -lam.real / abs(lam), "dominant": names[int(np.argmax(shape))]})
        return sorted(modes, key=lambda m: m["freq_hz"])

