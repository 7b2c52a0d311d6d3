"""Nightly: rerun what changed (cache), build the whole report in a temporary folder beside OUT, keep a
dated copy under OUT/history/, then swap it in. A failed or killed run leaves the last report in place."""
from datetime import datetime, timezone
import os
from pathlib import Path
import shutil
import tempfile

from ..report.html import write_report
from ..report.numbers import read_numbers
from .runner import run_studies
from .signals import uninterrupted

KEEP = ("README.md",)            # files of OUT that are not generated but belong there
HISTORY_FILES = ("index.html", "report.pdf", "numbers.json")


class StudyFailed(RuntimeError):
    pass


def _old(out: Path) -> Path:
    return out.with_name(f".{out.name}.old")


def recover(out: Path):
    """A run killed hard between the two renames of a swap left OUT only as .OUT.old: put it back."""
    if not out.exists() and _old(out).exists():
        _old(out).rename(out)


def _link_tree(src: Path, dst: Path):
    # history entries are never rewritten, so hard links are safe and cost no space
    try:
        shutil.copytree(src, dst, copy_function=os.link)
    except (OSError, shutil.Error):
        shutil.rmtree(dst, ignore_errors=True)
        shutil.copytree(src, dst)


def swap_in(tmp: Path, out: Path):
    with uninterrupted():
        old = _old(out)
        shutil.rmtree(old, ignore_errors=True)
        if out.exists():
            out.rename(old)
        tmp.rename(out)
    shutil.rmtree(old, ignore_errors=True)


def nightly(names, out: Path, quick: bool, jobs=None, cache=None, refresh=False, progress=None,
            pdf=True, meta=None, now=None):
    out = Path(out).absolute()
    out.parent.mkdir(parents=True, exist_ok=True)
    recover(out)
    previous = read_numbers(out)
    now = now or datetime.now(timezone.utc)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.build.", dir=out.parent))
    tmp.chmod(0o755)                # mkdtemp makes it private; a report is for reading
    try:
        runs = run_studies(names, tmp, quick, jobs, cache, refresh, progress)
        failed = [r.study.name for r in runs if r.failed]
        if failed:
            raise StudyFailed(f"every point failed in: {', '.join(failed)}")
        # a report of the same content as the last one is taken over from it (no new PDF rendering)
        write_report(tmp, runs, previous, pdf, meta, last=out)
        if (out / "history").is_dir():
            _link_tree(out / "history", tmp / "history")
        entry = tmp / "history" / now.strftime("%Y-%m-%dT%H%M%SZ")
        entry.mkdir(parents=True, exist_ok=True)
        for f in HISTORY_FILES:
            if (tmp / f).exists():
                os.link(tmp / f, entry / f)
        for f in KEEP:
            if (out / f).is_file() and not (tmp / f).exists():
                shutil.copy2(out / f, tmp / f)
        swap_in(tmp, out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return runs, entry.relative_to(tmp)
