"""Eigen-analysis of the car about its static equilibrium: body bounce, pitch, roll and wheel-hop modes.

The modes live in the constraint nullspace (q = q0 + N^T eta, N from an SVD of the constraint Jacobian,
as ``ComputeODE2Eigenvalues`` does). The stiffness is the constrained system's whole tangent: Exudyn's
``ComputeLinearizedSystem`` K (bodies, springs, loads) PLUS the stiffness of the constraint reactions,
-d(C_q^T lambda0)/dq at the static reactions lambda0 (:func:`reaction_stiffness`). Exudyn's linearisation
leaves that term out ("not considering the effects of algebraic constraints"), and on the car it is not
small: the suspension joints carry kN, and without it the car's static vertical compliance was 13 %
above Exudyn's own nonlinear static solution (with it 0.1 %; tests/vehicle/test_linear_car.py). A mode
is named by where its kinetic energy sits (phi' M phi restricted to coordinate groups): the chassis's
vertical translation (bounce), its rotation about y (pitch) or x (roll), or the vertical translation of
an axle's unsprung bodies (wheel hop, the wheels and hubs of that axle in phase).
"""
import exudyn as exu
import numpy as np
from scipy.linalg import eig

from .solver import static_settings


def _rotation_rows(i0):
    """Euler-parameter rows of a node whose ODE2 coordinates start at i0: ep1..ep3 ~ half the rotation
    about x, y, z near the reference orientation."""
    return i0 + 4, i0 + 5, i0 + 6


_CUR = exu.ConfigurationType.Current


def reaction_stiffness(mbs, ss, solver, eps: float = 1e-7) -> np.ndarray:
    """Stiffness of the constraint reactions at the current state, -d(-C_q(q)^T lambda0)/dq (n x n,
    the sign of K = -dR/dq): the part of the constrained tangent that Exudyn's ``ComputeLinearizedSystem``
    leaves out. lambda0 are the reactions that best balance the current state (least squares on the
    ODE2 residual; at a static equilibrium they are the solver's own multipliers). ``solver``: an
    initialised ``MainSolverStatic``; the state is left as found."""
    sd = mbs.systemData
    q0 = np.array(sd.GetODE2Coordinates(_CUR))
    lam_keep = np.array(sd.GetAECoordinates(_CUR))
    n, m = len(q0), len(lam_keep)

    def residual(q, lam):
        sd.SetODE2Coordinates(q, _CUR)
        sd.SetAECoordinates(lam, _CUR)
        solver.ComputeNewtonResidual(mbs, ss)
        return np.array(solver.GetSystemResidual())[:n]

    zero = np.zeros(m)
    free = residual(q0, zero)
    G = np.array([residual(q0, np.eye(m)[i]) - free for i in range(m)]).T      # the reactions' map, linear in lambda
    lam0 = np.linalg.lstsq(G, -free, rcond=None)[0]
    K = np.zeros((n, n))
    for j in range(n):
        d = np.zeros(n)
        d[j] = eps
        plus = residual(q0 + d, lam0) - residual(q0 + d, zero)
        minus = residual(q0 - d, lam0) - residual(q0 - d, zero)
        K[:, j] = -(plus - minus) / (2 * eps)
    sd.SetODE2Coordinates(q0, _CUR)
    sd.SetAECoordinates(lam_keep, _CUR)
    return K


def constrained_modes(M, K, N):
    """(frequencies [Hz], mode shapes in the ODE2 coordinates) of (M, K) in the constraint nullspace
    N (rows), lowest first; rigid-body modes (below 0.05 Hz) dropped. General (not symmetric)
    eigenproblem: the reactions' stiffness is symmetric only at an exact equilibrium."""
    lam, vec = eig(N @ K @ N.T, N @ M @ N.T)
    lam = lam.real
    keep = lam > (2 * np.pi * 0.05) ** 2
    order = np.argsort(lam[keep])
    return np.sqrt(lam[keep][order]) / (2 * np.pi), N.T @ vec[:, keep][:, order].real


def modes(fv) -> dict:
    """Frequencies [Hz] of the named modes of a statically settled :class:`FullVehicle` (build it with
    ``rolling=True`` for the modes of the moving car): the constrained tangent (module docstring)."""
    mbs = fv.mbs
    ss = static_settings()
    M, K, _, _, N = exu.solver.ComputeLinearizedSystem(mbs, ss, returnConstraintNullspace=True)
    solver = exu.MainSolverStatic()
    q, lam = mbs.systemData.GetODE2Coordinates(_CUR), mbs.systemData.GetAECoordinates(_CUR)
    solver.InitializeSolver(mbs, ss)
    mbs.systemData.SetODE2Coordinates(q, _CUR)
    mbs.systemData.SetAECoordinates(lam, _CUR)
    M, N = np.asarray(M), np.asarray(N)
    freqs, vecs = constrained_modes(M, np.asarray(K) + reaction_stiffness(mbs, ss, solver), N)
    return named_frequencies(fv, freqs, vecs, M)


def named_frequencies(fv, freqs, vecs, M) -> dict:
    """Frequencies [Hz] of the named modes among mode shapes ``vecs`` (columns, ODE2 coordinates of
    ``fv.mbs``) with frequencies ``freqs`` and mass matrix M (shared with the linearised car)."""
    mbs = fv.mbs
    b = fv.builder
    c0 = mbs.GetNodeODE2Index(b.node(fv.chassis))
    rx, ry, _ = _rotation_rows(c0)
    groups = {"body bounce": [c0 + 2], "body pitch": [ry], "body roll": [rx]}
    for axle in ("front", "rear"):
        rows = []
        for c in fv.axles[axle].corners.values():
            for body in (c.wheel, c.hub):
                rows.append(mbs.GetNodeODE2Index(b.node(body)) + 2)
        groups[f"{axle} wheel hop"] = rows
    share = {}
    for name, rows in groups.items():
        share[name] = []
        for k in range(vecs.shape[1]):
            phi = vecs[:, k]
            total = float(phi @ M @ phi)
            part = float(phi[rows] @ M[np.ix_(rows, rows)] @ phi[rows])
            in_phase = name.endswith("wheel hop") and np.all(np.sign(phi[rows[::2]]) == np.sign(phi[rows[0]]))
            share[name].append(part / total if (not name.endswith("wheel hop") or in_phase) else 0.0)
    return {name: float(freqs[int(np.argmax(s))]) for name, s in share.items()}
