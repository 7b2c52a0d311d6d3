"""Run operating points in parallel processes; a failing point is recorded, never fatal."""
from concurrent.futures import ProcessPoolExecutor
import multiprocessing as mp
import os
import sys
import traceback


def _guarded(fn, arg):
    try:
        return {"status": "ok", "error": "", **fn(arg)}
    except Exception as exc:  # noqa: BLE001 - one point's failure must not kill the study
        msg = f"{type(exc).__name__}: {exc}".replace("\n", " ")
        return {"status": "failed", "error": msg[:300]}


def default_jobs() -> int:
    return max(1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1)


def map_points(fn, args, jobs: int | None = None, label: str = "", progress=None) -> list:
    """[fn(a) for a in args] with per-point error capture, in ``jobs`` processes (1: in this process).

    ``progress(done, total)`` is called as points finish.
    """
    jobs = default_jobs() if jobs is None else max(1, int(jobs))
    args = list(args)
    out = [None] * len(args)
    if jobs == 1 or len(args) < 2:
        for i, a in enumerate(args):
            out[i] = _guarded(fn, a)
            if progress:
                progress(i + 1, len(args))
        return out
    ctx = mp.get_context("fork" if sys.platform.startswith("linux") else "spawn")
    with ProcessPoolExecutor(max_workers=jobs, mp_context=ctx) as pool:
        futures = [pool.submit(_guarded, fn, a) for a in args]
        for done, (i, f) in enumerate(zip(range(len(args)), futures), start=1):
            try:
                out[i] = f.result()
            except Exception as exc:  # noqa: BLE001 - a crashed worker is one failed point
                out[i] = {"status": "failed", "error": f"worker: {exc}"}
            if progress:
                progress(done, len(args))
    return out
