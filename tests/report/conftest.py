"""Fixtures of the report/pipeline tests: one quick report for the whole session, a private copy of the
data root (NU_EXUDYN_ROOT), and a counter of simulations."""
import os
import shutil

import pytest

from nu_exudyn.cli import main

ROOT = __import__("pathlib").Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def quick_report(tmp_path_factory):
    """`nu-report all --quick` once: (out folder, exit code).

    The cache is the session's shared one (where tests/test_cli.py's run puts it by default), so the
    quick grids are simulated once per test session, not twice."""
    out = tmp_path_factory.mktemp("quick") / "reports"
    cache = tmp_path_factory.getbasetemp() / ".nu_cache"
    # beside other xdist workers, one process: the cores are already busy with the rest of the tests
    jobs = "1" if int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1")) > 1 else "2"
    rc = main(["all", "--quick", "--jobs", jobs, "--out", str(out), "--cache-dir", str(cache)])
    return out, rc


@pytest.fixture
def root_copy(tmp_path, monkeypatch):
    """A copy of vehicle/ (templates linked) that the package reads through NU_EXUDYN_ROOT."""
    root = tmp_path / "root"
    shutil.copytree(ROOT / "vehicle", root / "vehicle")
    (root / "templates").symlink_to(ROOT / "templates")
    monkeypatch.setenv("NU_EXUDYN_ROOT", str(root))
    return root


@pytest.fixture
def simulations(monkeypatch):
    """Names of the studies actually simulated (not served from the cache), in order."""
    import nu_exudyn.pipeline.runner as runner
    seen = []
    real = runner.run_study

    def counting(study, *args, **kwargs):
        seen.append(study.name)
        return real(study, *args, **kwargs)
    monkeypatch.setattr(runner, "run_study", counting)
    return seen
