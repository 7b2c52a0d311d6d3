"""Fixed-axle uniformity rig in Exudyn (thesis Figs. 4.8, 5.1).

The rim sits at a prescribed axle height r(t) and moves forward at constant speed V; the wheel is free
to spin (one rotational DOF, inertia Iw) and carries the single-point non-uniform tyre. The three
states [phi, Omega, u] — wheel angle, spin speed and the tyre's longitudinal deflection — are one
Exudyn ``NodeGenericODE1`` integrated by Exudyn's DOPRI5 solver with adaptive steps; the contact law
enters through the ``ObjectGenericODE1`` right-hand-side user function. (An ODE1 form because the
explicit solvers are ~4x faster here than an ODE2 wheel coupled to an ODE1 tyre state, and no joint is
needed on a fixed axle.)
"""
from dataclasses import dataclass, asdict
import math

import exudyn as exu
from exudyn.itemInterface import NodeGenericODE1, ObjectGenericODE1, SensorNode
import numpy as np

from ..models.contact import ContactLaw
from ..results import Result
from ._solve import solve_dopri5
from .steady import DEFAULT as STEADY_RULE, ORDERS as STEADY_ORDERS, steady_point, with_rule


@dataclass(frozen=True)
class SolverSettings:
    """Integration settings of the fixed-axle rig (part of every cache key)."""

    relative_tolerance: float = 1e-7
    absolute_tolerance: float = 1e-10
    steps_per_period_max: float = 25.0    # cap on the step: the period of the highest significant
                                          # excitation order / this (states are resampled by angle)
    max_step_s: float = 1e-3              # and never more than this (resolves the ~50 Hz wheel mode)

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
    """One fixed-axle operating point: tyre law, wheel inertia, speed, axle motion."""

    def __init__(self, law: ContactLaw, Iw_kgm2: float, speed_mps: float,
                 axle: AxleMotion = AxleMotion(), solver: SolverSettings = SolverSettings()):
        self.law = law
        self.Iw = float(Iw_kgm2)
        self.V = float(speed_mps)
        self.axle = axle
        self.solver = solver
        self.r_nom = law.tyre.axle_height_m

    def run(self, t_end: float, x0, period_s: float) -> Result:
        """Integrate from state x0 = [phi, Omega, u] over [0, t_end]; record every step."""
        law, Iw, V, axle, r_nom = self.law, self.Iw, self.V, self.axle, self.r_nom

        def rhs(mbs, t, itemNumber, q):
            Fx, Fz, dudt, My = law(q[0], q[1], V, axle.r(r_nom, t), q[2])
            return [q[1], My / Iw, dudt]

        SC = exu.SystemContainer()
        mbs = SC.AddSystem()
        node = mbs.AddNode(NodeGenericODE1(referenceCoordinates=[0.0, 0.0, 0.0],
                                           initialCoordinates=[float(v) for v in x0],
                                           numberOfODE1Coordinates=3))
        mbs.AddObject(ObjectGenericODE1(nodeNumbers=[node], rhsUserFunction=rhs))
        sensor = mbs.AddSensor(SensorNode(nodeNumber=node, outputVariableType=exu.OutputVariableType.Coordinates,
                                          storeInternal=True, writeToFile=False))
        mbs.Assemble()

        s = self.solver
        solve_dopri5(mbs, t_end, min(s.max_step_s, period_s / s.steps_per_period_max), s, f"fixed axle, V = {V:.3f} m/s")
        data = mbs.GetSensorStoredData(sensor)
        t, phi, Om, u = data[:, 0], data[:, 1], data[:, 2], data[:, 3]
        r = np.array([axle.r(r_nom, ti_) for ti_ in t])
        states = {"phi": phi, "Omega": Om, "u": u, "r": r}
        Fx, Fz = self.rim_forces(states)
        return Result(
            channels={"time": t, **states, "Fx": Fx, "Fz": Fz},
            units={"time": "s", "phi": "rad", "Omega": "rad/s", "u": "m", "r": "m", "Fx": "N", "Fz": "N"},
            meta={"rig": "fixed_axle", "tyre": law.tyre.name, "tyre_hash": law.tyre.content_hash,
                  "speed_mps": V, "Iw_kgm2": Iw, "axle": asdict(axle), "solver": s.as_dict(),
                  "exudyn": exu.__version__, "steps": int(len(t) - 1),
                  "final_state": [float(phi[-1]), float(Om[-1]), float(u[-1])]})

    state_channels = ("phi", "Omega", "u", "r")
    output_units = {"Fx": "N", "Fz": "N"}

    def output_channels(self, states: dict) -> dict:
        return dict(zip(("Fx", "Fz"), self.rim_forces(states)))

    def contact_fz(self, states: dict):
        """Road-on-tyre radial force (no unbalance): zero where the tyre has left the road."""
        return self.law.evaluate(states["phi"], states["Omega"], self.V, states["r"], states["u"])["Fz_N"]

    def rim_forces(self, states: dict):
        """Forces on the rim from state arrays: the contact forces plus the unbalance's centrifugal force
        (the axle holds both)."""
        law = self.law
        f = law.evaluate(states["phi"], states["Omega"], self.V, states["r"], states["u"])
        ux, uz = law.nonuniformity.body_load(states["phi"], states["Omega"])
        return f["Fx_N"] + ux, f["Fz_N"] + uz

    def start(self):
        """Initial state on the linear periodic solution, the time its residual transient needs, Omega0."""
        lin, x0 = _linear_start(self.law, self.Iw, self.V, self.axle)
        return x0, SETTLE_FACTOR / lin.slowest_decay_rate, lin.Omega0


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
    """The fixed-axle rig for a tyre body: ``single_point`` (thesis) or ``rigid_ring``."""
    from ..models.tyre_body import check_tyre_model
    if check_tyre_model(tyre_model) == "rigid_ring":
        from .fixed_axle_ring import RingFixedAxleRig
        return RingFixedAxleRig(law.tyre, law.nonuniformity, Iw_kgm2, speed_mps, solver=solver)
    return FixedAxleRig(law, Iw_kgm2, speed_mps, solver=solver)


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
            "periodicity_error": st.periodicity_error, "converged": ok, "periodic": ok, "steps": st.steps}
