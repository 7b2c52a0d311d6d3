"""The non-uniform transient single-point tyre law (thesis eqs. 4.1-4.12, 4.19) — the one copy.

Everything that needs tyre forces calls this: the Exudyn user functions, the post-processing of
recorded states, the linearisation (finite differences of :func:`contact_core`) and, later, fitting.

Conventions (thesis section 4.1):
    rf  = rf0 + rc(phi)                         free radius with runout (4.1)
    rho = rf - r                                radial deflection, r = loaded radius (axle height) (4.2)
    Fz  = (CFz0 + CFza sin(phi + theta)) rho    radial force, 0 when rho <= 0 (4.3, 4.12)
    re  = re(rho) + rc(phi) + dre(phi)          effective rolling radius; linear re(rho) = re0 - eta (rho - rho0)
                                                (4.19); dre an optional variation not tied to runout
    VSx = V - Omega re                          slip velocity (4.4)
    du/dt = -VSx - |V| u / sigma_kappa          longitudinal deflection (4.5)
    Fx  = CFkappa u / sigma_kappa = CFx u       longitudinal force (4.6)
    My  = -r Fx - Fz drc/dphi                   moment on the wheel, Iw dOmega/dt = My (4.11)
The moment arm drc/dphi is the horizontal shift of the lowest point of the free tread circle; for the
first harmonic it is the thesis's rc cos(phi), and it generalises that term to any profile.
Fx and Fz are the forces of the road on the tyre, which the massless single-point tyre passes to the rim.
The non-uniformity's effects (models/effects) enter only through (rc, drc/dphi, CFz, dre) at phi; they are
compiled into one fast evaluator when the law is built. An effect that is not a contact input (the mass
unbalance, a tangential tread force) is a body load: the rigs add ``Nonuniformity.body_load`` -- Fx, Fz
and My, a moment about the spin axis with the sign of My here -- to the body that carries the tyre (the
rim for the single-point tyre, the ring for the rigid ring; models.tyre_body.TyreBody.contact).
"""
from dataclasses import dataclass
import bisect
import math

import numpy as np

from ..params.tyre import TyreParams
from .effects import CFZ, DRE, RC
from .nonuniformity import Nonuniformity, RunoutEvaluator


@dataclass(frozen=True)
class ContactConstants:
    """The numbers the core law needs, taken once from a TyreParams."""

    CFz0: float
    CFx: float
    sigma: float
    rf0: float
    rho0: float
    re0: float | None
    eta: float | None
    re_rho: tuple | None
    re_re: tuple | None
    # contact deflection -> whole-tyre deflection for the re(rho) law: 1 for the single-point tyre; for the
    # rigid ring the contact carries only the residual deflection (see models.tyre_body)
    rho_to_total: float = 1.0

    @staticmethod
    def of(tyre: TyreParams) -> "ContactConstants":
        return ContactConstants(CFz0=tyre.CFz_N_per_m, CFx=tyre.CFx_N_per_m, sigma=tyre.sigma_kappa_m,
                                rf0=tyre.rf0_m, rho0=tyre.rho0_m,
                                re0=tyre.re0_m, eta=tyre.eta,
                                re_rho=tyre.re_table_rho_m, re_re=tyre.re_table_re_m)


def effective_radius_uniform(c: ContactConstants, rho: float) -> float:
    """re of the uniform tyre at whole-tyre deflection rho: the set's lookup table, else eq. 4.19."""
    if c.re_rho is not None:
        xs, ys = c.re_rho, c.re_re
        i = min(max(bisect.bisect_right(xs, rho) - 1, 0), len(xs) - 2)
        return ys[i] + (ys[i + 1] - ys[i]) * (rho - xs[i]) / (xs[i + 1] - xs[i])
    return c.re0 - c.eta * (rho - c.rho0)


def rolling_radius(c: ContactConstants, rc: float, dre: float, rho: float) -> float:
    """re [m] at runout rc, effective-radius variation dre and contact deflection rho (eq. 4.19 with the
    non-uniformity): Vsx = V - Omega re, so d(-Vsx)/dOmega = re."""
    return effective_radius_uniform(c, rho * c.rho_to_total) + rc + dre


def radial_force(cfz: float, rho: float) -> float:
    """Fz [N] at radial deflection rho (eqs. 4.3, 4.12: no force off the road)."""
    return cfz * rho if rho > 0.0 else 0.0


def contact_core(c: ContactConstants, rc: float, drc: float, cfz: float, dre: float,
                 Omega: float, V: float, r: float, u: float):
    """Forces and state derivative for given runout value rc, slope drc/dphi, radial stiffness cfz and
    effective-radius variation dre.

    Returns (Fx [N], Fz [N], du/dt [m/s], My [N m]).
    """
    rho = c.rf0 + rc - r
    if rho <= 0.0:
        # off the road: no force, the tread deflection relaxes freely
        return 0.0, 0.0, -abs(V) * u / c.sigma, 0.0
    Fz = radial_force(cfz, rho)
    re = rolling_radius(c, rc, dre, rho)
    vsx = V - Omega * re
    dudt = -vsx - abs(V) * u / c.sigma
    Fx = c.CFx * u
    My = -r * Fx - Fz * drc
    return Fx, Fz, dudt, My


def _sum_of_sines(terms):
    """phi -> sum a sin(n phi + p) over terms (order, amplitude, phase), or None for no terms."""
    sin = math.sin
    if not terms:
        return None
    if len(terms) == 1:
        n, a, p = terms[0]
        if n == 1:
            return lambda phi: a * sin(phi + p)
        return lambda phi: a * sin(n * phi + p)
    return lambda phi: sum(a * sin(n * phi + p) for n, a, p in terms)


def compile_inputs(cfz0: float, rc_terms, cfz_terms, dre_terms):
    """The contact law's inputs(phi) -> (rc, drc/dphi, CFz, dre) for given channel terms, specialised
    once so that a call costs no more than the hand-written law did (it runs in every Exudyn user-function
    call). rc terms go through RunoutEvaluator (tabulated for long series); cfz/dre terms are
    (order, amplitude, phase) tuples."""
    rc_eval = RunoutEvaluator(rc_terms) if rc_terms else None
    cfz_f, dre_f = _sum_of_sines(cfz_terms), _sum_of_sines(dre_terms)
    if cfz_f is None and dre_f is None:
        if rc_eval is None:
            uniform = (0.0, 0.0, cfz0, 0.0)
            return lambda phi: uniform

        def inputs(phi):
            rc, drc = rc_eval(phi)
            return rc, drc, cfz0, 0.0
        return inputs
    rc_eval = rc_eval or (lambda phi: (0.0, 0.0))
    if dre_f is None:
        def inputs(phi):
            rc, drc = rc_eval(phi)
            return rc, drc, cfz0 + cfz_f(phi), 0.0
        return inputs
    if cfz_f is None:
        def inputs(phi):
            rc, drc = rc_eval(phi)
            return rc, drc, cfz0, dre_f(phi)
        return inputs

    def inputs(phi):
        rc, drc = rc_eval(phi)
        return rc, drc, cfz0 + cfz_f(phi), dre_f(phi)
    return inputs


class ContactLaw:
    """The law for one tyre set and one non-uniformity: ``law(phi, Omega, V, r, u)``.

    Pure: calling it changes nothing. Scalar calls are fast (for Exudyn user functions);
    :meth:`evaluate` takes arrays (for post-processing recorded states).
    """

    def __init__(self, tyre: TyreParams, nonuniformity: Nonuniformity | None = None,
                 constants: ContactConstants | None = None, cfza_scale: float = 1.0):
        """``constants``/``cfza_scale`` override the set's contact stiffnesses (the rigid ring's residual
        contact, see models.tyre_body); by default the law is the thesis's single-point tyre."""
        self.tyre = tyre
        self.nonuniformity = nonuniformity or Nonuniformity()
        self.constants = constants or ContactConstants.of(tyre)
        self._cfza_scale = cfza_scale
        n = self.nonuniformity
        cfz = tuple((t.order, t.amplitude * cfza_scale, t.phase_rad) for t in n.terms(CFZ))
        dre = tuple((t.order, t.amplitude, t.phase_rad) for t in n.terms(DRE))
        self.inputs = compile_inputs(self.constants.CFz0, n.terms(RC), cfz, dre)
        """inputs(phi) -> (rc [m], drc/dphi [m], CFz [N/m], dre [m]) at rotation angle phi."""

    def __reduce__(self):
        # the compiled evaluator is a closure: rebuild it in the worker process instead of pickling it
        return ContactLaw, (self.tyre, self.nonuniformity, self.constants, self._cfza_scale)

    def __call__(self, phi: float, Omega: float, V: float, r: float, u: float):
        rc, drc, cfz, dre = self.inputs(phi)
        return contact_core(self.constants, rc, drc, cfz, dre, Omega, V, r, u)

    def radial_force(self, phi: float, r: float) -> float:
        """The law's Fz [N] alone at angle phi and loaded radius r (the vertical spring's user function,
        called in every residual: it skips the slip and the effective radius)."""
        rc, _, cfz, _ = self.inputs(phi)
        return radial_force(cfz, self.constants.rf0 + rc - r)

    def evaluate(self, phi, Omega, V, r, u) -> dict:
        """Vectorised evaluation; returns arrays Fx_N, Fz_N, dudt_mps, My_Nm."""
        phi, Omega, V, r, u = np.broadcast_arrays(*(np.asarray(a, float) for a in (phi, Omega, V, r, u)))
        out = np.array([self(*args) for args in zip(phi.ravel(), Omega.ravel(), V.ravel(),
                                                     r.ravel(), u.ravel())]).reshape(phi.shape + (4,))
        return {"Fx_N": out[..., 0], "Fz_N": out[..., 1], "dudt_mps": out[..., 2], "My_Nm": out[..., 3]}

    @property
    def re0_m(self) -> float:
        """Effective rolling radius of the uniform tyre at the nominal deflection rho0."""
        return effective_radius_uniform(self.constants, self.constants.rho0)

    @property
    def eta_local(self) -> float:
        """-dre/drho at rho0 of the uniform tyre (equals eta for the linear law, the slope for a table)."""
        h = 1e-6
        c = self.constants
        return -(effective_radius_uniform(c, c.rho0 + h) - effective_radius_uniform(c, c.rho0 - h)) / (2 * h)
