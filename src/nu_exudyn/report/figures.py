"""Thesis-style figures of study tables. Each function takes the table, returns the Figure, never shows.

This module holds the fixed-axle figures and the registry of every figure by the name a study kind
declares (``StudyKind.figure``); the shared plotting helpers are in :mod:`.plotting`.
"""
import textwrap

import pandas as pd

from ..studies.kinds import kind_of
from .figures_beat import FIGURES as BEAT_FIGURES
from .figures_lateral import FIGURES as LATERAL_FIGURES
from .figures_steering import FIGURES as STEERING_FIGURES
from .figures_manoeuvres import FIGURES as MANOEUVRE_FIGURES
from .figures_models import FIGURES as MODEL_FIGURES
from .figures_production import FIGURES as PRODUCTION_FIGURES
from .figures_montecarlo import FIGURES as MONTECARLO_FIGURES
from .figures_vehicle import FIGURES as VEHICLE_FIGURES
from .figures_variants import FIGURES as VARIANT_FIGURES
from .plotting import (LINEAR, NONLINEAR, a4, failed_note as _failed_note, figure, floored, mark_below_floor,
                       ok_rows as _ok, phase_deg, phase_ticks)

PACEJKA = dict(ls="-.", lw=1.1, color="C2")
PACEJKA_LABEL = "Pacejka: + rolling resistance Ar Fz (reconstructed)"


def _title(study):
    return textwrap.fill(f"{study.title} (redoes thesis {study.figure})", 90)


def _force_panel(ax, df, ok, col, label, linear=None):
    """One force against speed; a force below its noise floor everywhere is drawn as 0 and said so."""
    values, floor, below = floored(ok, col)
    ax.plot(ok["speed_kmh"], values, **{**NONLINEAR, "label": label})
    if linear is not None:
        lin_col, lin_label, scale = linear
        lin, _, lin_below = floored(df, lin_col)
        if not lin_below:
            ax.plot(df["speed_kmh"], scale * lin, **{**LINEAR, "label": lin_label})
    if below:
        mark_below_floor(ax, floor, "N", col.split("_")[0])


def fixed_axle_sweep(df, study, summary):
    fig, (ax1, ax2) = figure(2, 1, height_in=4.6, sharex=True)
    ok = _ok(df)
    _force_panel(ax1, df, ok, "Fx_pp_N", "Fx peak-to-peak, nonlinear (Exudyn)",
                 ("Fx_h1_linear_N", "2|Fx/rc| rc, eq. 4.27", 2.0))
    if "eq429_min_speed_kmh" in summary:
        ax1.axvline(summary["eq429_min_speed_kmh"], color="grey", lw=0.8, ls=":",
                    label=f"eq. 4.29 minimum, {summary['eq429_min_speed_kmh']:.1f} km/h")
    ax1.set_ylabel("Fx peak-to-peak (TFV) [N]")
    ax1.legend()
    _force_panel(ax2, df, ok, "Fz_pp_N", "Fz peak-to-peak, nonlinear (Exudyn)",
                 ("Fz_pp_linear_N", "2(CFz rc + CFza rho0), eq. 4.14", 1.0))
    ax2.set_ylabel("Fz peak-to-peak (RFV) [N]")
    ax2.set_xlabel("forward speed V [km/h]")
    ax2.set_ylim(0, 1.2 * max(df["Fz_pp_linear_N"].max(), ok["Fz_pp_N"].max() if len(ok) else 1))
    ax2.legend(loc="lower right")
    _failed_note(ax2, df)
    fig.suptitle(_title(study))
    return fig


def frf_axle_height(df, study, summary):
    """Thesis Figs. 4.11/4.12: amplitude and phase of Fx/z against frequency, a column per speed."""
    fig, axes = figure(2, len(study.speeds_mps), height_in=4.8, sharex=True, squeeze=False)
    for j, v in enumerate(study.speeds_mps):
        sub = df[df["speed_mps"] == v]
        ok = _ok(sub)
        amp, ph = axes[0, j], axes[1, j]
        lin = pd.Series(phase_deg(sub["phase_linear_rad"]), index=sub.index)
        amp.plot(sub["freq_hz"], sub["gain_linear_N_per_m"], **{**LINEAR, "label": "linearised, eq. 4.26"})
        ph.plot(sub["freq_hz"], lin, **LINEAR)
        if "gain_pacejka_N_per_m" in sub:
            amp.plot(sub["freq_hz"], sub["gain_pacejka_N_per_m"], **{**PACEJKA, "label": PACEJKA_LABEL})
            ph.plot(sub["freq_hz"], phase_deg(sub["phase_pacejka_rad"], near=lin), **PACEJKA)
        amp.plot(ok["freq_hz"], ok["gain_nonlinear_N_per_m"], **{**NONLINEAR, "label": "nonlinear (Exudyn)"})
        ph.plot(ok["freq_hz"], phase_deg(ok["phase_nonlinear_rad"], near=lin[ok.index]), **NONLINEAR)
        amp.set_title(f"V = {v:g} m/s (thesis Fig. 4.{11 + j})" if len(study.speeds_mps) == 2 else f"V = {v:g} m/s")
        amp.set_ylim(bottom=0)
        phase_ticks(ph)
        ph.set_xlabel("frequency [Hz]")
        _failed_note(ph, sub)
    axes[0, 0].set_ylabel("|Fx / z| [N/m]")
    axes[1, 0].set_ylabel("phase of Fx / z [deg]")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=3)
    fig.suptitle(_title(study))
    return fig


def frf_runout(df, study, summary):
    """Thesis Fig. 4.13: amplitude and phase of Fx/rc against speed."""
    fig, (amp, ph) = figure(2, 1, height_in=4.8, sharex=True)
    ok = _ok(df)
    amp.plot(ok["speed_kmh"], ok["gain_nonlinear_N_per_m"], **{**NONLINEAR, "label": "|Fx h1| / rc, nonlinear (Exudyn)"})
    amp.plot(df["speed_kmh"], df["gain_linear_N_per_m"], **{**LINEAR, "label": "eq. 4.27"})
    if "gain_pacejka_N_per_m" in df:
        amp.plot(df["speed_kmh"], df["gain_pacejka_N_per_m"], **{**PACEJKA, "label": PACEJKA_LABEL})
    if "eq428_low_speed_limit_N_per_m" in summary:
        amp.axhline(summary["eq428_low_speed_limit_N_per_m"], color="grey", lw=0.8,
                    label=f"eq. 4.28 low-speed limit Fz0/r0 = {summary['eq428_low_speed_limit_N_per_m']:.0f} N/m")
        for ax in (amp, ph):
            ax.axvline(summary["eq429_min_speed_kmh"], color="grey", lw=0.8, ls=":",
                       label=f"eq. 4.29 minimum, {summary['eq429_min_speed_kmh']:.1f} km/h" if ax is amp else None)
    amp.set_ylabel("|Fx / rc| [N/m]")
    amp.set_ylim(bottom=0)
    amp.legend(loc="upper left")
    if "phase_linear_rad" in df:
        lin = phase_deg(df["phase_linear_rad"])
        ph.plot(df["speed_kmh"], lin, **{**LINEAR, "label": "eq. 4.27"})
        if "phase_pacejka_rad" in df:
            ph.plot(df["speed_kmh"], phase_deg(df["phase_pacejka_rad"], near=lin),
                    **{**PACEJKA, "label": "Pacejka (reconstructed)"})
    # the rig's harmonic phases are referred to its analysis window, not to the runout: not comparable
    ph.text(0.99, 0.04, "nonlinear phase not drawn: the rig's is referred to its analysis window",
            transform=ph.transAxes, ha="right", fontsize=7, color="0.35")
    phase_ticks(ph)
    ph.set_ylabel("phase of Fx / rc [deg]")
    ph.set_xlabel("forward speed V [km/h]")
    ph.legend(loc="upper left")
    _failed_note(ph, df)
    fig.suptitle(_title(study))
    return fig


FIGURES = {name: a4(draw) for name, draw in {
    "fixed_axle_sweep": fixed_axle_sweep, "frf_axle_height": frf_axle_height, "frf_runout": frf_runout,
    **MODEL_FIGURES, **VEHICLE_FIGURES, **MANOEUVRE_FIGURES, **VARIANT_FIGURES}.items()}
FIGURES.update(LATERAL_FIGURES)   # already wrapped in a4
FIGURES.update(PRODUCTION_FIGURES)
FIGURES.update(BEAT_FIGURES)
FIGURES.update(STEERING_FIGURES)
FIGURES.update(MONTECARLO_FIGURES)


def study_figure(df, study, summary):
    return FIGURES[kind_of(study).figure](df, study, summary)
