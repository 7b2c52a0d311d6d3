"""Kind ``production_montecarlo``: the committed (synthetic) example population through both judges, the
factory's low-speed RFV and the customer's predicted vibration at 80-120 km/h (production.montecarlo).

The table is one row per tyre, its judged quantities and verdicts (the drawn phasors stay in the CLI's
Parquet); the summary carries the shares with their Wilson intervals. Quick: 10^4 tyres, full: the file's n.
"""
from dataclasses import replace

from ...paths import vehicle_dir
from .base import StudyKind

QUICK_N = 10_000
EXAMPLE_SPEC = ("production", "example_population.toml")
_DROP = ("chunk",)


def example_spec_path():
    return vehicle_dir().joinpath(*EXAMPLE_SPEC)


def _spec(study, quick, tyre=None):
    from ...production.spec import load_spec
    spec = load_spec(example_spec_path())
    spec = replace(spec, tyre=tyre) if tyre else spec
    return spec.with_run(min(QUICK_N, spec.n) if quick else spec.n)


class ProductionMonteCarlo(StudyKind):
    name = "production_montecarlo"
    report_part = "production"
    figure = "production_montecarlo"
    caption = "production_montecarlo"

    def grid(self, study, quick):
        return [QUICK_N if quick else "spec n"]

    def files(self, study):
        return [example_spec_path()]

    def run(self, study, params, ctx):
        from ...production.montecarlo import run
        table, _, _ = run(_spec(study, ctx.quick, ctx.tyre))
        keep = [c for c in table.columns if c not in _DROP and not c.endswith(("_phase_rad",))
                and not c.startswith(("runout_", "stiffness_", "unbalance_"))]
        df = table[keep].copy()
        df.insert(0, "error", "")
        df.insert(0, "status", "ok")
        return df

    def summary(self, study, df, params):
        from ...production.montecarlo import shares
        from ...production.spec import load_spec
        spec = load_spec(example_spec_path())
        rows = shares(df, spec)
        out = {"spec_file": "/".join(("vehicle",) + EXAMPLE_SPEC), "synthetic": bool(spec.synthetic),
               "tyres": int(len(df)), "factory_kmh": float(spec.factory_kmh),
               "customer_kmh": [float(v) for v in spec.customer_kmh],
               "factory_limits": {k: float(v) for k, v in spec.factory_limits.items()},
               "customer_limits": {k: float(v) for k, v in spec.customer_limits.items()},
               "limits_source": spec.limits_source, "ci": "Wilson score, 95 %",
               "lift_off_tyres": int(df["lift_off"].astype(bool).sum()),
               "shares": [{"quantity": r.quantity, "description": r.description, "count": int(r.count),
                           "of": int(r.of), "share": float(r.share), "ci_low": float(r.ci_low),
                           "ci_high": float(r.ci_high)} for r in rows.itertuples()]}
        for r in rows.itertuples():
            if r.quantity in ("scrapped", "shakes", "scrapped_but_fine", "passed_but_shakes"):
                out[f"share_{r.quantity}"] = float(r.share)
        return out
