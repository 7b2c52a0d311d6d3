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

The twin's coordinates are the rolling car's: :class:`~nu_exudyn.vehicle.linear_car.LinearCar` builds the
same :class:`~nu_exudyn.vehicle.rolling_car.RollingCar` (single-point tyres on every corner), so its ODE2
vector and tyre order are those of the nonlinear car; a car with another tyre body on the non-uniform
corner (the rigid ring) has other coordinates and keeps the equilibrium start (:func:`twin_applies`).
The start is then put back on the constraints (:func:`onto_constraints`): q_eq + N^T eta meets them to
first order only, and the index-3 integrator closes the second-order rest (~1e-6 m for 1 mm of runout) in
its first step, a jolt of ~800 N of hub Fx ringing at the step frequency that spoilt the first
revolution; projected, the start's hub force is the twin's.

Then shooting (:func:`shooting_step`): one revolution from that start, and a Newton step of the
revolution map with the twin's monodromy matrix (:func:`monodromy`) as its Jacobian. Measured on 0.9 mm
runout: at 80 km/h the first check after it passes (4 revolutions in all, against 7-8 from the bare
equilibrium); at 10 km/h the first check misses on hub Fx (1.2 %, orders 2-3 and the wheel-hop band:
the nonlinear car's own content), so the point takes 4 revolutions there too (5 from the equilibrium).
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
    """The twin linearises the single-point tyre on the non-uniform corner only."""
    return tyre_model == "single_point"


def state_phasors(twin, nonuniformity) -> dict:
    """{order: (eta_k, s_k)} of the twin at its speed, every effect through its own inputs, summed."""
    out = {}
    for effect in nonuniformity.effects:
        for k, w in effect_inputs(effect, twin.Omega0_radps, twin.r0_m).items():
            eta, s = twin.state_response(k * twin.Omega0_radps, w)
            e0, s0 = out.get(k, (0j, 0j))
            out[k] = (e0 + eta, s0 + s)
    return out


def periodic_offsets(twin, N: np.ndarray, nonuniformity, phi: float):
    """(dq, dq', ds) of the twin's periodic response at wheel angle ``phi`` [rad] (module docstring)."""
    r, m = twin.Kn.shape[0], twin.Ss.shape[0]
    eta, eta_t, s = np.zeros(r), np.zeros(r), np.zeros(m)
    for k, (ek, sk) in state_phasors(twin, nonuniformity).items():
        turn = np.exp(1j * k * phi)
        eta += np.imag(ek * turn)
        eta_t += np.imag(1j * k * twin.Omega0_radps * ek * turn)
        s += np.imag(sk * turn)
    return N.T @ eta, N.T @ eta_t, s


def periodic_start(state, car, twin, N: np.ndarray, nonuniformity):
    """``state`` (the uniform car's rolling equilibrium, a :class:`CarState` of ``car``) with the twin's
    periodic response at the start's wheel angle added (module docstring). ``twin``, ``N``: the twin at
    the speed and its constraint nullspace (:func:`twin_at_speed`) of the same tyre set and load case."""
    q = np.array(state.system[0], float)
    v = np.array(state.system[1], float)
    if q.size != N.shape[1] or 2 * len(state.tyres) != twin.Ss.shape[0]:
        raise ValueError("the twin's car has other coordinates than the car it should start")
    tyre = car.tyres[car.nonuniform_corner]
    car.mbs.Assemble()          # the ODE2 index map exists once the system is assembled
    phi = float(q[car.mbs.GetNodeODE2Index(tyre.spin_node)])
    if not math.isclose(twin.Omega0_radps, float(v[car.mbs.GetNodeODE2Index(tyre.spin_node)]), rel_tol=0.05):
        raise ValueError("the twin's wheel speed is not the equilibrium's")
    dq, dv, ds = periodic_offsets(twin, N, nonuniformity, phi)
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


def shooting_step(car, twin, N: np.ndarray, before, after, T: float, layout):
    """One Newton step of the revolution map P with the twin's Jacobian (issue 15 item 1's "then
    shooting"): ``after`` = P(``before``) one period T later; d = P(z) - z in the twin's coordinates
    (eta = N dq with the travel along x and the spin angles removed, eta' = N dq', the slip states;
    ``layout``: ``CarStateMap``'s (body x/y, chassis x/y, spin) ODE2 indices); the fixed point
    z* = z + (I - Phi)^-1 d, applied to ``after`` as after + Phi (I - Phi)^-1 d. Phi's unit multipliers
    (the cyclic coordinates: travel, heading, spin angles) are left out; the slip states and the cruise
    integrator (not in the twin) are left as they are. Returns the state projected onto the constraints."""
    q0, q1 = (np.array(s.system[0], float) for s in (before, after))
    v0, v1 = (np.array(s.system[1], float) for s in (before, after))
    xy, chassis, spin = layout
    dq = q1 - q0
    dq[xy[:, 0]] -= dq[chassis[0]]          # every body's x by the chassis's travel
    dq[spin] = 0.0                          # cyclic: the map does not depend on them
    ds = np.concatenate([np.subtract(after.tyres[n], before.tyres[n]) for n in after.tyres])
    d = np.concatenate([N @ dq, N @ (v1 - v0), ds])
    with threadpool_limits(limits=1):       # a 50 x 50 SVD: threaded, it spun on busy cores (see onto_constraints)
        Phi = monodromy(twin, T)
        I = np.eye(Phi.shape[0])
        # multipliers within UNIT_MULTIPLIER of 1 (the cyclic coordinates, and the twin's slow lateral drift
        # mode, 1.002 at 10 km/h) are left out: no correction along them
        U, sv, Vt = np.linalg.svd(I - Phi)
    keep = sv > UNIT_MULTIPLIER
    delta = Phi @ (Vt[keep].T @ ((U[:, keep].T @ d) / sv[keep]))
    r = N.shape[0]
    q, v = q1 + N.T @ delta[:r], v1 + N.T @ delta[r:2 * r]
    # the slip states are left as the run ended them: they follow the wheel within sigma / V, and the
    # car's staggered slip update is not the twin's continuous one at low speed (correcting them, the
    # first check after the step at 10 km/h missed by 3.4 % on hub Fx; left alone, 1.2 %)
    tyres = dict(after.tyres)
    system = (q, v) + tuple(np.array(x, float) for x in after.system[2:])
    return onto_constraints(car.mbs, replace(after, system=system, tyres=tyres))
