"""Judging the candidate extensions: training fit, information criterion, held-out speeds, practical size.

Rules (an extension is the baseline plus one or more effects, refitted with the first-harmonic runout):
1. it must earn its parameters: a lower BIC on the training speeds than every model it extends
   (the reference is the runout-only refit ``runout_refit``);
2. it must generalise: on the held-out speeds its first-harmonic residual must be at most
   ``GENERALISE_RATIO`` of the best of the models it extends;
3. each of its effects must be of practical size: both the force the effect itself exerts and the
   change it makes to the predicted first-harmonic Fx or Fz (against the same candidate without it,
   refitted) must reach ``PRACTICAL_FRACTION`` of the first-harmonic radial force variation at the
   lowest speed, at some measured speed. (The change matters because a stiffness variation's Fz is
   largely traded against a smaller runout; the own force because two effects can cancel each other.
   Where the other effects can mimic it to within that size, it has not earned its place.)
Model-form errors (a slightly different loaded radius, nonlinearity) leave residuals far above the
sensor noise that any extra parameter soaks up on the training speeds; rules 2 and 3 stop those.
Among the admissible extensions the lowest BIC wins; none admissible means the cause is ``none``.
"""
from dataclasses import dataclass
import math

import numpy as np

from .fit import Model, bic, candidate_sets, fit_first_harmonic

PRACTICAL_FRACTION = 0.10
GENERALISE_RATIO = 0.8
REFERENCE = "runout_refit"
MIN_DOF = 2                # an exact fit (no residual left) says nothing: its BIC would be -inf
RULES = {
    "criterion": "BIC = n ln(RSS/n) + k ln n on the first-harmonic Fx, Fz phasors of the training speeds; "
                 "must be lower than that of every model the candidate extends",
    "reference": REFERENCE,
    "generalise_ratio": GENERALISE_RATIO,
    "generalise_rule": f"held-out first-harmonic residual <= {GENERALISE_RATIO:g} x that of the best model "
                       "the candidate extends",
    "practical_fraction": PRACTICAL_FRACTION,
    "practical_rule": f"each effect's own force and the change it makes to the predicted forces (against the "
                      f"candidate without it, refitted) reach >= {PRACTICAL_FRACTION:.0%} of the lowest-speed "
                      "first-harmonic Fz, at some measured speed, in Fx or Fz",
    "min_dof": MIN_DOF,
}


def held_out_split(n_speeds: int) -> tuple:
    """(train, test) indices of the speeds sorted ascending: the highest speed and every third one below
    it are held out (the top speed tests extrapolation, the others interpolation); the lowest speed,
    the baseline's anchor, always trains."""
    test = sorted(i for i in range(n_speeds - 1, 0, -3))
    train = [i for i in range(n_speeds) if i not in test]
    return tuple(train), tuple(test)


def rms_residual(measured: dict, model: np.ndarray, idx, first_only: bool = False) -> dict:
    """rms over the revolution of the periodic residual, averaged over the speeds idx, per channel [N]:
    sqrt(mean_speeds sum_n |X_meas - X_model|^2 / 2) over all orders (or the first only).
    ``model`` holds the phasors (speed, order, channel) at exactly the speeds idx."""
    idx = np.asarray(idx)
    sl = slice(0, 1) if first_only else slice(None)
    out = {}
    for c, ch in enumerate(("Fx", "Fz")):
        d = measured[ch][idx][:, sl] - model[:, sl, c]
        out[ch] = float(math.sqrt(np.mean(np.sum(np.abs(d) ** 2, axis=1) / 2)))
    return out


def combined(r: dict) -> float:
    return math.sqrt((r["Fx"] ** 2 + r["Fz"] ** 2) / 2)


@dataclass
class Candidate:
    name: str
    effects: tuple
    model: Model
    criterion: float
    dof: int               # real training values minus real parameters
    rms_h1: dict           # held-out, first harmonic (what rule 2 judges)
    rms: dict              # held-out, all orders (what is reported)
    effect_forces_N: dict
    contributions_N: dict = None
    admissible: bool = False
    verdict: str = ""

    def as_dict(self) -> dict:
        return {"name": self.name, "params": self.model.params(), "rms_residual_N": self.rms,
                "rms_residual_h1_N": self.rms_h1, "criterion": self.criterion, "criterion_kind": "BIC",
                "contributions_N": self.contributions_N, "effect_forces_N": self.effect_forces_N,
                "admissible": self.admissible,
                "verdict": self.verdict, "predicted_by": "linearised contact law"}


def _name(effects) -> str:
    return "+".join(effects) if effects else REFERENCE


def evaluate(base: Model, resp, meas: dict, train, test, threshold_N: float) -> list:
    """Fit and judge the reference and every combination of effects; returns all, reference first."""
    out = []
    for effects in [()] + candidate_sets():
        model, rss, n = fit_first_harmonic(base, resp, meas["Fx"], meas["Fz"], effects, train)
        pred = model.phasors(resp, test)
        out.append(Candidate(
            name=_name(effects), effects=effects, model=model,
            criterion=bic(rss, n, 2 * (1 + len(effects))), dof=n - 2 * (1 + len(effects)),
            rms_h1=rms_residual(meas, pred, test, first_only=True), rms=rms_residual(meas, pred, test),
            effect_forces_N={e: model.effect_force_N(resp, e) for e in effects}))
    by_effects = {c.effects: c for c in out}
    first = {c.effects: c.model.phasors(resp)[:, 0, :] for c in out}
    out[0].contributions_N = {}
    for c in out[1:]:
        without = {e: tuple(x for x in c.effects if x != e) for e in c.effects}
        c.contributions_N = {e: min(c.effect_forces_N[e], float(np.max(np.abs(first[c.effects] - first[w]))))
                             for e, w in without.items()}
        subs = [by_effects[s] for s in by_effects if set(s) < set(c.effects)]
        reasons = []
        if c.dof < MIN_DOF:
            reasons.append(f"too few training speeds for its {2 * (1 + len(c.effects))} parameters")
        if not all(c.criterion < s.criterion for s in subs):
            reasons.append("its extra parameters do not earn their place (BIC)")
        best_sub = min(combined(s.rms_h1) for s in subs)
        if combined(c.rms_h1) > GENERALISE_RATIO * best_sub:
            reasons.append(f"does not generalise: held-out first-harmonic residual {combined(c.rms_h1):.3g} N "
                           f"against {best_sub:.3g} N without it")
        small = [e for e in c.effects if c.contributions_N[e] < threshold_N]
        if small:
            reasons.append("below practical size: " + ", ".join(
                f"{e} contributes at most {c.contributions_N[e]:.3g} N < {threshold_N:.3g} N"
                for e in small))
        c.admissible = not reasons
        c.verdict = "admissible" if c.admissible else "; ".join(reasons)
    out[0].verdict = "reference: the baseline's runout refitted, no extra effect"
    return out


def choose(cands: list):
    """The admissible extension with the lowest criterion, or None (cause ``none``)."""
    ok = [c for c in cands[1:] if c.admissible]
    return min(ok, key=lambda c: c.criterion) if ok else None
