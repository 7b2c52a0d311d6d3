"""Run operating points in parallel: local processes, or an existing dask.distributed cluster.

A failing point is recorded with its error, never fatal. ``jobs`` is a worker count (``None``: all
cores) or a backend object with a ``map(fn, args, progress)`` method, e.g. :class:`DaskBackend`, so the
study runners pass it through untouched.

Local processes: ``jobs`` forked (spawned off Linux) workers, each fed one point at a time over its own
pipe, each point with a wall-clock limit (``NU_EXUDYN_POINT_TIMEOUT_S``, default 600 s; 0 = none). Not
concurrent.futures' pool, because a pool cannot end one hung worker, nor its workers on demand, and that
is what an interruption needs: on SIGINT/SIGTERM (an exception in this process, see signals.py) every
worker is terminated, then killed, before the exception goes on; a worker ignores SIGINT (the parent
decides) and, on Linux, dies with its parent even if the parent is killed outright. ``jobs=1`` runs in
this process (tests count and patch in-process) with the same limit through SIGALRM, which lands as
soon as the point runs Python again (every solver step with a Python user function).
"""
import io
import multiprocessing as mp
from multiprocessing.connection import wait
import os
import signal
import sys
import threading
import time
import warnings

from ..errors import InputError
from .signals import uninterrupted

DEFAULT_POINT_TIMEOUT_S = 600.0
TIMEOUT_ENV = "NU_EXUDYN_POINT_TIMEOUT_S"
TICK_S = 1.0          # while points run, progress hears from the executor about this often
GRACE_S = 2.0          # SIGTERM, then this long, then SIGKILL: well inside the 5 s an interruption may take


def point_timeout_s() -> float | None:
    """The per-point wall-clock limit in seconds (None: no limit), from ``NU_EXUDYN_POINT_TIMEOUT_S``."""
    text = os.environ.get(TIMEOUT_ENV, "").strip()
    if not text:
        return DEFAULT_POINT_TIMEOUT_S
    try:
        value = float(text)
    except ValueError:
        raise InputError(TIMEOUT_ENV, text, "expected seconds (a number; 0 for no limit)") from None
    if not value >= 0 or value == float("inf"):
        raise InputError(TIMEOUT_ENV, text, "expected finite seconds >= 0 (0 for no limit)")
    return value or None


#: failures that tell of the machine rather than of the point (its wall-clock limit, a lost worker, memory):
#: retried by the next run. Any other failed point (not periodic, a grip limit, a solver's divergence) is the
#: point's own result -- the cache keys hold the code and every input, so it would fail the same way again --
#: and is kept like an ok one (``--no-cache`` or the cache's refresh retries it)
RETRIED_FAILURES = ("timeout:", "worker:", "MemoryError", "KilledWorker", "CommClosedError", "CancelledError")


def retried(row) -> bool:
    """A failed row whose failure is the machine's (:data:`RETRIED_FAILURES`): not to be cached."""
    return (row is not None and row.get("status") == "failed"
            and str(row.get("error", "")).startswith(RETRIED_FAILURES))


def any_retried(df) -> bool:
    """Has a table (status/error columns) a row that :func:`retried` would retry? (Its failed rows only
    are looked at: a table of 100k ok rows costs no row-by-row pass.)"""
    if "status" not in df:
        return False
    return any(retried(r) for r in df[df["status"] == "failed"].to_dict("records"))


def _timeout_row(limit_s: float) -> dict:
    return {"status": "failed",
            "error": f"timeout: the point ran over its {limit_s:g} s wall-clock limit ({TIMEOUT_ENV})"}


def _failed(rows) -> int:
    return sum(1 for r in rows if r is not None and r["status"] == "failed")


ERROR_CHARS = 300       # of an exception's message in a point's error (a sentence and its numbers)
SAID_CHARS = 160        # of what a failed point printed or warned (the solver's banner, a numpy warning)


class _Quiet:
    """What a point prints (Exudyn's solver banner goes through ``sys.stdout``) and the warnings it would
    show (numpy's overflow as a solver diverges) are kept from the user's terminal: a point speaks through
    its row. Collected text is said in a failed point's ``error``; an ok point's is dropped. Warnings
    made errors by a filter (the tests' ``filterwarnings = error``) still raise: only their display is
    taken. Main thread only (a dask worker runs points in threads, where swapping ``sys.stdout`` would
    race; its output is the cluster's log anyway); the progress lines hold their own streams."""

    def __init__(self):
        self.active = threading.current_thread() is threading.main_thread()
        self.buffer = io.StringIO()
        self.shown = []

    def __enter__(self):
        if self.active:
            self._streams = sys.stdout, sys.stderr
            self._warnings = warnings.catch_warnings()
            self._warnings.__enter__()
            warnings.showwarning = self._show
            sys.stdout = sys.stderr = self.buffer
        return self

    def _show(self, message, category, filename, lineno, file=None, line=None):
        self.shown.append(f"{category.__name__}: {message}")

    def __exit__(self, *exc):
        if self.active:
            sys.stdout, sys.stderr = self._streams
            self._warnings.__exit__(*exc)
        return False

    def said(self) -> str:
        """The printed text and shown warnings in one line: decoration (rules of ``*``) and repeats out."""
        parts = []
        for piece in self.buffer.getvalue().splitlines() + self.shown:
            piece = " ".join(piece.replace("*", " ").split())
            if piece and piece not in parts:
                parts.append(piece)
        return "; ".join(parts)


def _guarded(fn, arg):
    with _Quiet() as quiet:
        try:
            row = {"status": "ok", "error": "", **fn(arg)}
        except Exception as exc:  # noqa: BLE001 - one point's failure must not kill the study
            row = {"status": "failed", "error": f"{type(exc).__name__}: {exc}".replace("\n", " ")[:ERROR_CHARS]}
    said = quiet.said() if row["status"] != "ok" else ""
    if said:
        row["error"] = f"{row['error']} (printed: {said[:SAID_CHARS]})"
    return row


def default_jobs() -> int:
    return max(1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1)


class _PointTimeout(Exception):
    pass


def _alarm(signum, frame):
    raise _PointTimeout()


class _Ticker:
    """``progress(done, total, failed)`` about every TICK_S from a helper thread while a point runs in
    this process, so that a log hears of a long point before it ends (only the serial path: no fork
    happens while it runs)."""

    def __init__(self, progress, total):
        self.progress, self.total, self.done, self.failed = progress, total, 0, 0
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self._beat, name="nu-progress-tick", daemon=True)

    def _beat(self):
        while not self.stop.wait(TICK_S):
            self.progress(self.done, self.total, self.failed)

    def __enter__(self):
        self.thread.start()
        return self

    def __exit__(self, *exc):
        self.stop.set()
        self.thread.join()


def _serial(fn, args, progress, limit_s):
    if progress is None:
        return _serial_run(fn, args, None, limit_s)
    with _Ticker(progress, len(args)) as ticker:
        def counted(done, total, failed):
            ticker.done, ticker.failed = done, failed
            progress(done, total, failed)
        return _serial_run(fn, args, counted, limit_s)


def _serial_run(fn, args, progress, limit_s):
    # SIGALRM works in the main thread only (a dask worker thread, a notebook kernel's helper thread:
    # no limit there)
    timed = limit_s is not None and threading.current_thread() is threading.main_thread()
    old = signal.signal(signal.SIGALRM, _alarm) if timed else None
    out = []
    try:
        for a in args:
            if timed:
                # re-armed every second after the limit, in case a solver swallows the first exception
                signal.setitimer(signal.ITIMER_REAL, limit_s, 1.0)
            started = time.monotonic()
            try:
                row = _guarded(fn, a)
            except _PointTimeout:
                row = _timeout_row(limit_s)
            finally:
                if timed:
                    signal.setitimer(signal.ITIMER_REAL, 0)
            if timed and row["status"] == "failed" and time.monotonic() - started >= limit_s:
                row = _timeout_row(limit_s)      # whatever the solver made of the alarm, it was the limit
            out.append(row)
            if progress:
                progress(len(out), len(args), _failed(out))
    finally:
        if timed:
            signal.signal(signal.SIGALRM, old)
    return out


def _die_with_parent(parent_pid: int):
    """Linux: the kernel kills this worker when its parent dies, even by SIGKILL (no orphan ever)."""
    if not sys.platform.startswith("linux"):
        return
    try:
        import ctypes
        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)     # 1 = PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass
    if os.getppid() != parent_pid:   # the parent died before prctl took hold
        os._exit(1)


def _single_threaded_blas():
    """A worker is one of ``jobs`` processes that share the cores: its BLAS (numpy's and scipy's OpenBLAS)
    runs one thread. Threaded, the small dense algebra of a point spun on busy cores (the full car's
    shooting step: a 50 x 50 SVD took 0.13 s wall on two busy cores, 1 ms on one thread; a chapter-5 point
    at 80 km/h 0.8 s of CPU against 0.6 s). The limit is set at run time: the forked worker inherits a
    BLAS that the parent loaded, so the environment variables would come too late."""
    from threadpoolctl import threadpool_limits
    threadpool_limits(limits=1)


def _worker_loop(fn, conn, parent_pid):
    _single_threaded_blas()
    signal.signal(signal.SIGINT, signal.SIG_IGN)      # Ctrl-C reaches the whole group: the parent decides
    signal.signal(signal.SIGTERM, signal.SIG_DFL)     # the parent's handler raises; here it must just end
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGTERM})   # a fork inside uninterrupted() blocks it
    _die_with_parent(parent_pid)
    while True:
        try:
            job = conn.recv()
        except EOFError:
            return
        if job is None:
            return
        i, arg = job
        conn.send((i, _guarded(fn, arg)))


class _Worker:
    """A long-lived worker process fed one point at a time over its own pipe: its per-process caches
    (e.g. the full car's lru_cache'd preloads) stay warm from point to point, as in a pool, and yet one
    hung point can be ended alone (a replacement worker takes the next point)."""

    def __init__(self, ctx, fn):
        self.conn, child = ctx.Pipe()
        self.proc = ctx.Process(target=_worker_loop, args=(fn, child, os.getpid()), daemon=True)
        self.proc.start()
        child.close()                   # else the parent never sees EOF when the worker dies
        self.index, self.deadline = None, float("inf")

    def give(self, i, arg, limit_s):
        self.conn.send((i, arg))
        self.index = i
        self.deadline = time.monotonic() + limit_s if limit_s else float("inf")

    def crashed_row(self) -> dict:
        self.proc.join(GRACE_S)
        return {"status": "failed",
                "error": f"worker: the point's process ended (exit code {self.proc.exitcode}) before returning"}


def _end(procs):
    """Terminate, wait up to GRACE_S, then kill whatever is left; reap all."""
    for p in procs:
        if p.is_alive():
            p.terminate()
    deadline = time.monotonic() + GRACE_S
    for p in procs:
        p.join(max(0.0, deadline - time.monotonic()))
    for p in procs:
        if p.is_alive():
            p.kill()
            p.join()


def _retire(workers):
    """Normal end: each worker leaves its loop; one that does not within GRACE_S is ended."""
    for w in workers:
        try:
            w.conn.send(None)
        except OSError:
            pass
    deadline = time.monotonic() + GRACE_S
    for w in workers:
        w.proc.join(max(0.0, deadline - time.monotonic()))
    _end([w.proc for w in workers])


def _processes(fn, args, jobs, progress, limit_s):
    ctx = mp.get_context("fork" if sys.platform.startswith("linux") else "spawn")
    out = [None] * len(args)
    queue = list(enumerate(args))
    workers = []
    finished = 0
    last_tick = time.monotonic()
    try:
        while finished < len(args):
            for w in [w for w in workers if w.index is None] + [None] * (jobs - len(workers)):
                if not queue:
                    break
                if w is None:
                    w = _Worker(ctx, fn)
                    workers.append(w)
                w.give(*queue.pop(0), limit_s)
            busy = [w for w in workers if w.index is not None]
            next_deadline = min(w.deadline for w in busy)
            ready = wait([w.conn for w in busy], timeout=min(TICK_S, max(0.0, next_deadline - time.monotonic())))
            now = time.monotonic()
            if progress and not ready and now - last_tick >= TICK_S:
                last_tick = now                 # nothing finished: say the run is alive
                progress(finished, len(args), _failed(out))
            for w in busy:
                lost = False
                if w.conn in ready:
                    try:
                        i, row = w.conn.recv()
                    except (EOFError, OSError):
                        i, row, lost = w.index, w.crashed_row(), True
                elif now > w.deadline:
                    i, row, lost = w.index, _timeout_row(limit_s), True
                else:
                    continue
                if lost:
                    _end([w.proc])      # hung or dead: a fresh worker takes the next point
                    w.conn.close()
                    workers.remove(w)
                w.index = None
                out[i] = row
                finished += 1
                if progress:
                    last_tick = now
                    progress(finished, len(args), _failed(out))
        _retire(workers)
        workers = []
    finally:
        # interrupted (SIGTERM, Ctrl-C) or failed: end every worker now, mid-point or not, a second
        # Ctrl-C held back until they are gone
        with uninterrupted():
            _end([w.proc for w in workers])
            for w in workers:
                w.conn.close()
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
                progress(done, len(args), _failed(out))
        return out

    def close(self):
        self.client.close()


def map_points(fn, args, jobs=None, label: str = "", progress=None) -> list:
    """[fn(a) for a in args] with per-point error capture, in ``jobs`` processes (1: in this process).

    ``jobs`` may also be a backend with ``.map`` (e.g. :class:`DaskBackend`; the per-point limit is the
    local path's). ``progress(done, total, failed)`` is called as points finish and, on the local
    path, about every TICK_S while they run (the same counts: a log can say the run is alive). A point
    over the wall-clock limit (:func:`point_timeout_s`) is a ``failed`` row naming the limit; the
    others go on.
    """
    args = list(args)
    if hasattr(jobs, "map"):
        return jobs.map(fn, args, progress)
    limit_s = point_timeout_s()
    jobs = default_jobs() if jobs is None else max(1, int(jobs))
    if jobs == 1 or len(args) < 2:
        return _serial(fn, args, progress, limit_s)
    return _processes(fn, args, min(jobs, len(args)), progress, limit_s)
