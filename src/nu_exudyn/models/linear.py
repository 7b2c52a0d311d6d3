"""Linearised frequency-domain model of the fixed-axle tyre (thesis sections 4.3-4.4).

Two views of the same linearisation:
* the thesis's closed forms (eqs. 4.26-4.29) in the tyre parameters, and
* a state-space model ``LinearFixedAxle`` obtained by finite differences of the contact law itself,
  which is what the rest of the package uses (so the linear model cannot drift from the law).
State x = [Omega~, u]; inputs w = [z, rc, drc/dphi, CFz~, dre, Lx, Lz, Lm] with z the axle-height
variation that increases the deflection (eq. 4.15: r = r_nom - z), CFz~ the radial-stiffness variation,
dre the effective-radius variation not tied to runout, and the body load of the non-uniformity
(models/effects: Lx, Lz on the rim, which the fixed axle holds, and Lm the moment about the spin axis,
which turns the wheel). The inputs of a non-uniformity, contact channels and body load, come from
:func:`nonuniformity_inputs`, for this model and for models.linear_body alike.
"""
from dataclasses import dataclass
import math

import numpy as np

from .contact import ContactLaw, contact_core
from .effects import CFZ, DRE, RC


# ---- the thesis's closed forms -------------------------------------------------------------------

def _parts(law: ContactLaw, V: float, Iw: float):
    t = law.tyre
    return (t.CFkappa_N, t.sigma_kappa_m, law.re0_m, t.axle_height_m, t.Fz0_N, law.eta_local, V / law.re0_m)


def fx_per_z_eq426(law: ContactLaw, V: float, omega: np.ndarray, Iw: float) -> np.ndarray:
    """Eq. 4.26: complex Fx~/z at forward speed V [m/s] and angular frequencies omega [rad/s]; N/m."""
    CFk, sig, re0, r0, _, eta, Om0 = _parts(law, V, Iw)
    w = np.asarray(omega, float)
    return CFk * (-eta * Om0 * Iw * 1j * w) / (-sig * Iw * w ** 2 + V * Iw * 1j * w + re0 * r0 * CFk)


def fx_per_rc_eq427(law: ContactLaw, V: np.ndarray, Iw: float) -> np.ndarray:
    """Eq. 4.27: complex Fx~/rc~ for first-harmonic runout at forward speed V [m/s]; N/m."""
    V = np.asarray(V, float)
    CFk, sig, re0, r0, Fz0, eta, Om0 = _parts(law, V, Iw)
    W = Om0
    num = -re0 * Fz0 * np.exp(1j * math.pi / 2) + (1 - eta) * Om0 * Iw * 1j * W
    return CFk * num / (-sig * Iw * W ** 2 + V * Iw * 1j * W + re0 * r0 * CFk)


def fx_per_rc_low_speed_eq428(law: ContactLaw) -> float:
    """Eq. 4.28: Fx~/rc~ -> -Fz0/r0 as the speed goes to zero; N/m."""
    return -law.tyre.Fz0_N / law.tyre.axle_height_m


def runout_minimum_speed_eq429(law: ContactLaw, Iw: float) -> float:
    """Eq. 4.29: forward speed [m/s] at which the two numerator terms of eq. 4.27 cancel."""
    re0, eta = law.re0_m, law.eta_local
    Om = math.sqrt(re0 * law.tyre.Fz0_N / ((1 - eta) * Iw))
    return Om * re0


# ---- state space from the law --------------------------------------------------------------------

@dataclass(frozen=True)
class LinearFixedAxle:
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray      # rows: Fx, Fz
    D: np.ndarray
    V: float
    Omega0: float
    r0_m: float        # the rim's centre above the road: the lever arm of a body load at the contact

    def frf(self, omega: float, w: np.ndarray) -> np.ndarray:
        """Complex output phasors [Fx, Fz] for the input phasor w at angular frequency omega."""
        x = np.linalg.solve(1j * omega * np.eye(2) - self.A, self.B @ w)
        return self.C @ x + self.D @ w

    def state(self, omega: float, w: np.ndarray) -> np.ndarray:
        """Complex state phasor [Omega~, u] for the input phasor w."""
        return np.linalg.solve(1j * omega * np.eye(2) - self.A, self.B @ w)

    @property
    def slowest_decay_rate(self) -> float:
        """Smallest |Re(lambda)| of A [1/s]: sets how long a transient takes to die out."""
        return float(np.min(np.abs(np.linalg.eigvals(self.A).real)))

    @property
    def natural_frequency_hz(self) -> float:
        """Undamped wheel-tyre frequency sqrt(det A)/(2 pi) (the |Fx/z| peak)."""
        return math.sqrt(abs(np.linalg.det(self.A))) / (2 * math.pi)


def linearise_fixed_axle(law: ContactLaw, V: float, Iw: float, r_nom: float | None = None) -> LinearFixedAxle:
    """Central finite differences of :func:`contact_core` around free rolling of the uniform tyre."""
    c = law.constants
    r_nom = law.tyre.axle_height_m if r_nom is None else r_nom
    Om0 = V / law.re0_m
    cfz0 = c.CFz0

    def f(x, w):
        Om, u = x
        z, rc, drc, dcfz, dre, Lx, Lz, Lm = w
        Fx, Fz, dudt, My = contact_core(c, rc, drc, cfz0 + dcfz, dre, Om, V, r_nom - z, u)
        # the body load acts on the rim with the contact force (Exudyn's rig: TyreBody.contact)
        return np.array([(My + Lm) / Iw, dudt]), np.array([Fx + Lx, Fz + Lz])

    x0 = np.array([Om0, 0.0])
    w0 = np.zeros(N_INPUTS)
    hx = np.array([1e-6 * max(Om0, 1.0), 1e-9])
    hw = np.array([1e-9, 1e-9, 1e-9, 1.0, 1e-9, 1.0, 1.0, 1.0])
    A = np.zeros((2, 2)); C = np.zeros((2, 2)); B = np.zeros((2, N_INPUTS)); D = np.zeros((2, N_INPUTS))
    for j in range(2):
        e = np.zeros(2); e[j] = hx[j]
        (fp, yp), (fm, ym) = f(x0 + e, w0), f(x0 - e, w0)
        A[:, j] = (fp - fm) / (2 * hx[j]); C[:, j] = (yp - ym) / (2 * hx[j])
    for j in range(N_INPUTS):
        e = np.zeros(N_INPUTS); e[j] = hw[j]
        (fp, yp), (fm, ym) = f(x0, w0 + e), f(x0, w0 - e)
        B[:, j] = (fp - fm) / (2 * hw[j]); D[:, j] = (yp - ym) / (2 * hw[j])
    return LinearFixedAxle(A=A, B=B, C=C, D=D, V=V, Omega0=Om0, r0_m=r_nom)


N_CONTACT_INPUTS = 5
#: input slots of the body load (Lx, Lz, Lm): force on the tread's body and moment about its spin axis
LOAD_SLOTS = (5, 6, 7)
N_INPUTS = N_CONTACT_INPUTS + len(LOAD_SLOTS)
_INDEX = {RC: 1, CFZ: 3, DRE: 4}     # input vector slots of the contact channels (drc/dphi is slot 2)


def input_vector(order: int, channels: dict) -> np.ndarray:
    """Input phasor w for contact-channel phasors {channel: complex} of one order n at n Omega0:
    the slope follows from rc, drc/dphi = i n rc."""
    w = np.zeros(N_INPUTS, complex)
    for ch, p in channels.items():
        w[_INDEX[ch]] += p
    w[2] = 1j * order * w[1]
    return w


def nonuniformity_inputs(nonuniformity, Omega0: float, r0_m: float) -> dict:
    """{order: input phasor w (N_INPUTS)} of a non-uniformity at spin rate Omega0: its contact channels
    and its body load (Effect.body_load_phasors, the body's centre r0_m above the road)."""
    return with_load_inputs(contact_inputs(nonuniformity), nonuniformity, Omega0, r0_m)


def contact_inputs(nonuniformity) -> dict:
    """{order: w} of the contact channels alone (the part of :func:`nonuniformity_inputs` that depends on
    neither the spin rate nor the lever arm)."""
    return {n: input_vector(n, chans) for n, chans in nonuniformity.contact_phasors().items()}


def with_load_inputs(contact: dict, nonuniformity, Omega0: float, r0_m: float) -> dict:
    """:func:`contact_inputs`' {order: w} with the body load's phasors added in its slots (a new dict)."""
    out = {n: w.copy() for n, w in contact.items()}
    for n, ps in nonuniformity.body_load_phasors(Omega0, r0_m).items():
        out.setdefault(n, np.zeros(N_INPUTS, complex))[list(LOAD_SLOTS)] += ps
    return dict(sorted(out.items()))


def runout_input(order: int, amplitude: complex = 1.0) -> np.ndarray:
    """Input phasor for a runout harmonic a e^{i n Omega0 t}: rc = a, drc/dphi = i n a."""
    return input_vector(order, {RC: amplitude})


AXLE_INPUT = np.eye(N_INPUTS)[0]


def order_phasors(lin: LinearFixedAxle, nonuniformity, orders) -> np.ndarray:
    """Linear steady-state [Fx, Fz] phasors (order, 2) of the rim forces at the given orders: the contact
    effects and the body loads through the state space."""
    out = np.zeros((len(orders), 2), complex)
    pos = {n: j for j, n in enumerate(orders)}
    for n, w in nonuniformity_inputs(nonuniformity, lin.Omega0, lin.r0_m).items():
        if n in pos:
            out[pos[n]] += lin.frf(n * lin.Omega0, w)
    return out


def linear_periodic_state(lin: LinearFixedAxle, nonuniformity, axle_z0_m: float = 0.0,
                          axle_freq_hz: float = 0.0) -> list:
    """Initial [phi, Omega, u] at phi = 0 on the linear periodic solution (effects plus a sinusoidal axle
    motion z0 sin(2 pi f t)), so that a simulation started there has little transient left."""
    x = np.zeros(2, complex)
    for n, w in nonuniformity_inputs(nonuniformity, lin.Omega0, lin.r0_m).items():
        x += lin.state(n * lin.Omega0, w)
    if axle_z0_m:
        x += lin.state(2 * math.pi * axle_freq_hz, AXLE_INPUT * axle_z0_m)
    return [0.0, lin.Omega0 + x[0].imag, x[1].imag]
