"""Kind ``production-batch``: a SYNTHETIC end-of-line batch (``vehicle/production/eol_synthetic.csv``, made
by ``examples/make_production_example.py``; no tyre in it was measured) through the car twin to the
factory's and the customer's verdicts, and match mounting on the synthetic rim (issue 19).

One row per tyre (the ``nu-report batch`` table, :mod:`~nu_exudyn.production.batch`); the quick form
takes the first :data:`QUICK_TYRES` tyres. The table is computed in one vectorised pass, not per point.
"""
from dataclasses import replace

import numpy as np

from ...paths import vehicle_dir
from .base import StudyKind

QUICK_TYRES = 100
#: the full form checks the twin against the nonlinear car for this many of the worst tyres (about a
#: minute each); the quick form does not
NONLINEAR_TYRES = 2
EXAMPLE = ("production", "eol_synthetic.csv")
RIM = ("production", "rim_synthetic.csv")


def example_files() -> tuple:
    return vehicle_dir().joinpath(*EXAMPLE), vehicle_dir().joinpath(*RIM)


class ProductionBatch(StudyKind):
    name = "production-batch"
    report_part = "production"
    figure = "production_batch"
    caption = "production_batch"

    def grid(self, study, quick):
        return [("tyres", QUICK_TYRES if quick else "all")]

    def files(self, study):
        # production's modules are imported where used: at import they would pull in the fitting engine (~2 s)
        from ...production.verdicts import customer_limits_file
        car = [vehicle_dir() / "bmw_e39.toml", vehicle_dir() / "dampers" / "front_mcpherson.csv",
               vehicle_dir() / "dampers" / "rear_multilink.csv"]
        return [*example_files(), customer_limits_file(), *car]

    def run(self, study, params, ctx):
        from ...production.batch import read_batch, run_batch
        from ...production.mounting import read_rim
        records, rim = example_files()
        eol, limit, _ = read_batch(records, params)
        if ctx.quick:
            eol = replace(eol, records=eol.records[:QUICK_TYRES])
            limit = None if limit is None else limit[:QUICK_TYRES]
        batch = run_batch(eol, params, limit, rim=read_rim(rim), nonlinear=0 if ctx.quick else NONLINEAR_TYRES)
        df = batch.tyres
        df.insert(0, "error", "")
        df.insert(0, "status", "ok")
        return df

    def summary(self, study, df, params):
        from ...production.verdicts import CELLS, load_customer_limits
        ok = df[df["status"] == "ok"]
        if ok.empty:
            return {}
        limits = load_customer_limits()
        out = {"synthetic": True, "data_file": "/".join(EXAMPLE), "rim_file": "/".join(RIM),
               "n_tyres": int(len(ok)), "rfv_limit_N": float(ok["rfv_limit_N"].iloc[0]),
               "customer_limits": {m: {"limit": lim.limit, "source": lim.source} for m, lim in limits.items()},
               "scrap_rate": float((ok["factory"] == "scrap").mean()),
               "would_shake_rate": float((ok["customer"] == "would_shake").mean())}
        out.update({f"n_{cell}": int((ok["cell"] == cell).sum()) for cell in CELLS.values()})
        if "twin_check_max_rel_dev" in ok and ok["twin_check_max_rel_dev"].notna().any():
            out["twin_check_tyres"] = int(ok["twin_check_max_rel_dev"].notna().sum())
            out["twin_check_max_rel_dev"] = float(ok["twin_check_max_rel_dev"].max())
        if "severity_opt" in ok:
            head = next(iter(limits))
            out["mounting_headline_metric"] = head
            out["mounting_median_gain_vs_random"] = float(np.median(ok["gain_vs_random"]))
            out["would_shake_rate_mounted_random"] = float(ok["shake_probability_random"].mean())
            out["would_shake_rate_mounted_optimum"] = float((ok["severity_opt"] > 1).mean())
            out[f"mean_{head}_mounted_random"] = float(ok[f"{head}_random_mean"].mean())
            out[f"mean_{head}_mounted_optimum"] = float(ok[f"{head}_opt"].mean())
            if "severity_rule" in ok:
                out["mounting_median_gain_vs_rule"] = float(np.median(ok["gain_vs_rule"]))
                out["would_shake_rate_mounted_rule"] = float((ok["severity_rule"] > 1).mean())
                out[f"mean_{head}_mounted_rule"] = float(ok[f"{head}_rule"].mean())
        return out
