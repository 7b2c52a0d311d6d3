"""Which causes the order harmonics call for, and what the data cannot decide (HSU tables and the like).

Baseline (the thesis's): every harmonic is runout, on the single point (runout per order, refitted).
Extending the model is one move at a time: a term (cause, order) of :mod:`.causes` or the rigid-ring
body. Forward selection takes the move with the lowest BIC while it is admissible:
1. it earns its parameters: BIC lower by at least :data:`BIC_MARGIN` (strong evidence, Kass & Raftery
   1995) and at least :data:`MIN_DOF` real values left over;
2. it is of practical size: it changes the predicted harmonics by at least ``PRACTICAL_FRACTION`` of
   the largest measured first-harmonic RFV, somewhere;
3. it is resolved: its amplitude's 95 % interval excludes zero (a ring's frequencies lie inside their
   bounds, not on them).
Rivals: a move of the chosen model is *not separable* from another (of another cause) when the other
leaves the BIC within :data:`RIVAL_MARGIN`, or an rms residual within :data:`RIVAL_RMS_RATIO` of the
chosen one's (the difference is the model-form error's luck), or reproduces the chosen model's own
prediction to within the residual the chosen model leaves, or could not be fitted at all for too few
values; the verdict names both and the measurement that separates them, and the cause names every candidate
of such a move ("a|b", :func:`cause_name`) instead of picking one. With no admissible move the cause is ``none``.
Costs on the ring: its frequencies are profiled once (the ring move), a term on the ring is screened at
the current frequencies and the contenders (BIC within the two margins of the best) refitted locally.
"""
import math

import numpy as np

from .causes import CAUSES, RING, RUNOUT, SINGLE_POINT, Fit, Observations, cause_orders, fit, rms_N

BIC_MARGIN = 6.0
RIVAL_MARGIN = 6.0
RIVAL_RMS_RATIO = 1.2      # a rival leaves at most this multiple of the chosen model's rms residual
PRACTICAL_FRACTION = 0.10
MIN_DOF = 1
MAX_MOVES = 3
#: BICs closer than this are a tie: equivalent columns (a tread force and an effective-radius variation,
#: see SEPARATING) differ only by the fit's rounding, and the causes' rank decides instead of the last digits
BIC_TIE = 1e-3

SEPARATING = {
    frozenset({RUNOUT, "radial_stiffness_variation"}):
        "the unloaded geometric radial runout (an end-of-line H{k}RR_mm record), or TFV with phases at three or "
        "more speeds",
    frozenset({"mass_unbalance", RING}):
        "harmonics H2-H4 at speeds where n x the wheel's rotation frequency nears the ring modes (60-110 Hz "
        "vertical, 25-60 Hz rotational), or more speeds spread over the range (a resonance bends, a speed-squared "
        "growth does not), or a balancing-machine check of the wheel",
    frozenset({"effective_radius_variation", "radial_stiffness_variation"}):
        "the unloaded geometric radial runout (an end-of-line H{k}RR_mm record: RFV beyond CFz x runout is the "
        "stiffness variation), or phases (H{k}RFV_phase_deg with H{k}TFV_phase_deg), or TFV at low speed (below "
        "~60 km/h an effective-radius variation's TFV and the runout's differ in shape; above, they scale alike)",
    # on the free axle a tread force Ft is the tread deflection Ft / CFx, which relaxes like the slip of the
    # effective-radius variation Ft (re / CFkappa + i n / CFx): the same TFV at every speed and order
    # (tests/diagnose/test_diagnose_tangential.py)
    frozenset({"effective_radius_variation", "tangential_force_variation"}):
        "TFV at a second wheel load (an effective-radius variation's TFV scales with the slip stiffness CFkappa, "
        "which grows with the load; a tread force's does not): at one load the two give the same TFV at every "
        "speed",
}
DEFAULT_SEPARATING = "more speeds over a wider range, with phases"


def _move_cause(move) -> str:
    return RING if move == RING else move[0]


def separating_measurement(a: str, b: str) -> str:
    for pair, text in SEPARATING.items():
        if {a, b} <= pair or (a in pair and b in pair):
            return text
    if RING in (a, b) and "mass_unbalance" in (a, b):
        return SEPARATING[frozenset({"mass_unbalance", RING})]
    return DEFAULT_SEPARATING


def _with(base: Fit, move):
    if move == RING:
        return base.terms, RING
    return base.terms + (move,), base.body


def has_ring(pl) -> bool:
    """The ring is a move only for a tyre set with a [rigid_ring] block (its mass and inertia)."""
    return pl is None or pl.law is None or pl.law.tyre.rigid_ring is not None


def _moves(obs: Observations, current: Fit, causes, pl=None) -> list:
    have = set(current.terms)
    orders = [n for j, n in enumerate(obs.orders) if obs.present[:, j, :].any()]
    out = [(c, n) for c in causes if c != RUNOUT for n in cause_orders(c, orders) if (c, n) not in have]
    if current.body == SINGLE_POINT and has_ring(pl):
        out.append(RING)
    return out


def _change_N(new: Fit, old: Fit, obs: Observations) -> float:
    """Largest change of a predicted harmonic where the file has values [N] (of its amplitude when the
    file has no phases: the two fits' phase references are then their own)."""
    d = new.predicted - old.predicted if obs.phases else np.abs(new.predicted) - np.abs(old.predicted)
    return float(np.max(np.abs(d)[obs.present]))


def _resolved(new: Fit, move) -> tuple:
    ci = new.intervals()
    if move == RING:
        if new.at_bound:
            return False, "ring frequency on its bound"
        return True, ""
    from .causes import amplitude_keys
    lo, _ = ci[amplitude_keys(*move)[0]]
    return (lo > 0), "" if lo > 0 else "amplitude interval includes zero"


def judge_move(obs, current: Fit, new: Fit, move, threshold_N: float) -> list:
    reasons = []
    if new.dof < MIN_DOF:
        reasons.append(f"too few values ({new.n}) for {new.k} parameters")
    elif not new.bic <= current.bic - BIC_MARGIN:
        reasons.append(f"BIC {new.bic:.1f} not {BIC_MARGIN:g} below {current.bic:.1f}")
    size = _change_N(new, current, obs)
    if size < threshold_N:
        reasons.append(f"changes the harmonics by at most {size:.3g} N < {threshold_N:.3g} N")
    ok, why = _resolved(new, move)
    if not ok:
        reasons.append(why)
    return reasons


def _refit(obs, pl, current: Fit, mv, screened: Fit) -> tuple:
    terms, body = _with(current, mv)
    new = fit(obs, pl, terms, body, start=screened, ring_search="local")
    return (new.bic, mv, new)


def _by_bic(tried) -> list:
    """(bic, move, fit) by BIC; a run of ties (within :data:`BIC_TIE` of the one before) by the causes' rank."""
    def rank(t):
        c = _move_cause(t[1])
        return (CAUSES.index(c) if c in CAUSES else len(CAUSES), t[0])
    out, run = [], []
    for t in sorted(tried, key=lambda t: t[0]):
        if run and t[0] - run[-1][0] > BIC_TIE:
            out += sorted(run, key=rank)
            run = []
        run.append(t)
    return out + sorted(run, key=rank)


def label(move) -> str:
    return RING if move == RING else f"{move[0]} H{move[1]}"


def select(obs: Observations, pl, threshold_N: float, causes=CAUSES) -> dict:
    """Baseline, forward selection, rivals: {"baseline": Fit, "extended": Fit, "steps": [...],
    "rivals": [...], "cause": str}."""
    orders = [n for j, n in enumerate(obs.orders) if obs.present[:, j, :].any()]
    base = fit(obs, pl, [(RUNOUT, n) for n in orders])
    current, steps, chosen = base, [], []
    ring_tried = None
    for _ in range(MAX_MOVES):
        tried = []
        for mv in _moves(obs, current, causes, pl):
            terms, body = _with(current, mv)
            if mv == RING:
                # the ring's frequencies profiled once; a later step starts from the ring tried before
                new = fit(obs, pl, terms, body, start=ring_tried or current)
                ring_tried = new
            else:
                # on the ring a term is screened at the current ring frequencies; the contenders are refitted
                new = fit(obs, pl, terms, body, start=current, ring_search="held" if current.body == RING else "auto")
            tried.append((new.bic, mv, new))
        if current.body == RING and tried:
            top = min(b for b, _, _ in tried) + BIC_MARGIN + RIVAL_MARGIN
            tried = [(f.bic, mv, f) if b > top else _refit(obs, pl, current, mv, f) for b, mv, f in tried]
        if not tried:
            break
        tried = _by_bic(tried)
        taken = None
        for bic_, mv, new in tried:
            reasons = judge_move(obs, current, new, mv, threshold_N)
            steps.append({"move": label(mv), "bic": bic_, "rms_N": rms_N(new, obs),
                          "admissible": not reasons, "verdict": "; ".join(reasons) or "admissible"})
            if not reasons:
                taken = (mv, new, tried)
                break
        if taken is None:
            break
        mv, new, tried = taken
        chosen.append((mv, current, new, tried))
        current = new
    rivals = _rivals(obs, pl, current, chosen)
    candidates = cause_candidates(chosen, rivals)
    return {"baseline": base, "extended": current, "steps": steps, "rivals": rivals,
            "cause": cause_name(current, candidates), "candidates": candidates,
            "moves": [label(m) for m, *_ in chosen]}


def cause_candidates(chosen, rivals) -> list:
    """Per chosen move, the causes the data cannot tell from it (itself first)."""
    out = []
    for mv, *_ in chosen:
        alts = [_move_cause(mv)]
        for r in rivals:
            if r["chosen"] == label(mv):
                c = r["rival"].split(" ")[0]
                if c not in alts:
                    alts.append(c)
        out.append(alts)
    return out


def cause_name(final: Fit, candidates) -> str:
    """The extended model's name, where a move the data cannot separate from a rival names every
    candidate ("a|b"): a verdict of not separable picks none of them as the cause."""
    def rank(c):
        return CAUSES.index(c) if c in CAUSES else len(CAUSES)
    if not candidates:
        return final.name
    # one cause at several orders is named once, as in Fit.name
    parts = dict.fromkeys("|".join(sorted(alts, key=rank)) for alts in sorted(candidates, key=lambda a: rank(a[0])))
    return "+".join(parts)


def _rivals(obs, pl, final: Fit, chosen) -> list:
    """Moves that explain the data as well as a chosen one, in either of two senses:
    * statistically: its BIC is within RIVAL_MARGIN of the chosen step's, or (amplitudes only) its rms
      residual within RIVAL_RMS_RATIO of the chosen one's;
    * structurally: fitted to the chosen model's own noise-free prediction, it reproduces it to within
      the residual the chosen model leaves on the data (so no measurement of this kind and quality
      could tell them apart, whatever the luck of the model-form error)."""
    out = []
    for mv, before, after, tried in chosen:
        own = rms_N(after, obs)
        clean = Observations(obs.speeds_kmh, obs.orders,
                             after.predicted if obs.phases else np.abs(after.predicted).astype(complex),
                             obs.present, obs.phases, obs.sigma)
        for bic_, other, new in tried:
            if other == mv or _move_cause(other) == _move_cause(mv):
                continue
            a, b = _move_cause(mv), _move_cause(other)
            entry = {"chosen": label(mv), "rival": label(other), "bic_chosen": after.bic, "bic_rival": bic_,
                     "chosen_rms_N": own, "separate_by": separating_measurement(a, b)}
            if new.dof < MIN_DOF:
                # the rival could not even be fitted: the choice is the data's size, not its content
                out.append({**entry, "why": f"too few values ({new.n}) to fit {label(other)} ({new.k} parameters)"})
                continue
            stat = bic_ <= after.bic + RIVAL_MARGIN and new.bic <= before.bic - BIC_MARGIN
            # the residual ratio stands in for model-form luck where amplitudes alone absorb it; with phases
            # a 20 % larger residual over every complex value is a difference the BIC already weighs
            close = not obs.phases and rms_N(new, obs) <= RIVAL_RMS_RATIO * own
            terms, body = _with(before, other)
            mimic = rms_N(fit(clean, pl, terms, body, start=new), clean)
            # with phases a systematic difference of rms `mimic` over n values shows once n (mimic/own)^2
            # passes the BIC margin (its chi-square against the residual level); amplitudes alone keep the
            # stricter reading: hidden whenever it is below the residual
            hidden = (new.n * (mimic / own) ** 2 <= RIVAL_MARGIN) if (obs.phases and own > 0) else mimic <= own
            if stat or close or hidden:
                # the rival's own parameters in the final model (the chosen step swapped for it): where the
                # data cannot tell them apart, either reading is the measurement's (a tread force in newtons
                # beside the effective-radius variation in metres)
                swapped = _swapped(obs, pl, final, mv, other) or new
                out.append({**entry, "rival_params": swapped.params(),
                            "rival_ci95": {k: [json_bound(x) for x in v] for k, v in swapped.intervals().items()},
                            "rival_rms_N": rms_N(new, obs), "rival_rms_on_chosen_prediction_N": mimic,
                            "why": "BIC within margin" if stat else ("residual as small" if close else
                                                                      "reproduces the chosen model's prediction")})
    return out


def json_bound(x):
    """An interval end for the JSON summary: a word as it is, inf (a parameter the data does not bound)
    as the string "unbounded" (JSON has no inf)."""
    return x if isinstance(x, str) or math.isfinite(x) else ("unbounded" if x > 0 else "-unbounded")


def _swapped(obs, pl, final: Fit, mv, other) -> "Fit | None":
    """The final model refitted with term move ``mv`` replaced by ``other`` (None for a ring move, or a
    move the final model does not hold); the ring's frequencies searched near the final's."""
    if RING in (mv, other) or mv not in final.terms:
        return None
    terms = tuple(other if t == mv else t for t in final.terms)
    if final.body == RING:
        return fit(obs, pl, terms, RING, start=final, ring_search="local")
    return fit(obs, pl, terms, final.body)


def residual_reduction(base: Fit, ext: Fit, obs: Observations) -> float:
    b, e = rms_N(base, obs), rms_N(ext, obs)
    return 0.0 if b == 0 else 1.0 - e / b


def identifiability_notes(obs: Observations) -> list:
    """What the data as given cannot decide, whatever the fit (stated, not computed)."""
    notes = []
    n_speeds = int(np.sum(obs.present.any(axis=(1, 2))))
    if n_speeds == 1:
        notes.append("one speed: runout, stiffness variation, unbalance and the ring all scale a harmonic by a "
                     "constant at one speed; nothing that depends on speed can be told apart (measure at a second "
                     "and third speed)")
    elif n_speeds == 2:
        notes.append("two speeds: a speed-squared growth and a resonance both pass through two points per order, "
                     "and a trend cannot be checked for curvature; a third speed (better: five or more over the range) "
                     "separates them")
    if not obs.phases:
        notes.append("amplitudes only: the phase between causes of one order is known only through how their sum "
                     "changes with speed (its sign not at all); phases (H{k}*_phase_deg) would pin it")
    if not obs.present[:, :, 0].any():
        notes.append("no TFV: runout and radial stiffness variation give the same RFV at every speed on the single "
                     "point; TFV or the geometric runout separates them")
    return notes

