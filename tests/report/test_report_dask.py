"""The dask.distributed path gives the same points as local processes (skipped without the extra)."""
from functools import partial

import pytest

from nu_exudyn.pipeline.executor import DaskBackend, map_points


def _square_or_fail(x):
    if x == 3:
        raise ValueError("three is bad")
    return {"y": x * x}


def test_dask_backend_matches_local():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  dashboard_address=None) as cluster:
        backend = DaskBackend(cluster.scheduler_address)
        try:
            seen = []
            remote = map_points(_square_or_fail, range(6), backend, progress=lambda d, t: seen.append((d, t)))
        finally:
            backend.close()
    local = map_points(_square_or_fail, range(6), 2)
    assert remote == local
    assert remote[3]["status"] == "failed" and "three is bad" in remote[3]["error"]
    assert seen[-1] == (6, 6)
