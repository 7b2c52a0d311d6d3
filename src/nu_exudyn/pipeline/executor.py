"""Run operating points in parallel: local processes, or an existing dask.distributed cluster.

A failing point is recorded with its error, never fatal. ``jobs`` is a worker count (``None``: all
cores) or a backend object with a ``map(fn, args, progress)`` method, e.g. :class:`DaskBackend`, so the
study runners pass it through untouched.
"""
from concurrent.futures import ProcessPoolExecutor
import multiprocessing as mp
import os
import sys

from ..errors import InputError


def _guarded(fn, arg):
    try:
        return {"status": "ok", "error": "", **fn(arg)}
    except Exception as exc:  # noqa: BLE001 - one point's failure must not kill the study
        msg = f"{type(exc).__name__}: {exc}".replace("\n", " ")
        return {"status": "failed", "error": msg[:300]}


def default_jobs() -> int:
    return max(1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1)


def _serial(fn, args, progress):
    out = []
    for a in args:
        out.append(_guarded(fn, a))
        if progress:
            progress(len(out), len(args))
    return out


def _processes(fn, args, jobs, progress):
    out = [None] * len(args)
    ctx = mp.get_context("fork" if sys.platform.startswith("linux") else "spawn")
    pool = ProcessPoolExecutor(max_workers=jobs, mp_context=ctx)
    try:
        futures = [pool.submit(_guarded, fn, a) for a in args]
        for i, f in enumerate(futures):
            try:
                out[i] = f.result()
            except Exception as exc:  # noqa: BLE001 - a crashed worker is one failed point
                out[i] = {"status": "failed", "error": f"worker: {exc}"}
            if progress:
                progress(i + 1, len(args))
    except BaseException:
        # interrupted (SIGTERM, Ctrl-C): drop queued points instead of finishing the whole grid
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown(wait=True)
    return out


class DaskBackend:
    """Operating points on an existing dask.distributed scheduler (``tcp://HOST:PORT``).

    dask is imported here only, when asked for; it is the optional ``cluster`` extra.
    """

    def __init__(self, address: str):
        try:
            from distributed import Client
        except ImportError:
            raise InputError("--scheduler", address,
                             "dask.distributed is not installed: pip install 'nu_exudyn[cluster]'") from None
        self.address = address
        try:
            self.client = Client(address, timeout="5s")
        except (OSError, TimeoutError, ValueError) as exc:
            raise InputError("--scheduler", address, f"cannot connect: {exc}") from None

    def map(self, fn, args, progress=None):
        from distributed import as_completed
        futures = self.client.map(_guarded, [fn] * len(args), args, pure=False)
        index = {f.key: i for i, f in enumerate(futures)}
        out = [None] * len(args)
        for done, f in enumerate(as_completed(futures), start=1):
            try:
                out[index[f.key]] = f.result()
            except Exception as exc:  # noqa: BLE001 - a lost worker is one failed point
                out[index[f.key]] = {"status": "failed", "error": f"dask worker: {exc}"}
            if progress:
                progress(done, len(args))
        return out

    def close(self):
        self.client.close()


def map_points(fn, args, jobs=None, label: str = "", progress=None) -> list:
    """[fn(a) for a in args] with per-point error capture, in ``jobs`` processes (1: in this process).

    ``jobs`` may also be a backend with ``.map`` (e.g. :class:`DaskBackend`). ``progress(done, total)``
    is called as points finish.
    """
    args = list(args)
    if hasattr(jobs, "map"):
        return jobs.map(fn, args, progress)
    jobs = default_jobs() if jobs is None else max(1, int(jobs))
    if jobs == 1 or len(args) < 2:
        return _serial(fn, args, progress)
    return _processes(fn, args, min(jobs, len(args)), progress)
