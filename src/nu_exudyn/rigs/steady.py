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

Issue 15 will replace the inside (waiting for the transient) by solving for the periodic state
(shooting / harmonic balance); the interface — a rig in, a :class:`SteadyState` with the reached error
out — stays.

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
"""
from dataclasses import dataclass, replace
import math

import numpy as np

from ..analysis.periodic import harmonics, last_whole_turn, peak_to_peak, periodicity_error, revolutions
from ..errors import InputError

ORDERS = (1, 2, 3, 4)


@dataclass(frozen=True)
class Periodicity:
    """Settings of the one periodicity rule (see the module docstring)."""

    tolerance: float = 1e-3          # max block-to-block change relative to peak-to-peak
    force_floor_N: float = 1.0       # below this peak-to-peak a signal counts as flat for the test
    n_rev: int = 2                   # revolutions in the window (at least)
    min_window_s: float = 0.0        # the window spans at least this time (then blocks are averages)
    detrend: bool = False            # remove a quadratic trend in time over the window before the
                                     # blocks (the full car's slow drift); it biases short windows
                                     # (issue 15 item 2: up to ~16 % at two revolutions) - not fixed here
    aligned: bool = False            # blocks start at multiples of 2 pi of the absolute angle (phasors)
    excitation_period_s: float = 0.0  # > 0: periodic in time with this period instead of the wheel angle
    max_extensions: int = 4
    checked: tuple = ("Fx", "Fz")    # the outputs the rule tests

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
        out.update({"periodicity_error": self.periodicity_error, "converged": ok, "periodic": ok,
                    "contact_Fz_min_N": self.contact_Fz_min_N, "lift_off": self.contact_Fz_min_N <= 0.0,
                    "simulated_s": self.simulated_s, "steps": self.steps})
        return out


def significant_order(nonuniformity, rel: float = 0.01) -> int:
    """Highest runout order with at least ``rel`` of the largest harmonic's amplitude (1 if none)."""
    series = nonuniformity.terms("rc")
    if not series:
        return 1
    top = max(h.amplitude for h in series)
    return max(h.order for h in series if h.amplitude >= rel * top)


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
    raw = {k: revolutions(angle, x, n, end=end) for k, x in chans.items()}
    raw_out = rig.output_channels(raw)
    if rule.detrend:
        # the trend is fitted to the outputs in time over the window and continued outside it (the grid
        # interpolates across the window's edges); the outputs are taken at the recorded samples here,
        # so this suits rigs whose outputs are recorded channels (the full car)
        window = (angle >= end - n * 2 * math.pi) & (angle <= end)
        t0 = t[window][0]
        outputs = {}
        for k, x in rig.output_channels(chans).items():
            x = np.asarray(x, float)
            coef = np.polyfit(t[window] - t0, x[window], 2)
            outputs[k] = revolutions(angle, x - np.polyval(coef, t - t0), n, end=end)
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


def with_rule(rig, **changes) -> Periodicity:
    """The rig's declared rule with some settings changed (e.g. ``aligned=True`` for phasors)."""
    return replace(getattr(rig, "periodicity", DEFAULT), **changes)
