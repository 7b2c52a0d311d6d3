"""Figures that compare tyre bodies and vehicle models (beyond the thesis's own figures)."""
from .figures import _failed_note, _ok, plt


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
    for c in summary.get("ring_resonance_speeds", []):
        for ax in axes:
            ax.axvline(c["speed_kmh"], color="grey", lw=0.7, ls=":")
        axes[1].text(c["speed_kmh"], axes[1].get_ylim()[0], f" {c['freq_hz']:.0f} Hz, order {c['order']}",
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
