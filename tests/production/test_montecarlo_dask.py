"""``nu-report montecarlo --scheduler`` on a LocalCluster gives the local population exactly: the chunks
are drawn from their own seeds, so where they run does not matter (in-process cluster, one worker thread).
The scheduler's HTTP server takes a free port (":0"): with no dashboard address it binds 8787, and another
cluster on the machine there fails the start (its warning is an error under the test settings)."""
import distributed
import pandas as pd

from nu_exudyn.cli import main

SPEC = """
synthetic = true
[population]
tyre = "radial_vehicle"
chunk = 700
[speeds]
customer_kmh = [90.0, 110.0]
[limits.factory]
rfv_pp_N = 60.0
[limits.customer]
rack_ay_rel_mps2 = 0.03
[draw.runout.h1]
distribution = "rayleigh"
scale_mm = 0.08
[draw.stiffness.h2]
distribution = "halfnormal"
scale_N_per_m = 800.0
[draw.unbalance.h1]
distribution = "constant"
value_gm = 1.5
angle = "fixed"
angle_deg = 30.0
"""


def test_montecarlo_on_a_scheduler_equals_the_local_run(tmp_path):
    spec = tmp_path / "pop.toml"
    spec.write_text(SPEC)
    common = ["montecarlo", str(spec), "--n", "2000", "--seed", "5"]
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=":0") as cluster:
        assert main(common + ["--scheduler", cluster.scheduler_address, "--out", str(tmp_path / "remote")]) == 0
    assert main(common + ["--out", str(tmp_path / "local")]) == 0
    remote = pd.read_parquet(tmp_path / "remote" / "population.parquet")
    local = pd.read_parquet(tmp_path / "local" / "population.parquet")
    assert len(local) == 2000 and sorted(local["chunk"].unique()) == [0, 1, 2]
    pd.testing.assert_frame_equal(remote, local, check_exact=True)
    pd.testing.assert_frame_equal(pd.read_csv(tmp_path / "remote" / "shares.csv"),
                                  pd.read_csv(tmp_path / "local" / "shares.csv"), check_exact=True)
