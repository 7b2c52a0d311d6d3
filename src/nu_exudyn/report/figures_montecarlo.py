"""The Monte Carlo population's figure and caption: factory RFV against the customer's vibration (the
confusion quadrants), the judged quantities' histograms with their limits, and the shares with their
intervals."""
import numpy as np

from ..production.montecarlo import metric_column
from .plotting import TEXT_WIDTH_IN, a4, plt

_LABELS = {"rfv_pp_N": "factory RFV peak-to-peak [N]", "rfv_h1_N": "factory RFV order 1 [N]",
           "rfv_h2_N": "factory RFV order 2 [N]", "rfv_h3_N": "factory RFV order 3 [N]", "rfv_h4_N": "factory RFV order 4 [N]",
           "rack_ay_rel_mps2": "rack acceleration, largest order [m/s^2]",
           "hub_Fz_N": "hub Fz, largest order [N]", "hub_Fx_N": "hub Fx, largest order [N]",
           "hub_Fy_N": "hub Fy, largest order [N]"}
_SHOWN = ("scrapped", "shakes", "scrapped_but_fine", "passed_but_shakes", "caught_of_shaking", "shaking_of_scrapped")
_SHARE_LABELS = {"scrapped": "scrapped", "shakes": "would shake",
                 "scrapped_but_fine": "scrapped, fine", "passed_but_shakes": "passed, shakes",
                 "caught_of_shaking": "shaking: scrapped", "shaking_of_scrapped": "scrapped: shake"}


def _hist(ax, df, limits, title):
    """Histograms of quantities of one unit, each with its limit (dashed) and the share over it; a log
    count axis, so that the tail beside the limit shows."""
    for i, (key, lim) in enumerate(limits.items()):
        x = df[metric_column(key)].to_numpy(float)
        name = _LABELS.get(key, key).split(" [")[0].replace("factory RFV ", "") + ": " if len(limits) > 1 else ""
        ax.hist(x, bins=60, histtype="step", color=f"C{i}", label=f"{name}limit {lim:g}\n{np.mean(x > lim):.1%} over")
        ax.axvline(lim, color=f"C{i}", ls="--", lw=1.0)
    ax.set_yscale("log")
    ax.set_ylim(0.5, ax.get_ylim()[1] * 30)          # headroom for the legend above the peak
    ax.set_ylabel("tyres")
    first = next(iter(limits), "")
    ax.set_xlabel(_LABELS.get(first, first) if len(limits) == 1 else
                  "factory RFV [N]" if first.startswith("rfv_") else first)
    ax.set_title(title)
    ax.legend(loc="upper right", fontsize=6.5)


def _quadrants(ax, ok, f_lim, c_lim):
    fx, cy = next(iter(f_lim), "rfv_pp_N"), next(iter(c_lim), "rack_ay_rel_mps2")
    scrap, shake = ok["scrapped"].astype(bool), ok["shakes"].astype(bool)
    for mask, colour, label in ((~scrap & ~shake, "0.6", "passed, fine"), (scrap & shake, "C3", "scrapped, shakes"),
                                (scrap & ~shake, "C1", "scrapped but fine"), (~scrap & shake, "C4", "passed but shakes")):
        ax.scatter(ok.loc[mask, metric_column(fx)], ok.loc[mask, metric_column(cy)], s=1.5, color=colour,
                   label=label, rasterized=True, lw=0)
    ax.axvline(f_lim.get(fx, np.nan), color="k", ls="--", lw=0.8)
    ax.axhline(c_lim.get(cy, np.nan), color="k", ls="--", lw=0.8)
    ax.set_xlabel(_LABELS.get(fx, fx))
    ax.set_ylabel(_LABELS.get(cy, cy))
    ax.set_title("each tyre (colour: all limits)")
    ax.set_ylim(top=ax.get_ylim()[1] * 1.45)          # headroom for the legend
    ax.legend(loc="upper left", markerscale=4, fontsize=6.5, ncols=2, columnspacing=0.5, handletextpad=0.1)


def _shares(ax, summary, n):
    rows = [r for q in _SHOWN for r in summary.get("shares", []) if r["quantity"] == q]
    y = np.arange(len(rows))
    share = np.array([r["share"] for r in rows]) * 100
    err = np.array([[r["share"] - r["ci_low"], r["ci_high"] - r["share"]] for r in rows]).reshape(-1, 2).T * 100
    ax.barh(y, share, color=["C1" if "scrapped" in r["quantity"] else "C4" for r in rows], alpha=0.6)
    ax.errorbar(share, y, xerr=err, fmt="none", color="k", capsize=2, lw=0.8)
    for yi, s, r in zip(y, share, rows):
        ax.text(r["ci_high"] * 100, yi, f" {s:.1f}", va="center", fontsize=7)
    ax.set_yticks(y)
    ax.set_yticklabels([_SHARE_LABELS[r["quantity"]] for r in rows])
    ax.invert_yaxis()
    if rows:
        ax.set_xlim(0, min(100.0, 1.25 * float(np.nanmax(share + err[1]))))
    ax.set_xlabel(f"share [%], {summary.get('ci', '95 % interval')}")
    ax.set_title(f"{n} tyres" + (" (synthetic population)" if summary.get("synthetic") else ""))


def _confusion(ax, summary):
    """The 2 x 2 table a quality engineer forwards: factory verdict against the customer's, each cell's
    share with its interval."""
    s = {r["quantity"]: r for r in summary.get("shares", [])}

    def cell(q):
        r = s.get(q)
        return "n/a" if r is None else f"{r['share']:.2%}\n[{r['ci_low']:.2%}, {r['ci_high']:.2%}]"
    ax.axis("off")
    table = ax.table(cellText=[[cell("scrapped_and_shakes"), cell("scrapped_but_fine")],
                               [cell("passed_but_shakes"), cell("passed_and_fine")]],
                     rowLabels=["scrapped", "passed"], colLabels=["would shake", "fine"],
                     cellLoc="center", loc="center", bbox=[0.16, 0.05, 0.84, 0.8])
    table.auto_set_font_size(False)
    table.set_fontsize(7.0)
    for (r, c), cell_ in table.get_celld().items():
        if (r, c) in ((1, 1), (2, 0)):          # the two wrong verdicts
            cell_.set_facecolor("#fde0c5" if (r, c) == (1, 1) else "#e4d7f0")
    ax.set_title("factory (rows) against customer (columns)")


def population(df, study, summary):
    ok = df[df["status"] == "ok"]
    f_lim, c_lim = summary.get("factory_limits", {}), summary.get("customer_limits", {})
    speeds = summary.get("customer_kmh", [])
    band = f"{min(speeds, default=0):g}-{max(speeds, default=0):g} km/h"
    hist_rows = (len(c_lim) + 1) // 2
    fig = plt.figure(figsize=(TEXT_WIDTH_IN, 2.6 * (1 + hist_rows) + 2.0), layout="constrained")
    gs = fig.add_gridspec(2 + hist_rows, 2, height_ratios=[2.6] * (1 + hist_rows) + [2.0])
    _quadrants(fig.add_subplot(gs[0, 0]), ok, f_lim, c_lim)
    _hist(fig.add_subplot(gs[0, 1]), ok, f_lim, f"factory, {summary.get('factory_kmh', 6):g} km/h (fixed axle)")
    for i, (key, lim) in enumerate(c_lim.items()):
        _hist(fig.add_subplot(gs[1 + i // 2, i % 2]), ok, {key: lim}, f"customer, {band} (car twin)")
    _confusion(fig.add_subplot(gs[-1, 0]), summary)
    _shares(fig.add_subplot(gs[-1, 1]), summary, len(ok))
    return fig


def montecarlo_caption(df, summary) -> list[str]:
    s = {r["quantity"]: r for r in summary.get("shares", [])}

    def pct(q):
        r = s.get(q)
        return "n/a" if r is None else f"{r['share']:.1%} [{r['ci_low']:.1%}, {r['ci_high']:.1%}]"
    speeds = summary.get("customer_kmh", [])

    def limits(d):
        return ", ".join(f"{k} = {v:g}" for k, v in (d or {}).items())
    parts = [f"{summary.get('tyres', len(df))} tyres drawn from {summary.get('spec_file', 'the spec')}"
             + (" (a SYNTHETIC population, not measured tyres)" if summary.get("synthetic") else ""),
             f"factory limits at {summary.get('factory_kmh', 6):g} km/h: {limits(summary.get('factory_limits'))}; "
             f"customer limits on the largest order amplitude at "
             f"{min(speeds, default=0):g}-{max(speeds, default=0):g} km/h: "
             f"{limits(summary.get('customer_limits'))} ({summary.get('limits_source') or 'no source given'})",
             f"scrapped {pct('scrapped')}, would shake {pct('shakes')} ({summary.get('ci', '')} intervals)",
             f"scrapped but fine {pct('scrapped_but_fine')}, passed but shakes {pct('passed_but_shakes')}; the "
             f"factory scraps {pct('caught_of_shaking')} of the tyres that would shake"]
    lift = summary.get("lift_off_tyres", 0)
    parts.append(f"{lift} tyre(s) would lift off the road at a customer speed (the linear twin does not describe "
                 "them; they count as shaking)" if lift else "no tyre's contact force swings past its static load "
                 "(the linear twin holds for every tyre)")
    return parts


FIGURES = {"production_montecarlo": a4(population)}
