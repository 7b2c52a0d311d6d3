"""The edge of the diagnosis: figures (matplotlib), the HTML section (jinja2) and writing the outputs.

``diagnosis.json`` and ``diagnosis.html`` are both rendered in memory before anything touches the disk,
so bad input or a failed simulation leaves ``--out`` as it was; then each is written to a temporary
file beside its target and renamed over it, so no reader ever sees half a file. (A whole-folder swap
like ``output.atomic_dir`` would wipe whatever else lives in ``--out``, e.g. the study folders.)
"""
import base64
import io
import json
from pathlib import Path

import jinja2
import matplotlib.pyplot as plt  # the backend is the CLI's choice (cli.main), not this module's
import numpy as np

from ..output import write_files as _write_folder
from ..paths import templates_dir
from .causes import CHANNELS
from .diagnosis import Diagnosis

CAR_PANELS = (("hub_Fx", "N", "hub Fx [N]"), ("hub_Fz", "N", "hub Fz [N]"), ("hub_Fy", "N", "hub Fy [N]"),
              ("rack_ay_rel", "mps2", "rack ay rel. chassis [m/s²]"))


def _float(rows) -> np.ndarray:
    """(speed, order) list with None (unbounded) as NaN: fill_between leaves those speeds open."""
    return np.array([[np.nan if x is None else x for x in r] for r in rows], float)


def car_figure(car: dict):
    """The full car's predicted order amplitudes (hub forces, rack acceleration) against speed with
    their 95 % band, the fixed-axle band's counterpart on the car."""
    fig, axes = plt.subplots(1, len(CAR_PANELS), figsize=(12, 3.0))
    v = car["speeds_kmh"]
    for ax, (key, unit, label) in zip(axes, CAR_PANELS):
        a, lo, hi = (_float(car[key][f"{w}_{unit}"]) for w in ("amplitude", "low", "high"))
        for j, n in enumerate(car["orders"]):
            ax.plot(v, a[:, j], color=f"C{j}", label=f"H{n}")
            ax.fill_between(v, lo[:, j], hi[:, j], color=f"C{j}", alpha=0.25)
        ax.set_title(f"car: {label}", fontsize=9)
        ax.set_xlabel("speed [km/h]")
    axes[0].legend(fontsize=7)
    fig.suptitle(f"full car twin, {car['tyre']}: 95 % band", fontsize=9)
    fig.tight_layout()
    return fig


def _car_png(pred: dict, figures: dict):
    if pred.get("car", {}).get("status") == "ok":
        figures["car"] = _png_b64(car_figure(pred["car"]))


def _png_b64(fig) -> str:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    plt.close(fig)
    return base64.b64encode(buf.getvalue()).decode()


def environment() -> jinja2.Environment:
    return jinja2.Environment(loader=jinja2.FileSystemLoader(str(templates_dir())),
                              autoescape=True,
                              undefined=jinja2.StrictUndefined)




def write_outputs(d: Diagnosis, out: Path) -> dict:
    """OUT/diagnosis.json and OUT/diagnosis.html of a time-series diagnosis (the order-harmonic page)."""
    return write_orders_outputs(d.summary, d.arrays, out, d.notes)


# ---- the order-harmonic page (time series, HSU tables, end-of-line records) ------------------------

ORDERS_TEMPLATE = "diagnosis_orders.html.j2"


def orders_figure(d: dict, arrays: dict):
    """Measured, baseline and extended amplitude per order against speed (RFV = Fz, TFV = Fx), the
    residuals, and the prediction band at customer speed."""
    v, orders = arrays["speeds_kmh"], arrays["orders"]
    meas, pres = arrays["measured"], arrays["present"]
    base, ext = arrays["baseline"], arrays["extended"]
    pred = d["prediction"]
    fig, axes = plt.subplots(3, 2, figsize=(9, 9))
    for c, (ch, fam) in enumerate(zip(CHANNELS, ("TFV", "RFV"))):
        ax, axr, axp = axes[0, c], axes[1, c], axes[2, c]
        for j, n in enumerate(orders):
            ok = pres[:, j, c]
            if not ok.any():
                continue
            m = np.abs(meas[ok, j, c])
            ax.plot(v[ok], m, "o", color=f"C{j}", label=f"measured H{n}")
            ax.plot(v, np.abs(base[:, j, c]), "--", color=f"C{j}", label=f"baseline H{n}")
            ax.plot(v, np.abs(ext[:, j, c]), "-", color=f"C{j}", label=f"extended H{n}")
            if "exudyn" in arrays:      # the time series' nonlinear check of the extended model
                ax.plot(v, np.abs(arrays["exudyn"]["extended"][:, j, c]), "x", color=f"C{j}",
                        label=f"extended H{n}, Exudyn")
            for arr, ls in ((base, "--"), (ext, "-")):
                r = (np.abs(meas[ok, j, c] - arr[ok, j, c]) if d["phases"]
                     else np.abs(np.abs(arr[ok, j, c]) - m))
                axr.plot(v[ok], r, ls, marker=".", color=f"C{j}")
            a = np.array(pred[ch]["amplitude_N"])[:, j]
            axp.plot(pred["speeds_kmh"], a, color=f"C{j}", label=f"H{n}")
            axp.fill_between(pred["speeds_kmh"], np.array(pred[ch]["low_N"])[:, j], np.array(pred[ch]["high_N"])[:, j],
                             color=f"C{j}", alpha=0.25)
        ax.set_title(f"{fam} ({ch}) harmonic amplitude [N]", fontsize=9)
        axr.set_title(f"{fam} residual [N] (dashed baseline, solid extended)", fontsize=9)
        axp.set_title(f"{ch} predicted, fixed axle, 95 % band [N]", fontsize=9)
        axp.set_xlabel("speed [km/h]")
    axes[0, 0].legend(fontsize=6, ncol=2)
    axes[2, 0].legend(fontsize=6)
    fig.suptitle(f"{Path(d['data_file']).name}: cause {d['cause']}", fontsize=9)
    fig.tight_layout()
    return fig


def eol_figure(d: dict):
    """Runout share against stiffness-variation share of RFV per order and tyre."""
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for j, n in enumerate(d["orders"]):
        pts = [(o["runout_share_N"], o["stiffness_share_N"]) for t in d["tyres"] for o in t["orders"]
               if o["order"] == n and "runout_share_N" in o]
        if pts:
            x, y = np.array(pts).T
            ax.plot(x, y, ".", color=f"C{j}", label=f"H{n}")
    ax.set_xlabel("runout share of RFV [N]")
    ax.set_ylabel("stiffness-variation share of RFV [N]")
    ax.legend(fontsize=7)
    fig.tight_layout()
    return fig


def render_orders_html(d: dict, arrays: dict | None, notes=()) -> str:
    figs = {}
    if arrays is not None:
        figs["orders"] = _png_b64(orders_figure(d, arrays))
        _car_png(d.get("prediction", {}), figs)
    elif d.get("tyres"):
        figs["eol"] = _png_b64(eol_figure(d))
    return environment().get_template(ORDERS_TEMPLATE).render(d=d, figures=figs, notes=list(notes))


def write_orders_outputs(d: dict, arrays: dict | None, out: Path, notes=()) -> dict:
    """OUT/diagnosis.json and OUT/diagnosis.html of an HSU or end-of-line diagnosis."""
    contents = {"diagnosis.json": json.dumps(d, indent=2, allow_nan=False, default=_jsonable) + "\n",
                "diagnosis.html": render_orders_html(d, arrays, notes)}
    return _write_folder(Path(out), contents)


def _jsonable(x):
    if isinstance(x, np.generic):
        return x.item()
    raise TypeError(f"not JSON: {type(x).__name__}")
