"""Figures and captions of the vehicle-level studies: the Campbell diagram (wheel orders against the cars'
eigenfrequencies) and the check of the thesis's conclusions."""
import math

from matplotlib.ticker import NullFormatter
import numpy as np

from ..analysis.wheel_orders import crossing_speed_kmh, order_frequency_hz
from .plotting import plt

VERDICT_COLOURS = {"holds": "C2", "does not hold": "C3", "not evaluated": "0.6"}


def _spread(values, gap):
    """Label positions (log10 units) at least ``gap`` apart, each as close to its value as that allows."""
    order = np.argsort(values)
    pos = np.array(values, float)[order]
    for i in range(1, len(pos)):
        pos[i] = max(pos[i], pos[i - 1] + gap)
    pos -= max(0.0, (pos[-1] - np.array(values, float)[order][-1]) / 2) if len(pos) else 0.0
    for i in range(1, len(pos)):
        pos[i] = max(pos[i], pos[i - 1] + gap)
    out = np.empty_like(pos)
    out[order] = pos
    return out


def campbell(modes, re_m: float, v_max_kmh: float, orders=(1, 2, 3, 4), ax=None, v_min_kmh: float = 1.0):
    """Wheel order lines f = n V / (2 pi re) against eigenfrequencies drawn as named horizontal lines.

    ``modes``: [(label, freq_hz)]. Log-log axes (order lines are parallel straight lines there and the
    body modes at a few km/h stay apart from the wheel hop at ~80 km/h). Each crossing inside the speed
    range is a dot with its speed in km/h. Returns the Figure."""
    fig, ax = (ax.figure, ax) if ax is not None else plt.subplots(figsize=(8, 5.5))
    freqs = [f for _, f in modes] or [1.0]
    f_lo, f_hi = 0.6 * min(freqs), 1.5 * max(freqs)
    v = np.geomspace(v_min_kmh, v_max_kmh, 200)
    for n in orders:
        ax.plot(v, order_frequency_hz(v, n, re_m), color=f"C{n - 1}", lw=1.5, label=f"wheel order {n}")
    label_y = 10 ** _spread([math.log10(f) for f in freqs], 0.035) if modes else []
    written = []
    for k, ((label, f), y) in enumerate(zip(modes, label_y)):
        ax.axhline(f, color="0.35", lw=0.8, ls=(0, (4, 2)) if k % 2 else "-")
        ax.annotate(f"{label} {f:.2f} Hz", (v_max_kmh, f), xytext=(v_max_kmh * 1.04, y), fontsize=6.5,
                    va="center", ha="left", color="0.2", annotation_clip=False,
                    arrowprops=dict(arrowstyle="-", color="0.6", lw=0.5))
        for n in orders:
            vc = crossing_speed_kmh(f, n, re_m)
            if v_min_kmh <= vc <= v_max_kmh:
                ax.plot(vc, f, "o", ms=3.5, color=f"C{n - 1}")
                if all(abs(math.log(vc / w)) > 0.04 or abs(math.log(f / g)) > 0.04 for w, g in written):
                    written.append((vc, f))
                    ax.annotate(f"{vc:.0f}", (vc, f), textcoords="offset points", xytext=(2, 3), fontsize=6,
                                color=f"C{n - 1}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(v_min_kmh, v_max_kmh)
    ax.set_ylim(f_lo, f_hi)
    for axis, lo, hi in ((ax.xaxis, v_min_kmh, v_max_kmh), (ax.yaxis, f_lo, f_hi)):
        ticks = [t for t in (0.2, 0.5, 1, 2, 5, 10, 20, 50, 100, 150, 200, 500) if lo <= t <= hi]
        axis.set_ticks(ticks, labels=[f"{t:g}" for t in ticks])
        axis.set_minor_formatter(NullFormatter())
    ax.set_xlabel("forward speed V [km/h]")
    ax.set_ylabel("frequency [Hz]")
    ax.grid(True, which="both", lw=0.3, color="0.85")
    ax.legend(fontsize=7, loc="upper left")
    return fig


def _mode_label(r):
    model = {"quarter_car": "quarter car", "full_vehicle": "full car"}.get(r["model"], r["model"])
    tyre = "" if r["tyre_model"] in ("", "point_spring") else f" ({r['tyre_model'].replace('_', '-')})"
    return f"{model}{tyre}: {r['mode']}"


def vehicle_campbell(df, study, summary):
    modes = [(_mode_label(m), m["freq_hz"]) for m in summary.get("resonances", [])]
    fig, ax = plt.subplots(figsize=(9, 5.5))
    campbell(modes, summary["re_m"], max(study.speeds_kmh), tuple(summary.get("orders", (1, 2, 3, 4))), ax=ax)
    ax.set_title(f"{study.title}\n(re = {summary['re_m']:.4f} m; dots: crossings, numbers: their speeds in km/h)",
                 fontsize=8)
    fig.subplots_adjust(left=0.09, right=0.66, top=0.9, bottom=0.1)
    return fig


def conclusions(df, study, summary):
    """The claims as a grid: a row per claim and quantity, a column per model and tyre body; each cell
    coloured by its verdict and carrying our number (a ratio, or N)."""
    from matplotlib.colors import to_rgb
    rows = sorted(dict.fromkeys(zip(df["claim"].str.split(":").str[0], df["quantity"])), key=lambda r: r[0])
    rank = {"fixed_axle": 0, "quarter_car": 1, "full_vehicle": 2}
    cols = sorted(dict.fromkeys(zip(df["model"], df["tyre_model"])), key=lambda c: rank.get(c[0], 3))
    fig, ax = plt.subplots(figsize=(3.2 + 1.15 * len(cols), 0.24 * max(len(rows), 4) + 1.4))
    img = np.ones((len(rows), len(cols), 3))
    for r in df.itertuples():
        i, j = rows.index((r.claim.split(":")[0], r.quantity)), cols.index((r.model, r.tyre_model))
        img[i, j] = to_rgb(VERDICT_COLOURS.get(r.verdict, "0.6"))
        text = ("n/a" if not np.isfinite(r.ours) else f"{r.ours:.0f} N" if r.unit == "N"
                else f"{r.ours:.3f}" if 0.1 <= abs(r.ours) < 10 else f"{r.ours:.3g}")
        ax.text(j, i, text, ha="center", va="center", fontsize=5.5, color="white" if r.verdict != "not evaluated" else "k")
    ax.imshow(img, aspect="auto", interpolation="nearest")
    ax.set_xticks(range(len(cols)), [f"{m.replace('_', ' ')}\n{t.replace('_', '-')}" for m, t in cols], fontsize=6.5)
    ax.xaxis.tick_top()
    ax.set_yticks(range(len(rows)), [f"{c} {q[:70]}" for c, q in rows], fontsize=5.5)
    ax.set_xlabel("model (tyre body); cell: ours, green holds, red does not hold, grey not evaluated", fontsize=7)
    ax.set_title(study.title, fontsize=8, pad=22)
    fig.tight_layout()
    return fig


FIGURES = {"vehicle_campbell": vehicle_campbell, "conclusions": conclusions}


def campbell_caption(df, summary) -> list[str]:
    ok = df[(df["status"] == "ok") & df["in_range"].astype(bool)]
    parts = [f"wheel orders {', '.join(str(o) for o in summary.get('orders', []))} of a tyre with effective "
             f"rolling radius {summary.get('re_m', float('nan')):.4f} m against "
             f"{len(summary.get('resonances', []))} eigenfrequencies"]
    for m in summary.get("resonances", []):
        hit = ok[(ok["model"] == m["model"]) & (ok["tyre_model"] == m["tyre_model"]) & (ok["mode"] == m["mode"])]
        speeds = ", ".join(f"order {int(r.order)} at {r.speed_kmh:.0f} km/h" for r in hit.itertuples())
        parts.append(f"{_mode_label(m)} {m['freq_hz']:.2f} Hz: " + (speeds or "no order meets it below "
                                                                    "the top speed"))
    return parts


def _who(model, tyre):
    return f"{model.replace('_', ' ')} ({tyre.replace('_', '-')})"


def conclusions_caption(df, summary) -> list[str]:
    """Per claim: the models for which every evaluated number holds, and for the others which number
    fails, with ours beside the thesis's criterion."""
    counts = df["verdict"].value_counts()
    parts = [f"{len(df)} claim rows: {counts.get('holds', 0)} hold, {counts.get('does not hold', 0)} do not hold, "
             f"{counts.get('not evaluated', 0)} could not be evaluated from the data (e.g. no grid point near "
             "a resonance speed)"]
    for claim, sub in df.groupby("claim", sort=False):
        holds, fails, open_ = [], [], []
        for (m, t), g in sub.groupby(["model", "tyre_model"], sort=False):
            bad = g[g["verdict"] == "does not hold"]
            if len(bad):
                r = bad.iloc[0]
                value = f"{r['ours']:.0f} N" if r["unit"] == "N" else f"{r['ours']:.3g}"
                fails.append(f"{_who(m, t)}: {r['quantity']} = {value}, thesis {r['thesis']}")
            elif (g["verdict"] == "holds").any():
                holds.append(_who(m, t))
            else:
                open_.append(_who(m, t))
        text = [f"holds for {', '.join(holds)}"] if holds else []
        text += [f"does not hold for {'; '.join(fails)}"] if fails else []
        text += [f"not evaluated for {', '.join(open_)}"] if open_ else []
        parts.append(f"{claim} ({sub['source'].iloc[0]}): " + "; ".join(text))
    return parts

