"""``nu-report batch RECORDS.csv --tyre NAME``: an end-of-line batch through to the customer.

Writes OUT/batch_tyres.csv (one row per tyre: causes, predicted orders, verdicts, mounting),
OUT/batch_orders.csv (one row per tyre, customer speed and order: the car's hub forces and rack
acceleration with their sd) and OUT/batch_summary.json (the confusion table, the rules and limits with
their sources, the mounting gains), all rendered before any is written, each renamed into place.
Exit 0 ok, 2 bad input (one line naming file and field, nothing written).
"""
import argparse
import json
import sys
from pathlib import Path

from ..errors import InputError

EXIT_OK, EXIT_USAGE = 0, 2
DEFAULT_OUT = Path("reports") / "batch"


def configure(p: argparse.ArgumentParser):
    p.add_argument("records", type=Path, metavar="RECORDS.csv",
                   help="end-of-line records tyre_id,speed_kmh,H1RR_mm,H1RR_phase_deg,H1RFV_N,H1RFV_phase_deg,... "
                   "(every order with runout, force and phases; optional RFV_limit_N per tyre)")
    p.add_argument("--tyre", required=True, help="tyre set name (vehicle/tyres/NAME.toml) or path to a .toml")
    p.add_argument("--car", default="unloaded", choices=("unloaded", "loaded"),
                   help="load case of the car model the twin linearises (default unloaded)")
    p.add_argument("--out", type=Path, default=DEFAULT_OUT, help=f"output folder (default: {DEFAULT_OUT})")
    p.add_argument("--rfv-limit-N", dest="rfv_limit_N", type=float, default=None,
                   help="factory limit on the peak-to-peak RFV at the machine [N] (default: the file's RFV_limit_N)")
    p.add_argument("--customer-limit", action="append", default=[], metavar="METRIC=VALUE",
                   help="replace or add a customer limit, e.g. hub_Fz_pp_N=150 (defaults and their sources: "
                   "vehicle/production/customer_limits.toml)")
    p.add_argument("--rim", type=Path, default=None, metavar="RIM.csv",
                   help="the rim's runout H{k}RR_mm,H{k}RR_phase_deg[,tyre_id]: adds match mounting")
    p.add_argument("--nonlinear", type=int, default=0, metavar="N",
                   help="run the nonlinear car for the N worst tyres at 100 km/h against the twin (about a "
                   "minute each; default 0)")


def render(batch) -> dict:
    return {"batch_tyres.csv": batch.tyres.to_csv(index=False, float_format="%.6g"),
            "batch_orders.csv": batch.orders.to_csv(index=False, float_format="%.6g"),
            "batch_summary.json": json.dumps(batch.summary, indent=2, allow_nan=False, default=_jsonable) + "\n"}


def _jsonable(x):
    import numpy as np
    if isinstance(x, np.generic):
        return x.item()
    raise TypeError(f"not JSON: {type(x).__name__}")


def run(args) -> int:
    from ..output import write_files
    from .batch import read_batch, run_batch
    from .mounting import read_rim
    from .verdicts import customer_limits
    try:
        if args.rfv_limit_N is not None and not args.rfv_limit_N > 0:
            raise InputError("--rfv-limit-N", str(args.rfv_limit_N), "a limit is > 0 N")
        if args.nonlinear < 0:
            raise InputError("--nonlinear", str(args.nonlinear), "a number of tyres, >= 0")
        limits = customer_limits(args.customer_limit)
        eol, file_limit, notes = read_batch(args.records, args.tyre)
        rim = read_rim(args.rim) if args.rim is not None else None
        limit = args.rfv_limit_N if args.rfv_limit_N is not None else file_limit
        batch = run_batch(eol, args.tyre, limit, limits, case=args.car, rim=rim, nonlinear=args.nonlinear)
        paths = write_files(args.out, render(batch))
    except InputError as exc:
        print(f"nu-report: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    for note in notes:
        print(f"batch: {note}")
    s = batch.summary
    c = s["confusion"]
    line = (f"batch: {s['n_tyres']} tyres, scrapped {c['scrapped_but_fine'] + c['scrapped_and_would_shake']} "
            f"({c['scrapped_but_fine']} of them fine), passed {c['passed_and_fine'] + c['passed_but_would_shake']} "
            f"({c['passed_but_would_shake']} of them would shake)")
    if "mounting" in s:
        m = s["mounting"]
        line += f"; match mounting: median gain {100 * m['median_gain_vs_random']:.0f} % over random"
        if "median_gain_vs_rule" in m:
            line += f", {100 * m['median_gain_vs_rule']:.1f} % over the marking rule"
    check = s["nonlinear_check"]
    if check["status"] == "ok":
        line += (f"; nonlinear car at {check['speed_kmh']:g} km/h for {len(check['tyres'])} tyres: the twin within "
                 f"{100 * check['max_rel_dev']:.1f} % of the largest order")
    elif args.nonlinear:
        line += f"; nonlinear check {check['status']}"
    print(f"{line}; {s['wall_s']:.1f} s -> {paths['batch_tyres.csv'].parent}")
    return EXIT_OK
