"""The steering-wheel figure and caption (study kind ``steering_wheel``): the rack force and the released
steering wheel's shake at the rim (unweighted and ISO 5349-1 Wh-weighted) per effect against speed, the
twin as lines (in-plane effects), the nonlinear car as markers (every effect), and the effects compared."""
import textwrap

from .plotting import a4, failed_note, figure, ok_rows

TWIN, CAR = "full_vehicle_twin", "full_vehicle"
STYLE = {(TWIN, "free"): dict(lw=1.2), (TWIN, "held"): dict(lw=0.8, ls=":"),
         (CAR, "free"): dict(marker="o", ms=4, lw=0), (CAR, "held"): dict(marker="^", ms=4, lw=0)}


def steering_wheel(df, study, summary):
    fig, (a_f, a_w) = figure(2, 1, height_in=6.5, sharex=True)
    ok = ok_rows(df)
    effects = list(dict.fromkeys(df["effect"])) if "effect" in df else []
    colour = {e: f"C{i % 10}" for i, e in enumerate(effects)}
    for (model, steering, effect), g in ok.groupby(["model", "steering", "effect"], sort=False):
        g = g.sort_values("speed_kmh")
        style = {**STYLE.get((model, steering), {}), "color": colour[effect]}
        who = "twin" if model == TWIN else "car"
        a_f.plot(g["speed_kmh"], g["rack_force_pp_N"], **style, label=f"{effect} ({who}, {steering})")
        if steering == "free":
            a_w.plot(g["speed_kmh"], g["sw_rim_Wh_rms_mps2"], **style, label=f"{effect} ({who}), Wh")
            if model == TWIN:
                a_w.plot(g["speed_kmh"], g["sw_rim_rms_mps2"], color=colour[effect], lw=0.6, ls="--")
    a_f.set_ylabel("rack force, peak-to-peak [N]")
    a_w.set_ylabel("steering-wheel rim acceleration\nrms, Wh-weighted (thin dashed: unweighted) [m/s$^2$]")
    a_w.set_xlabel("forward speed V [km/h]")
    for ax in (a_f, a_w):
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7, ncol=2, loc="best")
        ax.set_ylim(bottom=0)
    failed_note(a_w, df)
    fig.suptitle(textwrap.fill(f"{study.title} ({study.figure})", 90))
    return fig


def _by_effect(summary, prefix, key):
    """{effect: value} of summary keys ``{prefix}.{effect}.{key}``."""
    out = {}
    for k, v in summary.items():
        if k.startswith(prefix + ".") and k.endswith("." + key):
            out[k[len(prefix) + 1:-len(key) - 1]] = v
    return out


def steering_caption(ok, summary) -> list[str]:
    """The axes, what is valid where, and the effects compared (largest first)."""
    parts = ["the steering wheel is released (hands off: thesis eq. 3.1 with no driver torque) unless marked "
             "held; lines: the frequency-domain twin, in-plane effects only (it has no lateral input), dotted "
             "with the wheel held; markers: the nonlinear car, every effect; the rack force is the tie rods' "
             "force on the rack; the rim acceleration is the wheel's rotational acceleration times an assumed "
             "0.19 m rim radius, weighted order by order with ISO 5349-1 Wh beside the unweighted value (Wh "
             "falls as 1/f above 16 Hz); the steering wheel's own mode, sqrt(c/J_sw)/2 pi, is on the Campbell "
             "diagram"]
    for prefix, what in ((f"{TWIN}-free", "twin"), (f"{CAR}-free", "car")):
        shake = _by_effect(summary, prefix, "sw_rim_Wh_rms_max_mps2")
        at = _by_effect(summary, prefix, "sw_rim_Wh_rms_max_speed_kmh")
        force = _by_effect(summary, prefix, "rack_force_pp_max_N")
        if shake:
            ranked = sorted(shake, key=lambda e: -shake[e])
            parts.append(f"{what}, the effects by their largest Wh-weighted shake: " + ", ".join(
                f"{e} {shake[e]:.3g} m/s2 at {at.get(e, float('nan')):.0f} km/h"
                f" (rack {force.get(e, float('nan')):.3g} N pp)" for e in ranked))
    leak = _by_effect(summary, f"{TWIN}-free", "hub_Fy_to_in_plane_h1")
    if leak:
        at = _by_effect(summary, f"{TWIN}-free", "hub_Fy_to_in_plane_h1_speed_kmh")
        parts.append("in-plane effects alone give the front-left hub a first-order lateral force, against its "
                     "first-order in-plane force (the larger of Fx and Fz) where that is largest (twin): " + ", ".join(
                         f"{e} {100 * leak[e]:.3g} % at {at.get(e, float('nan')):.0f} km/h"
                         for e in sorted(leak, key=lambda e: -leak[e]))
                     + ". Not the lateral terms (they add exactly zero for an in-plane effect) but the McPherson "
                     "wheel's own motion: it moves sideways and steers as it bounces, so the hub carries the wheel's "
                     "lateral inertia and the tyre the slip angle of that motion; the tyre's static side forces "
                     "varying with the load add a small share (tests/vehicle/test_car_lateral.py splits it by source)")
    if any(k.startswith(f"{CAR}-free.conicity") or k.startswith(f"{CAR}-free.ply_steer") for k in summary):
        parts.append("a constant offset (conicity, ply-steer) pulls but does not shake the wheel: released, the "
                     "wheel turns until the rack force vanishes (delta_sw_mean_rad, yaw_rate_mean_radps in the "
                     "table); held, the pull is a mean rack force")
    return parts


FIGURES = {"steering_wheel": a4(steering_wheel)}
