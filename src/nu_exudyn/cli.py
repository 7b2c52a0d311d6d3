"""nu-report: the command line. Exit codes: 0 ok, 1 a study failed (or the run was interrupted),
2 bad usage or input.

Subcommands are a registry of ``Command(name, help, add_arguments, run)``: a new one is a function
pair and one line in COMMANDS.
"""
import argparse
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
import sys
from typing import Callable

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


def _scheduler(text):
    if not text.startswith(("tcp://", "tls://", "inproc://", "ucx://")):
        raise argparse.ArgumentTypeError(f"--scheduler: expected tcp://HOST:PORT, got {text!r}")
    return text


def _run_options(p):
    p.add_argument("--out", type=Path, default=Path("reports"), help="output folder (default: reports/)")
    p.add_argument("--quick", action="store_true", help="coarse grids (tests, CI)")
    p.add_argument("--jobs", type=_jobs, default=None, help="worker processes (default: all cores)")
    p.add_argument("--scheduler", type=_scheduler, default=None, metavar="tcp://HOST:PORT",
                   help="run points on this dask.distributed scheduler (needs the 'cluster' extra)")
    p.add_argument("--no-cache", action="store_true",
                   help="simulate everything even if cached (the fresh results are stored)")
    p.add_argument("--cache-dir", type=Path, default=None,
                   help="result cache (default: $NU_EXUDYN_CACHE or .nu_cache/ beside --out)")
    p.add_argument("--data-dir", type=Path, default=None, metavar="DIR",
                   help="your own parameter sets (DIR/tyres/NAME.toml, ...), looked up before the package's "
                   "(also $NU_EXUDYN_DATA)")


def _report_options(p):
    _run_options(p)
    p.add_argument("--no-pdf", action="store_true", help="write index.html only")


# --- the commands -------------------------------------------------------------------------------

def _list_args(p):
    pass


def cmd_list(args) -> int:
    from .studies import STUDIES
    # columns as wide as their longest entry, so every title starts in one column; one line per study
    # (scripts read the first word of each line as a study name)
    w_name = max((len(s.name) for s in STUDIES.values()), default=0)
    w_fig = max((len(s.figure) for s in STUDIES.values()), default=0)
    for s in STUDIES.values():
        print(f"{s.name:{w_name}s}  {s.figure:{w_fig}s}  {s.title}")
    return EXIT_OK


def _study_args(p):
    _run_options(p)
    p.add_argument("name", help="a study name (see nu-report list)")
    p.add_argument("--tyre", default=None, help="tyre set name or path to a .toml (overrides the study's)")


@contextmanager
def _session(args, n_studies):
    """(cache, jobs, progress) for a run; a dask client is closed when the run ends."""
    from .pipeline.cache import ResultCache, default_cache_dir
    from .pipeline.executor import DaskBackend
    from .pipeline.progress import Progress
    cache = ResultCache(args.cache_dir or default_cache_dir(args.out))
    jobs = DaskBackend(args.scheduler) if args.scheduler else args.jobs
    try:
        yield cache, jobs, Progress(n_studies)
    finally:
        if hasattr(jobs, "close"):
            jobs.close()


def _meta(args, jobs):
    from .pipeline.cache import versions
    return {"quick": args.quick, "jobs": getattr(jobs, "address", jobs), "versions": versions()}


def cmd_study(args) -> int:
    from .pipeline.runner import run_studies
    with _session(args, 1) as (cache, jobs, progress):
        [run] = run_studies([args.name], args.out, args.quick, jobs, cache, args.no_cache, progress, args.tyre)
    return EXIT_STUDY_FAILED if run.failed else EXIT_OK


def cmd_all(args) -> int:
    from .pipeline.runner import run_studies
    from .report.html import write_report
    from .report.numbers import read_numbers
    from .studies import STUDIES
    previous = read_numbers(args.out)
    with _session(args, len(STUDIES)) as (cache, jobs, progress):
        runs = run_studies(list(STUDIES), args.out, args.quick, jobs, cache, args.no_cache, progress)
        paths = write_report(args.out, runs, previous, pdf=not args.no_pdf, meta=_meta(args, jobs))
    shown = ", ".join(str(p) for k, p in paths.items() if k not in ("numbers", "unchanged"))
    if "unchanged" in paths:
        print(f"report: unchanged (the results of the report generated {paths['unchanged']}), kept: {shown}")
    else:
        print("report: " + shown)
    return EXIT_STUDY_FAILED if any(r.failed for r in runs) else EXIT_OK


def cmd_nightly(args) -> int:
    from .pipeline.nightly import StudyFailed, nightly
    from .studies import STUDIES
    try:
        with _session(args, len(STUDIES)) as (cache, jobs, progress):
            runs, entry = nightly(list(STUDIES), args.out, args.quick, jobs, cache, args.no_cache, progress,
                                  pdf=not args.no_pdf, meta=_meta(args, jobs))
    except StudyFailed as exc:
        print(f"nu-report: nightly: {exc}; the last report is kept", file=sys.stderr)
        return EXIT_STUDY_FAILED
    print(f"nightly: report swapped into {args.out}, history {args.out / entry}")
    return EXIT_OK


def _diagnose_args(p):
    from .diagnose.cli import _configure
    _configure(p)


def cmd_diagnose(args) -> int:
    from .diagnose.cli import run
    return run(args)


def _batch_args(p):
    from .production.batch_cli import configure
    configure(p)


def cmd_batch(args) -> int:
    from .production.batch_cli import run
    return run(args)
def _tyres(text):
    if not text.isdigit() or int(text) < 1:
        raise argparse.ArgumentTypeError(f"--n: expected a whole number of tyres >= 1, got {text!r}")
    return int(text)


def _seed(text):
    if not text.isdigit():
        raise argparse.ArgumentTypeError(f"--seed: expected a whole number >= 0, got {text!r}")
    return int(text)


def _montecarlo_args(p):
    p.add_argument("spec", type=Path, help="population file (see vehicle/production/example_population.toml)")
    p.add_argument("--n", type=_tyres, default=None, help="tyres drawn (default: the file's population.n)")
    p.add_argument("--seed", type=_seed, default=None, help="seed of the draw (default: the file's population.seed)")
    p.add_argument("--scheduler", type=_scheduler, default=None, metavar="tcp://HOST:PORT",
                   help="draw and judge the chunks on this dask.distributed scheduler (the same result)")
    p.add_argument("--out", type=Path, default=Path("reports") / "montecarlo",
                   help="output folder: population.parquet, shares.csv, summary.json (default: reports/montecarlo)")


def cmd_montecarlo(args) -> int:
    from .pipeline.executor import DaskBackend, map_points
    from .production.montecarlo import ChunkFailed, run, write_outputs
    from .production.spec import load_spec
    spec = load_spec(args.spec).with_run(args.n, args.seed)
    jobs = DaskBackend(args.scheduler) if args.scheduler else 1
    try:
        table, shares, facts = run(spec, lambda fn, chunks: map_points(fn, chunks, jobs))
    except ChunkFailed as exc:
        print(f"nu-report: montecarlo: {exc}; nothing written", file=sys.stderr)
        return EXIT_STUDY_FAILED
    finally:
        if hasattr(jobs, "close"):
            jobs.close()
    facts["backend"] = args.scheduler or "local"
    write_outputs(args.out, table, shares, facts)
    for r in shares.itertuples():
        print(f"{r.quantity:32s} {r.share:8.4f}  [{r.ci_low:.4f}, {r.ci_high:.4f}]  ({r.count} of {r.of})")
    print(f"montecarlo: {spec.n} tyres in {facts['population_s']:.2f} s (+ {facts['plant_build_s']:.1f} s unit "
          f"responses), written to {args.out}")
    return EXIT_OK


@dataclass(frozen=True)
class Command:
    name: str
    help: str
    add_arguments: Callable
    run: Callable


COMMANDS = [
    Command("list", "list every study with the thesis figure it redoes", _list_args, cmd_list),
    Command("study", "run one study: OUT/NAME/{data.csv,figure.png,summary.json}", _study_args, cmd_study),
    Command("all", "run every study (cached) and write OUT/index.html and OUT/report.pdf", _report_options, cmd_all),
    Command("nightly", "rerun what changed, swap in the new report atomically, keep OUT/history/",
            _report_options, cmd_nightly),
    Command("diagnose", "measured uniformity data in: what the simulation gets wrong, the cause, the gain",
            _diagnose_args, cmd_diagnose),
    Command("batch", "end-of-line records in: predicted vibration at 80-120 km/h, factory and customer verdicts, "
            "match mounting", _batch_args, cmd_batch),
    Command("montecarlo", "a drawn population of tyres: shares over the factory and customer limits, with intervals",
            _montecarlo_args, cmd_montecarlo),
]


def _file_backend():
    """The CLI only writes figures to files: the non-interactive backend, chosen here and nowhere in
    the package (a notebook importing nu_exudyn keeps its own)."""
    import matplotlib
    matplotlib.use("Agg")


def build_parser():
    p = _Parser(prog="nu-report", description="Tyre non-uniformity studies on Exudyn: reproduce the thesis, "
                "write the report.", epilog="exit codes: 0 ok, 1 a study failed or the run was interrupted, "
                "2 bad usage or input. 'nu-report COMMAND --help' for a command's options.")
    from . import __version__
    p.add_argument("--version", action="version", version=f"nu-report (nu_exudyn) {__version__}")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser, metavar="COMMAND")
    for c in COMMANDS:
        c.add_arguments(sub.add_parser(c.name, help=c.help, description=c.help))
    return p


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    _file_backend()
    from .pipeline.signals import Terminated, sigterm_raises
    from .paths import using_data_dir
    run = next(c.run for c in COMMANDS if c.name == args.command)
    try:
        if getattr(args, "out", None) is not None:
            from .output import check_can_create_dir
            check_can_create_dir(args.out)
        with sigterm_raises(), using_data_dir(getattr(args, "data_dir", None)):
            return run(args)
    except InputError as exc:
        print(f"nu-report: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except (KeyboardInterrupt, Terminated):
        print("nu-report: interrupted; nothing half-written is left", file=sys.stderr)
        return EXIT_STUDY_FAILED


if __name__ == "__main__":
    sys.exit(main())
