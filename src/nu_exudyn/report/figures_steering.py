"""The steering-wheel figure and caption (study kind ``steering_wheel``): the rack force per effect
against speed (twin lines, held wheel; nonlinear-car markers, wheel released) and the released wheel's
shake at the rim, unweighted and ISO 5349-1 Wh-weighted, with a comparison of the effects."""
import textwrap

from .plotting import a4, failed_note, figure, ok_rows

TWIN, CAR = "full_vehicle_twin", "full_vehicle"


def steering_wheel(df, study, summary):
    fig, (a_f, a_w) = figure(2, 1, height_in=6.0, sharex=True)
    ok = ok_rows(df)
    effects = list(dict.fromkeys(df["effect"])) if "effect" in df else []
    colour = {e: f"C{i % 10}" for i, e in enumerate(effects)}
    for (model, effect), g in ok.groupby(["model", "effect"], sort=False):
        g = g.sort_values("speed_kmh")
        if model == TWIN:
            a_f.plot(g["speed_kmh"], g["rack_force_pp_N"], color=colour[effect], lw=1.2, label=f"{effect} (twin, held)")
        else:
            a_f.plot(g["speed_kmh"], g["rack_force_pp_N"], color=colour[effect], marker="o", ms=4, lw=0,
                     label=f"{effect} (car, released)")
            a_w.plot(g["speed_kmh"], g["sw_rim_rms_mps2"], color=colour[effect], marker="o", ms=4, lw=0.8,
                     label=f"{effect}, unweighted")
            a_w.plot(g["speed_kmh"], g["sw_rim_Wh_rms_mps2"], color=colour[effect], marker="s", ms=4, lw=0.8,
                     ls="--", mfc="none", label=f"{effect}, Wh")
    a_f.set_ylabel("rack force, peak-to-peak [N]")
    a_w.set_ylabel("steering-wheel rim acceleration, rms [m/s$^2$]")
    a_w.set_xlabel("forward speed V [km/h]")
    if not len(ok) or not (ok["model"] == CAR).any():
        a_w.text(0.5, 0.5, "the released steering wheel is a nonlinear-car result: full form only",
                 transform=a_w.transAxes, ha="center", fontsize=8, color="0.4")
    for ax in (a_f, a_w):
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=6, ncol=3, loc="best")
        ax.set_ylim(bottom=0)
    failed_note(a_w, df)
    fig.suptitle(textwrap.fill(f"{study.title} ({study.figure})", 90))
    return fig


def _ranked(summary, model, key):
    vals = {k.split(".")[1]: v for k, v in summary.items() if k.startswith(model + ".") and k.endswith(key)}
    return sorted(vals.items(), key=lambda kv: -kv[1])


def steering_caption(ok, summary) -> list[str]:
    """The axes, what is valid where, and the effects compared (largest first)."""
    parts = ["lines: the frequency-domain twin, steering wheel held rigidly, in-plane effects only (it has no "
             "lateral input and linearises the held car); markers: the nonlinear car with the steering wheel "
             "released (hands off: thesis eq. 3.1 with no driver torque), every effect; the rack force is the tie "
             "rods' force on the rack; the rim acceleration is the wheel's rotational acceleration times an "
             "assumed 0.19 m rim radius, weighted order by order with ISO 5349-1 Wh (dashed) beside the "
             "unweighted value; Wh falls as 1/f above 16 Hz, so the higher orders count less"]
    for model, what in ((TWIN, "twin (held wheel)"), (CAR, "car (released wheel)")):
        r = _ranked(summary, model, ".rack_force_pp_max_N")
        if r:
            at = {k.split(".")[1]: v for k, v in summary.items() if k.startswith(model + ".")
                  and k.endswith("rack_force_pp_max_speed_kmh")}
            parts.append(f"largest rack force, {what}: " + ", ".join(
                f"{e} {v:.3g} N pp at {at.get(e, float('nan')):.0f} km/h" for e, v in r))
    r = _ranked(summary, CAR, ".sw_rim_Wh_rms_max_mps2")
    if r:
        parts.append("the effects by Wh-weighted steering-wheel shake: " + ", ".join(f"{e} {v:.3g} m/s2" for e, v in r)
                     + "; a constant offset (conicity, ply-steer) pulls (a mean rack force) but does not shake")
    return parts


FIGURES = {"steering_wheel": a4(steering_wheel)}
