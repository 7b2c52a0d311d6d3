"""The full car's start on its periodic solution: the frequency-domain twin's order response, evaluated at
the wheel angle where the run starts and laid onto the rolling equilibrium (issue 15, item 1).

The twin (:mod:`~nu_exudyn.vehicle.linear_car`) is the same car linearised at the speed: for each order k
of each effect its state phasors (eta_k, s_k) solve eq. 2 there (``TwinAtSpeed.state_response``), and the
periodic response at the non-uniform wheel's angle phi is

    q = q_eq + N^T sum_k Im(eta_k e^{i k phi}),   q' = q'_eq + N^T sum_k Im(i k Omega0 eta_k e^{i k phi}),
    s = s_eq + sum_k Im(s_k e^{i k phi})

(x = Im(X e^{i k phi}) is the twin's convention, ``full_vehicle_twin._row``; phi the spin coordinate the
contact law reads). q_eq, q'_eq, s_eq are the uniform car's rolling equilibrium (:func:`.full_vehicle.
rolling_equilibrium`), so the start carries the equilibrium's mean state (its cruise integrator, slip
offsets, the Magic-Formula tyres' offsets) and the twin's periodic part on top: what is left to decay is
the twin's error (nonlinearity, the cruise loop it lacks), not the whole response.

The twin's coordinates are those of the rolling car with single-point tyres on every corner (what
:class:`~nu_exudyn.vehicle.linear_car.LinearCar` builds; :func:`twin_car`). A car with a tyre body of its
own (the rigid ring on the non-uniform corner: a ring body and a spin ``Node1D`` besides, see
``RigidRing.attach``) has more; :class:`TwinMap` puts the twin's on them node by node (:func:`node_roles`:
the bodies by their names, the spins by corner; a node without its counterpart is an error, not an index
shift): every node takes the twin car's node of the same role, the ring body its wheel's motion and the
ring spin the rim spin's, and then the ring's own in-plane coordinates (x, z, spin) are solved order by
order from its own equations (``TyreBody.matrices``) under the rim's phasors and the twin's contact-force
phasor (Fx = CFx u, the twin's contact Fz, My = -r Fx - Fz drc/dphi): at the chapter-5 order-1
frequencies (0.7-21 Hz) far below the ring's ~80 Hz modes this is the sidewalls' quasi-static deflection
F / k on top of the rim's motion. The contact-law tyre's state u (Fx = CFx u) is rescaled to the ring's
residual stiffness (the same Fx: u CFx / Cx_res, 0.59), the Magic-Formula states are the same. Measured
(0.9 mm runout, ring on the front left): the first revolution's hub Fz is within 3 % of the steady one at
20 km/h (37.9 N against 39.0 N; Fx 8.1 N against 7.9 N), where the bare equilibrium's is 88 N (Fx 14 N);
at 150 km/h, where the ring car's steady Fz and Fx are 11 % and 13 % above the single-point twin's, its
first revolution is within 0.3 % on Fz and 9 % on Fx. The points then take 3-7 revolutions against 5-9
(the table in :mod:`.full_vehicle`), the amplitudes within 1 % of the equilibrium start's.
The start is then put back on the constraints (:func:`onto_constraints`): q_eq + N^T eta meets them to
first order only, and the index-3 integrator closes the second-order rest (~1e-6 m for 1 mm of runout) in
its first step, a jolt of ~800 N of hub Fx ringing at the step frequency that spoilt the first
revolution; projected, the start's hub force is the twin's.

Then shooting (:func:`shooting_step`): one revolution from that start, and a Newton step of the
revolution map with the twin's monodromy matrix (:func:`monodromy`) as its Jacobian. Measured on 0.9 mm
runout: at 80 km/h the first check after it passes (4 revolutions in all, against 7-8 from the bare
equilibrium); at 10 km/h the first check misses on hub Fx (1.2 %, orders 2-3 and the wheel-hop band:
the nonlinear car's own content), so the point takes 4 revolutions there too (5 from the equilibrium).
On the ring car the step is not taken (``full_vehicle.BODY_SHOOTING_STEPS``): its Jacobian is the
single-point car's, and the difference P(z) - z there is mostly the ring car's own departure from the
twin's periodic state (hub Fx +13 % at 150 km/h), which the step takes for a transient: measured with
it, 14 revolutions at 150 km/h (7 without), 4 at 2, 8 and 10 km/h (3 without), 4 at 5 km/h (4 without);
it saved 1-3 of the short revolutions at 20-80 km/h, which cost little (CPU over the nine speeds 2-150
km/h: 152 s with the step, 121 s without, 192 s from the equilibrium).
"""
from dataclasses import replace
from functools import lru_cache
import math

import exudyn as exu
import numpy as np
from threadpoolctl import threadpool_limits

from ..vehicle.linear_car import effect_inputs
from ..vehicle.solver import static_settings

_CUR = exu.ConfigurationType.Current
_EPS_Q = 1e-7            # [m, rad]: central differences of the constraint equations
UNIT_MULTIPLIER = 0.05   # singular values of I - Phi below this are not inverted (see shooting_step)
NEWTON_STEPS = 3         # Gauss-Newton steps of the projection (quadratic: ~1e-6 -> 1e-11 -> 1e-15)
RANK_RTOL = 1e-10        # singular values of the constraint Jacobian below this share of the largest: redundant


@lru_cache(maxsize=4)
def _preload(case):
    """Strut preloads of the kerb position (K&C rig under the static load): once per process."""
    from ..vehicle.assembly import FullVehicle
    return FullVehicle(case=case).preload_N


@lru_cache(maxsize=4)
def linear_car(tyre, case: str = "unloaded"):
    """The twin's linearisable car for a tyre set and load case, built once per process (~1-5 s): the
    one copy the twin's rows (``full_vehicle_twin``) and the twin start share."""
    from ..vehicle.linear_car import LinearCar
    return LinearCar(tyre=tyre, case=case, preload=_preload(case))


_TWINS = {}


def twin_at_speed(tyre, case: str, speed_kmh: float, parts: dict = None, cache_dir=None):
    """(TwinAtSpeed, N) of the twin at a speed: once per process, and with a cache folder once across
    processes (``parts``: the equilibrium's key parts, which name every file the car reads; the twin's
    matrices are stored beside the equilibria), so that a new process needs no linearisable car."""
    from dataclasses import fields
    from ..vehicle.linear_car import TwinAtSpeed
    from . import equilibrium_store as store
    twin_parts = None if parts is None else {**parts, "kind": "twin", "speed_kmh": float(speed_kmh)}
    key = store.key_of(twin_parts) if twin_parts is not None else (tyre, case, float(speed_kmh))
    if key not in _TWINS:
        root = store.store_root(cache_dir) if twin_parts is not None else None
        arrays = store.load_arrays(root, twin_parts) if root is not None else None
        if arrays is not None:
            values = {f.name: arrays[f.name] for f in fields(TwinAtSpeed)}
            for name in ("speed_mps", "Omega0_radps", "static_Fz_N", "r0_m"):
                values[name] = float(values[name])
            found = (TwinAtSpeed(**values), arrays["N"])
        else:
            linear = linear_car(tyre, case)
            twin = linear.at_speed(float(speed_kmh))
            found = (twin, linear.N)
            if root is not None:
                store.save_arrays(root, twin_parts, {**{f.name: getattr(twin, f.name) for f in fields(TwinAtSpeed)},
                                                     "N": linear.N})
        if len(_TWINS) >= 32:
            _TWINS.pop(next(iter(_TWINS)))
        _TWINS[key] = found
    return _TWINS[key]


def twin_applies(tyre_model: str) -> bool:
    """The twin linearises the single-point tyre; a tyre body with coordinates of its own (the rigid ring)
    is put on the twin's solution by :class:`TwinMap` (its coordinates follow its rim's, module docstring)."""
    from ..models.tyre_body import TYRE_MODELS
    return tyre_model in TYRE_MODELS


@lru_cache(maxsize=4)
def twin_car(tyre, case: str = "unloaded"):
    """A rolling car with the twin's coordinates (single-point tyres on every corner, as
    :class:`~nu_exudyn.vehicle.linear_car.LinearCar` builds it; ~0.2 s, no linearisation), assembled:
    what :class:`TwinMap` reads the twin's node layout from when the twin's matrices came from disk."""
    from ..vehicle.rolling_car import RollingCar
    car = RollingCar(case=case, tyre=tyre, preload=_preload(case))
    car.mbs.Assemble()
    return car


def node_roles(car) -> dict:
    """{role: node} of the nodes of ``car`` that carry ODE2 coordinates: a tyre's rim spin
    ``("rim_spin", corner)``, a tyre body's own nodes ``("body", corner)``, ``("body_spin", corner)``
    (the contact body and its spin when the contact is not on the rim), every other node by its Exudyn
    name (the builder's unique body names, which the same car template gives the same bodies)."""
    mbs = car.mbs
    mbs.Assemble()
    tyre_nodes = {}
    for name, t in car.tyres.items():
        # int(): Exudyn's NodeIndex does not hash as the int it equals
        tyre_nodes[int(t.rim.spin_node)] = ("rim_spin", name)
        if t.contact is not t.rim:
            tyre_nodes[int(t.contact.node)] = ("body", name)
            tyre_nodes[int(t.contact.spin_node)] = ("body_spin", name)
    roles = {}
    for i in range(mbs.systemData.NumberOfNodes()):
        fields = mbs.GetNode(i)
        if not fields["nodeType"].startswith(("RigidBody", "1D")):
            continue                # ground and data nodes: no ODE2 coordinates
        role = tyre_nodes.get(i, fields["name"])
        if role in roles:
            raise ValueError(f"two nodes of the car share the role {role!r}")
        roles[role] = i
    return roles


class TwinMap:
    """The twin's ODE2 coordinates (its car's: single-point tyres) on those of ``car``, node by node.

    A node of ``car`` takes the twin car's node of the same role (:func:`node_roles`); a tyre body's own
    nodes take their rim's (the ring body the wheel's, its spin the rim spin's): the rigid ring follows the
    rim far below its in-plane modes (~80 Hz, order 1 at 0.7-21 Hz). :meth:`body_phasors` then puts the
    body's own in-plane coordinates where its own equations (:meth:`~nu_exudyn.models.tyre_body.TyreBody.
    matrices`) put them for the rim's motion and the twin's contact force, order by order. A twin node
    that ``car`` lacks, or a node of ``car`` that has no source, is an error, never a silent zero."""

    def __init__(self, car, twin):
        self.car = car
        sys_c, sys_t = car.mbs.systemData, twin.mbs.systemData
        src, dst = node_roles(twin), node_roles(car)
        self.n_car, self.n_twin = len(sys_c.GetODE2Coordinates()), len(sys_t.GetODE2Coordinates())
        missing = set(src) - set(dst)
        if missing:
            raise ValueError(f"the car lacks the twin's nodes {sorted(map(str, missing))}")
        source = np.full(self.n_car, -1)
        own = np.zeros(self.n_car, bool)
        for role, node in dst.items():
            from_role = role
            if isinstance(role, tuple) and role[0] == "body":
                from_role = next(r for r, n in dst.items() if n == int(car.tyres[role[1]].rim.node))
            elif isinstance(role, tuple) and role[0] == "body_spin":
                from_role = ("rim_spin", role[1])
            to, fr = list(sys_c.GetNodeLTGODE2(node)), list(sys_t.GetNodeLTGODE2(src[from_role]))
            if len(to) != len(fr):
                raise ValueError(f"node {role!r}: {len(to)} coordinates in the car, {len(fr)} in the twin")
            source[to] = fr
            own[to] = from_role == role
        if (source < 0).any():
            raise ValueError("coordinates of the car without a source in the twin")
        self.source, self.own = source, own
        #: per corner with a tyre body of its own: (corner index, body, carrier ODE2 indices (x, z, spin),
        #: the body's own ODE2 indices (x, z, spin))
        self.bodies = []
        names = list(car.tyres)
        for name, t in car.tyres.items():
            if t.contact is not t.rim:
                wheel, body = (list(sys_c.GetNodeLTGODE2(n)) for n in (t.rim.node, t.contact.node))
                self.bodies.append((names.index(name), t.body,
                                    (wheel[0], wheel[2], sys_c.GetNodeLTGODE2(t.rim.spin_node)[0]),
                                    (body[0], body[2], sys_c.GetNodeLTGODE2(t.contact.spin_node)[0])))
        # the contact-law tyre's state is its deflection u (Fx = CFx u): the same Fx on a tyre body's
        # residual stiffness is another u; the Magic-Formula states (lagged slips) are the same
        scale = []
        for name, t in car.tyres.items():
            tt = twin.tyres[name]
            ratio = tt.law.constants.CFx / t.law.constants.CFx if t.longitudinal == "contact_law" else 1.0
            scale += [ratio, 1.0]
        self.slip_scale = np.array(scale)
        self.twin_CFx = np.array([tt.law.constants.CFx for tt in twin.tyres.values()])

    def onto_car(self, x):
        """A vector of the twin's coordinates on the car's (a body's own nodes: their rim's)."""
        return np.asarray(x)[..., self.source]

    def onto_twin(self, x):
        """A vector of the car's coordinates on the twin's: each twin coordinate its own node's."""
        out = np.zeros(np.shape(x)[:-1] + (self.n_twin,), np.asarray(x).dtype)
        out[..., self.source[self.own]] = np.asarray(x)[..., self.own]
        return out

    def body_phasors(self, dq_k, omega, forces):
        """``dq_k`` (the car's coordinate phasors of one order at angular frequency ``omega``) with each
        tyre body's own in-plane coordinates (x, z, spin) solved from its own equations,
        (-omega^2 M_oo + i omega D_oo + K_oo) q_o = F - (K_oc + i omega D_oc) q_c, for its carrier's
        phasors q_c and the contact force phasors ``forces[corner index]`` = (Fx, Fz, My) (absent: 0)."""
        out = np.array(dq_k, complex)
        for k_tyre, body, carrier, own in self.bodies:
            M, K, D = body.matrices()
            c, o = slice(0, 3), slice(3, M.shape[0])
            Z = -omega ** 2 * M + 1j * omega * D + K
            F = np.zeros(M.shape[0] - 3, complex)
            F[[s - 3 for s in body.contact_slots]] = forces.get(k_tyre, (0.0, 0.0, 0.0))
            out[list(own)] = np.linalg.solve(Z[o, o], F - Z[o, c] @ out[list(carrier)])
        return out


def state_phasors(twin, nonuniformity) -> dict:
    """{order: (eta_k, s_k, w_k)} of the twin at its speed, every effect through its own inputs, summed."""
    out = {}
    for effect in nonuniformity.effects:
        for k, w in effect_inputs(effect, twin.Omega0_radps, twin.r0_m).items():
            eta, s = twin.state_response(k * twin.Omega0_radps, w)
            e0, s0, w0 = out.get(k, (0j, 0j, 0j))
            out[k] = (e0 + eta, s0 + s, w0 + w)
    return out


def periodic_offsets(twin, N: np.ndarray, nonuniformity, phi: float, mapping: "TwinMap" = None, corner: int = 0):
    """(dq, dq', ds) of the twin's periodic response at wheel angle ``phi`` [rad] (module docstring), in
    the twin's coordinates, or with ``mapping`` in its car's (``corner``: the non-uniform tyre's index,
    whose contact force the twin outputs and a tyre body of its own carries)."""
    from ..vehicle.linear_car import INPUTS, OUTPUTS
    drc, body_Fx, body_Fz, body_My = (INPUTS.index(k) for k in ("drc", "body_Fx", "body_Fz", "body_My"))
    n = N.shape[1] if mapping is None else mapping.n_car
    m = twin.Ss.shape[0]
    q, q_t, s = np.zeros(n), np.zeros(n), np.zeros(m)
    contact_Fz = list(OUTPUTS).index("contact_Fz")
    for k, (ek, sk, wk) in state_phasors(twin, nonuniformity).items():
        omega = k * twin.Omega0_radps
        dq_k = N.T @ ek
        if mapping is not None:
            dq_k = mapping.onto_car(dq_k)
            if mapping.bodies:
                # the contact force (eq. 4.6 Fx = CFx u, the twin's contact Fz, eq. 4.11 My = -r Fx - Fz
                # drc/dphi) plus the body load, which acts on the body that carries the tread
                Fx = mapping.twin_CFx[corner] * sk[2 * corner] + wk[body_Fx]
                Fz = ((twin.Yq + 1j * omega * twin.Yv - omega ** 2 * twin.Ya) @ ek + twin.Ys @ sk
                      + twin.Yw @ wk)[contact_Fz] + wk[body_Fz]
                My = -twin.r0_m * (Fx - wk[body_Fx]) - twin.static_Fz_N * wk[drc] + wk[body_My]
                dq_k = mapping.body_phasors(dq_k, omega, {corner: (Fx, Fz, My)})
            sk = sk * mapping.slip_scale
        turn = np.exp(1j * k * phi)
        q += np.imag(dq_k * turn)
        q_t += np.imag(1j * omega * dq_k * turn)
        s += np.imag(sk * turn)
    return q, q_t, s


def periodic_start(state, car, twin, N: np.ndarray, nonuniformity, mapping: "TwinMap" = None):
    """``state`` (the uniform car's rolling equilibrium, a :class:`CarState` of ``car``) with the twin's
    periodic response at the start's wheel angle added (module docstring). ``twin``, ``N``: the twin at
    the speed and its constraint nullspace (:func:`twin_at_speed`) of the same tyre set and load case;
    ``mapping``: the twin's coordinates on the car's (None: :class:`TwinMap` from :func:`twin_car`)."""
    if mapping is None:
        mapping = TwinMap(car, twin_car(car.tyre, car.case))
    q = np.array(state.system[0], float)
    v = np.array(state.system[1], float)
    if q.size != mapping.n_car or mapping.n_twin != N.shape[1] or 2 * len(state.tyres) != twin.Ss.shape[0]:
        raise ValueError("the twin's car has other coordinates than the car it should start")
    tyre = car.tyres[car.nonuniform_corner]
    phi = float(q[car.mbs.GetNodeODE2Index(tyre.spin_node)])
    if not math.isclose(twin.Omega0_radps, float(v[car.mbs.GetNodeODE2Index(tyre.spin_node)]), rel_tol=0.05):
        raise ValueError("the twin's wheel speed is not the equilibrium's")
    dq, dv, ds = periodic_offsets(twin, N, nonuniformity, phi, mapping, list(car.tyres).index(car.nonuniform_corner))
    tyres = {}
    for i, (name, s) in enumerate(state.tyres.items()):
        tyres[name] = tuple(float(x) + float(d) for x, d in zip(s, ds[2 * i:2 * i + 2]))
    system = (q + dq, v + dv) + tuple(np.array(x, float) for x in state.system[2:])
    return onto_constraints(car.mbs, replace(state, system=system, tyres=tyres))


def onto_constraints(mbs, state):
    """``state`` with its ODE2 coordinates moved onto the constraints g(q) = 0 (least-norm Gauss-Newton
    steps) and its velocities onto C v = 0 (least-norm), C the constraint Jacobian (central differences
    of Exudyn's algebraic equations: its own ``ComputeJacobianAE`` block carries a solver scale factor)."""
    sd = mbs.systemData
    mbs.Assemble()
    sd.SetSystemState([list(map(float, x)) for x in state.system], configuration=exu.ConfigurationType.Initial)
    solver = exu.MainSolverStatic()
    solver.InitializeSolver(mbs, static_settings())
    n = solver.GetODE2size()
    first = n + solver.GetODE1size()

    def g(q):
        sd.SetODE2Coordinates(list(map(float, q)), _CUR)
        solver.ComputeAlgebraicEquations(mbs, False)
        return np.array(solver.GetSystemResidual())[first:]

    q = np.array(state.system[0], float)
    C = np.zeros((solver.GetAEsize(), n))
    for j in range(n):
        e = np.zeros(n)
        e[j] = _EPS_Q
        C[:, j] = (g(q + e) - g(q - e)) / (2 * _EPS_Q)
    C = np.where(np.abs(C) > 1e-12 * np.abs(C).max(), C, 0.0)     # the differences' round-off left out
    # least-norm steps through C's pseudo-inverse, one SVD for the Gauss-Newton steps and the velocities:
    # C has redundant rows (the joints' equations overlap; on the car rank 137 of 165, the singular values
    # fall from 0.09 to 1e-15), so no normal equations. On one BLAS thread: threaded, LAPACK spun on two
    # busy cores (this 165 x 158 SVD took 2 s at load 7, 12 ms on one thread); LSQR, the earlier way
    # round that, took 16 ms a solve, four a projection
    with threadpool_limits(limits=1):
        U, sv, Vt = np.linalg.svd(C, full_matrices=False)
        keep = sv > RANK_RTOL * sv[0]
        Uk, Vk, sk = U[:, keep], Vt[keep].T, sv[keep]

        def least_norm(b):
            return Vk @ ((Uk.T @ b) / sk)
        for _ in range(NEWTON_STEPS):
            q = q - least_norm(g(q))
        v = np.array(state.system[1], float)
        v = v - least_norm(C @ v)
    return replace(state, system=(q, v) + tuple(state.system[2:]))


def monodromy(twin, T: float) -> np.ndarray:
    """The twin's state transition over T (x = [eta, eta', s], the homogeneous eq. 2: exp(A T))."""
    from scipy.linalg import expm
    return expm(twin.state_matrix() * T)


def shooting_step(car, twin, N: np.ndarray, before, after, T: float, layout, mapping: TwinMap = None):
    """One Newton step of the revolution map P with the twin's Jacobian (issue 15 item 1's "then
    shooting"): ``after`` = P(``before``) one period T later; d = P(z) - z in the twin's coordinates
    (eta = N dq with the travel along x and the spin angles removed, eta' = N dq', the slip states;
    ``layout``: ``CarStateMap``'s (body x/y, chassis x/y, spin) ODE2 indices); the fixed point
    z* = z + (I - Phi)^-1 d, applied to ``after`` as after + Phi (I - Phi)^-1 d. Phi's unit multipliers
    (the cyclic coordinates: travel, heading, spin angles) are left out; the slip states and the cruise
    integrator (not in the twin) are left as they are. ``mapping``: the twin's coordinates on the car's
    (:class:`TwinMap`; None: the car has the twin's): d is read from each twin node's own node, and a tyre
    body's own coordinates take their rim's correction. Returns the state projected onto the constraints."""
    if mapping is None:
        mapping = TwinMap(car, twin_car(car.tyre, car.case))
    q0, q1 = (np.array(s.system[0], float) for s in (before, after))
    v0, v1 = (np.array(s.system[1], float) for s in (before, after))
    xy, chassis, spin = layout
    dq = q1 - q0
    dq[xy[:, 0]] -= dq[chassis[0]]          # every body's x by the chassis's travel
    dq[spin] = 0.0                          # cyclic: the map does not depend on them
    ds = np.concatenate([np.subtract(after.tyres[n], before.tyres[n]) for n in after.tyres])
    d = np.concatenate([N @ mapping.onto_twin(dq), N @ mapping.onto_twin(v1 - v0), ds / mapping.slip_scale])
    with threadpool_limits(limits=1):       # a 50 x 50 SVD: threaded, it spun on busy cores (see onto_constraints)
        Phi = monodromy(twin, T)
        I = np.eye(Phi.shape[0])
        # multipliers within UNIT_MULTIPLIER of 1 (the cyclic coordinates, and the twin's slow lateral drift
        # mode, 1.002 at 10 km/h) are left out: no correction along them
        U, sv, Vt = np.linalg.svd(I - Phi)
    keep = sv > UNIT_MULTIPLIER
    delta = Phi @ (Vt[keep].T @ ((U[:, keep].T @ d) / sv[keep]))
    r = N.shape[0]
    q, v = q1 + mapping.onto_car(N.T @ delta[:r]), v1 + mapping.onto_car(N.T @ delta[r:2 * r])
    # the slip states are left as the run ended them: they follow the wheel within sigma / V, and the
    # car's slip update (staggered but for Fx's implicit share, vehicle.rolling) is not the twin's
    # continuous one at low speed (measured when it was fully staggered: correcting them, the first check
    # after the step at 10 km/h missed by 3.4 % on hub Fx; left alone, 1.2 %)
    tyres = dict(after.tyres)
    system = (q, v) + tuple(np.array(x, float) for x in after.system[2:])
    return onto_constraints(car.mbs, replace(after, system=system, tyres=tyres))
