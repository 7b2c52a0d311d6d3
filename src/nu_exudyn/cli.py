"""nu-report: the command line. Exit codes: 0 ok, 1 a study failed, 2 bad usage or input."""
import argparse
import math
import sys
import time
from pathlib import Path

from .errors import InputError

EXIT_OK, EXIT_STUDY_FAILED, EXIT_USAGE = 0, 1, 2


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message}\n")


def _jobs(text):
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--jobs: expected a whole number, got {text!r}") from None
    if n < 1:
        raise argparse.ArgumentTypeError(f"--jobs: must be >= 1, got {n}")
    return n


def build_parser():
    p = _Parser(prog="nu-report", description="Tyre non-uniformity studies on Exudyn: reproduce the thesis, write the report.")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    sub.add_parser("list", help="list every study with the thesis figure it redoes")
    common = _Parser(add_help=False)
    common.add_argument("--out", type=Path, default=Path("reports"), help="output folder (default: reports/)")
    common.add_argument("--quick", action="store_true", help="coarse grids (tests, CI)")
    common.add_argument("--jobs", type=_jobs, default=None, help="worker processes (default: all cores)")
    s = sub.add_parser("study", parents=[common], help="run one study: OUT/NAME/data.csv and figure.png")
    s.add_argument("name")
    s.add_argument("--tyre", default=None, help="tyre set name or path to a .toml (overrides the study's)")
    sub.add_parser("all", parents=[common], help="run every study")
    return p


def _progress(name):
    tty = sys.stderr.isatty()
    start = time.time()

    def report(done, total):
        if tty:
            sys.stderr.write(f"\r{name}: {done}/{total} points, {time.time() - start:.1f} s")
            if done == total:
                sys.stderr.write("\n")
            sys.stderr.flush()
    return report


def run_one(name, out: Path, quick: bool, jobs, tyre=None) -> dict:
    """Run and write one study. Returns its summary; raises InputError on bad input."""
    from .studies import get_study, run_study
    from .studies.run import study_summary
    from .params.tyre import load_tyre
    from .output import atomic_dir, write_json
    from .report.figures import study_figure, save

    study = get_study(name)
    params = load_tyre(tyre or study.tyre)          # validate before anything is written
    t0 = time.time()
    df = run_study(study, quick=quick, jobs=jobs, tyre=tyre, progress=_progress(name))
    summary = study_summary(study, df, params)
    summary.update({"study": study.name, "figure": study.figure, "title": study.title, "quick": quick,
                    "tyre": params.name, "tyre_file": params.source_file, "wall_s": round(time.time() - t0, 2)})
    with atomic_dir(out / study.name) as tmp:
        df.to_csv(tmp / "data.csv", index=False)
        save(study_figure(df, study, summary), tmp / "figure.png")
        write_json(tmp / "summary.json", summary)
    failed = summary["failed_points"]
    print(f"{study.name}: {summary['points']} points, {failed} failed, {summary['wall_s']:.1f} s -> {out / study.name}")
    return summary


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        if args.command == "list":
            from .studies import STUDIES
            for s in STUDIES.values():
                print(f"{s.name:24s} {s.figure:18s} {s.title}")
            return EXIT_OK
        if args.command == "study":
            summary = run_one(args.name, args.out, args.quick, args.jobs, args.tyre)
            return EXIT_STUDY_FAILED if summary["failed_points"] == summary["points"] else EXIT_OK
        if args.command == "all":
            from .studies import STUDIES
            summaries = [run_one(n, args.out, args.quick, args.jobs) for n in STUDIES]
            from .report.html import write_index
            write_index(args.out, summaries)
            return EXIT_STUDY_FAILED if any(s["failed_points"] == s["points"] for s in summaries) else EXIT_OK
    except InputError as exc:
        print(f"nu-report: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("nu-report: interrupted", file=sys.stderr)
        return EXIT_STUDY_FAILED
    return EXIT_USAGE


if __name__ == "__main__":
    sys.exit(main())
