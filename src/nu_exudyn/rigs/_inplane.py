"""The in-plane system every rig with a tyre body builds: ODE2 coordinates q with constant M, K, D plus
generalised forces f(t, q, q_t, u), and the tread state u (ODE1) whose rate comes with the forces.

A rig stacks its own coordinates and the tyre body's (:func:`place`), says where the carrier's
x, z, theta are (None: held by the rig), and hands the force function here. State vectors are always
[q..., q_t..., u]. With no elasticity at all (a free wheel on a fixed axle) the system is integrated as
one first-order node: Exudyn's explicit solver is ~4x faster on that than on an ODE2 node coupled to
an ODE1 state, and no joint is needed.
"""
import exudyn as exu
from exudyn.itemInterface import (NodeGenericODE1, NodeGenericODE2, ObjectGenericODE1, ObjectGenericODE2,
                                  SensorNode)
import numpy as np

from ._solve import solve_dopri5

_COORDS, _COORDS_T = exu.OutputVariableType.Coordinates, exu.OutputVariableType.Coordinates_t


def place(body, M, K, D, carrier_idx, offset):
    """Add a tyre body's block into the system matrices: carrier rows go to ``carrier_idx`` (x, z, theta
    system indices, None where the rig holds that coordinate), its own rows from ``offset`` on.
    Returns the system index (or None) of every block row."""
    rows = list(carrier_idx) + list(range(offset, offset + len(body.coordinates)))
    for mat, block in zip((M, K, D), body.matrices()):
        for a, i in enumerate(rows):
            for b, j in enumerate(rows):
                if i is not None and j is not None:
                    mat[i, j] += block[a, b]
    return tuple(rows)


class CyclicState:
    """The iterate of the revolution map (steady's solve mode) of a state [q..., q_t..., u] whose angle
    coordinates (the wheel's spin, a ring's rotation) grow by 2 pi every revolution: the angles enter as
    differences to the contact body's angle ``ref`` (a ring's twist is a real state), ``ref`` itself is
    left out, everything else is kept."""

    def __init__(self, n: int, angle_rows, ref: int):
        self.n, self.ref = int(n), int(ref)
        self.others = tuple(sorted(int(i) for i in set(angle_rows) if i is not None and i != ref))
        self.keep = tuple(i for i in range(self.n) if i != self.ref and i not in self.others)

    def vector(self, state) -> np.ndarray:
        s = np.asarray(state, float)
        q = s[:self.n]
        return np.concatenate([q[list(self.keep)], q[list(self.others)] - q[self.ref], s[self.n:]])

    def with_vector(self, state, z) -> list:
        s = np.array(state, float)
        z = np.asarray(z, float)
        k, o = len(self.keep), len(self.others)
        s[list(self.keep)] = z[:k]
        s[list(self.others)] = s[self.ref] + z[k:k + o]
        s[self.n:] = z[k + o:]
        return [float(x) for x in s]


class RevolutionMap:
    """Mixin of the rigs built on :class:`InPlaneSystem`: the solve mode's ``state_vector`` and
    ``with_state_vector`` (rigs.steady) from the rig's ``cyclic_state`` (a :class:`CyclicState`)."""

    def state_vector(self, state) -> np.ndarray:
        return self.cyclic_state.vector(state)

    def with_state_vector(self, state, z):
        return self.cyclic_state.with_vector(state, z)


def harmonic_balance_start(nonuniform: "InPlaneSystem", uniform: "InPlaneSystem", x0, Omega: float,
                           samples: int = 128) -> list:
    """A start on the linearised system's periodic response (harmonic balance, orders 1..samples/2 - 1).

    ``x0`` = [q, q_t, u] is the uniform tyre's steady rolling state (q_t constant: the angles turn at
    their rate, nothing else moves) and ``uniform`` the same system with a uniform tyre. The forcing is
    what the non-uniformity adds along that motion over one revolution; the linearisation is the
    uniform forces' Jacobian at x0 (central differences). Per order k, with s = i k Omega:
    (s^2 M + s D + K - A_q - s A_v) Q - A_u U = F_k and (s - G_u) U - (G_q + s G_v) Q = G_k, A and G the
    force and tread-rate derivatives. Removes the forced transient a start from x0 would have to wait out.
    """
    n = nonuniform.n
    x0 = np.asarray(x0, float)
    q0, v0, u0 = x0[:n], x0[n:2 * n], float(x0[2 * n])

    def both(system, x):
        f, g = system.forces(0.0, x[:n], x[n:2 * n], float(x[2 * n]))
        return np.append(np.asarray(f, float), g)

    J = np.zeros((n + 1, 2 * n + 1))
    for j in range(2 * n + 1):
        h = 1e-7 * max(1.0, abs(x0[j]))
        dx = np.zeros(2 * n + 1)
        dx[j] = h
        J[:, j] = (both(uniform, x0 + dx) - both(uniform, x0 - dx)) / (2 * h)
    T = 2 * np.pi / Omega
    t = np.arange(samples) * T / samples
    forcing = np.array([both(nonuniform, np.concatenate([q0 + v0 * tj, v0, [u0]]))
                        - both(uniform, np.concatenate([q0 + v0 * tj, v0, [u0]])) for tj in t])
    F = np.fft.rfft(forcing, axis=0) / samples            # forcing = sum_k F_k e^{ik Omega t} + c.c.
    A_q, A_v, A_u = J[:n, :n], J[:n, n:2 * n], J[:n, 2 * n]
    G_q, G_v, G_u = J[n, :n], J[n, n:2 * n], J[n, 2 * n]
    y = np.zeros(2 * n + 1)
    for k in range(1, samples // 2):
        if not np.any(np.abs(F[k]) > 0.0):
            continue
        s = 1j * k * Omega
        S = np.zeros((n + 1, n + 1), complex)
        S[:n, :n] = s * s * nonuniform.M + s * nonuniform.D + nonuniform.K - A_q - s * A_v
        S[:n, n] = -A_u
        S[n, :n] = -(G_q + s * G_v)
        S[n, n] = s - G_u
        Z = np.linalg.solve(S, F[k])
        y[:n] += 2 * Z[:n].real
        y[n:2 * n] += 2 * (s * Z[:n]).real
        y[2 * n] += 2 * Z[n].real
    return [float(v) for v in x0 + y]


def block_arrays(rows, q, v):
    """Block coordinates (rows of arrays; a held coordinate is 0) from system coordinate arrays."""
    zero = np.zeros_like(np.asarray(q[0], float))
    return (np.array([q[i] if i is not None else zero for i in rows]),
            np.array([v[i] if i is not None else zero for i in rows]))


class InPlaneSystem:
    """``forces(t, q, q_t, u) -> (f, du/dt)``: generalised forces (a list of len(q)) and the tread rate."""

    def __init__(self, M, K, D, forces):
        self.M, self.K, self.D = (np.asarray(x, float) for x in (M, K, D))
        self.forces = forces
        self.n = self.M.shape[0]
        self.first_order = not (self.K.any() or self.D.any()) and np.count_nonzero(self.M - np.diag(np.diag(self.M))) == 0

    def build(self, x0, with_contact=True, frozen_tread=False):
        """The Exudyn system from state x0; returns (mbs, reader) with reader() -> (t, q, v, u) arrays
        (the reader holds the SystemContainer: keep it while ``mbs`` is used).
        For eigen-analysis: ``with_contact=False`` leaves the forces out, ``frozen_tread`` keeps them
        (their Jacobian is the contact's stiffness) with the tread state held at 0 and no ODE1 node."""
        n, forces = self.n, self.forces
        SC = exu.SystemContainer()
        mbs = SC.AddSystem()
        if self.first_order and with_contact:
            inv_m = [1.0 / m for m in np.diag(self.M)]
            node = mbs.AddNode(NodeGenericODE1(referenceCoordinates=[0.0] * (2 * n + 1),
                                               initialCoordinates=[float(v) for v in x0],
                                               numberOfODE1Coordinates=2 * n + 1))

            def rhs(mbs_, t, itemNumber, x):
                f, dudt = forces(t, x[:n], x[n:2 * n], x[2 * n])
                return [*x[n:2 * n], *(fi * im for fi, im in zip(f, inv_m)), dudt]
            mbs.AddObject(ObjectGenericODE1(nodeNumbers=[node], rhsUserFunction=rhs))
            sensor = mbs.AddSensor(SensorNode(nodeNumber=node, outputVariableType=_COORDS,
                                              storeInternal=True, writeToFile=False))
            mbs.Assemble()

            def read(container=SC):
                d = mbs.GetSensorStoredData(sensor)
                return d[:, 0], d[:, 1:n + 1].T, d[:, n + 1:2 * n + 1].T, d[:, 2 * n + 1]
            return mbs, read
        n2 = mbs.AddNode(NodeGenericODE2(referenceCoordinates=[0.0] * n, initialCoordinates=list(map(float, x0[:n])),
                                         initialCoordinates_t=list(map(float, x0[n:2 * n])),
                                         numberOfODE2Coordinates=n))
        if not with_contact or frozen_tread:
            def frozen(mbs_, t, itemNumber, q, q_t):
                return forces(t, q, q_t, 0.0)[0]
            mbs.AddObject(ObjectGenericODE2(nodeNumbers=[n2], massMatrix=self.M, stiffnessMatrix=self.K,
                                            dampingMatrix=self.D, forceUserFunction=frozen if with_contact else 0))
            mbs.Assemble()
            return mbs, lambda container=SC: None
        n1 = mbs.AddNode(NodeGenericODE1(referenceCoordinates=[0.0], initialCoordinates=[float(x0[2 * n])],
                                         numberOfODE1Coordinates=1))

        def force(mbs_, t, itemNumber, q, q_t):
            return forces(t, q, q_t, float(mbs_.GetNodeOutput(n1, _COORDS)))[0]   # 1-coordinate node: a float

        def tread(mbs_, t, itemNumber, u):
            return [forces(t, mbs_.GetNodeOutput(n2, _COORDS), mbs_.GetNodeOutput(n2, _COORDS_T), u[0])[1]]

        mbs.AddObject(ObjectGenericODE2(nodeNumbers=[n2], massMatrix=self.M, stiffnessMatrix=self.K,
                                        dampingMatrix=self.D, forceUserFunction=force))
        mbs.AddObject(ObjectGenericODE1(nodeNumbers=[n1], rhsUserFunction=tread))
        sensors = [mbs.AddSensor(SensorNode(nodeNumber=nd, outputVariableType=v, storeInternal=True, writeToFile=False))
                   for nd, v in ((n2, _COORDS), (n2, _COORDS_T), (n1, _COORDS))]
        mbs.Assemble()

        def read(container=SC):
            q, v, u = (mbs.GetSensorStoredData(s) for s in sensors)
            return q[:, 0], q[:, 1:].T, v[:, 1:].T, u[:, 1]
        return mbs, read

    def run(self, t_end, x0, h_max, solver, what):
        """Integrate from x0 over [0, t_end] (DOPRI5, steps capped at h_max): (t, q, v, u) arrays, q and v
        with one row per coordinate."""
        mbs, read = self.build(x0)
        solve_dopri5(mbs, t_end, h_max, solver, what)
        return read()
