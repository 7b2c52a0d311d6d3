"""Linearised fixed-axle response of any tyre body (models.tyre_body): the rim on a fixed axle, free to
spin, carrying the body; the body's contact law linearised by central differences of ``contact_core``.

The same linearisation as :func:`.linear.linearise_fixed_axle` (the single point), widened to a body
with coordinates of its own: the equations are the fixed-axle rig's (rigs.fixed_axle) -- the body's
block (:meth:`TyreBody.matrices`) on the spinning rim, the contact at the body's contact slots, the
rim force of :meth:`TyreBody.rim_force` -- so that for the rigid ring the ring's vertical, rotational
(twist) and longitudinal modes shape every cause's response as they do in the rig. Nothing of the ring
is reduced: the twist couples with the tread's slip (the contact's longitudinal stiffness in series)
and the vertical motion feeds the effective radius, hence Fx.

State x = [q, dq/dt, u] with q = [theta_w, the body's coordinates] (absolute, as the rig's), inputs
w = [z, rc, drc/dphi, CFz~, dre, Lx, Lz, Lm], those of :mod:`.linear` (z the axle-height variation, CFz~
the whole tyre's radial-stiffness variation; :func:`.linear.nonuniformity_inputs`): the body load
(Lx, Lz, Lm) acts on the body that carries the tread (a mass unbalance's centrifugal force, a tread force
with its moment about the spin axis), as in :meth:`TyreBody.contact`.
"""
from dataclasses import dataclass

import numpy as np

from .contact import contact_core
from .linear import LOAD_SLOTS, N_INPUTS, nonuniformity_inputs


@dataclass(frozen=True)
class LinearBodyAxle:
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray      # rows: rim Fx, Fz
    D: np.ndarray
    V: float
    Omega0: float
    r0_m: float        # the contact body's centre above the road (static): a body load's lever arm

    def transfer(self, omega: float) -> np.ndarray:
        """(2, N_INPUTS) complex rim-force response to every input at angular frequency omega."""
        n = self.A.shape[0]
        return self.C @ np.linalg.solve(1j * omega * np.eye(n) - self.A, self.B) + self.D

    def frf(self, omega: float, w: np.ndarray) -> np.ndarray:
        return self.transfer(omega) @ w


def _block_index(body) -> list:
    """Rig coordinate of every row of the body's block: the fixed axle holds the carrier's x and z."""
    return [None, None, 0] + list(range(1, 1 + len(body.coordinates)))


def linearise_body_fixed_axle(body, V: float, Iw: float, r_nom: float | None = None) -> LinearBodyAxle:
    """The body on the fixed axle linearised around free rolling of the uniform tyre (the body in its
    static position under Fz0, spinning with the rim): the contact law by central differences of
    ``contact_core``, the body's block and rim force as they are (both linear)."""
    return linearise_body_speeds(body, (V,), Iw, r_nom)[0]


def linearise_body_speeds(body, speeds_mps, Iw: float, r_nom: float | None = None) -> list:
    """:func:`linearise_body_fixed_axle` at several speeds; the body's part (its block on the rim, the
    rim force) is assembled once, only the contact's linearisation depends on the speed."""
    law = body.law
    c = law.constants
    tyre = law.tyre
    r_nom = tyre.axle_height_m if r_nom is None else r_nom
    idx = _block_index(body)
    n = 1 + len(body.coordinates)
    m = 2 * n + 1
    Mb, Kb, Db = body.matrices()
    rows = [i for i, j in enumerate(idx) if j is not None]
    at = [idx[i] for i in rows]
    M, K, Dm = (np.zeros((n, n)) for _ in range(3))
    M[0, 0] = Iw - body.spin_inertia_kgm2
    for big, small in ((M, Mb), (K, Kb), (Dm, Db)):
        big[np.ix_(at, at)] += small[np.ix_(rows, rows)]
    ix, iz, ith = (idx[s] for s in body.contact_slots)
    q_own, _ = body.static_state(tyre.Fz0_N, 0.0)
    q0 = np.array([0.0, *q_own])
    # the ring's contact takes the whole tyre's stiffness variation scaled to the residual contact
    scale = getattr(law, "_cfza_scale", 1.0)
    # the contact's arguments (Omega, vx, r, u, rc, drc, cfz, dre) in the state x = [q, v, u] and inputs w
    Sx = np.zeros((8, m))
    Sx[0, n + ith] = 1.0
    if ix is not None:
        Sx[1, n + ix] = 1.0
    if iz is not None:
        Sx[2, iz] = 1.0
    Sx[3, 2 * n] = 1.0
    Sw = np.zeros((8, N_INPUTS))
    Sw[2, 0] = -1.0                       # z raises the deflection: r = r_nom - z
    Sw[4, 1] = Sw[5, 2] = Sw[7, 4] = 1.0
    Sw[6, 3] = scale
    P = np.zeros((n, 3))                  # (Fx, Fz, My) -> generalised forces of the rig's coordinates
    for k, i in enumerate((ix, iz, ith)):
        if i is not None:
            P[i, k] = 1.0
    MinvP = np.linalg.solve(M, P)
    A0 = np.zeros((m, m))
    A0[:n, n:2 * n] = np.eye(n)
    A0[n:2 * n] = np.linalg.solve(M, np.hstack([-K, -Dm, np.zeros((n, 1))]))
    # the rim force is linear in (q, v, Fx, Fz): its columns from one call on unit arrays
    cols = 2 * n + 2
    Qb, Vb = np.zeros((len(idx), cols)), np.zeros((len(idx), cols))
    for i in rows:
        Qb[i, idx[i]] = 1.0
        Vb[i, n + idx[i]] = 1.0
    fx, fz = np.zeros(cols), np.zeros(cols)
    fx[2 * n], fz[2 * n + 1] = 1.0, 1.0
    Y = np.array(body.rim_force(Qb, Vb, fx, fz), float)
    C0 = np.hstack([Y[:, :2 * n], np.zeros((2, 1))])
    out = []
    for V in speeds_mps:
        Om0 = V / law.re0_m
        a0 = np.array([Om0, V, r_nom + (q0[iz] if iz is not None else 0.0), 0.0, 0.0, 0.0, c.CFz0, 0.0])
        h = np.array([1e-6 * max(Om0, 1.0), 1e-6 * max(V, 1.0), 1e-9, 1e-9, 1e-9, 1e-9, 1.0, 1e-9])
        # (Fx, Fz, du/dt, My) over the contact's arguments; Python floats: the law is scalar code
        f = [[contact_core(c, *a[4:], *a[:4]) for a in (a0 + sign * np.diag(h)).tolist()] for sign in (1.0, -1.0)]
        Jc = (np.array(f[0]) - np.array(f[1])).T / (2 * h)
        F_x = Jc[[0, 1, 3]] @ Sx          # (Fx, Fz, My) of the contact body
        F_w = Jc[[0, 1, 3]] @ Sw
        for k, slot in enumerate(LOAD_SLOTS):     # the body load acts with the contact on the same body
            F_w[k, slot] += 1.0
        A = A0.copy()
        A[n:2 * n] += MinvP @ F_x
        A[2 * n] = Jc[2] @ Sx
        B = np.zeros((m, N_INPUTS))
        B[n:2 * n] = MinvP @ F_w
        B[2 * n] = Jc[2] @ Sw
        C = C0 + Y[:, 2 * n:] @ F_x[:2]
        D = Y[:, 2 * n:] @ F_w[:2]
        out.append(LinearBodyAxle(A=A, B=B, C=C, D=D, V=V, Omega0=Om0, r0_m=float(a0[2])))
    return out


def body_order_phasors(lin: LinearBodyAxle, nonuniformity, orders) -> np.ndarray:
    """Linear steady-state rim [Fx, Fz] phasors (order, 2) of the body on the fixed axle."""
    out = np.zeros((len(orders), 2), complex)
    for n, w in nonuniformity_inputs(nonuniformity, lin.Omega0, lin.r0_m).items():
        if n in orders:
            out[list(orders).index(n)] += lin.frf(n * lin.Omega0, w)
    return out
