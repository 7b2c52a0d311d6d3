"""The production part's figure and caption (kind ``production-batch``): the confusion table, the
predicted customer vibration against the factory's RFV with both limits, and the match-mounting gain."""
import numpy as np

from ..production.verdicts import CELLS
from .plotting import a4, figure

CELL_STYLE = {"passed_and_fine": ("C2", "passed, fine"), "passed_but_would_shake": ("C3", "passed but would shake"),
              "scrapped_but_fine": ("C1", "scrapped but fine"), "scrapped_and_would_shake": ("0.35", "scrapped, would shake")}
MOUNTINGS = (("random_mean", "random (mean over angles)", dict(color="C3", ls="--")),
             ("rule", "marking rule", dict(color="C0", ls="-.")),
             ("opt", "optimum", dict(color="C2", ls="-")))


def _confusion_panel(ax, ok):
    n = len(ok)
    grid = np.array([[(ok["cell"] == CELLS[(f, c)]).sum() for c in (True, False)] for f in (True, False)])
    ax.imshow(grid, cmap="Greys", vmin=0, vmax=2.5 * max(grid.max(), 1))
    for i in range(2):
        for j in range(2):
            ax.text(j, i, f"{grid[i, j]}\n{100 * grid[i, j] / n:.0f} %", ha="center", va="center", fontsize=8,
                    color=CELL_STYLE[CELLS[(i == 0, j == 0)]][0], fontweight="bold")
    ax.set_xticks([0, 1], ["fine", "would\nshake"])
    ax.set_yticks([0, 1], ["passed", "scrapped"])
    ax.set_xlabel("customer (twin, 80-120 km/h)")
    ax.set_ylabel("factory (6 km/h)")
    ax.set_title(f"confusion table, {n} tyres", fontsize=9)


def _scatter_panel(ax, ok, summary, head):
    for cell, (color, label) in CELL_STYLE.items():
        sub = ok[ok["cell"] == cell]
        if len(sub):
            ax.plot(sub["rfv_pp_N"], sub[head], ".", ms=4, color=color, label=f"{label} ({len(sub)})")
    ax.axvline(summary["rfv_limit_N"], color="k", lw=0.8, ls=":")
    ax.text(summary["rfv_limit_N"], ax.get_ylim()[1], " factory limit", fontsize=7, va="top")
    lim = summary["customer_limits"].get(head, {}).get("limit")
    if lim:
        ax.axhline(lim, color="k", lw=0.8, ls="--")
        ax.text(ax.get_xlim()[1], lim, f"customer limit {lim:g} N ", fontsize=7, ha="right", va="bottom")
    ax.set_xlabel("factory: RFV pp, H1-H4 at 6 km/h [N]")
    ax.set_ylabel("hub Fz pp, max 80-120 km/h [N]")
    ax.legend(fontsize=7, loc="lower right")
    ax.set_title("predicted vs factory\n(colour: verdict on every customer limit)", fontsize=8)


def _mounting_panel(ax, ok, summary, head):
    lim = summary["customer_limits"].get(head, {}).get("limit")
    for key, label, style in MOUNTINGS:
        col = f"{head}_{key}"
        if col in ok:
            x = np.sort(ok[col].to_numpy())
            ax.plot(x, 1.0 - np.arange(len(x)) / len(x), lw=1.3, label=f"{label}: mean {x.mean():.0f} N", **style)
    if lim:
        ax.axvline(lim, color="k", lw=0.8, ls="--")
    ax.set_xlabel("hub Fz pp on the rim, max 80-120 km/h [N]")
    ax.set_ylabel("share of tyres above")
    ax.set_ylim(0, 1.02)
    ax.legend(fontsize=7, loc="upper right")
    ax.set_title("match mounting on the synthetic rim", fontsize=8)


def _shake_panel(ax, ok):
    """Share of tyres that would shake: on a true rim and on the rim at each mounting."""
    bars = [("true rim", (ok["customer_severity"] > 1).mean())]
    if "shake_probability_random" in ok:
        bars.append(("random", ok["shake_probability_random"].mean()))
    for key, label in (("severity_rule", "rule"), ("severity_opt", "optimum")):
        if key in ok:
            bars.append((label, (ok[key] > 1).mean()))
    x = np.arange(len(bars))
    ax.bar(x, [100 * b[1] for b in bars], color=["0.6", "C3", "C0", "C2"][:len(bars)])
    for i, (_, v) in enumerate(bars):
        ax.text(i, 100 * v, f"{100 * v:.0f} %", ha="center", va="bottom", fontsize=7)
    ax.set_xticks(x, [b[0] for b in bars])
    ax.set_ylim(0, 1.15 * max(100 * max(b[1] for b in bars), 1.0))
    ax.set_ylabel("tyres that would shake [%]")
    ax.set_title("customer complaints by mounting\n(random: expected share over angles)", fontsize=8)


def production_batch(df, study, summary):
    ok = df[df["status"] == "ok"]
    head = summary.get("mounting_headline_metric", "hub_Fz_pp_N")
    fig, axes = figure(2, 2, height_in=6.2)
    _confusion_panel(axes[0, 0], ok)
    _scatter_panel(axes[0, 1], ok, summary, head)
    if f"{head}_opt" in ok:
        _mounting_panel(axes[1, 0], ok, summary, head)
        _shake_panel(axes[1, 1], ok)
    else:
        axes[1, 0].set_axis_off()
        axes[1, 1].set_axis_off()
    fig.suptitle("SYNTHETIC batch (no tyre measured): factory against customer, match mounting", fontsize=9)
    return fig


def _pct(x) -> str:
    return f"{100 * x:.0f} %"


def production_caption(ok, summary) -> list[str]:
    n = summary.get("n_tyres", len(ok))
    parts = [f"a SYNTHETIC batch: {n} end-of-line records drawn by examples/make_production_example.py "
             f"({summary.get('data_file')}); no tyre in it was measured, the numbers show the method, not a factory"]
    parts.append(f"factory verdict: the peak-to-peak RFV of the H1-H4 signal at the machine against "
                 f"{summary['rfv_limit_N']:g} N (the example's limit, a choice); {_pct(summary['scrap_rate'])} scrapped")
    lims = "; ".join(f"{m} <= {v['limit']:g} ({v['source'].split(':')[0]})" for m, v in summary["customer_limits"].items())
    parts.append(f"customer verdict: the car twin's hub forces at 80-120 km/h, a tyre would shake when any of "
                 f"{lims} is exceeded (sources in full: vehicle/production/customer_limits.toml); "
                 f"{_pct(summary['would_shake_rate'])} would")
    parts.append(f"confusion table: {summary['n_scrapped_but_fine']} scrapped but fine, "
                 f"{summary['n_passed_but_would_shake']} passed but would shake, {summary['n_passed_and_fine']} "
                 f"passed and fine, {summary['n_scrapped_and_would_shake']} scrapped and would shake")
    if "twin_check_tyres" in summary:
        parts.append(f"the nonlinear car at 100 km/h for the {summary['twin_check_tyres']} worst tyres: the twin's hub "
                     f"Fz and Fx orders within {100 * summary['twin_check_max_rel_dev']:.1f} % of the largest order")
    else:
        parts.append("the twin is not checked against the nonlinear car in the quick form (the full report checks "
                     "the worst tyres; nu-report batch --nonlinear N)")
    if "mounting_median_gain_vs_random" in summary:
        head = summary["mounting_headline_metric"]
        text = (f"match mounting on the synthetic rim ({summary['rim_file']}): the optimum angle lowers the severity "
                f"(largest customer metric over its limit) by {_pct(summary['mounting_median_gain_vs_random'])} "
                f"(median) against a random angle")
        if "mounting_median_gain_vs_rule" in summary:
            text += (f" and by {100 * summary['mounting_median_gain_vs_rule']:.1f} % against the high-point/low-point "
                     f"marking rule; tyres that would shake: {_pct(summary['would_shake_rate'])} on a true rim, "
                     f"{_pct(summary['would_shake_rate_mounted_random'])} at a random angle (expected), "
                     f"{_pct(summary.get('would_shake_rate_mounted_rule', 0))} with the rule, "
                     f"{_pct(summary['would_shake_rate_mounted_optimum'])} at the optimum")
        text += (f"; mean {head}: {summary[f'mean_{head}_mounted_random']:.0f} N random, "
                 f"{summary[f'mean_{head}_mounted_optimum']:.0f} N optimum")
        parts.append(text)
    return parts


FIGURES = {"production_batch": a4(production_batch)}
