"""The rolling car linearised about straight running at a speed: the frequency-domain twin (issue 15 item 4).

What is linearised is the nonlinear car itself: the :class:`~.rolling_car.RollingCar` assembly (the
same bodies, joints, struts, anti-roll coupling, the rolling tyres of :mod:`.rolling` with the one
contact law of thesis eqs. 4.1-4.12 and the PAC2002 lateral/longitudinal tyres), never integrated in
time. Its equations are, with q the ODE2 coordinates, s the tyre slip states and w the contact inputs
of the non-uniform tyre,

    M q'' = R(q, q', s, w) - C_q^T lambda,    g(q) = 0,    s' = S(q, q', s, w)                  (1)

R is Exudyn's ODE2 right-hand side (``MainSolverStatic.ComputeODE2RHS``: bodies, joints' neighbours,
struts, the vertical contact-law spring of every tyre (eqs. 4.1-4.3, 4.12 at the loaded radius) and the
loads). The horizontal tyre forces are staggered Python loads in the rolling car, which Exudyn's own
linearisation (``ComputeLinearizedSystem``) sees only as constants, so their part is differentiated
here through the rolling car's own tyre code: :meth:`~.rolling.CarTyre.advance` sets the loads of a
state and steps the slip states (eq. 4.5 for the contact-law tyre: du/dt = -Vsx - |V| u / sigma with
Vsx = V - Omega re (eqs. 4.4, 4.19); the lagged kappa', alpha' of the Magic-Formula tyres), so

    dR/dq, dR/dq'   the mechanism's stiffness and damping: central differences of R over every ODE2
                    coordinate at the standing start (Exudyn's M and constraint nullspace come from
                    ``ComputeLinearizedSystem``); plus the tyre loads' part, J^T dL/dq, with dL the
                    change of a tyre's 7 load values (force, torque on the wheel, spin torque) when
                    ``advance`` is re-run at a perturbed wheel state and J^T the generalized force of a
                    unit load value (from R); the base loads' geometric stiffness is in the first part
    dR/ds, dS/d*    the same for the slip states; the slip-state rate is read from ``advance`` over a
                    tiny step H (its exact exponential update, error ~ |V| H / 2 sigma)

(Fx = CFx u, eq. 4.6; the moment -r Fx - Fz drc/dphi about the axle, eq. 4.11, and the gyroscopic
moment all come out of ``advance``). The inputs w = (rc, drc/dphi, CFz~, dre, Fx_b, Fz_b, My_b) enter through
a probe on the non-uniform tyre's law (:class:`ContactLaw` with its ``inputs`` replaced by the probe
values, eqs. 4.1, 4.12, 4.19) and a body load (the unbalance; a tread force and its moment about the
axle) on the wheel as in the rolling car, and are differentiated the same way: the linearisation cannot
drift from the law because it calls it.

Two places where a tangent would not be the rolling car's small-stroke behaviour, so the derivative is
a central secant: the dampers' lookup curves (bump and rebound slopes differ at v = 0; the central
difference gives their mean, the first-harmonic rate of a sinusoidal stroke) and the effective rolling
radius table re(rho) (eq. 4.19 as a lookup table; it has a node at the nominal deflection, so the
radial inputs (wheel height, runout) are differenced over +-0.5 mm, the mean of the two segments).

Constraints: q = q0 + N^T eta with N the nullspace of the constraint Jacobian at q0 (SVD, as
``ComputeODE2Eigenvalues`` does), so the twin has the eigen-analysis's coordinates. The stiffness is the
constrained tangent: besides -dR/dq, the constraint reactions' stiffness -d(-C_q^T lambda0)/dq at the
reactions lambda0 that balance the base (:func:`.eigen.reaction_stiffness`, shared with the
eigen-analysis). Exudyn's linearisation leaves that term out; on the car (joints carrying kN) it is
13 % of the vertical stiffness, and without it the twin's hub Fz was 8-9 % below the nonlinear car at
10-20 km/h, where order 1 meets the body modes (issue 15; tests/vehicle/test_linear_car.py checks the
tangent against Exudyn's nonlinear static solution).

At the angular frequency omega of wheel order k (omega = k Omega0, Omega0 = V / re the rolling wheel's
spin rate):

    [ -w^2 N M N^T + i w N D N^T + N K N^T     -N R_s ] [eta]   [N R_w]
    [ -(S_q + i w S_v) N^T                  i w - S_s ] [ s ] = [ S_w ] w_k                      (2)

with w_k the input phasor of order k (``models.linear.input_vector``: drc/dphi = i k rc) or the body
load phasor of the effect. Outputs (front-left hub force = tyre force + body load + weight - m a of the
wheel, as the rolling car records it; chassis CoG accelerations; rack lateral acceleration relative to
the chassis at the rack centre) are linear in (q, q', q'', s, w), their maps taken the same way
(accelerations through Exudyn's outputs at unit q'').

Base state: the rolling car's settled start (the standing car's static equilibrium on point springs
carrying the rolling tyre's vertical law, every body at V, wheels at V/re, slip states zero), i.e. the
state the time-domain run's shared start is settled from. It is not the exact rolling equilibrium: the
Magic-Formula tyres' offsets and the axles' toe (lagged slip angles up to 0.004 rad at the rear in
the rolling equilibrium) are unbalanced there; they enter only through geometric terms and the reactions'
fit. The settled start is also the right base for the dampers: its strut stroke velocities are exactly
zero, so the central difference straddles the curves' kink and takes the mean of bump and rebound
slopes (the first-harmonic rate of the stroke the non-uniformity drives). Linearised at the nonlinear
car's settled rolling state instead (issue 15's candidate), the residual stroke velocities there
(5e-6 to 3e-4 m/s, above the 1e-6 m/s step) pick one side's slope: the damping alone moved the 80 km/h
hub Fx from 71.3 N to 58.0 N (nonlinear car 73.7 N), its positions and slip states < 1 %. Not modelled: the cruise control (PI on forward speed, ~0.3 Hz bandwidth: a tenth of its gains
moved the nonlinear car's 10 km/h Fz by 0.7 %) and the lane keeper; nonlinearity and lift-off (the twin
is linear: a dynamic contact-force amplitude above the static load is flagged, not clipped; the
nonlinear car's amplitudes per mm of runout at 10 km/h were the same within 0.4 % for 0.45-1.8 mm).
"""
from dataclasses import dataclass
import math

import exudyn as exu
import numpy as np

from ..models.contact import ContactLaw
from ..models.linear import nonuniformity_inputs
from .eigen import named_frequencies, reaction_stiffness
from .solver import static_settings

_CUR = exu.ConfigurationType.Current
_ACC = exu.OutputVariableType.Acceleration
G_MPS2 = 9.81
#: input slots of the twin: the contact law's channels (eqs. 4.1, 4.12, 4.19) and the body load
INPUTS = ("rc", "drc", "cfz", "dre", "body_Fx", "body_Fz", "body_My")
#: output name -> unit (the chapter-5 column stems of rigs.full_vehicle.CHANNELS, plus the contact force)
OUTPUTS = {"Fx": "N", "Fz": "N", "Fy": "N", "ax": "mps2", "ay": "mps2", "az": "mps2", "rack_ay_rel": "mps2",
           "contact_Fz": "N"}
_EPS_Q, _EPS_V, _EPS_S = 1e-7, 1e-6, 1e-8
#: deflection step [m] of the tyre's radial inputs (wheel height, runout): the re(rho) lookup table is
#: piecewise linear with a node at the nominal deflection (20.0 mm; the front left sits at 19.98 mm), so a
#: tangent would take one segment's slope; the secant over +-0.5 mm takes their mean, the first-harmonic
#: (describing-function) slope of any stroke beyond ~0.1 mm, which is what the rolling car sees
_EPS_RHO = 5e-4
_EPS_W = (_EPS_RHO, 1e-8, 1.0, 1e-8, 1e-3, 1e-3, 1e-3)
_RATE_STEP_S = 1e-7


class _ProbeLoads:
    """Stands for the non-uniformity's body load in :meth:`CarTyre.advance`: the probe's value."""

    loads_body = True

    def __init__(self):
        self.value = (0.0, 0.0, 0.0)

    def body_load(self, phi, Omega, r):
        return self.value


class _Probe:
    """Input values w of the non-uniform tyre, read by its contact law and its body load."""

    def __init__(self, law: ContactLaw):
        self.w = np.zeros(len(INPUTS))
        self.cfz0 = law.constants.CFz0
        self.loads = _ProbeLoads()
        law.inputs = self.inputs
        law.nonuniformity = self.loads

    def inputs(self, phi):
        w = self.w
        return w[0], w[1], self.cfz0 + w[2], w[3]

    def set(self, w):
        self.w = np.asarray(w, float)
        self.loads.value = (float(self.w[4]), float(self.w[5]), float(self.w[6]))


@dataclass
class TwinAtSpeed:
    """The twin's matrices at one speed (eq. 2) and what its outputs need."""

    speed_mps: float
    Omega0_radps: float
    Mn: np.ndarray
    Dn: np.ndarray
    Kn: np.ndarray
    Rs: np.ndarray          # N R_s
    Rw: np.ndarray          # N R_w
    Sq: np.ndarray          # S_q N^T
    Sv: np.ndarray          # S_v N^T
    Ss: np.ndarray
    Sw: np.ndarray
    Yq: np.ndarray          # output maps on eta, eta', eta'', s, w
    Yv: np.ndarray
    Ya: np.ndarray
    Ys: np.ndarray
    Yw: np.ndarray
    static_Fz_N: float
    r0_m: float             # the non-uniform wheel's loaded radius at the base: a body load's lever arm

    def response(self, omega: float, w: np.ndarray) -> np.ndarray:
        """Output phasors (in the order of ``OUTPUTS``) for the input phasor w at angular frequency omega."""
        eta, s = self.state_response(omega, w)
        return (self.Yq + 1j * omega * self.Yv - omega ** 2 * self.Ya) @ eta + self.Ys @ s + self.Yw @ w

    def state_response(self, omega: float, w: np.ndarray) -> tuple:
        """State phasors (eta, slip states s) of eq. 2 for the input phasor w at angular frequency omega."""
        r, m = self.Kn.shape[0], self.Ss.shape[0]
        A = np.zeros((r + m, r + m), complex)
        A[:r, :r] = -omega ** 2 * self.Mn + 1j * omega * self.Dn + self.Kn
        A[:r, r:] = -self.Rs
        A[r:, :r] = -(self.Sq + 1j * omega * self.Sv)
        A[r:, r:] = 1j * omega * np.eye(m) - self.Ss
        b = np.concatenate([self.Rw @ w, self.Sw @ w])
        x = np.linalg.solve(A, b)
        return x[:r], x[r:]

    def undamped_modes(self):
        """(frequencies [Hz], mode shapes in eta) of K, M alone (the slip states' forces are
        velocity-like, not stiffness): the modes the eigen-analysis names."""
        from scipy.linalg import eig
        lam, vec = eig(self.Kn, self.Mn)
        lam = lam.real
        keep = lam > (2 * math.pi * 0.05) ** 2
        order = np.argsort(lam[keep])
        return np.sqrt(lam[keep][order]) / (2 * math.pi), vec[:, keep][:, order].real

    def state_matrix(self) -> np.ndarray:
        """A of the homogeneous eq. 2 as a first-order system x' = A x, x = [eta, eta', s]."""
        r, m = self.Kn.shape[0], self.Ss.shape[0]
        Minv = np.linalg.inv(self.Mn)
        A = np.zeros((2 * r + m, 2 * r + m))
        A[:r, r:2 * r] = np.eye(r)
        A[r:2 * r, :r] = -Minv @ self.Kn
        A[r:2 * r, r:2 * r] = -Minv @ self.Dn
        A[r:2 * r, 2 * r:] = Minv @ self.Rs
        A[2 * r:, :r] = self.Sq
        A[2 * r:, r:2 * r] = self.Sv
        A[2 * r:, 2 * r:] = self.Ss
        return A

    def damped_modes_hz(self) -> np.ndarray:
        """Damped frequencies [Hz] of the whole linear system (eq. 2 homogeneous), slip states included."""
        lam = np.linalg.eigvals(self.state_matrix())
        return np.sort(lam.imag[lam.imag > 2 * math.pi * 0.05]) / (2 * math.pi)


class LinearCar:
    """The rolling car (uniform tyres, the non-uniform corner's law probed), built once; linearised at any
    speed by :meth:`at_speed` (see the module docstring)."""

    def __init__(self, tyre="radial_vehicle", case="unloaded", vehicle=None, preload=None, nonuniform_corner="fl",
                 release_steering=False, mf_file=None):
        from .rolling_car import RollingCar
        self.car = car = RollingCar(vehicle=vehicle, case=case, tyre=tyre, preload=preload,
                                    nonuniform_corner=nonuniform_corner, mf_file=mf_file)
        if release_steering:        # issue 17: the hands-off steering wheel (eq. 3.1 with no driver torque)
            car.fv.axles["front"].rack.release()
        self.corner = nonuniform_corner
        self.mbs = mbs = car.mbs
        self.tyre = car.tyres[nonuniform_corner]
        if self.tyre.contact is not self.tyre.rim:
            raise ValueError("the twin takes the single-point tyre on the non-uniform corner")
        self.probe = _Probe(self.tyre.law)
        self.tyre._uniform = False          # read drc/dphi and the body load from the probe
        self.ss = static_settings()
        car._set_initial_state(0.0)
        self.q0 = np.array(mbs.systemData.GetODE2Coordinates(_CUR))
        self.n = n = len(self.q0)
        M, _, _, _, N = exu.solver.ComputeLinearizedSystem(mbs, self.ss, returnConstraintNullspace=True)
        self.M, self.N = np.asarray(M), np.asarray(N)
        self.tyre_columns = {}
        for name, t in car.tyres.items():
            i = mbs.GetNodeODE2Index(t.wheel_node)
            self.tyre_columns[name] = (list(range(i, i + 7)), mbs.GetNodeODE2Index(t.spin_node))
        self._solver = exu.MainSolverStatic()
        self._solver.InitializeSolver(mbs, self.ss)
        self.K0, self.D0 = self._mechanism_jacobians()
        self.K0 += reaction_stiffness(mbs, self.ss, self._solver)
        self.load_maps = self._load_maps()
        self._acc_maps()

    def _mechanism_jacobians(self):
        """-dR/dq, -dR/dq' by central differences at the standing start (loads held): speed-independent
        (no angular velocity at the base). Central, not Exudyn's one-sided derivative: at the dampers'
        kink (bump and rebound slopes of the lookup curve differ at v = 0) it gives the mean slope,
        the first-harmonic (describing-function) rate of a small sinusoidal stroke."""
        q0 = np.array(self.mbs.systemData.GetODE2Coordinates(_CUR))
        v0 = np.array(self.mbs.systemData.GetODE2Coordinates_t(_CUR))
        K, D = np.zeros((self.n, self.n)), np.zeros((self.n, self.n))
        for J, eps, vel in ((K, _EPS_Q, False), (D, _EPS_V, True)):
            for j in range(self.n):
                d = np.zeros(self.n)
                d[j] = eps
                self._set(q0 + (0 if vel else d), v0 + (d if vel else 0))
                rp = self._rhs()
                self._set(q0 - (0 if vel else d), v0 - (d if vel else 0))
                J[:, j] = -(rp - self._rhs()) / (2 * eps)
        self._set(q0, v0)
        return K, D

    # ---- Exudyn evaluations ----
    def _set(self, q, v):
        sd = self.mbs.systemData
        sd.SetODE2Coordinates(q, _CUR)
        sd.SetODE2Coordinates_t(v, _CUR)

    def _rhs(self) -> np.ndarray:
        self._solver.ComputeODE2RHS(self.mbs)
        return np.array(self._solver.GetSystemResidual())[:self.n]

    def _acc_maps(self):
        """Accelerations of the chassis CoG, the rack relative to the chassis and the non-uniform wheel
        per unit q'' (at zero angular velocity they are linear in q'')."""
        mbs, fv, b = self.mbs, self.car.fv, self.car.builder
        chassis_node = b.node(fv.chassis)
        rack = fv.axles["front"].rack
        rack_node, rack_local = b.node(rack.rack), b.local(fv.chassis, rack.centre)
        wheel = self.tyre.wheel_node
        sd = self.mbs.systemData

        def read():
            a_c = np.asarray(mbs.GetNodeOutput(chassis_node, _ACC))
            a_rb = np.asarray(mbs.GetObjectOutputBody(fv.chassis, _ACC, localPosition=rack_local))
            a_r = np.asarray(mbs.GetNodeOutput(rack_node, _ACC))
            a_w = np.asarray(mbs.GetNodeOutput(wheel, _ACC))
            return np.concatenate([a_c, [a_r[1] - a_rb[1]], a_w])

        zero = np.zeros(self.n)
        sd.SetODE2Coordinates_tt(zero, _CUR)
        base = read()
        A = np.zeros((len(base), self.n))
        for j in range(self.n):
            e = zero.copy()
            e[j] = 1.0
            sd.SetODE2Coordinates_tt(e, _CUR)
            A[:, j] = read() - base
        sd.SetODE2Coordinates_tt(zero, _CUR)
        self.acc_map = A           # rows: chassis ax, ay, az, rack ay rel, wheel ax, ay, az

    def _load_values(self, tyre) -> np.ndarray:
        """The 7 values a tyre's loads hold: force and torque on the wheel (world), spin torque."""
        f, m, spin = tyre._loads
        g = self.mbs.GetLoadParameter
        return np.concatenate([g(f, "loadVector"), g(m, "loadVector"), [g(spin, "load")]]).astype(float)

    def _set_load_values(self, tyre, L):
        f, m, spin = tyre._loads
        self.mbs.SetLoadParameter(f, "loadVector", list(map(float, L[0:3])))
        self.mbs.SetLoadParameter(m, "loadVector", list(map(float, L[3:6])))
        self.mbs.SetLoadParameter(spin, "load", float(L[6]))

    def _load_maps(self) -> dict:
        """Generalized force per unit load value, per tyre (n x 7): the loads' J^T at the base (their
        geometric stiffness, J(q)^T of the base loads, is in K0)."""
        out = {}
        r0 = self._rhs()
        for name, t in self.car.tyres.items():
            L0 = self._load_values(t)
            B = np.zeros((self.n, 7))
            for j in range(7):
                L = L0.copy()
                L[j] += 1.0
                self._set_load_values(t, L)
                B[:, j] = self._rhs() - r0
            self._set_load_values(t, L0)
            out[name] = B
        return out

    def _evaluate(self, tyre, q, v, w=None):
        """(load values of ``tyre``, its slip-state rate, hub-force parts of the non-uniform tyre) at
        (q, v, tyre.state); ``tyre``'s loads are left set at that state."""
        self._set(q, v)
        if w is not None:
            self.probe.set(w)
        s0 = list(tyre.state)
        tyre.advance(self.mbs, _RATE_STEP_S)
        rate = (np.array(tyre.state) - np.array(s0)) / _RATE_STEP_S
        tyre.state = s0
        fl = self.tyre
        o = fl.last
        Fz = fl.vertical(self.mbs)
        return self._load_values(tyre), rate, np.array([o["force"][0], o["force"][1], Fz, Fz])

    # ---- the twin at a speed ----
    def at_speed(self, speed_kmh: float) -> TwinAtSpeed:
        """The twin linearised at a speed, once per speed: it does not depend on the non-uniformity, and
        every chapter-5 study, phase and the steering-wheel rows ask for the same speeds (the five
        chapter-5 studies linearised 180 times for 30 speeds, ~0.06 s each, in the report's main process)."""
        V = float(speed_kmh) / 3.6
        if not (math.isfinite(V) and V > 0.0):
            raise ValueError(f"speed_kmh must be > 0 for the rolling twin, got {speed_kmh!r}")
        memo = self.__dict__.setdefault("_at_speed", {})
        if V not in memo:
            memo[V] = self._linearised(V)
        return memo[V]

    def forget_speeds(self):
        """Drop the twins kept by :meth:`at_speed` (a benchmark that times the linearisation itself)."""
        self.__dict__.pop("_at_speed", None)
        self.__dict__.pop("_named_modes", None)

    def _linearised(self, V: float) -> TwinAtSpeed:
        car, mbs, n = self.car, self.mbs, self.n
        car._set_initial_state(V)
        self._solver.InitializeSolver(mbs, self.ss)
        q0 = np.array(mbs.systemData.GetODE2Coordinates(_CUR))
        v0 = np.array(mbs.systemData.GetODE2Coordinates_t(_CUR))
        w0 = np.zeros(len(INPUTS))
        self.probe.set(w0)
        tyres = list(car.tyres.values())
        for t in tyres:
            t.advance(mbs, 0.0)
        Omega0 = self.tyre.spin_rate(mbs)
        K, D = self.K0.copy(), self.D0.copy()
        m_s = 2 * len(tyres)
        Rs, Ss, Ys = np.zeros((n, m_s)), np.zeros((m_s, m_s)), np.zeros((4, m_s))
        Sq, Sv = np.zeros((m_s, n)), np.zeros((m_s, n))
        Yq, Yv = np.zeros((4, n)), np.zeros((4, n))
        for k, t in enumerate(tyres):
            B = self.load_maps[t.name]
            rows = slice(2 * k, 2 * k + 2)
            cols, spin = self.tyre_columns[t.name]
            steps = [(j, False, _EPS_RHO if j == cols[2] else _EPS_Q) for j in cols[2:]]     # x, y: no effect
            for j, is_vel, eps in steps + [(j, True, _EPS_V) for j in cols + [spin]]:
                dq = np.zeros(n)
                dq[j] = eps
                plus = self._evaluate(t, q0 + (0 if is_vel else dq), v0 + (dq if is_vel else 0))
                minus = self._evaluate(t, q0 - (0 if is_vel else dq), v0 - (dq if is_vel else 0))
                dL, ds, dy = ((a - b) / (2 * eps) for a, b in zip(plus, minus))
                (D if is_vel else K)[:, j] -= B @ dL
                (Sv if is_vel else Sq)[rows, j] = ds
                if t is self.tyre:
                    (Yv if is_vel else Yq)[:, j] = dy
            for i in range(2):
                s0 = list(t.state)
                out = []
                for sign in (1, -1):
                    t.state = list(s0)
                    t.state[i] += sign * _EPS_S
                    out.append(self._evaluate(t, q0, v0))
                t.state = s0
                dL, ds, dy = ((a - b) / (2 * _EPS_S) for a, b in zip(*out))
                Rs[:, 2 * k + i] = B @ dL
                Ss[rows, 2 * k + i] = ds
                if t is self.tyre:
                    Ys[:, 2 * k + i] = dy
            self._set(q0, v0)
            t.advance(mbs, 0.0)      # back to the base loads
        kfl = tyres.index(self.tyre)
        Rw, Sw, Yw = np.zeros((n, len(INPUTS))), np.zeros((m_s, len(INPUTS))), np.zeros((4, len(INPUTS)))
        B = self.load_maps[self.tyre.name]
        for i, eps in enumerate(_EPS_W):
            dw = np.zeros(len(INPUTS))
            dw[i] = eps
            out = []
            for sign in (1, -1):
                L, rate, hub = self._evaluate(self.tyre, q0, v0, sign * dw)
                out.append((self._rhs(), rate, hub))     # the vertical spring reads the probe too
            dr, ds, dy = ((a - b) / (2 * eps) for a, b in zip(*out))
            Rw[:, i], Sw[2 * kfl:2 * kfl + 2, i], Yw[:, i] = dr, ds, dy
        self._evaluate(self.tyre, q0, v0, w0)
        N = self.N
        # outputs in OUTPUTS order: hub Fx, Fz, Fy; ax, ay, az; rack_ay_rel; contact Fz
        A = self.acc_map
        m_w = sum(m for _, m in self.tyre.masses)
        n_out = len(OUTPUTS)

        def outputs(Y4):
            Y = np.zeros((n_out, Y4.shape[1]))
            Y[0:3] = Y4[[0, 2, 1]]
            Y[7] = Y4[3]
            return Y
        Ya = np.zeros((n_out, n))
        Ya[0:3] = -m_w * A[[4, 6, 5]]
        Ya[3:7] = A[0:4]
        static_Fz = float(self.tyre.vertical(mbs))
        r0 = float(self.tyre.last["r_m"])     # recorded by the base-state evaluation above
        return TwinAtSpeed(speed_mps=V, Omega0_radps=Omega0,
                           Mn=N @ self.M @ N.T, Dn=N @ D @ N.T, Kn=N @ K @ N.T, Rs=N @ Rs, Rw=N @ Rw,
                           Sq=Sq @ N.T, Sv=Sv @ N.T, Ss=Ss, Sw=Sw,
                           Yq=outputs(Yq) @ N.T, Yv=outputs(Yv) @ N.T, Ya=Ya @ N.T, Ys=outputs(Ys), Yw=outputs(Yw),
                           static_Fz_N=static_Fz, r0_m=r0)

    def named_modes(self, twin: TwinAtSpeed) -> dict:
        """The twin's undamped modes named as the eigen-analysis names them (body bounce, pitch, roll,
        front/rear wheel hop) [Hz]; once per twin (a copy: the caller may add to it)."""
        memo = self.__dict__.setdefault("_named_modes", {})
        if id(twin) not in memo:
            f, vec = twin.undamped_modes()
            memo[id(twin)] = (twin, named_frequencies(self.car.fv, f, self.N.T @ vec, self.M))
        return dict(memo[id(twin)][1])


def effect_inputs(effect_or_nonuniformity, Omega0: float, r0_m: float) -> dict:
    """{order: input phasor w (INPUTS order)} of a non-uniformity (or one effect) at spin rate Omega0 on
    the loaded radius r0_m: ``models.linear.nonuniformity_inputs`` (drc/dphi = i k rc, the body load's
    phasors) without the axle-height slot the car does not have."""
    return {k: w[1:] for k, w in nonuniformity_inputs(effect_or_nonuniformity, Omega0, r0_m).items()}
