"""The dask.distributed path gives the same points and the same study table as local execution.

dask is in the dev extra, so these run in the default test run (imported outright: a missing extra
fails here instead of skipping the cluster path, as it did before). The clusters are in-process
(processes=False), one worker thread, tiny grids: a few seconds."""
import distributed
import pandas as pd
import pytest

from nu_exudyn.cli import main
from nu_exudyn.pipeline.executor import DaskBackend, map_points


def _square_or_fail(x):
    if x == 3:
        raise ValueError("three is bad")
    return {"y": x * x}


@pytest.fixture
def cluster():
    # ":0": a free port for the scheduler's HTTP server; None binds 8787, which the montecarlo dask test's
    # cluster on the other xdist worker may hold at the same moment ("Port 8787 is already in use")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=":0") as c:
        yield c


def test_dask_backend_matches_local(cluster):
    backend = DaskBackend(cluster.scheduler_address)
    try:
        seen = []
        remote = map_points(_square_or_fail, range(6), backend, progress=lambda d, t, failed: seen.append((d, t)))
    finally:
        backend.close()
    local = map_points(_square_or_fail, range(6), 2)
    assert remote == local
    assert remote[3]["status"] == "failed" and "three is bad" in remote[3]["error"]
    assert seen[-1] == (6, 6)


def test_study_on_scheduler_equals_local_run(cluster, tmp_path):
    """`nu-report study --scheduler` writes the table a local `--jobs 1` run writes."""
    common = ["study", "fixed-axle-runout", "--quick", "--no-cache", "--cache-dir", str(tmp_path / "cache")]
    assert main(common + ["--scheduler", cluster.scheduler_address, "--out", str(tmp_path / "remote")]) == 0
    assert main(common + ["--jobs", "1", "--out", str(tmp_path / "local")]) == 0
    remote = pd.read_csv(tmp_path / "remote" / "fixed-axle-runout" / "data.csv")
    local = pd.read_csv(tmp_path / "local" / "fixed-axle-runout" / "data.csv")
    assert len(local) == 10 and (local["status"] == "ok").all()
    pd.testing.assert_frame_equal(remote, local, check_exact=False, rtol=1e-9)
