"""The thesis's conclusions (sections 5.6 and 6.1) computed from the chapter-5 study tables, per model.

Each claim becomes a number of ours (a ratio of two of our curves, or a force amplitude), a criterion it
must beat and a verdict: "holds", "does not hold", or "not evaluated" (the data for it is not there,
e.g. a quick grid without a point near the resonance speed). Every (model, tyre body) present in the
tables is evaluated, so rows of a model added later (the rolling full vehicle) are picked up as they
come. Force amplitudes are half the peak-to-peak at the wheel-hub joint, as the thesis plots them.
"""
import math

import numpy as np
import pandas as pd

from ..paths import vehicle_dir

FIXED = "fixed_axle"
BAND_KMH = (80.0, 120.0)        # "the speed range from which most customer feedback is received" (ch. 5)
LOW_KMH = 50.0                  # peak against harmonic: "up to 50 km/h" (5.6, 6.1)
LOW_SPEED_KMH = 6.0             # "the speed at which radial force variations are measured" (6.1)
AMPLIFIED = 1.05                # an amplification must exceed 5 %: a ratio of 1.01 is not a resonance
WINDOW = 0.15                   # a resonance speed's neighbourhood, +-15 %, on the study's speed grid,
MIN_WINDOW_KMH = 5.0            # and at least one step of the full car's 5 km/h grid (bounce is at ~8 km/h)
REL_TOL = 0.10                  # the thesis's "in the order of" N read as approximately (10 %)
# "larger" / "lower" needs more than 1 %: the fixed-axle amplitudes are tuned equal (180 N) and a periodic
# steady state is resolved to ~0.1 %, so a ratio of 1.005 says "equal", not "larger"
EQUAL = 0.01
# runout a sin(phi) (eq. 4.1) with stiffness CFza sin(phi + theta) (eq. 4.12): the runout's maximum
# (phi = pi/2) meets the stiffness minimum when theta = pi, the thesis's anti-phase (section 5.5)
ANTI_PHASE_RAD = math.pi
# the mode driving each resonance of the non-uniform (front-left) wheel, per model's mode names
RESONANCE_MODES = {"bounce": ("bounce", "body bounce"), "wheel hop": ("wheel hop", "front wheel hop")}
COLUMNS = ["claim", "model", "tyre_model", "quantity", "thesis", "verdict", "status", "error",
           "ours", "criterion", "unit", "detail", "ref_id", "source", "thesis_model"]
# "not significantly influenced" (5.6, 4th point) read as: the four phases' largest Fx within 25 % of the smallest
PHASE_FX_SPREAD = 1.25
# "the dip is not visible" (5.4) read as: the low-speed Fx minimum less than 25 % below the lowest speed's Fx
NO_DIP = 0.25
DIP_FROM_KMH = 10.0             # a dip needs a point below ~10 km/h to start from (eq. 4.29's minimum is ~40 km/h)
CLAIMS = {
    "a1": ("suspension resonances amplify the radial force variation",
           "p. 67, section 5.6 (1st point); p. 68, section 6.1"),
    "a2": ("in 80-120 km/h the force variation is amplified relative to the fixed axle",
           "p. 67, section 5.6 (1st point)"),
    "b1": ("'peak' gives larger force variations than 'harmonic' up to 50 km/h",
           "p. 67, section 5.6 (3rd point); p. 69, section 6.1"),
    "b2": ("above 50 km/h the force variations are higher with 'harmonic'", "p. 67, section 5.6 (3rd point)"),
    "c1": ("the anti-phase combination gives the lowest radial force variation of the four phases",
           "p. 67, section 5.6 (4th point); p. 69, section 6.1"),
    "c2": ("the longitudinal force variations are not significantly influenced by the phase of the combination",
           "p. 67, section 5.6 (4th point); Fig. 5.14"),
    "d1": ("anti-phase gives lower radial force variation than runout or stiffness variation alone (80-120 km/h)",
           "p. 69, section 6.1"),
    "d2": ("maximal radial force variation in 80-120 km/h, anti-phase", "p. 69, section 6.1"),
    "d3": ("maximal radial force variation in 80-120 km/h, runout only", "p. 69, section 6.1"),
    "d4": ("maximal radial force variation in 80-120 km/h, stiffness variation only", "p. 69, section 6.1"),
    "d5": ("stiffness variation alone gives ~25 % more radial force variation than runout alone (225 against 180 N, "
           "80-120 km/h)", "p. 69, section 6.1"),
    "e1": ("stiffness variation gives larger radial force variation than runout (models with suspension)",
           "p. 67, section 5.6 (2nd point)"),
    "e2": ("stiffness variation gives smaller longitudinal force variation than runout",
           "p. 67, section 5.6 (2nd point)"),
    "f1": ("runout: longitudinal force variation in 80-120 km/h exceeds that at ~6 km/h", "p. 68, section 6.1"),
    "g1": ("the full vehicle's wheel hop lies at a higher speed than the quarter car's", "p. 58-59, section 5.1"),
    "h1": ("under stiffness variation the full vehicle's radial force variations clearly dominate the quarter car's",
           "p. 60, section 5.2; Fig. 5.6"),
    "i1": ("runout: the full car's chassis y-acceleration slightly dominates its x-acceleration", "p. 59, section 5.1; Fig. 5.5"),
    "j1": ("with the 'harmonic' profile the low-speed dip of the longitudinal force variation is not visible",
           "p. 64, section 5.4; Fig. 5.12"),
}
ALL_MODELS = ("fixed_axle", "quarter_car", "full_vehicle")
#: the models the thesis drew each claim from (its figures and words); rows of the other models are ours
#: beyond the thesis, and the fixed axle's are tuned to 180 N by construction where a claim compares Fz
THESIS_MODELS = {"a1": ("quarter_car",), "a2": ("quarter_car", "full_vehicle"), "b1": ("quarter_car", "full_vehicle"),
                 "b2": ("quarter_car", "full_vehicle"), "c1": ("full_vehicle",), "c2": ("full_vehicle",),
                 "d1": ("full_vehicle",), "d2": ("full_vehicle",), "d3": ("full_vehicle",), "d4": ("full_vehicle",),
                 "d5": ("full_vehicle",), "e1": ("quarter_car", "full_vehicle"), "e2": ("quarter_car", "full_vehicle"),
                 "f1": ALL_MODELS, "g1": ("full_vehicle",), "h1": ("full_vehicle",), "i1": ("full_vehicle",),
                 "j1": ALL_MODELS}
THESIS_TYRE = ("single_point", "point_spring")     # the thesis's tyre: a single contact point
D_REFERENCE = {"d2": "ch6_fz_anti_phase", "d3": "ch6_fz_runout_only", "d4": "ch6_fz_stiffness_only"}


def verdict(ours: float, criterion: float, rule: str) -> str:
    """rule '>' / '<': ours above / below the criterion by more than EQUAL; '~': within REL_TOL of it."""
    if ours is None or criterion is None or not (math.isfinite(ours) and math.isfinite(criterion)):
        return "not evaluated"
    ok = {">": ours > criterion * (1 + EQUAL), "<": ours < criterion * (1 - EQUAL),
          "~": abs(ours - criterion) <= REL_TOL * abs(criterion)}[rule]
    return "holds" if ok else "does not hold"


def _thesis_text(criterion, rule, unit, words=""):
    if rule == "~":
        return f"about {criterion:g} {'' if unit == '-' else unit}".strip()
    return f"{rule} {criterion:g}" + (f" ({words})" if words else "")


def _row(cid, model, tm, quantity, ours, criterion, rule, unit="-", words="", ref_id="", detail=""):
    text, source = CLAIMS[cid]
    ours = float(ours) if ours is not None and np.isfinite(ours) else float("nan")
    if rule != "~" and abs(ours - criterion) <= EQUAL * abs(criterion):
        detail = "; ".join(d for d in (detail, "equal within 1 %") if d)
    return {"claim": f"{cid}: {text}", "model": model, "tyre_model": tm, "quantity": quantity,
            "thesis": _thesis_text(criterion, rule, unit, words), "verdict": verdict(ours, criterion, rule),
            "status": "ok", "error": "", "ours": ours, "criterion": float(criterion), "unit": unit,
            "detail": detail, "ref_id": ref_id, "source": source,
            "thesis_model": model in THESIS_MODELS[cid] and tm in THESIS_TYRE}


def _ok(df):
    if df is None or not len(df) or "status" not in df:
        return pd.DataFrame(columns=["model", "tyre_model", "speed_kmh"])
    return df[df["status"] == "ok"]


def _pairs(*tables):
    """(model, tyre_model) present in any of the tables, in order of appearance."""
    seen = []
    for df in tables:
        for key in zip(df.get("model", []), df.get("tyre_model", [])):
            if key not in seen:
                seen.append(key)
    return seen


def _curve(df, model, tm, col, phase=None):
    """Series speed_kmh -> col for one model / tyre body (and phase, for ch5-phase)."""
    sub = df[(df["model"] == model) & (df["tyre_model"] == tm)] if len(df) else df
    if phase is not None and len(sub):
        sub = sub[np.isclose(np.mod(sub["phase_rad"].astype(float), 2 * math.pi), np.mod(phase, 2 * math.pi))]
    if not len(sub) or col not in sub:
        return pd.Series(dtype=float)
    return sub.groupby("speed_kmh")[col].max().sort_index()


def _band_max(curve, lo, hi):
    sel = curve[(curve.index >= lo) & (curve.index <= hi)]
    return float(sel.max()) if len(sel) else float("nan")


def _at(curve, v):
    """The curve at speed v: the grid value, or linear between neighbours at most one 5 km/h step apart."""
    if v in curve.index:
        return float(curve[v])
    below, above = curve.index[curve.index < v], curve.index[curve.index > v]
    if len(below) and len(above) and above.min() - below.max() <= MIN_WINDOW_KMH:
        return float(np.interp(v, [below.max(), above.min()], [curve[below.max()], curve[above.min()]]))
    return float("nan")


def _baseline(df, tm):
    """The fixed-axle curve to compare a model against: same tyre body, else the single-point one."""
    for t in (tm, "single_point"):
        c = _curve(df, FIXED, t, "Fz_amp_N")
        if len(c):
            return c
    return pd.Series(dtype=float)


def resonance_speeds(campbell, model, tm) -> dict:
    """{'bounce': km/h, 'wheel hop': km/h} of order 1 for a model (its tyre body, else any)."""
    ok = _ok(campbell)
    ok = ok[(ok.get("order") == 1)] if len(ok) else ok
    out = {}
    for label, names in RESONANCE_MODES.items():
        for pick in (lambda d: d[(d["model"] == model) & (d["tyre_model"] == tm)], lambda d: d[d["model"] == model]):
            sub = pick(ok) if len(ok) else ok
            sub = sub[sub["mode"].isin(names)] if len(sub) else sub
            if len(sub):
                out[label] = float(sub["speed_kmh"].iloc[0])
                break
    return out


def _window(v):
    return max(WINDOW * v, MIN_WINDOW_KMH)


def own_peak(curve, v, other):
    """(peak / trough, detail) of a resonance in a model's own curve: the largest value within the window
    around its speed v over the smallest between the window and halfway to the other resonance's speed.
    The thesis's "amplified by the suspension's eigenfrequencies" is a peak standing out of the model's
    own curve; a quarter car under runout carries less than the fixed axle's 180 N at bounce (the body
    follows the runout at low frequency), so the fixed axle is no baseline for it."""
    w = _window(v)
    near = curve[(curve.index >= v - w) & (curve.index <= v + w)]
    if other is None or not len(near):
        return float("nan"), "no grid point near the resonance" if other is not None else "other resonance unknown"
    mid = 0.5 * (v + other)
    lo, hi = (v + w, mid) if other > v else (mid, v - w)
    side = curve[(curve.index > lo) & (curve.index < hi)]
    if not len(side):
        return float("nan"), f"no grid point between {lo:.0f} and {hi:.0f} km/h"
    return (float(near.max() / side.min()),
            f"peak {near.max():.0f} N at {near.idxmax():g} km/h over {side.min():.0f} N at {side.idxmin():g} km/h")


def _amplification(tables, nu_study, nu_label, campbell):
    df = _ok(tables.get(nu_study))
    rows = []
    for model, tm in _pairs(df):
        if model == FIXED:
            continue
        base, curve = _baseline(df, tm), _curve(df, model, tm, "Fz_amp_N")
        speeds = resonance_speeds(campbell, model, tm)
        for label, other in (("bounce", "wheel hop"), ("wheel hop", "bounce")):
            v = speeds.get(label)
            ratio, where = own_peak(curve, v, speeds.get(other)) if v is not None else (float("nan"), "")
            where = f"{label} speed {v:.0f} km/h: {where}" if v is not None else "no resonance speed known"
            rows.append(_row("a1", model, tm, f"{nu_label}: Fz amplitude at the {label} peak / its own trough",
                             ratio, AMPLIFIED, ">", words="amplified", detail=where))
        ratio = _band_max(curve, *BAND_KMH) / _band_max(base, *BAND_KMH)
        rows.append(_row("a2", model, tm, f"{nu_label}: max Fz amplitude 80-120 km/h / fixed axle",
                         ratio, 1.0, ">", words="amplified"))
    return rows


def _peak_harmonic(tables):
    peak, harm = _ok(tables.get("ch5-peak")), _ok(tables.get("ch5-harmonic"))
    rows = []
    for model, tm in _pairs(peak, harm):
        for col, name in (("Fz_amp_N", "Fz"), ("Fx_amp_N", "Fx")):
            p, h = _curve(peak, model, tm, col), _curve(harm, model, tm, col)
            common = p.index.intersection(h.index)
            for cid, sel, num, den, words in (
                    ("b1", common[common <= LOW_KMH], p, h, "peak larger"),
                    ("b2", common[common > LOW_KMH], h, p, "harmonic larger")):
                ratio = float(num[sel].mean() / den[sel].mean()) if len(sel) else float("nan")
                span = "up to 50 km/h" if cid == "b1" else "above 50 km/h"
                what = "peak / harmonic" if cid == "b1" else "harmonic / peak"
                rows.append(_row(cid, model, tm, f"mean {name} amplitude {span}, {what}", ratio, 1.0, ">", words=words))
    return rows


def _phases(tables):
    ph, runout, stiff = (_ok(tables.get(n)) for n in ("ch5-phase", "ch5-runout", "ch5-stiffness"))
    rows = []
    for model, tm in _pairs(ph):
        sub = ph[(ph["model"] == model) & (ph["tyre_model"] == tm)]
        phases = sorted({float(x) for x in sub["phase_rad"].dropna()})
        anti = [x for x in phases if math.isclose(math.cos(x - ANTI_PHASE_RAD), 1.0, abs_tol=1e-9)]
        others = [x for x in phases if x not in anti]
        a = _curve(ph, model, tm, "Fz_amp_N", ANTI_PHASE_RAD) if anti else pd.Series(dtype=float)
        peaks = [float(_curve(ph, model, tm, "Fz_amp_N", x).max()) for x in others]
        ratio = float(a.max()) / min(peaks) if len(a) and peaks else float("nan")
        rows.append(_row("c1", model, tm, "max Fz amplitude, anti-phase / lowest of the other phases",
                         ratio, 1.0, "<", words="lowest"))
        band = {"anti-phase": _band_max(a, *BAND_KMH),
                "runout only": _band_max(_curve(runout, model, tm, "Fz_amp_N"), *BAND_KMH),
                "stiffness only": _band_max(_curve(stiff, model, tm, "Fz_amp_N"), *BAND_KMH)}
        singles = [v for k, v in band.items() if k != "anti-phase" and math.isfinite(v)]
        ratio = band["anti-phase"] / min(singles) if singles else float("nan")
        rows.append(_row("d1", model, tm, "max Fz amplitude 80-120 km/h, anti-phase / lower of the single ones",
                         ratio, 1.0, "<", words="lower"))
        rows.append(_phase_fx(ph, model, tm, phases))
    ref = reference_values()
    for model, tm in _pairs(ph, runout, stiff):
        for cid, (df, phase) in {"d2": (ph, ANTI_PHASE_RAD), "d3": (runout, None), "d4": (stiff, None)}.items():
            rid = D_REFERENCE[cid]
            if rid not in ref or (model, tm) not in _pairs(df):
                continue          # a model the study does not run (ch5-phase: no quarter car) has no row
            value = _band_max(_curve(df, model, tm, "Fz_amp_N", phase), *BAND_KMH) if len(df) else float("nan")
            rows.append(_row(cid, model, tm, "max Fz amplitude 80-120 km/h [N]", value, ref[rid], "~", unit="N",
                             ref_id=rid, detail=_tuned_note(model)))
        if {"ch6_fz_runout_only", "ch6_fz_stiffness_only"} <= set(ref):
            r = _band_max(_curve(runout, model, tm, "Fz_amp_N"), *BAND_KMH) if len(runout) else float("nan")
            st = _band_max(_curve(stiff, model, tm, "Fz_amp_N"), *BAND_KMH) if len(stiff) else float("nan")
            rows.append(_row("d5", model, tm, "max Fz amplitude 80-120 km/h, stiffness only / runout only",
                             st / r if r else float("nan"), ref["ch6_fz_stiffness_only"] / ref["ch6_fz_runout_only"], "~",
                             detail=_tuned_note(model)))
    return rows


def _tuned_note(model):
    return ("the fixed axle is tuned to 180 N by construction" if model == FIXED
            else "the thesis's number is the full vehicle's")


def _phase_fx(ph, model, tm, phases):
    """c2: the spread of the Fx amplitude over the phases at each speed, its largest."""
    curves = [_curve(ph, model, tm, "Fx_amp_N", x) for x in phases]
    spread = pd.concat(curves, axis=1).dropna() if curves else pd.DataFrame()
    ratio = float((spread.max(axis=1) / spread.min(axis=1)).max()) if len(spread) and len(phases) > 1 else float("nan")
    where = ""
    if math.isfinite(ratio):
        v = (spread.max(axis=1) / spread.min(axis=1)).idxmax()
        where = f"at {v:g} km/h: Fx {spread.loc[v].min():.0f} to {spread.loc[v].max():.0f} N"
    return _row("c2", model, tm, "Fx amplitude over the phases, largest / smallest (worst speed)", ratio,
                PHASE_FX_SPREAD, "<", words="not significantly influenced", detail=where)


def _stiffness_vs_runout(tables):
    runout, stiff = _ok(tables.get("ch5-runout")), _ok(tables.get("ch5-stiffness"))
    rows = []
    for model, tm in _pairs(runout, stiff):
        for cid, col, rule, words in (("e1", "Fz_amp_N", ">", "stiffness larger"), ("e2", "Fx_amp_N", "<", "stiffness smaller")):
            if cid == "e1" and model == FIXED:
                continue          # both are tuned to 180 N on the fixed axle: equal by construction
            r, s = _curve(runout, model, tm, col), _curve(stiff, model, tm, col)
            ratio = float(s.max() / r.max()) if len(r) and len(s) and r.max() > 0 else float("nan")
            rows.append(_row(cid, model, tm, f"max {col.split('_')[0]} amplitude, stiffness / runout", ratio, 1.0, rule,
                             words=words))
    return rows


def _full_over_quarter(tables):
    """h1: the full car's largest Fz under stiffness variation over the quarter car's, at the speeds both ran."""
    stiff = _ok(tables.get("ch5-stiffness"))
    pairs = _pairs(stiff)
    rows = []
    for model, tm in pairs:
        if model != "full_vehicle":
            continue
        full = _curve(stiff, model, tm, "Fz_amp_N")
        quarter = _curve(stiff, "quarter_car", tm, "Fz_amp_N")
        common = full.index.intersection(quarter.index)
        ratio = float(full[common].max() / quarter[common].max()) if len(common) else float("nan")
        rows.append(_row("h1", model, tm, "stiffness variation: max Fz amplitude, full vehicle / quarter car", ratio,
                         AMPLIFIED, ">", words="clearly dominate",
                         detail=f"at the {len(common)} speed(s) both ran" if len(common) else ""))
    return rows


def _ay_over_ax(tables):
    """i1: runout, the full car's chassis accelerations (its rows of ch5-runout): largest ay over largest ax."""
    runout = _ok(tables.get("ch5-runout"))
    rows = []
    for model, tm in _pairs(runout):
        ax, ay = (_curve(runout, model, tm, c) for c in ("ax_amp_mps2", "ay_amp_mps2"))
        if model != "full_vehicle" or not len(ax.dropna()) or not len(ay.dropna()):
            continue
        rows.append(_row("i1", model, tm, "runout: max chassis ay amplitude / max ax amplitude",
                         float(ay.max() / ax.max()), 1.0, ">", words="ay slightly dominates",
                         detail=f"ax {ax.max():.3f}, ay {ay.max():.3f} m/s2"))
    return rows


def low_speed_dip(curve) -> float:
    """1 - (smallest Fx up to 50 km/h) / (Fx at the lowest speed, at most DIP_FROM_KMH): 0 without a dip."""
    low = curve[curve.index <= LOW_KMH]
    if not len(low) or low.index.min() > DIP_FROM_KMH or not low.iloc[0] > 0:
        return float("nan")
    return float(1.0 - low.min() / low.iloc[0])


def _harmonic_dip(tables):
    harm = _ok(tables.get("ch5-harmonic"))
    return [_row("j1", model, tm, "harmonic: low-speed Fx dip depth, 1 - min / lowest-speed value",
                 low_speed_dip(_curve(harm, model, tm, "Fx_amp_N")), NO_DIP, "<", words="no dip")
            for model, tm in _pairs(harm)]


def _fx_speed(tables):
    runout = _ok(tables.get("ch5-runout"))
    rows = []
    for model, tm in _pairs(runout):
        c = _curve(runout, model, tm, "Fx_amp_N")
        low = _at(c, LOW_SPEED_KMH)
        rows.append(_row("f1", model, tm, "runout: max Fx amplitude 80-120 km/h / Fx amplitude at 6 km/h",
                         _band_max(c, *BAND_KMH) / low if low else float("nan"), 1.0, ">", words="larger at speed"))
    return rows


def _wheel_hop_speeds(campbell):
    ok = _ok(campbell)
    if not len(ok) or "full_vehicle" not in set(ok["model"]):
        return []
    full = resonance_speeds(campbell, "full_vehicle", "").get("wheel hop")
    rows = []
    for tm in dict.fromkeys(ok[ok["model"] == "quarter_car"]["tyre_model"]):
        qc = resonance_speeds(campbell, "quarter_car", tm).get("wheel hop")
        ratio = full / qc if full and qc else float("nan")
        rows.append(_row("g1", "full_vehicle", "point_spring",
                         f"wheel-hop speed (order 1), full car / quarter car ({tm.replace('_', '-')} tyre)",
                         ratio, 1.0, ">", words="higher",
                         detail=f"full car {full:.1f} km/h, quarter car ({tm}) {qc:.1f} km/h" if full and qc else ""))
    return rows


def reference_values() -> dict:
    """The thesis's numbers of section 6.1 from vehicle/thesis_reference.csv (the one reference table)."""
    ref = pd.read_csv(vehicle_dir() / "thesis_reference.csv")
    return {r.id: float(r.value) for r in ref.itertuples() if r.id in D_REFERENCE.values()}


def evaluate(tables: dict) -> pd.DataFrame:
    """Every claim's rows from ``tables`` (study name -> table); missing tables give no rows or
    'not evaluated' ones, never an error."""
    campbell = tables.get("campbell")
    rows = (_amplification(tables, "ch5-runout", "runout", campbell)
            + _amplification(tables, "ch5-stiffness", "stiffness variation", campbell)
            + _peak_harmonic(tables) + _phases(tables) + _stiffness_vs_runout(tables) + _fx_speed(tables)
            + _wheel_hop_speeds(campbell) + _full_over_quarter(tables) + _ay_over_ax(tables) + _harmonic_dip(tables))
    return pd.DataFrame(rows, columns=COLUMNS)


def conclusions_summary(df: pd.DataFrame) -> dict:
    """Counts of verdicts, and the full vehicle's 80-120 km/h numbers under the thesis's reference ids
    (the report puts them beside the thesis's with its own tolerance; the other models' are in the table)."""
    counts = df["verdict"].value_counts() if len(df) else {}
    out = {f"claims_{k.replace(' ', '_')}": int(counts.get(k, 0)) for k in ("holds", "does not hold", "not evaluated")}
    for r in df[df["ref_id"].fillna("") != ""].itertuples() if len(df) else []:
        if math.isfinite(r.ours) and r.model == "full_vehicle":     # the thesis's numbers are the full car's
            out[f"{r.ref_id}@{r.model.replace('_', ' ')}, {r.tyre_model.replace('_', '-')} tyre"] = float(r.ours)
    return out
