"""The chapter-5 figure: Fx and Fz amplitude at the wheel-hub joint against speed, a column per vehicle
model on one y-scale per force (the figure exists to compare the models), at most MAX_CURVES curves a
panel, and the stand-in profile a study runs on drawn beside the thesis figure it stands in for."""
import math
import re
import textwrap

from matplotlib.lines import Line2D
import numpy as np

from ..analysis.wheel_orders import Resonance, find
from .plotting import MAX_CURVES, TEXT_WIDTH_IN, failed_note, ok_rows, phase_label, plt, share_y

QUANTITIES = (("Fx_amp_N", "Fx amplitude [N]"), ("Fz_amp_N", "Fz amplitude [N]"))
#: vehicle models drawn in one panel: the twin (a second implementation of the full car) dashed beside it
GROUPS = (("fixed_axle", "fixed axle", ("fixed_axle",)), ("quarter_car", "quarter car", ("quarter_car",)),
          ("full_vehicle", "full car", ("full_vehicle", "full_vehicle_twin")))
MEMBER_STYLE = {"full_vehicle_twin": "--"}
MEMBER_WORD = {"full_vehicle_twin": "full-car twin (dashed)"}
TYRE_MARKER = {"single_point": "o", "rigid_ring": "s"}
TYRE_WORD = {"single_point": "single-point tyre", "rigid_ring": "rigid-ring tyre"}


def variant_label(name, phase) -> str:
    return name if phase is None or (isinstance(phase, float) and math.isnan(phase)) \
        else f"{name}, theta = {phase_label(phase)}"


def _variants(df):
    return list(dict.fromkeys(zip(df["nonuniformity"], df["phase_rad"].fillna(-1.0))))


def _groups(models):
    """[(title, members)] in the thesis's order; a model the report does not know is its own group."""
    known = {m for _, _, ms in GROUPS for m in ms}
    out = [(title, [m for m in ms if m in models]) for _, title, ms in GROUPS]
    out += [(m.replace("_", " "), [m]) for m in models if m not in known]
    return [(t, ms) for t, ms in out if ms]


def layout(df):
    """(columns, rows): columns [(title, models)], rows [(quantity, label, tyre_models)], splitting tyre
    bodies into rows and then the twin into its own column until no panel holds more than MAX_CURVES."""
    models = list(dict.fromkeys(df["model"]))
    tyres = list(dict.fromkeys(df["tyre_model"]))
    n_var = len(_variants(df))
    cols = _groups(models)
    n_mem = max(len(ms) for _, ms in cols)
    split_tyres = n_var * len(tyres) * n_mem > MAX_CURVES and len(tyres) > 1
    if n_var * (1 if split_tyres else len(tyres)) * n_mem > MAX_CURVES:
        cols = [(t if len(ms) == 1 or k == 0 else MEMBER_WORD.get(m, m).split(" (")[0], [m])
                for t, ms in cols for k, m in enumerate(ms)]
    tyre_sets = [[t] for t in tyres] if split_tyres else [tyres]
    rows = [(q, f"{label}" + (f"\n{TYRE_WORD.get(ts[0], ts[0])}" if split_tyres else ""), ts)
            for ts in tyre_sets for q, label in QUANTITIES]
    return cols, rows


def resonances(summary) -> list[Resonance]:
    return [Resonance.from_dict(d) for d in summary.get("resonances", [])]


def _resonance_speeds(summary, members, study):
    res = resonances(summary)
    out = []
    for label, car_mode in (("bounce", "body bounce"), ("wheel hop", "front wheel hop")):
        # the full car's own modes; the quarter car's (first tyre body) on the other columns
        r = (find(res, "full_vehicle", car_mode) if any(m.startswith("full_vehicle") for m in members)
             else find(res, "quarter_car", label, study.tyre_models[0]))
        if r is not None:
            out.append((label, r.speed_kmh(1)))
    return out


def _data(ax):
    return any(len(line.get_xdata()) for line in ax.get_lines())


def stand_in(study):
    """[(name, thesis figure, phi_deg, rc_mm, scaling words)] of the catalogue profiles marked STAND-IN
    that the study runs."""
    from ..models.catalogue import named_nonuniformity
    from ..params.nonuniformity_data import catalogue, catalogue_dir
    from ..params.tyre import load_tyre
    cat, out = catalogue(), []
    for name in dict.fromkeys(p.strip() for n in study.nonuniformity_names for p in n.split("+")):
        entry = cat.get(name, {})
        if "file" not in entry:
            continue
        head = (catalogue_dir() / entry["file"]).read_text().splitlines()[0]
        if "STAND-IN" not in head.upper():
            continue
        fig = re.search(r"Fig\.\s*[\d.]*\d", head)
        terms = named_nonuniformity(name, load_tyre(study.tyre)).terms("rc")
        phi = np.linspace(0.0, 2 * np.pi, 361)
        rc = sum(t.amplitude * np.sin(t.order * phi + t.phase_rad) for t in terms)
        target = entry.get("target_fz_amp_N")
        scaled = f"scaled to a fixed-axle Fz amplitude of {target:g} N" if target else "as catalogued"
        out.append((name, fig.group(0) if fig else "the thesis's profile", np.degrees(phi), 1e3 * np.asarray(rc),
                    scaled))
    return out


def chapter5(df, study, summary):
    """Thesis-style amplitude against speed (Figs. 5.4, 5.6, 5.9, 5.12, 5.14)."""
    cols, rows = layout(df)
    profiles = stand_in(study)
    n_extra = 1 if profiles else 0
    fig = plt.figure(figsize=(TEXT_WIDTH_IN, 1.75 * len(rows) + 0.9 + 1.5 * n_extra), layout="constrained")
    grid = fig.add_gridspec(len(rows) + n_extra, len(cols), height_ratios=[0.8] * n_extra + [1.0] * len(rows))
    axes = np.array([[fig.add_subplot(grid[n_extra + i, j]) for j in range(len(cols))] for i in range(len(rows))])
    ok = ok_rows(df)
    variants = _variants(df)
    tyres = list(dict.fromkeys(df["tyre_model"]))
    by_colour = "variant" if len(variants) > 1 else "tyre"
    same_name = len({n for n, _ in variants}) == 1      # the legend then names the phases only
    handles = {}
    for j, (title, members) in enumerate(cols):
        for i, (q, ylabel, ts) in enumerate(rows):
            ax = axes[i, j]
            for k, (name, phase) in enumerate(variants):
                for t in ts:
                    for m in members:
                        part = ok[(ok["model"] == m) & (ok["tyre_model"] == t) & (ok["nonuniformity"] == name)
                                  & (ok["phase_rad"].fillna(-1.0) == phase)].sort_values("speed_kmh")
                        if part.empty:
                            continue
                        colour = f"C{k if by_colour == 'variant' else tyres.index(t)}"
                        words = ([variant_label("" if same_name else name, None if phase < 0 else phase).lstrip(", ")]
                                 if len(variants) > 1 else []) \
                            + ([TYRE_WORD.get(t, t)] if len(tyres) > 1 and len(ts) > 1 else [])
                        label = ", ".join(words) or TYRE_WORD.get(t, t)
                        (h,) = ax.plot(part["speed_kmh"], part[q], color=colour, ls=MEMBER_STYLE.get(m, "-"),
                                       marker=TYRE_MARKER.get(t, "."), ms=3, lw=1.1, label=label)
                        # the legend names colours once; a line style gets one entry of its own
                        key = MEMBER_WORD.get(m, label)
                        if m in MEMBER_WORD:
                            h = Line2D([], [], color="0.3", ls=MEMBER_STYLE[m], lw=1.1)
                        handles.setdefault(key, h)
            if not _data(ax):
                ax.text(0.5, 0.5, "not run\nfor this model", transform=ax.transAxes, ha="center", va="center",
                        fontsize=7, color="0.45")
            marks = _resonance_speeds(summary, members, study)
            for label, v in marks:
                ax.axvline(v, color="grey", lw=0.7, ls=":")
            if i == len(rows) - 1:
                ax.set_xlabel("forward speed V [km/h]" if len(cols) <= 3 else "speed V [km/h]")
            if i == 0:
                # the resonance speeds named above the panels, where no curve runs
                top = ax.secondary_xaxis("top")
                top.set_xticks([v for _, v in marks], [f"{label}\n{v:.0f}" for label, v in marks], fontsize=7,
                               color="0.35")
                top.tick_params(length=2, pad=1)
                ax.set_title(title)
            if j == 0:
                ax.set_ylabel(ylabel)
            ax.set_xlim(0, max(150.0, float(df["speed_kmh"].max())))
        failed_note(axes[-1, j], df[df["model"].isin(members)])
    for q, _ in QUANTITIES:
        share_y([axes[i, j] for i, r in enumerate(rows) if r[0] == q for j in range(len(cols))])
    for ax in axes[:, 1:].flat:
        ax.tick_params(labelleft=False)
    if profiles:
        pax = fig.add_subplot(grid[0, :])
        for k, (name, thesis_fig, phi, rc, scaled) in enumerate(profiles):
            pax.plot(phi, rc, color=f"C{k}", label=f"'{name}' stand-in, {scaled} (drawn for {thesis_fig})")
        pax.set_xlim(0, 360)
        pax.set_xticks(range(0, 361, 45))
        pax.set_xlabel("tyre rotation angle [deg]")
        pax.set_ylabel("radial runout rc [mm]")
        pax.set_title(f"the profile this study runs on: a stand-in for thesis {profiles[0][1]} "
                      "(runout from a measured force variation)")
        pax.legend(loc="upper left")
    handles = dict(sorted(handles.items(), key=lambda kv: kv[0] in MEMBER_WORD.values()))
    fig.legend(list(handles.values()), list(handles), loc="outside lower center",
               ncol=min(2 if max(map(len, handles), default=0) > 30 else 4, len(handles)))
    title = f"{study.figure}: {study.title}. Amplitude = half peak-to-peak; dotted: speeds (km/h) where " \
            "wheel order 1 meets each model's bounce and wheel hop"
    if same_name and len(variants) > 1:
        title += f"; {variants[0][0]} at each phase theta"
    fig.suptitle(textwrap.fill(title, 95))
    fig.get_layout_engine().set(w_pad=0.06, wspace=0.04)
    return fig


def chapter5_note(study) -> list[str]:
    """Caption words for what the figure draws beyond the table: the stand-in profile, and why the study
    runs fewer models than the chapter's others (``studies.definitions.SCOPE_NOTES``)."""
    from ..studies.definitions import SCOPE_NOTES
    scope = [SCOPE_NOTES[study.name]] if study.name in SCOPE_NOTES else []
    return scope + [f"the top panel draws the '{name}' profile the study runs on, a stand-in for thesis {fig} (the "
            f"thesis prints that figure, not its numbers), {scaled}" for name, fig, _, _, scaled in stand_in(study)]
