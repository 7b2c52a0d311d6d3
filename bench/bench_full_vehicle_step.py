"""The cost of one chapter-5 full-car point with the per-step savings of issue 15 against the settings they
replaced, on the same points, in one run (the rigid ring too).

Each point (runout 0.9 mm, ``rigs.full_vehicle.straight_run``, the solved periodic state) runs warm: the
rolling equilibrium and the twin are computed first and kept, as in a worker after its first point at
that speed. Measured as CPU time (a busy machine inflates wall time, not the work), best of ``--repeat``:

- ``old``: Newton to 1e-8 in the car's runs (``NEWTON_TOLERANCE``), every channel recorded
  (``StraightRunRig.recorded_channels = None``), the standing car built and settled for each point
  (``rolling_car._STANDING`` cleared), BLAS with its default thread count;
- ``new``: the defaults (Newton 1e-5, the rig's channels, the standing car once per process, BLAS on one
  thread as in the point workers, ``pipeline.executor``).

Prints, per point, both times, the ratio old / new, the steps, and the change of the hub amplitudes and
of the periodicity error. The Python savings that have no old path left (plain floats in the tyre step
and the strut, the tyre's Fz alone in the vertical spring) are in both.
With ``--baseline-src DIR`` (another checkout's ``src``, e.g. the main branch's) it instead compares the
per-step CPU of this source tree against that one on the same points, in one run: each point runs in a
fresh process per tree (the two trees alternating ``--rounds`` times, best of each), warm (the rolling
start computed first), over ``--revs`` wheel revolutions from the same start, and its recorded channels are
compared between the trees (max relative difference, hub amplitudes; each tree with its own result cache); ``--manoeuvre`` adds a straight ABS stop
(``manoeuvre_tests.point_braking``, 50 km/h, braking from 1 s to the end, 3 s: the stop and the car at rest), its CPU inside ``RollingCar.run`` and its metrics.

Usage:
    python bench/bench_full_vehicle_step.py [--points 10:single_point,80:single_point,150:single_point,80:rigid_ring]
                                            [--repeat 2]
    python bench/bench_full_vehicle_step.py --baseline-src /work/main/src [--points ...] [--revs 4] [--rounds 3]
                                            [--manoeuvre]
"""
import argparse
import json
import math
import os
from pathlib import Path
import pickle
import subprocess
import sys
import tempfile
import time

import numpy as np

from threadpoolctl import threadpool_limits

from nu_exudyn.models.catalogue import named_nonuniformity
from nu_exudyn.params.tyre import load_tyre
from nu_exudyn.rigs import full_vehicle as fv
from nu_exudyn.vehicle import rolling_car

NEW = {"tolerance": fv.NEWTON_TOLERANCE, "record": fv.StraightRunRig.recorded_channels}
OLD_TOLERANCE = 1e-8      # RollingCar.run's default, the car's runs before


def _point(tyre, nu, speed_kmh, tyre_model, old: bool):
    fv.NEWTON_TOLERANCE = OLD_TOLERANCE if old else NEW["tolerance"]
    fv.StraightRunRig.recorded_channels = None if old else NEW["record"]
    if old:
        rolling_car._STANDING.clear()
    c = time.process_time()
    if old:
        out = fv.straight_run(tyre, nu, speed_kmh, tyre_model=tyre_model)
    else:
        with threadpool_limits(limits=1):
            out = fv.straight_run(tyre, nu, speed_kmh, tyre_model=tyre_model)
    return out, time.process_time() - c


def _worker(kind, speed_kmh, tyre_model, revs, out_path):
    """One point in this process (the tree on sys.path): CPU per step of the timed runs, channels to ``out_path``."""
    from nu_exudyn.vehicle.rolling_car import RollingCar
    spent = {"cpu": 0.0, "steps": 0}
    run = RollingCar.run

    def timed(self, *args, **kw):
        c = time.process_time()
        res = run(self, *args, **kw)
        spent["cpu"] += time.process_time() - c
        spent["steps"] += len(res["time"]) * kw.get("record_every", 1)
        return res
    with threadpool_limits(limits=1):
        if kind == "manoeuvre":
            from nu_exudyn.studies import manoeuvre_tests as mt
            mt.point_braking("unloaded", speed_kmh, mt.Timing(1.0, 3.0))          # the standing car, once
            RollingCar.run = timed
            out = mt.point_braking("unloaded", speed_kmh, mt.Timing(1.0, 3.0))
            channels = {f"metric {q}": np.array([v]) for q, v, _ in out["metrics"]}
            channels.update({f"row {q}": np.array([y for q_, _, y, *_ in out["rows"] if q_ == q])
                             for q in {r[0] for r in out["rows"]}})
        else:
            tyre = load_tyre("radial_vehicle")
            rig = fv.StraightRunRig(tyre, named_nonuniformity("runout", tyre, None), speed_kmh, tyre_model=tyre_model)
            state, _, Omega = rig.start()
            T = 2 * math.pi / Omega
            best = None
            for _ in range(2):
                spent.update(cpu=0.0, steps=0)
                RollingCar.run = timed
                res = rig.run(revs * T, state, T)
                RollingCar.run = run
                best = spent["cpu"] / spent["steps"] if best is None else min(best, spent["cpu"] / spent["steps"])
            spent.update(cpu=best, steps=1)
            channels = {k: np.asarray(res[k]) for k in res.channels}
    with open(out_path, "wb") as f:
        pickle.dump(channels, f)
    print(json.dumps({"cpu_per_step_s": spent["cpu"] / spent["steps"]}))


def _compare(base, new) -> tuple:
    """(max relative difference over the channels, each scaled by its largest magnitude; hub pp ratios - 1)."""
    worst = 0.0
    for k, x in base.items():
        y = new[k]
        if x.shape != y.shape:
            return math.inf, {}
        scale = np.max(np.abs(x)) if x.size else 0.0
        if scale > 0.0:
            worst = max(worst, float(np.nanmax(np.abs(y - x)) / scale))
    hub = {k: float(np.ptp(new[k]) / np.ptp(base[k]) - 1.0) for k in base if k.startswith("hub_")}
    return worst, hub


def against_baseline(a):
    """Per-step CPU of this tree / the baseline's, in alternating fresh processes (see the module docstring)."""
    own = str(Path(__file__).resolve().parents[1] / "src")
    items = [("point", *item.split(":")) for item in a.points.split(",")]
    if a.manoeuvre:
        items.append(("manoeuvre", "50", "-"))
    with tempfile.TemporaryDirectory() as tmp:
        for kind, v, tm in items:
            best, outs = {}, {}
            for r in range(a.rounds):
                for tree, src in (("base", a.baseline_src), ("new", own)):
                    path = os.path.join(tmp, f"{tree}.pkl")
                    # each tree its own result cache: its starts computed by itself in the first round (an
                    # equilibrium stored by an earlier process (here a test run) differed from a fresh one within
                    # the periodicity tolerance) and kept for the next rounds
                    env = {**os.environ, "PYTHONPATH": src, "NU_EXUDYN_CACHE": os.path.join(tmp, f"cache-{tree}")}
                    line = subprocess.run([sys.executable, __file__, "--worker", kind, v, tm, str(a.revs), path],
                                          env=env, check=True, capture_output=True, text=True).stdout.splitlines()[-1]
                    cpu = json.loads(line)["cpu_per_step_s"]
                    best[tree] = min(best.get(tree, math.inf), cpu)
                    with open(path, "rb") as f:
                        outs[tree] = pickle.load(f)
            worst, hub = _compare(outs["base"], outs["new"])
            hubs = "  ".join(f"{k} pp {1e2 * d:+.2e} %" for k, d in hub.items())
            print(f"{kind:9s} {float(v):5.0f} km/h {tm:<12} per step: base {1e3 * best['base']:.4f} ms  "
                  f"new {1e3 * best['new']:.4f} ms  new/base {best['new'] / best['base']:.3f}  "
                  f"max rel. channel difference {worst:.2e}  {hubs}", flush=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", default="10:single_point,80:single_point,150:single_point,80:rigid_ring")
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--baseline-src", help="another tree's src: per-step CPU of this tree against it")
    ap.add_argument("--revs", type=float, default=4.0, help="wheel revolutions timed per point (--baseline-src)")
    ap.add_argument("--rounds", type=int, default=3, help="alternations of the two trees (--baseline-src)")
    ap.add_argument("--manoeuvre", action="store_true", help="and a straight ABS stop (--baseline-src)")
    ap.add_argument("--worker", nargs=5, help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    if a.worker:
        kind, v, tm, revs, path = a.worker
        return _worker(kind, float(v), tm, float(revs), path)
    if a.baseline_src:
        return against_baseline(a)
    tyre = load_tyre("radial_vehicle")
    nu = named_nonuniformity("runout", tyre, None)
    fv._preload("unloaded")
    total = {False: 0.0, True: 0.0}
    try:
        for item in a.points.split(","):
            v, tm = item.split(":")
            v = float(v)
            _point(tyre, nu, v, tm, old=False)           # the equilibrium and the twin at this speed, kept
            best = {}
            for old in (True, False):
                for _ in range(a.repeat):
                    out, cpu = _point(tyre, nu, v, tm, old)
                    if old not in best or cpu < best[old][1]:
                        best[old] = (out, cpu)
            (o, c_old), (n, c_new) = best[True], best[False]
            total[True] += c_old
            total[False] += c_new
            print(f"{v:5.0f} km/h {tm:<12} old {c_old:6.2f} s  new {c_new:6.2f} s  ratio old/new {c_old / c_new:4.2f}  "
                  f"steps {o['steps']}/{n['steps']}  Fz_pp {n['Fz_pp_N']:.3f} N ({1e2 * (n['Fz_pp_N'] / o['Fz_pp_N'] - 1):+.4f} %)  "
                  f"Fx_pp {n['Fx_pp_N']:.3f} N ({1e2 * (n['Fx_pp_N'] / o['Fx_pp_N'] - 1):+.4f} %)  "
                  f"periodicity {o['periodicity_error']:.5f} -> {n['periodicity_error']:.5f}", flush=True)
    finally:
        fv.NEWTON_TOLERANCE, fv.StraightRunRig.recorded_channels = NEW["tolerance"], NEW["record"]
    print(f"all points: old {total[True]:.2f} s, new {total[False]:.2f} s CPU, ratio old/new {total[True] / total[False]:.2f}")


if __name__ == "__main__":
    main()
