"""Captions written from the data: ranges, where the maxima lie, how far the linear model is from the
nonlinear rig, failed points and the thesis's numbers beside ours."""
import re

import numpy as np

from ..studies.kinds import kind_of
from .columns import axes, curves, label_of, linear_pairs, unit_of
from .figures_beat import beat_caption
from .figures_lateral import lateral_caption
from .figures_steering import steering_caption
from .figures_manoeuvres import manoeuvre_caption
from .figures_production import production_caption
from .figures_montecarlo import montecarlo_caption
from .figures_chapter5 import chapter5_note
from .figures_vehicle import campbell_caption, conclusions_caption
from .plotting import floored, phase_label

PREFERRED = ("Fx_pp_N", "Fz_pp_N")
MAX_CURVES = 4                          # beyond this a caption summarises instead of listing each curve
#: the captions a study kind names (``StudyKind.caption``): tables that are not a curve over speed
CAPTIONS = {"vehicle_campbell": campbell_caption, "conclusions": conclusions_caption, "manoeuvre": manoeuvre_caption,
            "fixed_axle_lateral": lateral_caption, "production_batch": production_caption,
            "tyre_beat": beat_caption, "steering_wheel": steering_caption, "production_montecarlo": montecarlo_caption}
PACEJKA_NOTE = ("the dash-dotted curve is Pacejka's linear model as the thesis describes it (p. 51): the linearised "
                "equation plus the rolling resistance Fr = Fr0 + Ar (Fz - Fz0) of Table C.1 slowing the wheel; the "
                "thesis prints no equation for it, so this is a reconstruction")
#: what a figure draws beyond its table, by the figure a kind names (``StudyKind.figure``)
FIGURE_NOTES = {"chapter5": chapter5_note,
                "frf_axle_height": lambda study: [PACEJKA_NOTE],
                "frf_runout": lambda study: [PACEJKA_NOTE, "the rig's phase is referred to its analysis window, "
                                             "not to the runout, and is not drawn"]}


def _fmt(v) -> str:
    if isinstance(v, str):
        return v
    return f"{v:.3g}" if abs(v) < 100 else f"{v:.0f}"


def _with_unit(v, col) -> str:
    unit = unit_of(col)
    return f"{_fmt(v)} {unit}".strip()


RAD = re.compile(r"(-?\d+(?:\.\d+)?(?:e-?\d+)?) rad\b(?!/)")


def _phases(text: str) -> str:
    """Raw radians in a label ("phase = 4.71239 rad") as fractions of pi with degrees."""
    return RAD.sub(lambda m: phase_label(float(m.group(1))), text)


def _extent(df, col, x) -> str:
    sub = df[[x, col]].dropna()
    if sub.empty:
        return ""
    name = label_of(col).split(" [")[0]
    if unit_of(col) == "N":
        _, floor, below = floored(df.loc[sub.index], col)
        if below:
            return (f"{name} stays below the round-off floor of {floor:.1g} N at every point: reported as 0 "
                    "(no force of this kind arises)")
    lo, hi = sub[col].min(), sub[col].max()
    if hi - lo <= 1e-3 * max(abs(hi), abs(lo)):
        return f"{name} stays at {_with_unit(hi, col)} (within 0.1 %) over the whole range"
    i = sub[col].idxmax()
    return (f"{name} spans {_with_unit(sub[col].min(), col)} to "
            f"{_with_unit(sub[col].max(), col)}, largest at {x.split('_')[0]} = {_with_unit(sub.loc[i, x], x)}")


def redoes(figure: str) -> str:
    """ "redoes thesis Fig. 4.9", or the study's own words when it goes beyond the thesis."""
    return f"redoes thesis {figure}" if figure.lower().startswith(("fig", "table", "eq")) else figure


def agreement(df, nonlinear, linear) -> str:
    a, b = df[nonlinear].to_numpy(float), df[linear].to_numpy(float)
    mask = np.isfinite(a) & np.isfinite(b) & (np.abs(b) > 1e-9 * np.nanmax(np.abs(b)))
    if not mask.any():
        return ""
    dev = np.abs(a[mask] - b[mask]) / np.abs(b[mask])
    return (f"{linear} and {nonlinear} differ by {100 * np.median(dev):.2g} % (median), "
            f"{100 * dev.max():.2g} % at most")


TWIN_PART_REL = 0.05        # twin and nonlinear car "part" beyond this relative difference


def twin_parts(df) -> list[str]:
    """Where the full car's frequency-domain twin and the nonlinear car part: their Fz and Fx amplitudes
    at the same non-uniformity and speed, and the speeds where the twin's linear contact force would
    lift the tyre off (the nonlinear car's contact force stops at zero there; the twin's does not)."""
    if "model" not in df.columns:
        return []
    ok = df[df["status"] == "ok"]
    twin, car = ok[ok["model"] == "full_vehicle_twin"], ok[ok["model"] == "full_vehicle"]
    if twin.empty:
        return []
    keys = ["nonuniformity", "phase_rad", "speed_kmh"]
    twin, car = twin.assign(phase_rad=twin["phase_rad"].fillna(-1.0)), car.assign(phase_rad=car["phase_rad"].fillna(-1.0))
    both = car.merge(twin, on=keys, suffixes=("", "_twin"))
    parts = []
    for col in ("Fz_amp_N", "Fx_amp_N"):
        if both.empty or col not in both or f"{col}_twin" not in both:
            continue
        dev = (both[f"{col}_twin"] - both[col]).abs() / both[col].abs().clip(lower=1e-9)
        apart = both[dev > TWIN_PART_REL]
        name = label_of(col).split(" [")[0]
        text = (f"the linear twin and the nonlinear full car differ in {name} by {100 * dev.median():.2g} % "
                f"(median of {len(both)} speeds), {100 * dev.max():.2g} % at most")
        if len(apart):
            text += (f"; they part (> {100 * TWIN_PART_REL:.0f} %) at "
                     + ", ".join(f"{v:g}" for v in sorted(set(apart["speed_kmh"]))) + " km/h")
        parts.append(text)
    if "lift_off" in twin:
        lifted = twin[twin["lift_off"].astype(bool)]
        if len(lifted):
            parts.append("the twin's linear contact force exceeds the static load (lift-off: the linear twin "
                         "no longer describes the car) at " + ", ".join(f"{v:g}" for v in sorted(set(lifted["speed_kmh"])))
                         + " km/h")
        else:
            parts.append("the twin's contact force stays above zero at every speed (no lift-off)")
    return parts


def _over_curves(groups, col, x) -> str:
    """Many curves: where the largest and smallest peaks of ``col`` lie."""
    peaks = [(g[col].max(), label, g.loc[g[col].idxmax(), x]) for label, g in groups if g[col].notna().any()]
    hi, lo = max(peaks), min(peaks)
    name = label_of(col).split(" [")[0]
    return (f"over the {len(groups)} curves, the largest {name} is {_with_unit(hi[0], col)} ({hi[1]}, "
            f"{x.split('_')[0]} = {_with_unit(hi[2], x)}) and the smallest peak {_with_unit(lo[0], col)} ({lo[1]})")


def _tyre_bodies_on_cars(summary: dict) -> list:
    """The quarter car's and the full car's Fz amplitude per tyre body (``Chapter5.summary``)."""
    texts = []
    for key, ratio in summary.items():
        if not key.startswith("Fz_amp_full_over_quarter_at_"):
            continue
        speed, tm = key.removeprefix("Fz_amp_full_over_quarter_at_").split("kmh_", 1)
        quarter = summary[f"Fz_amp_N_at_{speed}kmh_quarter_car_{tm}"]
        full = summary[f"Fz_amp_N_at_{speed}kmh_full_vehicle_{tm}"]
        texts.append(f"{tm.replace('_', '-')} tyre: {_fmt(quarter)} N on the quarter car, {_fmt(full)} N on "
                     f"the full car (x{ratio:.2f})")
    return [f"Fz amplitude at {speed} km/h, " + "; ".join(texts)] if texts else []


def caption(df, study, summary: dict, comparisons: list) -> str:
    ok = df[df["status"] == "ok"]
    x, groups = axes(df)
    parts = [f"{redoes(study.figure)}, with tyre set {summary.get('tyre', study.tyre)} over "
             f"{summary.get('points', len(df))} operating points"]
    own = kind_of(study).caption
    if own and len(ok):
        parts += CAPTIONS[own](ok, summary)
    elif x is not None and len(ok):
        pairs = [p for p in linear_pairs(ok) if unit_of(p[0]) != "rad"]   # phases: no spans, no % apart
        cols = [c for c in PREFERRED if c in ok.columns] + [p[0] for p in pairs]
        cols = list(dict.fromkeys(cols))[:3] or [c for c in ok.columns if unit_of(c) and c != x and c not in groups][:1]
        groups = [(_phases(label), g) for label, g in curves(ok)]
        if len(groups) <= MAX_CURVES:
            for label, g in groups:
                where = f"at {label}: " if label else ""
                texts = [t for t in (_extent(g, c, x) for c in cols) if t]
                if texts:
                    parts.append(where + "; ".join(texts))
        else:
            parts += [_over_curves(groups, c, x) for c in cols]
        parts += [t for t in (agreement(ok, nl, lin) for nl, lin in pairs) if t]
        parts += twin_parts(df)
    parts += _tyre_bodies_on_cars(summary)
    note = FIGURE_NOTES.get(kind_of(study).figure)
    if note:
        parts += note(study)
    if "figure_error" in summary:
        parts.append(f"the figure could not be drawn: {summary['figure_error']}")
    failed = summary.get("failed_points", len(df) - len(ok))
    parts.append(f"{failed} point(s) failed (listed below)" if failed else "every point ran")
    for c in comparisons:
        if c.verdict == "not computed":
            parts.append(f"the thesis states {c.quantity} = {_fmt(c.thesis)} {c.unit} ({c.source}); "
                         "no number of ours answers it yet")
        else:
            parts.append(f"{c.quantity}: thesis {_fmt(c.thesis)} {c.unit}, ours {_fmt(c.ours)} {c.unit} "
                         f"({c.ours_label}), {100 * c.rel_dev:.1f} % apart: {c.verdict} "
                         f"(tolerance {100 * c.rel_tol:.0f} %)")
    return _phases(". ".join(p[0].upper() + p[1:] for p in parts) + ".")
