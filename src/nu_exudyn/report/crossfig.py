"""Side-by-side figures across studies: non-uniformity types on one model, one non-uniformity on
several models, and phase combinations. Built from whatever studies share an axis and a result column."""
import matplotlib.pyplot as plt

from .columns import curves, label_of, unit_of
from .structure import part_of

X = "speed_kmh"
Y = ("Fx_pp_N", "Fz_pp_N")


def _label(run):
    nu = getattr(run.study, "nonuniformity", None)
    return f"{run.study.name} ({getattr(nu, 'label', '') or 'no label'})"


def _curves(run):
    """(label, ok rows) per curve: one per value of the study's group column (e.g. tyre model)."""
    ok = run.df[run.df["status"] == "ok"]
    return [(f"{_label(run)}, {label}" if label else _label(run), sub) for label, sub in curves(ok)]


def _usable(runs):
    return [r for r in runs if X in r.df.columns and all(y in r.df.columns for y in Y)
            and (r.df["status"] == "ok").any()]


def overlay(runs, title):
    curves = [c for r in runs for c in _curves(r)]
    ncol = 1 if len(curves) <= 8 else 2
    # one legend under the axes, the figure growing with it: 25 curves do not fit inside an axes
    fig, axs = plt.subplots(len(Y), 1, figsize=(7.5, 2.6 * len(Y) + 0.16 * len(curves) / ncol + 0.4),
                            sharex=True, layout="constrained")
    lines = []
    for ax, y in zip(axs, Y):
        for i, (label, ok) in enumerate(curves):
            ax.plot(ok[X], ok[y], marker="o", ms=2.5, lw=1, color=f"C{i % 10}",
                    ls=("-", "--", ":")[(i // 10) % 3], label=label)
        ax.set_ylabel(label_of(y))
        ax.ticklabel_format(axis="y", useOffset=False)
    axs[-1].set_xlabel(label_of(X))
    handles, labels = axs[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=ncol, fontsize=6)
    fig.suptitle(title, fontsize=9)
    for y in Y:
        for label, ok in curves:
            i = ok[y].idxmax()
            lines.append(f"{label}: largest {y.split('_N')[0]} {ok.loc[i, y]:.3g} {unit_of(y)} "
                         f"at {ok.loc[i, X]:g} {unit_of(X)}")
    return fig, "; ".join(lines) + "."


def _distinct(runs, key):
    seen, out = set(), []
    for r in runs:
        k = key(r)
        if k not in seen:
            seen.add(k)
            out.append(r)
    return out


def comparison_figures(runs) -> list[dict]:
    """[{id, title, figure, caption}] for every comparison that has at least two curves."""
    runs = _usable(runs)
    out = []
    by_part = {}
    for r in runs:
        by_part.setdefault(part_of(r.study), []).append(r)
    for (pid, ptitle), group in by_part.items():
        group = _distinct(group, lambda r: repr(r.study.nonuniformity))
        if len(group) >= 2 and pid != "phase":
            out.append((f"nu-types-{pid}", f"Across non-uniformity types: {ptitle}", group))
        if pid == "phase" and len(group) >= 2:
            out.append(("phases", "Across phase combinations", group))
    by_nu = {}
    for r in runs:
        by_nu.setdefault(repr(r.study.nonuniformity), []).append(r)
    for nu, group in by_nu.items():
        group = _distinct(group, lambda r: part_of(r.study))
        if len(group) >= 2:
            label = getattr(group[0].study.nonuniformity, "label", "") or "same non-uniformity"
            out.append((f"models-{len(out)}", f"Across models: {label}", group))
    figs = []
    for fid, title, group in out:
        fig, cap = overlay(group, title)
        figs.append({"id": fid, "title": title, "figure": fig, "caption": cap,
                     "kind": fid.split("-")[0]})
    return figs
