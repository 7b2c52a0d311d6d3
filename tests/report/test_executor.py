"""Local execution of operating points: a per-point wall-clock limit (a hung point is one failed row, the
others go on), a crashed worker is one failed row, and an interrupted study stops every worker within
5 s, exits 1 with its one line, leaves nothing half-written and no process behind."""
import os
from pathlib import Path
import signal
import subprocess
import sys
import time

import pytest

from nu_exudyn import InputError
from nu_exudyn.pipeline import executor
from nu_exudyn.pipeline.executor import map_points

ROOT = Path(__file__).resolve().parents[2]


def _point(x):
    """0.05 s of work; x == 2 hangs (far longer than any limit in these tests); x == 3 kills its process."""
    if x == 2:
        time.sleep(60)
    if x == 3:
        os._exit(7)
    time.sleep(0.05)
    return {"y": x * x}


@pytest.fixture
def limit_1s(monkeypatch):
    monkeypatch.setenv(executor.TIMEOUT_ENV, "1")


def test_default_limit_is_stated_and_env_checked(monkeypatch):
    monkeypatch.delenv(executor.TIMEOUT_ENV, raising=False)
    assert executor.point_timeout_s() == executor.DEFAULT_POINT_TIMEOUT_S == 600.0
    monkeypatch.setenv(executor.TIMEOUT_ENV, "0")
    assert executor.point_timeout_s() is None
    for bad in ("ten", "-1", "nan", "inf"):
        monkeypatch.setenv(executor.TIMEOUT_ENV, bad)
        with pytest.raises(InputError, match=executor.TIMEOUT_ENV):
            executor.point_timeout_s()


def test_hung_point_fails_with_reason_others_go_on_in_processes(limit_1s):
    t0 = time.monotonic()
    rows = map_points(_point, [0, 1, 2, 3, 4, 5], 2)
    wall = time.monotonic() - t0
    assert wall < 10, f"the hung point held the study for {wall:.1f} s"
    assert [r["status"] for r in rows] == ["ok", "ok", "failed", "failed", "ok", "ok"]
    assert [r.get("y") for r in rows] == [0, 1, None, None, 16, 25]
    assert rows[2]["error"].startswith("timeout:") and "1 s wall-clock limit" in rows[2]["error"]
    assert "exit code 7" in rows[3]["error"]


def test_hung_point_fails_with_reason_in_serial(limit_1s):
    t0 = time.monotonic()
    rows = map_points(_point, [0, 2, 4], 1)
    assert time.monotonic() - t0 < 10
    assert [r["status"] for r in rows] == ["ok", "failed", "ok"] and rows[2]["y"] == 16
    assert rows[1]["error"].startswith("timeout:")
    assert signal.getsignal(signal.SIGALRM) is signal.SIG_DFL and signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)


def test_processes_equal_serial():
    args = [0, 1, 4, 5]
    assert map_points(_point, args, 2) == map_points(_point, args, 1) == [
        {"status": "ok", "error": "", "y": x * x} for x in args]


def _blas_threads(x):
    import numpy  # noqa: F401 - the BLAS the point would use
    from threadpoolctl import threadpool_info
    return {"threads": sorted({i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"})}


def test_a_worker_runs_its_blas_on_one_thread():
    """The points of a study share the cores between ``jobs`` processes: each worker's BLAS is single-
    threaded (threaded, small dense solves spun on busy cores)."""
    rows = map_points(_blas_threads, [0, 1], 2)
    assert [r["threads"] for r in rows] == [[1], [1]]


def _pid(x):
    time.sleep(60 if x == 2 else 0.3)
    return {"pid": os.getpid()}


def test_workers_persist_across_points_and_a_hung_one_is_replaced(limit_1s):
    """Per-process caches stay warm (two workers serve six points); the worker that hung is gone."""
    rows = map_points(_pid, [0, 1, 3, 4, 5, 6], 2)
    assert len({r["pid"] for r in rows}) == 2 and os.getpid() not in {r["pid"] for r in rows}
    rows = map_points(_pid, range(12), 2)                # 9 x 0.3 s left after the hang: not one worker's 1 s
    assert rows[2]["status"] == "failed" and all(r["status"] == "ok" for i, r in enumerate(rows) if i != 2)
    assert len({r.get("pid") for r in rows} - {None}) == 3   # the two first workers, then the replacement


# --- interruption, end to end ---------------------------------------------------------------------

def _group_members(pgid: int) -> list[int]:
    """Live (not zombie) processes of a process group, from /proc."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
        except OSError:
            continue
        fields = stat[stat.rindex(")") + 2:].split()      # after "pid (comm) ": state ppid pgrp ...
        if int(fields[2]) == pgid and fields[0] != "Z":
            found.append(int(entry.name))
    return found


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads the process table from /proc")
@pytest.mark.parametrize("how", ["SIGTERM to the run", "Ctrl-C to its group"])
def test_interrupted_study_stops_every_worker(tmp_path, how):
    out, cache = tmp_path / "out", tmp_path / "cache"
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    # ch5-peak --quick: 13 full-vehicle points of several seconds each
    proc = subprocess.Popen([sys.executable, "-m", "nu_exudyn.cli", "study", "ch5-peak", "--quick", "--jobs", "2",
                             "--out", str(out), "--cache-dir", str(cache)], env=env, cwd=tmp_path,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
                            # as from a terminal: a shell that started us in the background (CI, nohup, &) set
                            # SIGINT to ignored, which exec passes on, and Python then installs no Ctrl-C handler
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        deadline = time.monotonic() + 120
        while len(_group_members(proc.pid)) < 3:             # the run and two workers
            assert proc.poll() is None, proc.communicate()
            assert time.monotonic() < deadline, "no workers started"
            time.sleep(0.2)
        time.sleep(0.5)
        t0 = time.monotonic()
        if how.startswith("SIGTERM"):
            os.kill(proc.pid, signal.SIGTERM)
        else:
            os.killpg(proc.pid, signal.SIGINT)
        _, err = proc.communicate(timeout=15)
        took = time.monotonic() - t0
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    left = _group_members(proc.pid)
    if left:
        os.killpg(proc.pid, signal.SIGKILL)
    assert took < 5, f"exit took {took:.1f} s"
    assert proc.returncode == 1
    assert err.strip().splitlines()[-1] == "nu-report: interrupted; nothing half-written is left"
    assert "Traceback" not in err
    assert not left, f"processes left behind: {left}"
    assert not out.exists() or not list(out.iterdir()), "a study folder or a temporary one was left"
    assert not list(cache.glob("*/*")), "a cache entry was written"


def _noisy_point(x):
    """What a diverging Exudyn point does: the solver's banner through exudyn.Print (sys.stdout), a numpy
    overflow warning, then the error; x == 0 is an ok point that prints the same."""
    import exudyn as exu
    import numpy as np
    exu.Print("\n******************************\nDYNAMIC SOLVER FAILED:\n  use showHints=True to show helpful "
              "information\n******************************\n")
    np.array([1e200]).dot(np.array([1e200]))
    print("a stray print")
    if x:
        raise RuntimeError("rolling car: time integration failed at t = 11.373 s")
    return {"y": 1}


@pytest.mark.parametrize("jobs", [1, 2])
def test_a_failed_point_is_quiet_and_its_output_goes_into_its_error(jobs, capfd):
    """Issue 15: Exudyn's banner and numpy's warning of a failed point never reach the terminal (neither
    stream, in this process or a worker); the failed row's error carries the exception and what was said."""
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("default")       # as a user's run shows warnings (the tests make them errors)
        rows = map_points(_noisy_point, [0, 1], jobs)
    out, err = capfd.readouterr()
    assert out == "" and err == ""
    assert rows[0] == {"status": "ok", "error": "", "y": 1}
    error = rows[1]["error"]
    assert rows[1]["status"] == "failed" and error.startswith("RuntimeError: rolling car: time integration failed")
    for said in ("DYNAMIC SOLVER FAILED", "RuntimeWarning: overflow encountered in dot", "a stray print"):
        assert said in error
    assert "*" not in error
