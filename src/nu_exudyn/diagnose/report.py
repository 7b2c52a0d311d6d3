"""The edge of the diagnosis: figures (matplotlib), the HTML section (jinja2) and writing the outputs.

``diagnosis.json`` and ``diagnosis.html`` are both rendered in memory before anything touches the disk,
so bad input or a failed simulation leaves ``--out`` as it was; then each is written to a temporary
file beside its target and renamed over it, so no reader ever sees half a file. (A whole-folder swap
like ``output.atomic_dir`` would wipe whatever else lives in ``--out``, e.g. the study folders.)
"""
import base64
import io
import json
import os
from pathlib import Path
import tempfile

import jinja2
import matplotlib.pyplot as plt  # the backend is the CLI's choice (cli.main), not this module's
import numpy as np

from ..paths import templates_dir
from .diagnosis import CHANNELS, Diagnosis

TEMPLATE = "diagnosis.html.j2"
MEASURED = dict(marker="o", ms=6, lw=0, color="k", zorder=3)
BASELINE = dict(ls="--", lw=1.5, color="C3", marker=".", label="baseline: all runout (Exudyn)")
PHASE_SPAN_RAD = 0.5
EXTENDED = dict(ls="-", lw=1.5, color="C0", marker=".", label="extended (Exudyn)")


def _measured_points(ax, v, y, test, label):
    train = np.setdiff1d(np.arange(len(v)), test)
    ax.plot(v[train], y[train], **MEASURED, label=f"{label} (fit)")
    ax.plot(v[test], y[test], **{**MEASURED, "mfc": "none"}, label=f"{label} (held out)")


def first_harmonic_figure(d: Diagnosis):
    """Measured vs baseline vs extended, first harmonic of Fx and Fz: amplitude and phase against speed."""
    fig, axes = plt.subplots(2, 2, figsize=(9, 6), sharex=True)
    v, test = d.speeds_kmh, np.asarray(d.test)
    for c, ch in enumerate(CHANNELS):
        m = d.measured[ch][:, 0]
        for col, f, unit in ((0, np.abs, "N"), (1, lambda z: np.unwrap(np.angle(z)), "rad")):
            ax = axes[c, col]
            _measured_points(ax, v, f(m), test, "measured")
            ax.plot(v, f(d.baseline[:, 0, c]), **BASELINE)
            if d.summary["cause"] != "none":
                ax.plot(v, f(d.extended[:, 0, c]), **{**EXTENDED, "label": f"extended: {d.summary['cause']} (Exudyn)"})
            ax.set_ylabel(f"{ch} order 1 {'amplitude' if col == 0 else 'phase'} [{unit}]")
            lo, hi = ax.get_ylim()
            if col == 0:
                ax.set_ylim(0, hi * 1.05)
            elif hi - lo < PHASE_SPAN_RAD:      # do not blow noise up into a trend
                mid = (lo + hi) / 2
                ax.set_ylim(mid - PHASE_SPAN_RAD / 2, mid + PHASE_SPAN_RAD / 2)
    for ax in axes[1]:
        ax.set_xlabel("speed [km/h]")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle(f"{Path(d.summary['data_file']).name}, tyre {d.summary['tyre']}: cause {d.summary['cause']}",
                 fontsize=9)
    fig.tight_layout()
    return fig


def residual_figure(d: Diagnosis):
    """|measured - model| per order against speed: how the baseline's error grows, what the extension leaves."""
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.8), sharey=True)
    v = d.speeds_kmh
    for c, ch in enumerate(CHANNELS):
        ax = axes[c]
        for j, n in enumerate(d.orders):
            ax.semilogy(v, np.abs(d.measured[ch][:, j] - d.baseline[:, j, c]) + 1e-3, ls="--", color=f"C{j}",
                        label=f"baseline, order {n}")
            if d.summary["cause"] != "none":
                ax.semilogy(v, np.abs(d.measured[ch][:, j] - d.extended[:, j, c]) + 1e-3, ls="-", color=f"C{j}",
                            label=f"extended, order {n}")
        ax.semilogy(v, 3 * d.noise[ch], color="grey", lw=0.8, ls=":", label="3 x phasor noise")
        for i in d.test:
            ax.axvline(v[i], color="grey", lw=0.5, alpha=0.5)
        ax.set_title(f"{ch} residual (grey lines: held-out speeds)", fontsize=9)
        ax.set_xlabel("speed [km/h]")
    axes[0].set_ylabel("|measured - model| [N]")
    axes[1].legend(fontsize=7, ncol=2)
    fig.tight_layout()
    return fig


def _png_b64(fig) -> str:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    plt.close(fig)
    return base64.b64encode(buf.getvalue()).decode()


def environment() -> jinja2.Environment:
    return jinja2.Environment(loader=jinja2.FileSystemLoader(str(templates_dir())),
                              autoescape=True,
                              undefined=jinja2.StrictUndefined)


def section_context(d: Diagnosis) -> dict:
    """What the template's ``section`` macro takes: ``section(d, figures, first_harmonic)``; a larger
    report can import the macro and include the diagnosis as one of its sections."""
    figures = {"first_harmonic": _png_b64(first_harmonic_figure(d)), "residuals": _png_b64(residual_figure(d))}
    first = [r for r in d.summary["baseline_residuals"] if r["order"] == 1]
    return {"d": d.summary, "figures": figures, "first_harmonic": first}


def render_html(d: Diagnosis) -> str:
    """The stand-alone page diagnosis.html."""
    return environment().get_template(TEMPLATE).render(**section_context(d))


def _file_mode() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


def _replace_atomically(folder: Path, contents: dict):
    tmps = {}
    mode = _file_mode()    # mkstemp makes 0600 files; outputs should be readable like any other
    try:
        for name, text in contents.items():
            fd, tmp = tempfile.mkstemp(prefix=f".{name}.", dir=folder)
            with os.fdopen(fd, "w", encoding="utf-8") as fh:
                fh.write(text)
            os.chmod(tmp, mode)
            tmps[name] = tmp
        for name, tmp in tmps.items():
            os.replace(tmp, folder / name)
    except BaseException:
        for tmp in tmps.values():
            if os.path.exists(tmp):
                os.unlink(tmp)
        raise


def write_outputs(d: Diagnosis, out: Path) -> dict:
    """Render everything, then write OUT/diagnosis.json and OUT/diagnosis.html. Returns the paths."""
    contents = {"diagnosis.json": json.dumps(d.summary, indent=2, allow_nan=False) + "\n",
                "diagnosis.html": render_html(d)}
    out = Path(out)
    created = not out.exists()
    out.mkdir(parents=True, exist_ok=True)
    try:
        _replace_atomically(out, contents)
    except BaseException:
        if created and not any(out.iterdir()):
            out.rmdir()
        raise
    return {name: out / name for name in contents}
