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
import exudyn.solver
from exudyn.itemInterface import NodeGenericODE1, ObjectGenericODE1, SensorNode
import numpy as np

from ..analysis.periodic import revolutions, peak_to_peak, harmonics, periodicity_error, sine_fit
from ..models.contact import ContactLaw
from ..results import Result

# Recording every step into a sensor allocates once per step; Exudyn then prints a "memory allocations"
# hint on long runs. We record on purpose (the analysis resamples by angle), so the hint is noise.
exudyn.solver.solverCheckMemoryAllocationsThreshold = 10**15


@dataclass(frozen=True)
class SolverSettings:
    """Integration settings of the fixed-axle rig (part of every cache key)."""

    relative_tolerance: float = 1e-7
    absolute_tolerance: float = 1e-10
    steps_per_period_max: float = 100.0   # cap on the step: a period of excitation / this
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
        h_max = min(s.max_step_s, period_s / s.steps_per_period_max)
        ss = exu.SimulationSettings()
        ti = ss.timeIntegration
        ti.endTime = t_end
        ti.numberOfSteps = max(1, int(math.ceil(t_end / h_max)))
        ti.automaticStepSize = True
        ti.relativeTolerance = s.relative_tolerance
        ti.absoluteTolerance = s.absolute_tolerance
        ti.verboseMode = 0
        ss.solution.file.write = False
        ss.solution.sensors.writePeriod = 0.0
        ok = mbs.SolveDynamic(ss, solverType=exu.DynamicSolverType.DOPRI5)
        if not ok:
            raise RuntimeError(f"Exudyn DOPRI5 failed at V = {V:.3f} m/s")
        data = mbs.GetSensorStoredData(sensor)
        t, phi, Om, u = data[:, 0], data[:, 1], data[:, 2], data[:, 3]
        r = np.array([axle.r(r_nom, ti_) for ti_ in t])
        forces = law.evaluate(phi, Om, V, r, u)
        # forces on the rim: the contact forces plus the unbalance's centrifugal force (the axle holds both)
        ux, uz = law.nonuniformity.unbalance_force(phi, Om)
        return Result(
            channels={"time": t, "phi": phi, "Omega": Om, "u": u, "r": r,
                      "Fx": forces["Fx_N"] + ux, "Fz": forces["Fz_N"] + uz, "My": forces["My_Nm"]},
            units={"time": "s", "phi": "rad", "Omega": "rad/s", "u": "m", "r": "m",
                   "Fx": "N", "Fz": "N", "My": "N m"},
            meta={"rig": "fixed_axle", "tyre": law.tyre.name, "tyre_hash": law.tyre.content_hash,
                  "speed_mps": V, "Iw_kgm2": Iw, "axle": asdict(axle), "solver": s.as_dict(),
                  "exudyn": exu.__version__, "steps": int(len(t) - 1)})


# ---- operating points ----------------------------------------------------------------------------

PERIODIC_TOL = 1e-3       # max change between the last two revolutions, relative to peak-to-peak
FORCE_FLOOR_N = 1.0       # below this peak-to-peak a signal counts as flat for the periodicity test
SETTLE_FACTOR = math.log(100.0)   # starting from the linear periodic state, wait until 1 % is left
MAX_EXTENSIONS = 4
ORDERS = (1, 2, 3, 4)


def _linear_start(law: ContactLaw, Iw: float, V: float, axle: AxleMotion):
    """Initial [phi, Omega, u] on the linear periodic solution, so that little transient is left."""
    from ..models.linear import linearise_fixed_axle, runout_input, effective_radius_input, AXLE_INPUT
    lin = linearise_fixed_axle(law, V, Iw)
    x = np.zeros(2, complex)
    n = law.nonuniformity
    for h in n.runout.series():
        w = runout_input(h.order, h.amplitude_m * np.exp(1j * h.phase_rad))
        x += lin.state(h.order * lin.Omega0, w)
    if n.re_var_m:
        x += lin.state(lin.Omega0, effective_radius_input(n.re_var_m * np.exp(1j * n.re_var_phase_rad)))
    if axle.z0_m:
        x += lin.state(2 * math.pi * axle.freq_hz, AXLE_INPUT * axle.z0_m)
    return lin, [0.0, lin.Omega0 + x[0].imag, x[1].imag]


def steady_rolling(law: ContactLaw, Iw_kgm2: float, speed_mps: float,
                   solver: SolverSettings = SolverSettings(), n_rev: int = 2) -> dict:
    """Roll at constant speed until periodic; forces over whole revolutions.

    Returns scalars: Fx_pp_N, Fz_pp_N, Fx_h{n}_N / Fz_h{n}_N (amplitude of order n),
    their phases, Fz_mean_N, periodicity error, simulated time, steps.
    """
    if not speed_mps > 0:
        raise ValueError(f"speed must be > 0 m/s, got {speed_mps}")
    rig = FixedAxleRig(law, Iw_kgm2, speed_mps, solver=solver)
    lin, x0 = _linear_start(law, Iw_kgm2, speed_mps, AxleMotion())
    T = 2 * math.pi / lin.Omega0
    t_run = SETTLE_FACTOR / lin.slowest_decay_rate + (n_rev + 0.05) * T
    sim_time, steps = 0.0, 0
    for _ in range(MAX_EXTENSIONS + 1):
        res = rig.run(t_run, x0, T)
        sim_time += t_run
        steps += res.meta["steps"]
        revs = {k: revolutions(res["phi"], res[k], n_rev) for k in ("Fx", "Fz")}
        err = max(periodicity_error(revs[k], FORCE_FLOOR_N) for k in revs)
        if err <= PERIODIC_TOL:
            break
        x0 = [res["phi"][-1], res["Omega"][-1], res["u"][-1]]
        t_run *= 2
    out = {"Fx_pp_N": peak_to_peak(revs["Fx"]), "Fz_pp_N": peak_to_peak(revs["Fz"]),
           "Fz_mean_N": float(revs["Fz"][-1].mean()), "Fx_mean_N": float(revs["Fx"][-1].mean())}
    for k in ("Fx", "Fz"):
        for n, (amp, ph) in harmonics(revs[k], ORDERS).items():
            out[f"{k}_h{n}_N"] = amp
            out[f"{k}_h{n}_phase_rad"] = ph
    out.update({"periodicity_error": err, "periodic": err <= PERIODIC_TOL,
                "simulated_s": sim_time, "steps": steps})
    return out


def axle_excitation(law: ContactLaw, Iw_kgm2: float, speed_mps: float, z0_m: float, freq_hz: float,
                    solver: SolverSettings = SolverSettings()) -> dict:
    """Sinusoidal axle-height motion z0 sin(2 pi f t) at constant speed; Fx at the excitation frequency.

    Returns gain_N_per_m = |Fx~|/z0, its phase, and the periodicity check between successive periods.
    """
    if not speed_mps > 0 or not freq_hz > 0 or not z0_m > 0:
        raise ValueError("speed, frequency and amplitude must be > 0")
    axle = AxleMotion(z0_m=z0_m, freq_hz=freq_hz)
    rig = FixedAxleRig(law, Iw_kgm2, speed_mps, axle=axle, solver=solver)
    lin, x0 = _linear_start(law, Iw_kgm2, speed_mps, axle)
    omega = 2 * math.pi * freq_hz
    T = 1.0 / freq_hz
    n_fit = max(4, int(math.ceil(0.1 / T)))
    settle = SETTLE_FACTOR / lin.slowest_decay_rate
    # whole periods only: the axle input restarts at t = 0 of the run, so the run length is a multiple of T
    t_run = math.ceil((settle + 2 * n_fit * T) / T) * T
    for _ in range(MAX_EXTENSIONS + 1):
        res = rig.run(t_run, x0, T)
        t, fx = res["time"], res["Fx"]
        X = sine_fit(t, fx, omega, n_fit)
        X_prev = sine_fit(t[t <= t[-1] - n_fit * T + 1e-12], fx[t <= t[-1] - n_fit * T + 1e-12], omega, n_fit)
        err = abs(X - X_prev) / max(abs(X), 1e-9)
        if err <= PERIODIC_TOL:
            break
        t_run *= 2
    return {"gain_N_per_m": abs(X) / z0_m, "phase_rad": float(np.angle(X)),
            "periodicity_error": float(err), "periodic": err <= PERIODIC_TOL, "steps": res.meta["steps"]}
