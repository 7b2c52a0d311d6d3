"""The full car driving straight at constant speed with a non-uniform tyre (chapter 5, full-vehicle rows).

:func:`straight_run` runs :class:`~nu_exudyn.vehicle.rolling_car.RollingCar` with the non-uniform tyre
on the front-left wheel (uniform tyres elsewhere, cruise control holding the speed, steering wheel held)
through the one periodic steady state of every rig (:mod:`.steady`, via :class:`StraightRunRig`), then
reports the last whole revolutions of the front-left wheel: the force the wheel puts on its hub (x
forward, z up, world axes; the thesis's "force at the wheel-hub revolute joint"), the chassis CoG
accelerations and the steering rack's lateral acceleration relative to the chassis. Amplitudes are half
the peak-to-peak of the wheel-periodic part (as the chapter-5 rows of the other models), with harmonics
1-4 of wheel rotation beside them.

**The periodic state is solved, not waited for** (issue 15; ``method="solve"``, the default):

1. the uniform car's rolling equilibrium at the speed (same case, tyre set and front-left tyre body, no
   non-uniformity; :func:`rolling_equilibrium`): the car settled for :data:`EQUILIBRIUM_SETTLE_S` from
   its standstill equilibrium with every body set to the speed, then polished by reduced-rank
   extrapolation over short runs (:func:`_settle_and_polish`: the slow cruise, pitch and longitudinal
   tyre-loop transients removed, not waited for). It is a steady state (a relative equilibrium: the
   car's lateral CoG offset makes it turn by ~1e-3 rad/s, which does not change the wheel loads), shared
   by every non-uniformity, phase and profile at that speed: once per process, and once across processes
   and runs in the cache folder (:mod:`.equilibrium_store`, keyed by every file and the code it reads);
2. each point starts on the frequency-domain twin's periodic solution (:mod:`.full_vehicle_start`): the
   linear car's order response at the start's wheel angle laid onto that equilibrium and projected onto
   the constraints, then one Newton (shooting) step of the revolution map with the twin's monodromy
   matrix as its Jacobian (:data:`SHOOTING_STEPS`; the revolution it costs is counted in the point's
   ``simulated_s``). What is left is the twin's error (nonlinearity, the cruise loop it lacks). The twin
   linearises the single-point tyre; a car with the rigid ring on the front left starts from the same
   twin's solution mapped onto its coordinates node by node (``full_vehicle_start.TwinMap``: the ring
   follows the rim, far below its ~80 Hz modes, deflected by the twin's contact force), without the
   shooting step (:data:`BODY_SHOOTING_STEPS`). Measured on the ring car (0.9 mm runout; revolutions /
   simulated s / CPU s, equilibrium start against the ring's twin start; amplitudes within 0.92 %, mostly
   0.3 %): 2 km/h 4 / 14.1 / 69 against 3 / 10.6 / 58, 5 km/h 9 / 12.7 / 64 against 4 / 5.6 / 27,
   8 km/h 8 / 7.0 / 30 against 3 / 2.6 / 12, 10 km/h 5 / 3.5 / 13 against 3 / 2.1 / 9,
   20 km/h 7 / 2.5 / 7.3 against 5 / 1.8 / 6.3, 30 km/h 8 against 7, 50 and 80 km/h 7 both, 150 km/h 9
   against 7; stiffness variation at 20 and 80 km/h 7 and 8 against 5 and 7, the 'peak' profile at 20
   and 80 km/h 4 and 5 against 4 and 4 (CPU over these nine runout speeds 192 s against 121 s).
   ``start="equilibrium"`` (the earlier start) is kept for comparison;
3. :func:`~.steady.steady_point` in solve mode runs one revolution at a time (the car can continue a
   run), applies the rule to the last two revolutions, and every few revolutions that miss it jumps the
   state by reduced-rank extrapolation of the revolution map (:class:`CarStateMap`: the ODE2 coordinates
   with positions relative to the chassis and without the spin angles, which are cyclic, all velocities,
   the slip states and the cruise integrator; a jump is projected onto the constraints) — see
   :mod:`.steady`;
4. the window is two revolutions, compared without trend removal: a periodic state needs none, and the
   rule is the one of every rig, at :data:`PERIODIC_TOL` = 1 %; a point that misses it within
   ``max_revolutions`` is reported failed with the error it reached.

Why not a full Newton or harmonic balance on the nonlinear car: its state has ~160 coordinates plus
velocities and slip states, and the time integration is the only evaluator of its equations (staggered
tyres in Python, constraints), so an exact Jacobian costs hundreds of revolutions; the twin gives an
approximate one for free, and what it misses lives in a few slow modes, which step 3 removes. Measured
(bench/bench_full_vehicle_ch5.py): at 80 km/h the point takes 4 revolutions (1 shooting + 3), at 10 km/h
also 4, where the first check after the shot misses 1 % on hub Fx (1.2 %: orders 2-3 and the
wheel-hop band, the nonlinear car's own content that the linear twin does not predict).

**The step from the physics** (:func:`car_step`): at most 2 ms, at least :data:`STEPS_PER_ORDER`
(:data:`BODY_STEPS_PER_ORDER` where it excites a tyre body's own modes) steps in the period of the highest significant order of the profile (``steady.significant_order``: a
'peak' bump has ~21 orders, 460 Hz at 150 km/h) and :data:`STEPS_PER_MODE` in the period of the highest
mode of interest (wheel hop ~15 Hz; the rigid ring's in-plane modes when the ring is on the car and the
excitation reaches them, :data:`MODE_REACH`), and
:data:`STEPS_PER_LAG` in the tyre's lag time sigma / V (the staggered slip states are first order in
h V / sigma: at 150 km/h a 1 ms step moved the amplitudes by more than 2 % when halved), and a tyre body's
own staggering bound over :data:`STAGGER_MARGIN` (:func:`body_step`; neither body has one now). The
tyre's Fx is staggered but its dependence on the end-of-step spin rate and wheel-centre speed is
implicit (vehicle.rolling), so the spin / slip loops set no bound: the single-point car at 1, 2 and
5 km/h and the ring car at 1 and 5 km/h roll stably at 1 ms (the ring's at 2.5 ms too). The fully
staggered update needed h <= (V / sigma) / 2e4 for the wheel (0.49 ms at 5 km/h, 0.1 ms at 1 km/h) and
the ring's own bound (0.16 ms at 5 km/h, 0.25 ms at 20 km/h); now the ring car steps as the single-point
one wherever its modes are not excited (2 ms up to the lag rule for runout), else at its mode rule's
0.625 ms. The uniform rolling equilibrium is settled at :func:`body_step` too (2 ms, the cap):
at 1 ms the fully staggered ring's mode grew at 36 1/s at 20 km/h and reversed the ring's spin within
the settling (issue 15 item 5), which no extrapolation recovers.

``method="settle"`` keeps the earlier settle-and-window run (4 s of settling from the standstill car at
the speed, a window of at least 2 s split into synchronously averaged halves after a joint trend
removal, a 1 ms step) for comparison (bench/bench_full_vehicle_ch5.py); it is judged by the same rule.
"""
import math

import numpy as np

from ..analysis.periodic import periodicity_error
from ..results import Result
from .full_vehicle_start import (TwinMap, _preload, onto_constraints, periodic_start, shooting_step, twin_applies,
                                 twin_at_speed, twin_car)
from .steady import ORDERS, Periodicity, rre, significant_order, steady_point

SETTLE_S = 4.0              # method="settle": settling from the standstill car set to the speed
EQUILIBRIUM_SETTLE_S = 0.5  # solve: settling of the uniform rolling equilibrium before its polish
POLISH_ROUNDS = 3           # the equilibrium's extrapolation rounds (see _settle_and_polish)
POLISH_CHUNKS = 6           # runs per round (RRE over 6 differences: the few slow modes the settling left)
POLISH_CHUNK_S = 0.1        # [s] a run of the polish (the uniform car is stationary: any length is a period)
MIN_WINDOW_S = 2.0          # method="settle" only
N_REV = 2
PERIODIC_TOL = 0.01         # the one tolerance of the car's points (issue 15): 1 % of peak-to-peak
FORCE_FLOOR_N = 5.0         # below this peak-to-peak a hub force counts as flat for the rule: the car's
                            # own hub forces carry a non-periodic ~0.3 N peak-to-peak at 10 km/h (the
                            # lightly damped longitudinal tyre loop), so 1 % of 1 N is below what the car
                            # resolves (stiffness variation at 10 km/h: Fx 0.56 N peak-to-peak)
SOLVE_EVERY = 5             # revolutions that miss the tolerance before an extrapolation jump
MAX_REVOLUTIONS = 40
MAX_EXTENSIONS = 1          # method="settle": one continuation, twice as long
MAX_STEP_S = 2e-3           # the cap of the step from the physics (car_step): below ~30 km/h neither the orders,
                            # the wheel hop (20 steps: 3.3 ms) nor the lag time bind, and 2 ms against 1 ms moved
                            # hub Fx / Fz amplitudes by 0.0 / 0.24 % at 5 km/h, 0.04 / 0.02 % at 10 km/h and
                            # 0.09 / 0.11 % at 20 km/h (0.9 mm runout; 'peak' at 5 km/h 0.06 / 0.09 %; ring at
                            # 10 km/h 0.05 / 0.02 %) at half the steps; the manoeuvres' STEP_S is 2 ms too
SETTLE_STEP_S = 1e-3        # the step of a settling whose end state is used as it is (the released steering
                            # wheel's start, method="settle"). The uniform rolling equilibrium is polished to its
                            # fixed point, which does not depend on the step (a stationary state of the implicit
                            # step and the exact lag update): it settles at body_step (the cap, 2 ms), measured
                            # against 1 ms: the next runout point's hub amplitudes equal to 5 digits at 5, 20 and
                            # 150 km/h on both tyre bodies, at 60-75 % of the CPU
NEWTON_TOLERANCE = 1e-5     # the car's runs: Newton's residual reduction in a step (Exudyn's relative tolerance;
                            # RollingCar's default 1e-8): ~2 iterations a step instead of 3.5 with the modified
                            # Newton's kept Jacobian, the hub Fz/Fx amplitudes moved by < 1e-4 relative at 10, 80
                            # and 150 km/h (bench/bench_full_vehicle_step.py), far below the step's own error
SPIN_TOL = 0.25             # the equilibrium's front-left spin rate within this of V / re0, else no rolling
STEPS_PER_ORDER = 16        # steps in the period of the highest significant order: the contact's quasi-static
                            # response to it (measured, 'peak', order 21, single point: halving the step from 16
                            # moved hub Fx / Fz by 0.08 / 0.09 % at 80 km/h and 0.09 / 0.07 % at 150 km/h; 16
                            # against 25 steps: -0.07 / -0.11 %)
BODY_STEPS_PER_ORDER = 25   # where the excitation reaches a tyre body's own modes (MODE_REACH) the body's response
                            # to that order is dynamic: the rigid ring at 80 km/h ('peak') moved hub Fx by 1.5 %
                            # when 16 steps were halved, against 25 steps' -1.1 %
STEPS_PER_MODE = 20         # steps in the period of the highest mode of interest
STAGGER_MARGIN = 2.0        # a tyre body's own staggering limit (TyreBody.stagger_limit_s, its neutral step)
                            # over this (none of the bodies has one since Fx's spin and speed dependence is
                            # implicit; the fully staggered wheel's rule sat twice below its neutral step)
STEPS_PER_LAG = 8           # steps in the tyre's lag time sigma / V (the staggered slip update is first
                            # order in h V / sigma: at 150 km/h 1 ms moved the amplitudes by > 2 % on halving)
WHEEL_HOP_HZ = 15.0         # the car's wheel hop (eigen-analysis: 12-15 Hz)
MODE_REACH = 0.5            # a tyre body's own modes (the rigid ring's ~80 Hz) set the step only when the
                            # highest excited frequency (highest significant order x wheel frequency) reaches
                            # this share of them: the periodic steady state holds only the excited
                            # frequencies, which the order rule resolves; an unexcited mode only has to decay,
                            # which the implicit integrator does at any step. Measured (0.9 mm runout, ring
                            # car): 1 ms against the mode rule's 0.625 ms moved hub Fx / Fz amplitudes by
                            # 0.02 / 0.01 % at 10 km/h, 0 / 0.1 % at 5 km/h, 0.6 / 0.002 % at 40 km/h
                            # ('harmonic' at 20 km/h: 0.02 / 0.04 %), at a third of the CPU
METHODS = ("solve", "settle")
SHOOTING_STEPS = 1          # twin start: Newton steps of the revolution map with the twin's Jacobian
BODY_SHOOTING_STEPS = 0     # the same on a car with a tyre body of its own (the rigid ring): none. The twin's
                            # Jacobian is the single-point car's, and P(z) - z holds the ring car's own
                            # departure from the twin's periodic state (hub Fx +13 % at 150 km/h), which the
                            # step takes for a transient: measured (0.9 mm runout) 14 revolutions at 150 km/h
                            # against 7 without, 4 against 3 at 2, 8 and 10 km/h, 4 both at 5 km/h (the
                            # costly speeds: 152 s of CPU over nine speeds against 121 s); it saved 1-3 of
                            # the short revolutions at 20-80 km/h
STARTS = ("twin", "equilibrium")   # solve: the twin's periodic solution on the equilibrium, or the equilibrium
#: channel of the RollingCar Result -> column stem and unit of the study
CHANNELS = {"hub_Fx_N": ("Fx", "N"), "hub_Fz_N": ("Fz", "N"), "hub_Fy_N": ("Fy", "N"),
            "ax_mps2": ("ax", "mps2"), "ay_mps2": ("ay", "mps2"), "az_mps2": ("az", "mps2"),
            "rack_ay_rel_mps2": ("rack_ay_rel", "mps2")}


def lane_keeper(car, speed_mps, t_end_s):
    """A driver holding the start line (pure pursuit, 1.5 s preview): the car's own asymmetry (the
    lateral CoG offset its corner weights imply) would otherwise make it drift and yaw slowly, which
    modulates the wheel loads at a frequency that is not a wheel order. ``steer(t, state)`` takes the
    time since the driver started (a continued run passes its own time plus what went before)."""
    from ..driver.controllers import PathFollower, PurePursuit
    from ..driver.paths import Polyline
    g = car.vehicle.global_
    b = g.wheelbase_m + car.vehicle.mass_case(car.case).body_cog_m[0]      # CoG to rear axle (x < 0)
    follower = PathFollower(PurePursuit(wheelbase_m=g.wheelbase_m, steering_ratio=g.steer_ratio,
                                        rear_axle_offset_m=b, lookahead_min_m=5.0, lookahead_time_s=1.5,
                                        offset_integral_gain_rad_per_m_s=0.002))
    h, line = [None], []

    def steer(t, state):
        if not line:        # the line through the start position, along x
            line.append(Polyline((state["x"] - 10.0, state["x"] + speed_mps * t_end_s + 200.0),
                                 (state["y"], state["y"])))
        dt = t - h[0] if h[0] is not None else 1e-3
        h[0] = t
        return follower.step(max(dt, 1e-6), line[0], state["x"], state["y"], state["yaw"], state["v"],
                             state["vy"], state["yaw_rate"])
    return steer


def highest_mode_hz(tyre, tyre_model: str) -> float:
    """The highest mode the car's step must resolve: the wheel hop, or the tyre body's own in-plane
    modes on a fixed rim (from its matrices) when it has coordinates (the rigid ring's ~80 Hz)."""
    from ..models.tyre_body import tyre_body
    from ..params.tyre import load_tyre
    body = tyre_body(tyre_model, load_tyre(tyre))
    f = WHEEL_HOP_HZ
    if body.coordinates:
        M, K, _ = body.matrices()
        own = slice(3, M.shape[0])
        Mo, Ko = M[own, own], K[own, own]
        w2 = np.linalg.eigvals(np.linalg.solve(Mo, Ko)).real
        f = max(f, float(np.sqrt(max(w2.max(), 0.0))) / (2 * math.pi))
    return f


def car_step(period_s: float, order: int, mode_hz: float, lag_s: float = math.inf, body_s: float = math.inf) -> float:
    """The car's time step [s] from the physics (module docstring): ``period_s`` of the wheel, the
    profile's highest significant ``order``, the highest mode of interest ``mode_hz``, the tyre's
    lag time ``lag_s`` = sigma / V and the tyre body's own staggering bound ``body_s`` (:func:`body_step`).
    A mode above the wheel hop (a tyre body's own) is of interest only where the excitation reaches it
    (:data:`MODE_REACH`)."""
    per_order = STEPS_PER_ORDER
    if mode_hz > WHEEL_HOP_HZ:
        if order / period_s < MODE_REACH * mode_hz:
            mode_hz = WHEEL_HOP_HZ
        else:
            per_order = BODY_STEPS_PER_ORDER
    return min(MAX_STEP_S, period_s / order / per_order, 1.0 / mode_hz / STEPS_PER_MODE,
               lag_s / STEPS_PER_LAG, body_s)


def body_step(tyre, tyre_model: str, speed_kmh: float) -> float:
    """The largest step [s], at most :data:`MAX_STEP_S`, that keeps the front-left tyre body's own spin /
    slip mode stable under the car's slip update (staggered, Fx's spin dependence implicit) with the margin :data:`STAGGER_MARGIN`
    (:meth:`~nu_exudyn.models.tyre_body.TyreBody.stagger_limit_s`): :data:`MAX_STEP_S` for the single
    point (its loop is the wheel's, bounded in :func:`car_step`)."""
    from ..models.tyre_body import tyre_body
    from ..params.tyre import load_tyre
    body = tyre_body(tyre_model, load_tyre(tyre))
    return min(MAX_STEP_S, body.stagger_limit_s(speed_kmh / 3.6 / body.law.constants.sigma) / STAGGER_MARGIN)


#: for the order in which a study hands out its points only (``RunContext.points``' cost): revolutions a
#: solved point typically simulates and the CPU of one step of the car (bench/bench_full_vehicle_step.py)
COST_REVOLUTIONS = 5
COST_STEP_CPU_S = 8e-4


def point_cost_s(tyre, tyre_model: str, speed_kmh: float) -> float:
    """A rough CPU estimate [s] of one straight-run point (order 1 at the step from the physics): what a
    study needs to hand out its most expensive points first, not a prediction to report."""
    from ..models.tyre_body import tyre_body
    from ..params.tyre import load_tyre
    V = speed_kmh / 3.6
    law = tyre_body(tyre_model, load_tyre(tyre)).law
    period = 2 * math.pi * law.re0_m / V
    step = car_step(period, 1, highest_mode_hz(tyre, tyre_model), law.constants.sigma / V,
                    body_step(tyre, tyre_model, speed_kmh))
    return COST_REVOLUTIONS * period / step * COST_STEP_CPU_S


_EQUILIBRIA = {}


def equilibrium_parts(speed_kmh: float, case: str, tyre, tyre_model: str, settle_s: float) -> dict:
    """The key parts of the rolling equilibrium (:func:`.equilibrium_store.key_parts`): every file the
    car reads, the speed, the step (:func:`body_step`), the settling and the code."""
    from ..models.magic_formula import MagicFormulaTyre
    from ..params.tyre import load_tyre
    from ..params.vehicle import vehicle_file
    from ..paths import vehicle_dir
    from . import equilibrium_store as store
    # the car's default vehicle file, named (parsing it took 10 ms of each point, twice)
    return store.key_parts(speed_kmh, case, load_tyre(tyre), tyre_model, settle_s, body_step(tyre, tyre_model, speed_kmh),
                           vehicle_file(), vehicle_dir() / "tyres" / MagicFormulaTyre.DEFAULT_FILE,
                           sorted((vehicle_dir() / "dampers").glob("*.csv")))


def rolling_equilibrium(speed_kmh: float, case: str, tyre, tyre_model: str, settle_s: float = EQUILIBRIUM_SETTLE_S,
                        cache_dir=None):
    """The uniform car's rolling equilibrium at a speed: (CarState, front-left spin rate [rad/s],
    simulated s, wall s), computed once per process for (speed, case, tyre set, front-left tyre body)
    and, with a cache folder (``cache_dir``, else ``NU_EXUDYN_CACHE``), once across processes
    (:mod:`.equilibrium_store`: keyed by every input file, the step and the code)."""
    from ..params.tyre import load_tyre
    from ..vehicle.rolling_car import RollingCar
    from . import equilibrium_store as store
    params = load_tyre(tyre)
    parts = equilibrium_parts(speed_kmh, case, params, tyre_model, settle_s)
    key = store.key_of(parts)
    if key not in _EQUILIBRIA:
        root = store.store_root(cache_dir)
        found = store.load(root, parts) if root is not None else None
        if found is None:
            car = RollingCar(case=case, tyre=params, preload=_preload(case), tyre_models={"fl": tyre_model})
            found = _settle_and_polish(car, speed_kmh, settle_s, body_step(params, tyre_model, speed_kmh))
            if root is not None:
                store.save(root, parts, *found)
        if len(_EQUILIBRIA) >= 32:
            _EQUILIBRIA.pop(next(iter(_EQUILIBRIA)))
        _EQUILIBRIA[key] = found
    return _EQUILIBRIA[key]


def _settle_and_polish(car, speed_kmh: float, settle_s: float, step_s: float = MAX_STEP_S):
    """(state, front-left spin rate, simulated s, wall s) of the uniform ``car`` at the speed, stepping
    at ``step_s``: settled for ``settle_s`` from the standstill car set to the speed, then :data:`POLISH_ROUNDS` rounds of
    :data:`POLISH_CHUNKS` runs of :data:`POLISH_CHUNK_S`, each round ending in a reduced-rank
    extrapolation of the chunk map to its fixed point (the uniform car's state is stationary, so any
    chunk length is a period; see ``steady.rre``). What the settling leaves are a few slow modes (the
    cruise loop, body pitch, the lightly damped longitudinal tyre loop at low speed); at 10 km/h 4 s of
    settling left 0.9 N peak-to-peak of hub Fx a revolution, which alone spent 1 % of a 0.9 mm runout's
    21 N for three revolutions of every point; 0.5 s and three rounds leave 0.015 N (5 km/h: 0.016 N of
    Fx, 0.023 N of Fz; two rounds left 0.25 N of Fz there)."""
    res = car.run(speed_kmh, settle_s, step_s=step_s, newton_tolerance=NEWTON_TOLERANCE)
    sim, wall = float(settle_s), float(res.meta["wall_s"])
    state, smap = car.get_state(), CarStateMap(car)
    for _ in range(POLISH_ROUNDS):
        zs = [smap.vector(state)]
        for _ in range(POLISH_CHUNKS):
            res = car.run(speed_kmh, POLISH_CHUNK_S, step_s=step_s, initial_state=state,
                          newton_tolerance=NEWTON_TOLERANCE)
            state = car.get_state()
            zs.append(smap.vector(state))
            sim, wall = sim + POLISH_CHUNK_S, wall + float(res.meta["wall_s"])
        state = smap.with_vector(state, rre(zs))
    res = car.run(speed_kmh, POLISH_CHUNK_S, step_s=step_s, initial_state=state,   # its spin rate, settled
                  newton_tolerance=NEWTON_TOLERANCE)
    sim, wall = sim + POLISH_CHUNK_S, wall + float(res.meta["wall_s"])
    return car.get_state(), float(res[f"{car.nonuniform_corner}_Omega_radps"][-1]), sim, wall


class CarStateMap:
    """A :class:`~nu_exudyn.vehicle.rolling_car.CarState` of ``car`` as the vector the revolution map
    (and the equilibrium's polish) iterates, and back."""

    def __init__(self, car):
        self.car = car
        self._layout = None

    def layout(self):
        """(ODE2 indices of node x/y positions, of the chassis x/y, of spin angles) of the car."""
        if self._layout is None:
            mbs = self.car.mbs
            mbs.Assemble()          # the coordinate map exists once the system is assembled
            sysd = mbs.systemData
            xy, spin = [], []
            for i in range(sysd.NumberOfNodes()):
                kind = mbs.GetNode(i)["nodeType"]
                ltg = list(sysd.GetNodeLTGODE2(i)) if kind.startswith(("RigidBody", "1D")) else []
                if kind.startswith("RigidBody"):
                    xy.append(ltg[:2])
                elif kind.startswith("1D"):
                    spin.append(ltg[0])
            chassis = list(sysd.GetNodeLTGODE2(self.car.builder.node(self.car.fv.chassis)))[:2]
            self._layout = (np.array(xy, int), np.array(chassis, int), np.array(spin, int))
        return self._layout

    def vector(self, state) -> np.ndarray:
        """Positions relative to the chassis (x, y), other coordinates but the spin angles, all
        velocities, the slip states, the cruise integrator and its last speed."""
        xy, chassis, spin = self.layout()
        q = np.array(state.system[0], float)
        rel = q[xy] - q[chassis]
        other = np.delete(q, np.concatenate([xy.ravel(), spin]))
        tyres = np.concatenate([state.tyres[k] for k in sorted(state.tyres)])
        d = state.drive
        pid = [d.integral, d.last_measurement or 0.0] if d is not None else []
        return np.concatenate([rel.ravel(), other, np.asarray(state.system[1], float), tyres, pid])

    def with_vector(self, state, z):
        """``state`` with the parts :meth:`vector` holds replaced by ``z`` (chassis position and
        spin angles kept: the map does not depend on them)."""
        from dataclasses import replace
        xy, chassis, spin = self.layout()
        q = np.array(state.system[0], float)
        n_xy = xy.size
        rel = z[:n_xy].reshape(xy.shape)
        others = np.setdiff1d(np.arange(q.size), np.concatenate([xy.ravel(), spin]))
        n_other = others.size
        base = q[chassis].copy()
        q[others] = z[n_xy:n_xy + n_other]
        q[xy] = base + rel
        k = n_xy + n_other
        v = z[k:k + len(state.system[1])]
        k += len(state.system[1])
        tyres = {}
        for name in sorted(state.tyres):
            m = len(state.tyres[name])
            tyres[name] = tuple(float(x) for x in z[k:k + m])
            k += m
        drive = state.drive
        if drive is not None:
            drive = replace(drive, integral=float(z[k]), last_measurement=float(z[k + 1]))
        system = (q, v) + tuple(np.array(x, float) for x in state.system[2:])
        # an extrapolated state meets the (curved) constraints to first order only: projected, the first
        # step after a jump does not ring (see full_vehicle_start.onto_constraints)
        return onto_constraints(self.car.mbs, replace(state, system=system, tyres=tyres, drive=drive))


class StraightRunRig:
    """The full car's constant-speed operating point in the rig protocol of :mod:`.steady`.

    The states are :class:`~nu_exudyn.vehicle.rolling_car.CarState` (a run continues from one); the
    outputs are the recorded channels themselves. ``step_s=None``: the step from the physics
    (:func:`car_step`).
    """

    output_units = {stem: unit for stem, unit in CHANNELS.values()}
    state_channels = tuple(CHANNELS) + ("fl_Fz_N",)
    #: what a run records (RollingCar.run's ``record``; the non-uniform corner's spin angle besides): the
    #: state channels and what straight_run reads, the rest of the car's record costs time every step
    #: (None: everything)
    recorded_channels = state_channels + ("vx_mps", "y_m")

    def __init__(self, tyre, nonuniformity, speed_kmh: float, case: str = "unloaded",
                 step_s: float = None, settle_s: float = None, n_rev: int = N_REV, keep_lane: bool = False,
                 tyre_model: str = "single_point", method: str = "solve", tolerance: float = PERIODIC_TOL,
                 start: str = "twin"):
        if not (math.isfinite(speed_kmh) and speed_kmh > 0.0):
            raise ValueError(f"speed_kmh must be > 0 for straight running, got {speed_kmh!r}")
        if method not in METHODS:
            raise ValueError(f"method {method!r}: expected one of {METHODS}")
        if start not in STARTS:
            raise ValueError(f"start {start!r}: expected one of {STARTS}")
        from ..vehicle.rolling_car import RollingCar
        self.car = RollingCar(case=case, tyre=tyre, nonuniformity=nonuniformity, preload=_preload(case),
                              tyre_models={"fl": tyre_model})
        self.tyre, self.case, self.tyre_model, self.method = tyre, case, tyre_model, method
        self.start_kind = start if twin_applies(tyre_model) else "equilibrium"
        self.law = self.car.tyres[self.car.nonuniform_corner].law
        if settle_s is None:
            settle_s = SETTLE_S if method == "settle" else EQUILIBRIUM_SETTLE_S
        self.speed_kmh, self.settle_s, self.keep_lane = float(speed_kmh), float(settle_s), keep_lane
        self.V = self.speed_kmh / 3.6
        self.mode_hz = highest_mode_hz(tyre, tyre_model)
        self.body_step_s = body_step(tyre, tyre_model, self.speed_kmh)
        self.fixed_step_s = step_s if step_s is not None else (SETTLE_STEP_S if method == "settle" else None)
        self.step_s = None           # the step of the last run
        self.shared_start_s = 0.0    # simulated s of the shared rolling equilibrium (solve)
        self._steer, self._t_driven = None, 0.0
        if method == "solve":
            self.periodicity = Periodicity(tolerance=tolerance, force_floor_N=FORCE_FLOOR_N, n_rev=n_rev,
                                           solve_every=SOLVE_EVERY, max_revolutions=MAX_REVOLUTIONS)
        else:
            self.periodicity = Periodicity(tolerance=tolerance, force_floor_N=FORCE_FLOOR_N, n_rev=n_rev,
                                           min_window_s=MIN_WINDOW_S, detrend=True, max_extensions=MAX_EXTENSIONS)
        self.state_map = CarStateMap(self.car)
        self.start_run_s, self.start_steps = 0.0, 0     # the twin start's shooting revolutions

    def start(self):
        """solve: the shared uniform rolling equilibrium, no settling, its front-left spin rate (the
        revolution map's period); settle: the standstill car at the speed, ``settle_s``, V / re0."""
        if self.method == "settle":
            return None, self.settle_s, self.V / self.law.re0_m
        state, Omega, self.shared_start_s, _ = rolling_equilibrium(self.speed_kmh, self.case, self.tyre,
                                                                   self.tyre_model, self.settle_s)
        rolling = self.V / self.law.re0_m
        if not abs(Omega / rolling - 1.0) <= SPIN_TOL:
            # a spin rate far from V / re0 is no rolling equilibrium (the rigid ring settled at a step
            # beyond its staggering limit reversed its spin: -32 rad/s at 20 km/h, see body_step); its
            # "period" would be meaningless or negative
            raise RuntimeError(f"the uniform car did not settle to rolling at {self.speed_kmh:g} km/h: front-left "
                               f"spin rate {Omega:.4g} rad/s against V / re0 = {rolling:.4g} rad/s "
                               f"(tyre body {self.tyre_model})")
        self.start_run_s, self.start_steps = 0.0, 0
        if self.start_kind == "twin":
            twin, N = twin_at_speed(self.tyre, self.case, self.speed_kmh,
                                    equilibrium_parts(self.speed_kmh, self.case, self.tyre, "single_point",
                                                      self.settle_s))
            mapping = TwinMap(self.car, twin_car(self.tyre, self.case))
            state = periodic_start(state, self.car, twin, N, self.car.nonuniformity, mapping)
            shots = BODY_SHOOTING_STEPS if mapping.bodies else SHOOTING_STEPS
            if shots:
                T = 2 * math.pi / Omega
                T_step = T / significant_order(self.law.nonuniformity)
                for _ in range(shots):
                    res = self.run(T, state, T_step)
                    self.start_run_s += T
                    self.start_steps += int(res.meta["steps"])
                    state = shooting_step(self.car, twin, N, state, res.meta["final_state"], T,
                                          self.state_map.layout(), mapping)
        return state, 0.0, Omega

    def step_for(self, period_s: float) -> float:
        """The step of a run whose highest significant order has period ``period_s``."""
        if self.fixed_step_s is not None:
            return float(self.fixed_step_s)
        return car_step(period_s, 1, self.mode_hz, self.law.constants.sigma / self.V, self.body_step_s)

    def run(self, t_end: float, x0, period_s: float) -> Result:
        """The car over [0, t_end] from state ``x0`` (None: the standstill car set to the speed), at
        the step :meth:`step_for` gives for ``period_s`` (the period of the highest significant order)."""
        self.step_s = self.step_for(period_s)
        if x0 is None:
            self._t_driven = 0.0
            if self.keep_lane:
                self._steer = lane_keeper(self.car, self.V, 60.0)
        steer = None
        if self.keep_lane:       # the driver's clock runs on over continued runs
            t0, keeper = self._t_driven, self._steer or lane_keeper(self.car, self.V, 60.0)
            self._steer = keeper
            steer = lambda t, state: keeper(t + t0, state)          # noqa: E731
        res = self.car.run(self.speed_kmh, t_end, step_s=self.step_s, steer=steer, initial_state=x0,
                           newton_tolerance=NEWTON_TOLERANCE,
                           record=None if self.recorded_channels is None
                           else self.recorded_channels + (f"{self.car.nonuniform_corner}_phi_rad",))
        self._t_driven += float(t_end)
        phi = res[f"{self.car.nonuniform_corner}_phi_rad"]
        return Result(channels={**res.channels, "phi": phi}, units={**res.units, "phi": "rad"},
                      meta={**res.meta, "steps": int(len(res["time"])), "final_state": self.car.get_state()})

    # ---- the state as a vector (the revolution map of steady's solve mode): CarStateMap ----
    def state_vector(self, state) -> np.ndarray:
        return self.state_map.vector(state)

    def with_state_vector(self, state, z):
        return self.state_map.with_vector(state, z)

    def output_channels(self, states: dict) -> dict:
        return {stem: states[ch] for ch, (stem, _) in CHANNELS.items()}

    def contact_fz(self, states: dict):
        return states["fl_Fz_N"]


def straight_run(tyre, nonuniformity, speed_kmh: float, case: str = "unloaded", step_s: float = None,
                 settle_s: float = None, n_rev: int = N_REV, keep_lane: bool = False,
                 tyre_model: str = "single_point", method: str = "solve", tolerance: float = PERIODIC_TOL,
                 start: str = "twin") -> dict:
    """One operating point: scalars with units in their names (see the module docstring).
    ``tyre_model``: the tyre body (models.tyre_body) of the non-uniform front-left tyre; ``step_s``:
    None for the step from the physics; ``method``: "solve" or "settle" (module docstring)."""
    rig = StraightRunRig(tyre, nonuniformity, speed_kmh, case, step_s, settle_s, n_rev, keep_lane, tyre_model,
                         method, tolerance, start)
    st = steady_point(rig)
    out = st.scalars(ORDERS)
    for stem, unit in CHANNELS.values():
        out[f"{stem}_amp_{unit}"] = out[f"{stem}_pp_{unit}"] / 2
    res = st.result
    # the car's means are time means of the whole window (a better level estimate than the last half
    # for a slowly drifting car)
    start, end = st.window_rad
    window = (res["phi"] >= start) & (res["phi"] <= end)
    for ch, (stem, unit) in CHANNELS.items():
        out[f"{stem}_mean_{unit}"] = float(np.mean(res[ch][window]))
    for stem in ("Fx", "Fz"):
        out[f"{stem}_periodicity_error"] = periodicity_error(st.blocks[stem], FORCE_FLOOR_N)
    out.update({"az_body_amp_mps2": out["az_amp_mps2"], "wheel_frequency_Hz": rig.V / rig.law.re0_m / (2 * math.pi),
                "speed_mean_kmh": float(np.mean(res["vx_mps"][window]) * 3.6),
                "lateral_drift_m": float(res["y_m"][-1] - res["y_m"][0]),
                "simulated_s": st.simulated_s + rig.start_run_s, "steps": st.steps + rig.start_steps, "sim_per_wall": res.meta["sim_per_wall"],
                "step_s": rig.step_s, "shared_start_s": rig.shared_start_s, "solve_jumps": st.extensions})
    return out


def full_vehicle_resonances(tyre: str, case: str = "unloaded") -> list:
    """The rolling car's named eigenfrequencies as typed records (their wheel-order speeds follow)."""
    from ..analysis.wheel_orders import Resonance
    from ..models.contact import ContactLaw
    from ..params.tyre import load_tyre
    from ..vehicle.assembly import FullVehicle
    from ..vehicle.eigen import modes
    fv = FullVehicle(case=case, tyre=tyre, rolling=True, preload=_preload(case))
    fv.static_equilibrium()
    re = ContactLaw(load_tyre(tyre)).re0_m
    return [Resonance("full_vehicle", "point_spring", name, float(f), re) for name, f in modes(fv).items()]
