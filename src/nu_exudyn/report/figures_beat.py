"""The four-tyre beat figure and caption (study kind ``tyre_beat``): the envelopes of the steering (rack)
acceleration and of the front-left hub force over time, and the beat period against the two tyres'
effective-radius difference beside the kinematic prediction."""
import math
import textwrap

import numpy as np

from .plotting import a4, failed_note, figure

#: the periods shown, by quantity of the table: label and marker
PERIODS = {"rack_acceleration": ("rack acceleration (steering)", "o"), "chassis_az": ("chassis az", "s"),
           "hub_Fx": ("hub Fx", "^"), "hub_Fz": ("hub Fz", "v")}
#: tyre-to-tyre scatter of the free radius the issue names ("a few tenths of a millimetre") [mm]
SCATTER_MM = (0.1, 0.5)


def _metric(df, variant, quantity):
    m = df[(df["variant"] == variant) & (df["quantity"] == quantity) & df["x"].isna()]
    return float(m["y"].iloc[0]) if len(m) else math.nan


def _history(df, variant, quantity):
    h = df[(df["variant"] == variant) & (df["quantity"] == quantity) & df["x"].notna()].sort_values("x")
    return h["x"].to_numpy(), h["y"].to_numpy()


def tyre_beat(df, study, summary):
    fig, (a_rack, a_hub, a_T) = figure(3, 1, height_in=8.0)
    variants = [v for v in df["variant"].unique() if isinstance(v, str) and v]
    for i, v in enumerate(variants):
        c = f"C{i}"
        T_kin = _metric(df, v, "beat_period_kinematic_s")
        t, e = _history(df, v, "envelope_rack_acceleration")
        a_rack.plot(t, e, color=c, lw=1.0, label=f"{v}: kinematic T = {T_kin:.3g} s")
        for q, ls in (("hub_Fx", "-"), ("hub_Fz", "--")):
            t, e = _history(df, v, f"envelope_{q}")
            a_hub.plot(t, e, color=c, lw=1.0, ls=ls, label=f"{q}, {v}" if i == 0 or len(variants) < 3 else None)
    a_rack.set_ylabel("envelope of rack lateral\nacceleration [m/s^2]")
    a_hub.set_ylabel("envelope of front-left\nhub force [N]")
    a_rack.set_ylim(bottom=0)
    for ax in (a_rack, a_hub):
        ax.set_xlabel("time [s]")
        ax.legend(fontsize=7, loc="best")
    # the period against the effective-radius difference: the kinematic curve at each speed's mean radius
    speeds = sorted({float(s) for s in df["speed_kmh"].dropna()})
    d_all = []
    for j, speed in enumerate(speeds):
        vs = [v for v in variants if float(df[df["variant"] == v]["speed_kmh"].iloc[0]) == speed]
        re = np.nanmean([0.5 * (_metric(df, v, "re_fl_m") + _metric(df, v, "re_fr_m")) for v in vs])
        V = np.nanmean([_metric(df, v, "speed_mean_kmh") for v in vs]) / 3.6
        d = np.array([_metric(df, v, "re_difference_mm") for v in vs])
        d_all += list(np.abs(d))
        grid = np.geomspace(0.05, 20.0, 200)
        a_T.plot(grid, 2 * math.pi * re * (re + grid * 1e-3) / (V * grid * 1e-3), color=f"C{j}", lw=1.0,
                 label=f"kinematic 2 pi r1 r2 / (V |r1 - r2|), {speed:g} km/h")
        for q, (label, marker) in PERIODS.items():
            T = [_metric(df, v, f"beat_period_{q}_s") for v in vs]
            a_T.plot(np.abs(d), T, marker=marker, lw=0, ms=5, mfc="none" if q != "rack_acceleration" else None,
                     color=f"C{j}", label=f"{label}, {speed:g} km/h" if j == 0 else None)
    a_T.axvspan(*SCATTER_MM, color="0.9", zorder=0, label="tyre-to-tyre scatter (a few tenths of a mm)")
    a_T.set_xscale("log")
    a_T.set_yscale("log")
    if d_all:
        a_T.set_xlim(0.05, max(20.0, 2 * max(d_all)))
    a_T.set_xlabel("effective rolling radius difference |re_fr - re_fl| [mm] (measured in the run)")
    a_T.set_ylabel("beat period [s]")
    a_T.legend(fontsize=7, loc="best")
    failed_note(a_T, df)
    fig.suptitle(textwrap.fill(f"{study.title} ({study.figure})", 90))
    return fig


def beat_caption(ok, summary) -> list[str]:
    """The radii and periods per run, and how far the fitted periods are from the kinematic one."""
    parts = ["both front tyres carry the same non-uniformity at the same mounting angle, the front-right one's free "
             "radius is larger by the offset; the effective rolling radii are measured in the run (mean wheel-centre "
             "speed over mean spin rate); envelopes are the Hilbert envelopes around the wheel order, and each beat "
             "period is a cosine fit to the squared envelope; the rack's lateral acceleration (relative to the body) "
             "stands in for the steering wheel's; the hub force is the front-left one, dominated by its own tyre, so "
             "its envelope swells and fades less than the steering's"]
    labels = sorted({k.split("@", 1)[1] for k in summary if k.startswith("beat_period_kinematic_s@")})
    for label in labels:
        g = lambda q: summary.get(f"{q}@{label}", math.nan)      # noqa: E731
        parts.append(f"{label}: re {g('re_fl_m') * 1e3:.2f} / {g('re_fr_m') * 1e3:.2f} mm (fl / fr), kinematic "
                     f"T {g('beat_period_kinematic_s'):.3g} s; fitted T: rack {g('beat_period_rack_acceleration_s'):.3g} s "
                     f"({g('beat_period_rack_acceleration_error_pct'):+.2g} %), chassis az "
                     f"{g('beat_period_chassis_az_s'):.3g} s, hub Fx {g('beat_period_hub_Fx_s'):.3g} s, "
                     f"hub Fz {g('beat_period_hub_Fz_s'):.3g} s; rack envelope "
                     f"{g('envelope_rack_acceleration_min_mps2'):.2g} to {g('envelope_rack_acceleration_max_mps2'):.2g} m/s^2")
    if "beat_period_rack_acceleration_max_abs_error_pct" in summary:
        parts.append(f"the steering's beat period is at most {summary['beat_period_rack_acceleration_max_abs_error_pct']:.2g} % "
                     "from the kinematic prediction")
    parts.append("for a scatter of a few tenths of a millimetre the kinematic curve gives beat periods of minutes at "
                 "100 km/h: the vibration swells and fades over a long straight")
    return parts


FIGURES = {"tyre_beat": a4(tyre_beat)}
