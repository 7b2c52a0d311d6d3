"""Figures that compare tyre bodies and vehicle models (beyond the thesis's own figures)."""
from ..analysis.wheel_orders import ORDERS, Resonance, find
from .plotting import failed_note as _failed_note, ok_rows as _ok, plt


def _resonances(summary) -> list[Resonance]:
    return [Resonance.from_dict(d) for d in summary.get("resonances", [])]


def _ring_crossings(summary) -> list[tuple]:
    """(freq_hz, order, speed_kmh) where a wheel order meets a ring mode below the study's top speed;
    the two translation modes are one frequency (the ring is axisymmetric), drawn once."""
    seen, out = set(), []
    for r in _resonances(summary):
        if round(r.freq_hz, 3) in seen:
            continue
        seen.add(round(r.freq_hz, 3))
        out += [(r.freq_hz, n, r.speed_kmh(n)) for n in ORDERS if r.speed_kmh(n) <= summary.get("v_max_kmh", 0.0)]
    return out


def fixed_axle_tyre_models(df, study, summary):
    fig, axes = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    styles = {"single_point": dict(color="C0", marker="o", ms=3, lw=1),
              "rigid_ring": dict(color="C3", marker="s", ms=3, lw=1)}
    for model, sub in _ok(df).groupby("tyre_model"):
        st = styles.get(model, {})
        axes[0].plot(sub["speed_kmh"], sub["Fx_pp_N"], label=f"{model}: peak-to-peak", **st)
        axes[0].plot(sub["speed_kmh"], 2 * sub["Fx_h1_N"], ls="--", color=st.get("color"),
                     label=f"{model}: 2 x first harmonic")
        axes[1].plot(sub["speed_kmh"], sub["Fz_pp_N"], label=f"{model}: peak-to-peak", **st)
        axes[1].plot(sub["speed_kmh"], 2 * sub["Fz_h1_N"], ls="--", color=st.get("color"),
                     label=f"{model}: 2 x first harmonic")
    for freq, order, v in _ring_crossings(summary):
        for ax in axes:
            ax.axvline(v, color="grey", lw=0.7, ls=":")
        axes[1].text(v, axes[1].get_ylim()[0], f" {freq:.0f} Hz, order {order}",
                     rotation=90, fontsize=7, va="bottom", color="grey")
    axes[0].set_ylabel("Fx on the rim [N]")
    axes[1].set_ylabel("Fz on the rim [N]")
    axes[1].set_xlabel("forward speed V [km/h]")
    axes[0].legend(fontsize=7)
    _failed_note(axes[1], df)
    fig.suptitle(f"{study.title}\n(dotted: wheel orders meeting the ring's fixed-rim modes)", fontsize=9)
    fig.tight_layout()
    return fig


FIGURES = {"fixed_axle_tyre_models": fixed_axle_tyre_models}


def chapter5(df, study, summary):
    """Thesis-style amplitude against speed: a column per vehicle model, rows Fx and Fz at the joint."""
    models = list(dict.fromkeys(df["model"]))
    fig, axes = plt.subplots(2, len(models), figsize=(4.2 * len(models), 6), sharex=True, squeeze=False)
    ok = _ok(df)
    line = {"single_point": "-", "rigid_ring": "--"}
    variants = list(dict.fromkeys(zip(df["nonuniformity"], df["phase_rad"].fillna(-1.0))))
    res = _resonances(summary)
    for col, model in enumerate(models):
        sub = ok[ok["model"] == model]
        for k, (name, phase) in enumerate(variants):
            label_nu = name if phase < 0 else f"{name}, theta = {phase / 3.141592653589793:.2g} pi"
            for tm, part in sub[(sub["nonuniformity"] == name) & (sub["phase_rad"].fillna(-1.0) == phase)].groupby("tyre_model"):
                for row, key in enumerate(("Fx_amp_N", "Fz_amp_N")):
                    axes[row, col].plot(part["speed_kmh"], part[key], ls=line.get(tm, ":"), color=f"C{k}",
                                        marker=".", ms=3, label=f"{label_nu} ({tm})")
        for label, car_mode in (("bounce", "body bounce"), ("wheel hop", "front wheel hop")):
            # the full car's own modes; the quarter car's (first tyre body) on the other columns
            r = (find(res, "full_vehicle", car_mode) if model == "full_vehicle"
                 else find(res, "quarter_car", label, study.tyre_models[0]))
            if r is not None:
                v = r.speed_kmh(1)
                for row in (0, 1):
                    axes[row, col].axvline(v, color="grey", lw=0.7, ls=":")
                axes[1, col].text(v, 0, f" {label} {v:.0f} km/h", rotation=90, fontsize=7, color="grey",
                                  va="bottom")
        axes[0, col].set_title(f"{model.replace('_', ' ')}: forces at the wheel-hub joint", fontsize=9)
        axes[0, col].set_ylabel("Fx amplitude [N]")
        axes[1, col].set_ylabel("Fz amplitude [N]")
        axes[1, col].set_xlabel("forward speed V [km/h]")
        for row in (0, 1):
            axes[row, col].set_ylim(bottom=0)
        _failed_note(axes[1, col], df[df["model"] == model])
    axes[0, 0].legend(fontsize=6)
    fig.suptitle(f"{study.title} (redoes thesis {study.figure}; amplitude = half peak-to-peak;\n"
                 "solid single-point tyre, dashed rigid ring; dotted: bounce and wheel-hop speeds of each model)",
                 fontsize=8)
    fig.tight_layout()
    return fig


FIGURES["chapter5"] = chapter5

_ACC_PANELS = (("ax_amp_mps2", "chassis x acceleration amplitude [m/s^2]"),
               ("ay_amp_mps2", "chassis y acceleration amplitude [m/s^2]"),
               ("az_amp_mps2", "chassis z acceleration amplitude [m/s^2]"),
               ("rack_ay_rel_amp_mps2", "rack y acceleration rel. to chassis [m/s^2]"),
               ("az_wk_rms_mps2", "Wk-weighted z acceleration, rms [m/s^2]"),
               ("ax_wd_rms_mps2", "Wd-weighted x acceleration, rms [m/s^2]"))


def ch5_accelerations(df, study, summary):
    """Thesis Figs. 5.5/5.7/5.10/5.13/5.15: body and rack accelerations against speed, one line per
    non-uniformity (and phase), with the ISO 2631-1 weighted values."""
    fig, axes = plt.subplots(2, 3, figsize=(12, 6.5), sharex=True)
    ok = _ok(df)
    variants = list(dict.fromkeys(zip(ok["nonuniformity"], ok["phase_rad"].fillna(-1.0))))
    for k, (name, phase) in enumerate(variants):
        part = ok[(ok["nonuniformity"] == name) & (ok["phase_rad"].fillna(-1.0) == phase)]
        label = name if phase < 0 else f"{name}, theta = {phase / 3.141592653589793:.2g} pi"
        for ax, (col, _) in zip(axes.flat, _ACC_PANELS):
            ax.plot(part["speed_kmh"], part[col], color=f"C{k}", marker="o", ms=4, label=label)
    for ax, (col, ylabel) in zip(axes.flat, _ACC_PANELS):
        ax.set_ylabel(ylabel, fontsize=8)
        ax.set_ylim(bottom=0)
        for name in ("body bounce", "body pitch", "front wheel hop"):
            r = find(_resonances(summary), "full_vehicle", name)
            v = r.speed_kmh(1) if r is not None else None
            if v is not None and v <= 150:
                ax.axvline(v, color="grey", lw=0.7, ls=":")
    for ax in axes[1]:
        ax.set_xlabel("forward speed V [km/h]")
    axes[0, 0].legend(fontsize=6)
    fig.suptitle(f"{study.title} (redoes thesis {study.figure}; amplitude = half peak-to-peak at the CoG;\n"
                 "dotted: speeds where wheel order 1 meets the car's body bounce, pitch and front wheel hop)",
                 fontsize=8)
    fig.tight_layout()
    return fig


FIGURES["ch5_accelerations"] = ch5_accelerations


def kc(df, study, summary):
    """Each K&C quantity that has a thesis target, as model / target, with the +-15 % band."""
    rows = df[df["target"].notna() & (df["status"] == "ok")]
    fig, ax = plt.subplots(figsize=(7, 0.45 * max(len(rows), 3) + 1.2))
    ratio = rows["value"] / rows["target"]
    labels = [f"{q} [{u}]: {v:.3g} vs {t:.3g}" for q, u, v, t in
              zip(rows["quantity"], rows["unit"], rows["value"], rows["target"])]
    colors = ["C2" if abs(r - 1) <= 0.15 else "C3" for r in ratio]
    ax.barh(range(len(rows)), ratio, color=colors)
    ax.axvspan(0.85, 1.15, color="grey", alpha=0.2, label="thesis target +-15 %")
    ax.axvline(1.0, color="k", lw=0.8)
    ax.set_yticks(range(len(rows)))
    ax.set_yticklabels(labels, fontsize=7)
    ax.set_xlabel("model / thesis value [-] (green: within 15 %)")
    ax.legend(fontsize=7)
    ax.set_title(f"{study.title}\n(redoes thesis {study.figure})", fontsize=9)
    fig.tight_layout()
    return fig


FIGURES["kc"] = kc
