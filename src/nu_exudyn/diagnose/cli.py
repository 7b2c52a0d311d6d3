"""``nu-report diagnose DATA.csv --tyre NAME [--out DIR]``: the command-line entry of the diagnosis.

``add_subcommand(subparsers)`` adds the subcommand to an argparse subparsers object and ``run(args)``
executes it: exit 0 ok, 1 a simulation failed, 2 bad input (one line on stderr naming file and field,
nothing written). ``python -m nu_exudyn.diagnose.cli DATA.csv --tyre NAME`` runs it standalone.
"""
import argparse
import sys
from pathlib import Path

from ..errors import InputError

EXIT_OK, EXIT_FAILED, EXIT_USAGE = 0, 1, 2
DEFAULT_OUT = Path("reports") / "diagnosis"


def _configure(p: argparse.ArgumentParser):
    p.add_argument("data", type=Path, metavar="DATA.csv",
                   help="measured uniformity data, recognised by its header: a fixed-axle time series "
                   "speed_kmh,angle_deg,Fx_N,Fz_N[,Fy_N], an HSU table speed_kmh,RFV_N,H1RFV_N,... or "
                   "end-of-line records tyre_id,speed_kmh,H1RR_mm,H1RFV_N,...")
    p.add_argument("--tyre", required=True, help="tyre set name (vehicle/tyres/NAME.toml) or path to a .toml")
    p.add_argument("--out", type=Path, default=DEFAULT_OUT,
                   help=f"folder for diagnosis.json and diagnosis.html (default: {DEFAULT_OUT})")
    p.set_defaults(command="diagnose")


def add_subcommand(subparsers):
    """Add ``diagnose`` to an argparse subparsers object; returns the new parser."""
    p = subparsers.add_parser("diagnose", help="name the cause of measured force variations and measure the gain")
    _configure(p)
    return p


def run(args) -> int:
    """Read and validate the file, then dispatch by its format: a time series is reduced to its order
    harmonics and goes through the order-harmonic diagnosis with an Exudyn re-simulation (diagnosis.py),
    an HSU table and end-of-line records through the same diagnosis without it (hsu_diagnosis.py) and
    the end-of-line split (eol_diagnosis.py)."""
    from .formats import EOLFile, HSUTable, input_notes, read_data
    try:
        data = read_data(args.data, args.tyre)          # every format validated before any fit
        notes = input_notes(data)
        if isinstance(data, HSUTable):
            from .hsu_diagnosis import diagnose_hsu
            from .report import write_orders_outputs
            s, arrays = diagnose_hsu(data, args.tyre)
            paths = write_orders_outputs(s, arrays, args.out, notes)
            gain = f"residual -{100 * s['gain']['residual_reduction']:.0f} % (linear model), {s['verdict']}"
        elif isinstance(data, EOLFile):
            from .eol_diagnosis import diagnose_eol
            from .report import write_orders_outputs
            s = diagnose_eol(data, args.tyre)
            paths = write_orders_outputs(s, None, args.out, notes)
            gain = f"{len(s['tyres'])} tyres, " + "; ".join(
                f"{k}: " + ", ".join(f"{v} {n}" for v, n in c.items()) for k, c in s["verdict_counts"].items())
        else:
            from . import diagnosis, report
            d = diagnosis.diagnose(data, args.tyre)
            paths = report.write_outputs(d, args.out)
            s = d.summary
            ex = s["gain"].get("exudyn", {})
            gain = f"residual -{100 * s['gain']['residual_reduction']:.0f} % (linear model), {s['verdict']}"
            if ex.get("status") == "ok" and s["cause"] != "none":
                gain += f"; Fx residual -{100 * ex['fx_residual_reduction']:.0f} % re-simulated in Exudyn"
    except InputError as exc:
        print(f"nu-report: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except RuntimeError as exc:
        print(f"nu-report: diagnose failed: {exc}", file=sys.stderr)
        return EXIT_FAILED
    for note in notes:
        print(f"diagnose: {note}")
    print(f"diagnose: cause {s['cause']}, {gain}, {s['wall_s']:.1f} s -> {paths['diagnosis.json']}, "
          f"{paths['diagnosis.html']}")
    return EXIT_OK


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message}\n")


def main(argv=None) -> int:
    p = _Parser(prog="nu-report diagnose", description=__doc__.splitlines()[0])
    _configure(p)
    return run(p.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
