"""The one periodic steady state of every rig (issue 14, item 3).

Every constant-speed operating point — fixed axle (single point or rigid ring), quarter car, the full car,
diagnose's confirmation and the axle-height excitation — goes through :func:`steady_point`:

1. the rig gives its start (a state close to the periodic solution and the time its transient needs);
2. the run covers that settling time plus a window of whole revolutions of the wheel angle ``phi`` (or
   of whole periods of an excitation, ``Periodicity.excitation_period_s``);
3. the window is split into two blocks of revolutions (one revolution each unless the rule asks for a
   minimum window, then each block is the synchronous average of half the window); the states are
   resampled by angle and the rig evaluates its outputs on that grid;
4. **the rule**: the periodicity error is max |last block - the block before| over the checked outputs,
   relative to max(peak-to-peak of the last block, force floor). Below the tolerance the point is
   ``converged``; otherwise the run is extended (continued from its final state, or rerun longer when the
   rig cannot continue) up to ``max_extensions`` times, and the point is reported with the error it
   reached and ``converged = False`` — never silently as a steady state.

**Solving instead of waiting** (issue 15, ``Periodicity.solve_every > 0``, for rigs that can continue a
run and expose their state as a vector, ``state_vector``/``with_state_vector``): the run goes one
revolution at a time from the rig's start (the full car: its uniform rolling equilibrium, shared by every
non-uniformity at that speed), which makes the sequence z_k of states at whole revolutions the iterates of
the Poincaré (revolution) map P. Near the periodic orbit z* = P(z*), z_k - z* is a sum of the few slow
modes the start left (body bounce and pitch, the cruise loop, the longitudinal tyre loop at low speed),
each multiplied by its Floquet multiplier every revolution. Reduced-rank extrapolation (RRE, Sidi; the
vector form of Aitken's method) takes ``solve_every`` differences, finds the combination of the
iterates whose change is least, and jumps the state there: the slow modes are removed instead of waited
for. Why RRE and not Newton-Krylov: a Jacobian-vector product costs one revolution per Krylov vector and
the car's state has ~300 components with only a handful of slow modes, which is exactly what RRE uses
without any derivative, and it needs no linear model of the car. After a jump (or any revolution) the rule
above decides, on the last ``n_rev`` simulated revolutions (never on an extrapolation): the reported
point is always a simulated one, with the error it reached. The map is stroboscopic: runs of
T = 2 pi / Omega0, the start's spin rate (the car's rolling equilibrium's, so the orbit closes to ~1e-4
of a revolution), and the blocks are those runs, compared in time.

The one status rule (:func:`point_status`): a point whose periodicity error is above its tolerance after
the extensions is ``status = "failed"`` with ``error`` naming the error reached and the tolerance; every
table row made from :meth:`SteadyState.scalars` carries it (and ``periodicity_tolerance``).

The rig protocol (duck-typed; see ``FixedAxleRig``, ``QuarterCarRig`` and
``full_vehicle.StraightRunRig``):

- ``start() -> (x0, settle_s, Omega0_radps)``
- ``run(t_end_s, x0, period_s) -> Result`` with channels ``time``, ``phi`` and ``state_channels``; the
  step resolves ``period_s``; ``meta["steps"]``; ``meta["final_state"]`` (None: cannot continue)
- ``state_channels``: names of the recorded channels the outputs are computed from
- ``output_channels(states) -> {name: array}`` on resampled state arrays; ``output_units``: name -> unit
- ``contact_fz(states)``: road-on-tyre radial force (lift-off check)
- ``law``: the contact law (its non-uniformity sets the step); optional ``periodicity``: the rule's
  settings the rig declares (default :data:`DEFAULT`)
- optional, for the solve mode: ``state_vector(state) -> np.ndarray`` (the non-cyclic part of a
  ``final_state``, the iterate of the revolution map) and ``with_state_vector(state, z) -> state``
"""
from dataclasses import dataclass, replace
import math

import numpy as np

from ..analysis.periodic import (RESAMPLING, harmonics, last_whole_turn, peak_to_peak, periodicity_error,
                                 remove_trend, revolutions)
from ..errors import InputError
from ..models.effects import CHANNELS
from ..results import Result

ORDERS = (1, 2, 3, 4)


@dataclass(frozen=True)
class Periodicity:
    """Settings of the one periodicity rule (see the module docstring)."""

    tolerance: float = 1e-3          # max block-to-block change relative to peak-to-peak
    force_floor_N: float = 1.0       # below this peak-to-peak a signal counts as flat for the test
    n_rev: int = 2                   # revolutions in the window (at least)
    min_window_s: float = 0.0        # the window spans at least this time (then blocks are averages)
    detrend: bool = False            # remove a quadratic trend in time over the window before the
                                     # blocks, fitted jointly with an arbitrary wheel-periodic part (one
                                     # value per angle sample): unbiased for any order content (issue 15)
    aligned: bool = False            # blocks start at multiples of 2 pi of the absolute angle (phasors)
    excitation_period_s: float = 0.0  # > 0: periodic in time with this period instead of the wheel angle
    max_extensions: int = 4
    checked: tuple = ("Fx", "Fz")    # the outputs the rule tests
    solve_every: int = 0             # > 0: solve for the periodic state (module docstring): RRE jump after
                                     # this many revolutions without meeting the tolerance
    max_revolutions: int = 40        # solve mode: revolutions simulated at most (then reported failed)
    resampling: str = "linear"       # how the recorded states go onto the angle grid (analysis.periodic.
                                     # revolutions): "cubic" for records far apart in angle (large steps)

    def __post_init__(self):
        own = "Periodicity"
        if not (math.isfinite(self.tolerance) and self.tolerance > 0):
            raise InputError(own, "tolerance", f"must be > 0, got {self.tolerance!r}")
        if not (math.isfinite(self.force_floor_N) and self.force_floor_N > 0):
            raise InputError(own, "force_floor_N", f"must be > 0, got {self.force_floor_N!r}")
        if int(self.n_rev) != self.n_rev or self.n_rev < 2:
            raise InputError(own, "n_rev", f"must be an integer >= 2 (two blocks are compared), got {self.n_rev!r}")
        if not (self.min_window_s >= 0 and self.excitation_period_s >= 0):
            raise InputError(own, "min_window_s/excitation_period_s", "must be >= 0")
        if int(self.max_extensions) != self.max_extensions or self.max_extensions < 0:
            raise InputError(own, "max_extensions", f"must be an integer >= 0, got {self.max_extensions!r}")
        if not self.checked:
            raise InputError(own, "checked", "name at least one output to test")
        if int(self.solve_every) != self.solve_every or self.solve_every < 0 or self.solve_every == 1:
            raise InputError(own, "solve_every", f"must be 0 (wait) or an integer >= 2, got {self.solve_every!r}")
        if int(self.max_revolutions) != self.max_revolutions or self.max_revolutions < self.n_rev + 1:
            raise InputError(own, "max_revolutions", f"must be an integer >= n_rev + 1, got {self.max_revolutions!r}")
        if self.resampling not in RESAMPLING:
            raise InputError(own, "resampling", f"must be one of {RESAMPLING}, got {self.resampling!r}")


DEFAULT = Periodicity()


@dataclass(frozen=True)
class SteadyState:
    """What :func:`steady_point` reached: the two compared blocks of every output on the angle grid
    (row -1 is the reported one), the periodicity error and whether it met the tolerance."""

    blocks: dict                   # output name -> (2, samples per revolution)
    means: dict                    # output name -> mean of the last block without trend removal
    units: dict                    # output name -> unit
    periodicity_error: float
    tolerance: float
    contact_Fz_min_N: float
    simulated_s: float
    steps: int
    extensions: int
    window_rad: tuple              # (start, end) of the analysed whole revolutions in the angle of ``result``
    result: object                 # the last run's Result (rigs add their own scalars from it)

    @property
    def converged(self) -> bool:
        return self.periodicity_error <= self.tolerance

    def phasors(self, name: str, orders) -> np.ndarray:
        """Complex order phasors amp * e^{i phase} of output ``name`` (convention of ``harmonics``)."""
        h = harmonics(self.blocks[name], orders)
        return np.array([h[n][0] * np.exp(1j * h[n][1]) for n in orders])

    def scalars(self, orders=ORDERS) -> dict:
        """Table columns: {out}_pp_{unit}, {out}_mean_{unit}, {out}_h{n}_{unit} and phases, the error,
        ``converged`` (and ``periodic``, the same flag under its older name), contact minimum, cost."""
        out = {}
        for k, unit in self.units.items():
            out[f"{k}_pp_{unit}"] = peak_to_peak(self.blocks[k])
            out[f"{k}_mean_{unit}"] = self.means[k]
            for n, (amp, ph) in harmonics(self.blocks[k], orders).items():
                out[f"{k}_h{n}_{unit}"] = amp
                out[f"{k}_h{n}_phase_rad"] = ph
        ok = bool(self.converged)
        out.update({"periodicity_error": self.periodicity_error, "periodicity_tolerance": self.tolerance,
                    "converged": ok, "periodic": ok,
                    "contact_Fz_min_N": self.contact_Fz_min_N, "lift_off": self.contact_Fz_min_N <= 0.0,
                    "simulated_s": self.simulated_s, "steps": self.steps,
                    **point_status(self.periodicity_error, self.tolerance)})
        return out


def point_status(periodicity_error: float, tolerance: float) -> dict:
    """The one status rule of a steady operating point: {} when the periodicity error reached is within
    the tolerance, else ``status = "failed"`` with the error reached (a table row that is not a steady
    state is never ``ok``)."""
    if periodicity_error <= tolerance:
        return {}
    return {"status": "failed",
            "error": f"not periodic: two successive blocks of revolutions differ by {100 * periodicity_error:.3g} % of "
                     f"peak-to-peak (tolerance {100 * tolerance:.3g} %)"}


def significant_order(nonuniformity, rel: float = 0.01) -> int:
    """Highest order of any contact channel (runout, stiffness, effective radius) with at least ``rel``
    of that channel's largest harmonic amplitude (1 if none)."""
    top_order = 1
    for ch in CHANNELS:
        series = nonuniformity.terms(ch)
        if series:
            top = max(abs(h.amplitude) for h in series)
            top_order = max(top_order, max(h.order for h in series if abs(h.amplitude) >= rel * top))
    return top_order


def window_revolutions(T: float, rule: Periodicity) -> int:
    """Revolutions (periods) in the analysed window: n_rev, or enough to span min_window_s."""
    return max(rule.n_rev, int(math.ceil(rule.min_window_s / T))) if rule.min_window_s else rule.n_rev


def blocks_of(rows: np.ndarray) -> np.ndarray:
    """Two blocks from n revolution rows: the means of the first n//2 and of the rest (one row each
    when n = 2), so that the change between them is what the rule tests."""
    half = rows.shape[0] // 2
    return np.vstack([rows[:half].mean(axis=0), rows[half:].mean(axis=0)])


def analyse(rig, res, rule: Periodicity, n: int, T: float):
    """Blocks, means, contact minimum, periodicity error and the analysed angle window of one run (see
    the module docstring)."""
    t = np.asarray(res["time"], float)
    angle = 2 * math.pi * t / T if rule.excitation_period_s else np.asarray(res["phi"], float)
    end = last_whole_turn(angle) if rule.aligned else angle[-1]
    chans = {k: np.asarray(res[k], float) for k in rig.state_channels}
    raw = {k: revolutions(angle, x, n, end=end, kind=rule.resampling) for k, x in chans.items()}
    raw_out = rig.output_channels(raw)
    if rule.detrend:
        t_rows = revolutions(angle, t, n, end=end, kind=rule.resampling)
        outputs = {k: remove_trend(t_rows, np.asarray(x, float)) for k, x in raw_out.items()}
    else:
        outputs = raw_out
    blocks = {k: blocks_of(np.asarray(outputs[k])) for k in rig.output_units}
    means = {k: float(blocks_of(np.asarray(raw_out[k]))[-1].mean()) for k in rig.output_units}
    err = max(periodicity_error(blocks[k], rule.force_floor_N) for k in rule.checked)
    fz = np.asarray(rig.contact_fz(raw))
    return blocks, means, float(np.min(fz[fz.shape[0] - (n - n // 2):])), err, (end - n * 2 * math.pi, end)


def steady_point(rig, rule: Periodicity = None) -> SteadyState:
    """Run ``rig`` until two successive blocks of whole revolutions agree within the rule's tolerance
    (or the extensions are used up); see the module docstring."""
    rule = rule if rule is not None else getattr(rig, "periodicity", DEFAULT)
    x0, settle, Omega0 = rig.start()
    T = rule.excitation_period_s or 2 * math.pi / Omega0
    n = window_revolutions(T, rule)
    # the step must resolve the highest order the non-uniformity really has (a narrow 'peak' profile has
    # ~20), not only the revolution: cap it by the period of that order
    T_step = T / significant_order(rig.law.nonuniformity)
    if rule.solve_every and hasattr(rig, "state_vector") and not rule.excitation_period_s:
        return _solved(rig, rule, x0, settle, T, T_step, n)
    if rule.excitation_period_s:
        # whole periods: the input restarts at t = 0 of each run, so its phase carries over
        t_run = math.ceil((settle + n * T) / T) * T
    else:
        # aligned blocks lose up to one revolution at the cut
        t_run = settle + (n + (1 if rule.aligned else 0) + 0.05) * T
    sim_time, steps = 0.0, 0
    for extension in range(rule.max_extensions + 1):
        res = rig.run(t_run, x0, T_step)
        sim_time += t_run
        steps += int(res.meta["steps"])
        blocks, means, fz_min, err, window = analyse(rig, res, rule, n, T)
        if err <= rule.tolerance:
            break
        final = res.meta.get("final_state")
        if final is not None:      # continue from where the run ended; else rerun from the start, longer
            x0 = final
        t_run *= 2
    return SteadyState(blocks=blocks, means=means, units=dict(rig.output_units), periodicity_error=err,
                       tolerance=rule.tolerance, contact_Fz_min_N=fz_min, simulated_s=sim_time, steps=steps,
                       extensions=extension, window_rad=window, result=res)


def rre(states) -> np.ndarray:
    """Reduced-rank extrapolation of the fixed point of a map from its iterates z_0..z_k (k >= 2):
    gamma (sum 1) minimising |sum gamma_j (z_{j+1} - z_j)| (each component scaled by its largest change,
    so that the state's units do not weigh), then z* = sum gamma_j z_{j+1}. Exact for a linear map with
    at most k - 1 modes left."""
    Z = np.asarray(states, float)
    U = np.diff(Z, axis=0).T                       # components x k differences
    scale = np.max(np.abs(U), axis=1)
    keep = scale > 1e-14 * max(float(np.max(scale)), 1e-300)
    Us = U[keep] / scale[keep, None]
    # gamma_0 = 1 - sum(rest): min |u_0 + sum_j g_j (u_j - u_0)|
    g = np.linalg.lstsq(Us[:, 1:] - Us[:, :1], -Us[:, 0], rcond=1e-10)[0]
    gamma = np.concatenate([[1.0 - g.sum()], g])
    return gamma @ Z[1:]


def concatenate(results) -> Result:
    """Successive runs (each from t = 0) as one record on a continuous time axis; a run whose record
    starts with its start state (t = 0, the end of the run before) drops that repeated sample."""
    offset, times, cut = 0.0, [], []
    for i, r in enumerate(results):
        t = np.asarray(r["time"], float)
        skip = 1 if i and t[0] <= 0.0 else 0
        times.append(t[skip:] + offset)
        cut.append(skip)
        offset = times[-1][-1]
    chans = {k: np.concatenate([np.asarray(r[k], float)[c:] for r, c in zip(results, cut)])
             for k in results[-1].channels if k != "time"}
    return Result(channels={"time": np.concatenate(times), **chans}, units=dict(results[-1].units),
                  meta=dict(results[-1].meta))


def _solved(rig, rule: Periodicity, x0, settle: float, T: float, T_step: float, n: int) -> SteadyState:
    """Solve mode of :func:`steady_point` (module docstring): revolution by revolution from the start,
    a reduced-rank extrapolation jump after every ``rule.solve_every`` revolutions that missed the
    tolerance; the rule is applied to the last ``n`` simulated revolutions since the last jump (
    the blocks are whole runs of the map's period T, compared in time: the map is stroboscopic, so
    its period, not the angle, makes the blocks fit the runs exactly)."""
    sim_time, steps, jumps = 0.0, 0, 0
    x = x0
    if settle > 0.0:
        res = rig.run(settle, x, T_step)
        sim_time, steps, x = settle, int(res.meta["steps"]), res.meta["final_state"]
    runs, zs = [], [rig.state_vector(x)]
    err, found = math.inf, None
    by_time = replace(rule, excitation_period_s=T, aligned=False)
    for _ in range(rule.max_revolutions):
        res = rig.run(T, x, T_step)
        sim_time += T
        steps += int(res.meta["steps"])
        x = res.meta["final_state"]
        runs.append(res)
        zs.append(rig.state_vector(x))
        if len(runs) >= n:
            rec = concatenate(runs[-n:])
            found = analyse(rig, rec, by_time, n, T) + (rec,)
            err = found[3]
            if err <= rule.tolerance:
                break
        if len(zs) > rule.solve_every:
            x = rig.with_state_vector(x, rre(zs))
            runs, zs = [], [rig.state_vector(x)]
            jumps += 1
    if found is None:
        raise RuntimeError(f"steady point: {rule.max_revolutions} revolutions gave no window of {n} "
                           "revolutions after the last jump (raise max_revolutions)")
    blocks, means, fz_min, err, _, rec = found
    window = (float(rec["phi"][0]), float(rec["phi"][-1]))
    return SteadyState(blocks=blocks, means=means, units=dict(rig.output_units), periodicity_error=err,
                       tolerance=rule.tolerance, contact_Fz_min_N=fz_min, simulated_s=sim_time, steps=steps,
                       extensions=jumps, window_rad=window, result=rec)


def with_rule(rig, **changes) -> Periodicity:
    """The rig's declared rule with some settings changed (e.g. ``aligned=True`` for phasors)."""
    return replace(getattr(rig, "periodicity", DEFAULT), **changes)
