"""What every figure module shares: the A4 page geometry and type sizes, the line styles of nonlinear and
linearised results, the failed-points note, the noise floor, phase labels and saving. No backend is
chosen here: importing the package must not switch a notebook's backend; the CLI (report writing) picks
the non-interactive one."""
import functools
import math

import matplotlib as mpl
import matplotlib.pyplot as plt
import numpy as np

#: the report's text width on A4 (210 mm less 2 x 25 mm margins, see the template's @page rule): every
#: figure is drawn this wide so that the PDF shows it at 100 % and the type sizes below are the printed ones
TEXT_WIDTH_IN = 16.0 / 2.54
MIN_FONT_PT = 7.0
MAX_CURVES = 6                  # per axes: more is a tangle on paper
FONT = {"font.size": 8.0, "axes.titlesize": 8.0, "axes.labelsize": 8.0, "xtick.labelsize": 7.5,
        "ytick.labelsize": 7.5, "legend.fontsize": 7.0, "figure.titlesize": 8.5, "lines.linewidth": 1.1,
        "lines.markersize": 3.5}

NONLINEAR = dict(marker="o", ms=3, lw=0, color="C0", label="nonlinear (Exudyn rig)")
LINEAR = dict(ls="--", lw=1.5, color="C3", label="linearised (thesis eq.)")
#: a force this small relative to the table's largest force of the same unit is round-off, not signal
FLOOR_REL = 1e-6

__all__ = ["plt", "NONLINEAR", "LINEAR", "ok_rows", "failed_note", "save", "figure", "TEXT_WIDTH_IN",
           "MIN_FONT_PT", "a4", "FONT", "MAX_CURVES", "noise_floor", "floored", "phase_label", "phase_ticks", "phase_deg", "share_y"]


def a4(draw):
    """Draw under the report's type sizes (a context: a notebook's own rc settings stay as they are)."""
    @functools.wraps(draw)
    def wrapped(*args, **kw):
        with mpl.rc_context(FONT):
            return draw(*args, **kw)
    return wrapped


def figure(nrows=1, ncols=1, height_in=3.2, **kw):
    """A figure the width of the A4 text, constrained layout (no clipped titles or labels)."""
    return plt.subplots(nrows, ncols, figsize=(TEXT_WIDTH_IN, height_in), layout="constrained", **kw)


def ok_rows(df):
    return df[df["status"] == "ok"]


def failed_note(ax, df):
    n = int((df["status"] != "ok").sum())
    if n:
        ax.text(0.01, 0.02, f"{n} point(s) failed: see data.csv", transform=ax.transAxes, fontsize=7, color="red")


def noise_floor(df, col) -> float:
    """The stated floor of ``col``: FLOOR_REL times the largest magnitude in any column of the table that
    shares its unit suffix (Fx beside Fz: the stiffness variation's Fx is round-off next to its Fz)."""
    suffix = "_" + col.rsplit("_", 1)[-1]
    cols = [c for c in df.columns if c.endswith(suffix) and np.issubdtype(df[c].dtype, np.number)
            and not any(w in c for w in ("phase", "mean", "min", "max"))]
    scale = max((float(np.nanmax(np.abs(df[c].to_numpy(float)))) for c in cols if df[c].notna().any()),
                default=0.0)
    return FLOOR_REL * scale


def floored(df, col):
    """(values, floor, all_below): the column with every value below its noise floor set to 0."""
    floor = noise_floor(df, col)
    v = df[col].to_numpy(float).copy()
    below = np.abs(v) < floor
    v[below] = 0.0
    return v, floor, bool(len(v)) and bool(below[np.isfinite(v)].all())


def mark_below_floor(ax, floor, unit, what):
    """The axis says that a zero line is the floor, not a measured zero."""
    ax.set_ylim(-1, 1)
    ax.text(0.5, 0.62, f"{what} below the floor of {floor:.1g} {unit} at every point: reported as 0 "
            "(round-off, not signal)", transform=ax.transAxes, ha="center", fontsize=7, color="0.3")


def phase_label(rad) -> str:
    """A phase as a fraction of pi with its degrees: "pi/2 (90°)"; never a raw float of radians."""
    if rad is None or (isinstance(rad, float) and math.isnan(rad)):
        return "as catalogued"
    deg = math.degrees(rad)
    quarter = rad / (math.pi / 4)
    if abs(quarter - round(quarter)) < 1e-4:       # captions print radians to 6 digits
        n = int(round(quarter))
        frac = {0: "0", 4: "pi", -4: "-pi"}.get(n)
        if frac is None:
            from fractions import Fraction
            f = Fraction(n, 4)
            frac = f"{'-' if f < 0 else ''}{abs(f.numerator) if abs(f.numerator) != 1 else ''}pi/{f.denominator}"
        return f"{frac} ({deg:.0f}°)"
    return f"{deg:.0f}°"


def phase_deg(rad, near=None):
    """Phases [rad] along a sweep as continuous degrees (unwrapped, the first in (-180°, 180°]); with
    ``near`` [deg], each point on the branch closest to it (a second curve drawn beside a first)."""
    r = np.unwrap(np.asarray(rad, float))
    if len(r):
        r -= 2 * np.pi * np.round(r[0] / (2 * np.pi))
    d = np.degrees(r)
    if near is not None:
        d = d - 360.0 * np.round((d - np.asarray(near, float)) / 360.0)
    return d


def phase_ticks(ax):
    """A phase axis in degrees, ticks at multiples of 90°."""
    from matplotlib.ticker import MultipleLocator
    ax.yaxis.set_major_locator(MultipleLocator(90))


def share_y(axes, bottom=0.0):
    """One y-scale across the panels that compare models (matplotlib's sharey ties tick labels too)."""
    axes = [a for a in axes if a.has_data()]
    if not axes:
        return
    top = max(a.get_ylim()[1] for a in axes)
    for a in axes:
        a.set_ylim(bottom, top)


def save(fig, path):
    # zlib level 1: PIL's default (6) spent a sixth of the quick report's figure time compressing
    fig.savefig(path, dpi=150, pil_kwargs={"compress_level": 1})
    plt.close(fig)
