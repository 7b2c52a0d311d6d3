"""Fixed-axle uniformity rig in Exudyn (thesis Figs. 4.8, 5.1), for any tyre body.

The rim sits at a prescribed axle height r(t) and moves forward at constant speed V; the wheel is free
to spin (one rotational DOF theta_w, inertia Iw less what the tyre body takes) and carries a tyre body
(:mod:`~nu_exudyn.models.tyre_body`): the single-point tyre acts on the rim, the rigid ring adds its
coordinates [ring_x, ring_z, ring_rot] (relative to the fixed rim centre) on sidewall springs. The rig
holds speed, axle motion and inertia; the system (:mod:`._inplane`) is the wheel's and the body's
coordinates plus the tread state u, integrated by Exudyn's DOPRI5 with adaptive steps. The single-point
tyre has no elasticity of its own, so its [theta_w, Omega, u] is one first-order node (fast); the ring
is an ODE2 node with the sidewall matrices plus the tread ODE1.
Forces reported (Fx, Fz) are those on the rim, what the axle measures: the contact forces plus the
unbalance for the single-point tyre, the sidewall forces for the ring.
"""
from dataclasses import dataclass, asdict, replace
import math

import exudyn as exu
import numpy as np

from ..errors import InputError
from ..models.contact import ContactLaw
from ..models.nonuniformity import Nonuniformity
from ..models.tyre_body import SinglePoint, tyre_body
from ..results import Result
from ._inplane import InPlaneSystem, block_arrays, harmonic_balance_start, place
from .steady import DEFAULT as STEADY_RULE, ORDERS as STEADY_ORDERS, point_status, steady_point, with_rule


@dataclass(frozen=True)
class SolverSettings:
    """Integration settings of the fixed-axle rig (part of every cache key)."""

    # What sets the steps (measured against rtol 1e-9 with 0.25 ms and 100 steps a period, runout and
    # 'peak' at 2-150 km/h on both rigs and tyre bodies, tests/integration/test_inplane_step_accuracy).
    # The states are resampled by angle with a cubic spline (the rigs' periodicity, resampling="cubic"):
    # linearly, even the former 1 ms / 25 a period were off by up to 8e-4 (Fx_pp at 150 km/h, ~45
    # records a revolution).
    relative_tolerance: float = 1e-6      # DOPRI5's local error per step: sets only the ring's steps
                                          # (the single point's follow the caps below); amplitudes within
                                          # 1e-4 of the reference, 1e-7 took 1.3-1.6x the ring's steps
    absolute_tolerance: float = 1e-10     # the ring's x displacement is ~1e-5 m: the floor stays below it
    steps_per_period_max: float = 20.0    # cap on the step: the period of the highest significant
                                          # excitation order / this. A cubic spline through 20 records
                                          # a period loses at most 5 (2 pi / 20)^4 / 384 = 1.3e-4 of
                                          # that order's amplitude (linear interpolation: 1.2e-2)
    steps_per_revolution_min: float = 180.0   # and a revolution / this: the records' spacing in wheel
                                          # angle sets the block-to-block scatter of the resampled forces
                                          # whatever the tolerance (single point, runout, rtol 1e-6..1e-9:
                                          # max |dFx| 7e-5 N at 9 mrad, 4e-4 N at 18, 1e-3 N at 36, 5e-3 N
                                          # at 71, alike at 10-80 km/h); 35 mrad keeps it at 2.3e-4 of Fx_pp
                                          # where Fx cancels (40 km/h, 3.6 N), under the 1e-3 tolerance
    max_step_s: float = 4e-3              # and never more than this: DOPRI5's error control resolves what a
                                          # mode is excited to (the former 1 ms cap: 4x the steps at
                                          # 2 km/h), but at the edge of its stability region the step
                                          # controller chatters: the bias-ply tyre's stiffness variation
                                          # at 3 km/h (fixed-axle-stiffness) was not periodic to 2e-3 at
                                          # an 8 or 10 ms cap (171 s simulated, Fz blocks 2 N apart) and
                                          # exact (1e-12) at 6, 5 and 4 ms; 4 ms keeps a 2x margin. The
                                          # ring's faster modes bound its own steps (~1.5 ms)

    def max_step(self, period_s: float, revolution_s: float) -> float:
        """The step cap of a run: ``period_s`` the period of the highest significant order,
        ``revolution_s`` the wheel's."""
        return min(self.max_step_s, period_s / self.steps_per_period_max, revolution_s / self.steps_per_revolution_min)

    def as_dict(self):
        return asdict(self)


@dataclass(frozen=True)
class AxleMotion:
    """Axle-height input r(t) = r_nom - z0 sin(2 pi f t) (z > 0 deflects the tyre more, eq. 4.15)."""

    z0_m: float = 0.0
    freq_hz: float = 0.0

    def r(self, r_nom: float, t: float) -> float:
        if self.z0_m == 0.0:
            return r_nom
        return r_nom - self.z0_m * math.sin(2 * math.pi * self.freq_hz * t)


class FixedAxleRig:
    """One fixed-axle operating point: tyre body, wheel inertia, speed, axle motion.

    ``body``: a :class:`~nu_exudyn.models.tyre_body.TyreBody`; None: the single-point tyre carrying
    ``law`` (the body's own law is used otherwise, ``law`` only names the tyre set then).
    """

    #: the one rule at its 0.1 % tolerance; the records are the integrator's steps, resampled by a cubic
    #: spline (SolverSettings: the steps are not made small for a linear interpolation's sake)
    periodicity = replace(STEADY_RULE, resampling="cubic")

    def __init__(self, law: ContactLaw, Iw_kgm2: float, speed_mps: float,
                 axle: AxleMotion = AxleMotion(), solver: SolverSettings = SolverSettings(), body=None):
        self.body = body if body is not None else SinglePoint(law.tyre, law=law)
        if axle.z0_m and self.body.coordinates:
            raise InputError("fixed axle", self.body.name,
                             "axle motion moves the rim under a body with own coordinates: not modelled")
        self.law = self.body.law
        self.tyre = self.law.tyre
        self.Iw = float(Iw_kgm2)
        self.V = float(speed_mps)
        self.axle = axle
        self.solver = solver
        self.r_nom = self.tyre.axle_height_m
        self.names = ("theta_w",) + self.body.coordinates
        n = len(self.names)
        M, K, D = np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n))
        M[0, 0] = self.Iw - self.body.spin_inertia_kgm2       # the rim: the body carries the rest
        self.rows = place(self.body, M, K, D, (None, None, 0), 1)
        self.contact_rows = tuple(self.rows[i] for i in self.body.contact_slots)
        self.system = InPlaneSystem(M, K, D, self._forces)

    def _forces(self, t, q, q_t, u):
        ix, iz, ith = self.contact_rows
        vx = self.V + q_t[ix] if ix is not None else self.V
        r = self.axle.r(self.r_nom, t) + (q[iz] if iz is not None else 0.0)
        Fx, Fz, dudt, My = self.body.contact(q[ith], q_t[ith], vx, r, u)
        f = [0.0] * len(self.names)
        if ix is not None:
            f[ix] += Fx
        if iz is not None:
            f[iz] += Fz
        f[ith] += My
        return f, dudt

    def run(self, t_end: float, x0, period_s: float) -> Result:
        """Integrate from state x0 = [coordinates, their rates, u] over [0, t_end]; record every step."""
        s, V = self.solver, self.V
        t, q, v, u = self.system.run(t_end, x0, s.max_step(period_s, 2 * math.pi * self.law.re0_m / V), s,
                                     f"fixed axle ({self.body.name}), V = {V:.3f} m/s")
        states = {**{k: q[i] for i, k in enumerate(self.names)}, **{k + "_t": v[i] for i, k in enumerate(self.names)},
                  "u": u, "r": np.array([self.axle.r(self.r_nom, ti_) for ti_ in t])}
        ith = self.contact_rows[2]
        contact = self._contact_arrays(states)
        units = {k: ("rad" if k.startswith("theta") or k.endswith("rot") else "m") for k in self.names}
        units.update({k + "_t": units[k] + "/s" for k in self.names})
        return Result(
            channels={"time": t, **states, "phi": q[ith], "Omega": v[ith], **self.output_channels(states),
                      "Fx_contact": contact[0], "Fz_contact": contact[1]},
            units={"time": "s", **units, "phi": "rad", "Omega": "rad/s", "u": "m", "r": "m", "Fx": "N", "Fz": "N",
                   "Fx_contact": "N", "Fz_contact": "N"},
            meta={"rig": "fixed_axle", "tyre_model": self.body.name, "tyre": self.tyre.name,
                  "tyre_hash": self.tyre.content_hash, "speed_mps": V, "Iw_kgm2": self.Iw,
                  "axle": asdict(self.axle), "solver": s.as_dict(), "exudyn": exu.__version__,
                  "steps": int(len(t) - 1),
                  "final_state": [float(x[-1]) for x in (*q, *v)] + [float(u[-1])]})

    @property
    def state_channels(self):
        # phi, Omega: the contact body's angle and spin rate (duplicates of its coordinate), kept for
        # code that reads them by those names whatever the body
        return self.names + tuple(k + "_t" for k in self.names) + ("phi", "Omega", "u", "r")

    output_units = {"Fx": "N", "Fz": "N"}

    def _block(self, states):
        q = [states[k] for k in self.names]
        return block_arrays(self.rows, q, [states[k + "_t"] for k in self.names])

    def _contact_state(self, states):
        """(phi, Omega, vx, r, u) arrays of the contact body."""
        ix, iz, ith = (self.names[i] if i is not None else None for i in self.contact_rows)
        vx = self.V + (states[ix + "_t"] if ix else 0.0)
        r = states["r"] + (states[iz] if iz else 0.0)
        return states[ith], states[ith + "_t"], vx, r, states["u"]

    def _contact_arrays(self, states):
        return self.body.contact_arrays(*self._contact_state(states))

    def output_channels(self, states: dict) -> dict:
        """Forces on the rim (what the axle measures), from state arrays."""
        return dict(zip(("Fx", "Fz"), self.rim_forces(states)))

    def contact_fz(self, states: dict):
        """Road-on-tyre radial force (no unbalance): zero where the tyre has left the road."""
        return self.law.evaluate(*self._contact_state(states))["Fz_N"]

    def rim_forces(self, states: dict):
        """Forces on the rim from state arrays: for the single-point tyre the contact forces plus the
        unbalance's centrifugal force (the axle holds both), for the ring the sidewall forces."""
        qb, vb = self._block(states)
        return self.body.rim_force(qb, vb, *self._contact_arrays(states))

    def start(self):
        """Initial state, the time its residual transient needs, Omega0."""
        if not self.body.coordinates:
            # the linearised fixed axle (models.linear) is the rim-only system: start on its periodic
            # solution, so that little transient is left
            lin, x0 = _linear_start(self.law, self.Iw, self.V, self.axle)
            return x0, SETTLE_FACTOR / lin.slowest_decay_rate, lin.Omega0
        # the body's static position under Fz0, free rolling (the uniform tyre's equilibrium), plus the
        # linearised rig's periodic response to the non-uniformity (harmonic balance, as the quarter
        # car's start); then, as for the single point, wait until 1 % of what the linearisation leaves
        # is left, over the body's slowest modes and the wheel-tread mode (V / 2 sigma of the whole
        # tyre). From the static state alone the first window missed the tolerance at 4-40 km/h
        # (runout, 'peak' at 10) and was extended, 3x the simulated time: 59.6 s against 42.4 s on
        # runout and 'peak' at 2-150 km/h
        Om0 = self.V / self.law.re0_m
        q_own, v_own = self.body.static_state(self.tyre.Fz0_N, Om0)
        x0 = [0.0, *q_own, Om0, *v_own, 0.0]
        if not self.law.nonuniformity.is_uniform:
            uniform = FixedAxleRig(self.law, self.Iw, self.V, solver=self.solver,
                                   body=type(self.body)(self.tyre, Nonuniformity()))
            x0 = harmonic_balance_start(self.system, uniform.system, x0, Om0)
        rates = self.body.decay_rates() + [self.V / (2 * self.tyre.sigma_kappa_m)]
        return x0, SETTLE_FACTOR / min(rates), Om0

    def body_frequencies_fixed_rim_hz(self) -> np.ndarray:
        """In-plane natural frequencies of the tyre body on a fixed (non-rotating) rim, no road contact,
        from Exudyn's ODE2 eigenvalue analysis (rim spin coordinate constrained); none for a body
        without coordinates."""
        if not self.body.coordinates:
            return np.array([])
        mbs, _ = self.system.build([0.0] * (2 * len(self.names) + 1), with_contact=False)
        values, _ = mbs.ComputeODE2Eigenvalues(constrainedCoordinates=[0], convert2Frequencies=True)
        return np.sort(np.asarray(values))


# ---- operating points ----------------------------------------------------------------------------

# the one periodicity rule lives in .steady; these names stay for the scripts and benches that read them
PERIODIC_TOL = STEADY_RULE.tolerance       # max change between the last two revolutions, relative to peak-to-peak
FORCE_FLOOR_N = STEADY_RULE.force_floor_N  # below this peak-to-peak a signal counts as flat for the periodicity test
SETTLE_FACTOR = math.log(100.0)   # starting from the linear periodic state, wait until 1 % is left
MAX_EXTENSIONS = STEADY_RULE.max_extensions
ORDERS = STEADY_ORDERS


def _linear_start(law: ContactLaw, Iw: float, V: float, axle: AxleMotion):
    """Initial [phi, Omega, u] on the linear periodic solution, so that little transient is left."""
    from ..models.linear import linearise_fixed_axle, linear_periodic_state
    lin = linearise_fixed_axle(law, V, Iw)
    return lin, linear_periodic_state(lin, law.nonuniformity, axle.z0_m, axle.freq_hz)


def make_rig(law: ContactLaw, Iw_kgm2: float, speed_mps: float, tyre_model: str = "single_point",
             solver: SolverSettings = SolverSettings()):
    """The fixed-axle rig for a tyre body by name (models.tyre_body.TYRE_MODELS), built from
    ``law.tyre`` and ``law.nonuniformity``."""
    body = tyre_body(tyre_model, law.tyre, law.nonuniformity)
    return FixedAxleRig(body.law, Iw_kgm2, speed_mps, solver=solver, body=body)


def steady_rolling(law: ContactLaw, Iw_kgm2: float, speed_mps: float,
                   solver: SolverSettings = SolverSettings(), n_rev: int = 2,
                   tyre_model: str = "single_point") -> dict:
    """Roll at constant speed until periodic; forces on the rim over whole revolutions.

    Returns scalars: Fx_pp_N, Fz_pp_N, Fx_h{n}_N / Fz_h{n}_N (amplitude of order n),
    their phases, Fz_mean_N, periodicity error, simulated time, steps.
    For ``tyre_model="rigid_ring"`` the ring is built from ``law.tyre`` and ``law.nonuniformity``.
    """
    if not speed_mps > 0:
        raise ValueError(f"speed must be > 0 m/s, got {speed_mps}")
    return steady_state(make_rig(law, Iw_kgm2, speed_mps, tyre_model, solver), n_rev)


def steady_state(rig, n_rev: int = 2) -> dict:
    """Run any rig (the protocol of :mod:`.steady`) until two revolutions repeat.

    Returns the peak-to-peak, mean and harmonics of every output ``rig.output_channels`` gives over
    the last revolution, the periodicity error reached, ``converged``, simulated time and steps.
    """
    return steady_point(rig, with_rule(rig, n_rev=n_rev)).scalars(ORDERS)


def axle_excitation(law: ContactLaw, Iw_kgm2: float, speed_mps: float, z0_m: float, freq_hz: float,
                    solver: SolverSettings = SolverSettings()) -> dict:
    """Sinusoidal axle-height motion z0 sin(2 pi f t) at constant speed; Fx at the excitation frequency.

    The one steady state of :mod:`.steady`, periodic in time with the excitation period: two blocks of
    n_fit whole periods (at least 4 and 0.1 s) compared by the rule. Returns gain_N_per_m = |Fx~|/z0
    (order 1 of the last block), its phase against sin(2 pi f t), the periodicity error reached and
    ``converged``.
    """
    if not speed_mps > 0 or not freq_hz > 0 or not z0_m > 0:
        raise ValueError("speed, frequency and amplitude must be > 0")
    rig = FixedAxleRig(law, Iw_kgm2, speed_mps, axle=AxleMotion(z0_m=z0_m, freq_hz=freq_hz), solver=solver)
    T = 1.0 / freq_hz
    n_fit = max(4, int(math.ceil(0.1 / T)))
    st = steady_point(rig, with_rule(rig, excitation_period_s=T, n_rev=2 * n_fit, checked=("Fx",)))
    X = st.phasors("Fx", (1,))[0]
    ok = bool(st.converged)
    return {"gain_N_per_m": float(abs(X)) / z0_m, "phase_rad": float(np.angle(X)),
            "periodicity_error": st.periodicity_error, "periodicity_tolerance": st.tolerance, "converged": ok,
            "periodic": ok, "steps": st.steps, **point_status(st.periodicity_error, st.tolerance)}
