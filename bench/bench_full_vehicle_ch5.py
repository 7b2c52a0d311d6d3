"""The full car's chapter-5 point by the solved periodic state (issue 15) against the settle-and-window
method, on the same point, in one run.

For each speed (default 80 and 10 km/h; runout 0.9 mm, single-point tyre on the front left):

- ``settle``: the earlier method as it was (rigs/full_vehicle ``method="settle"``: 4 s of settling from
  the standstill car set to the speed, >= 2 s window, 1 ms step, its old 3 % tolerance, one extension);
- ``solve cold``: the new method (``method="solve"``: the twin's periodic solution on the uniform car's
  rolling equilibrium, one shooting step, then revolution by revolution) in a fresh state: nothing in
  memory, an empty cache folder, so it includes the rolling equilibrium at that speed and the twin's
  linearisable car, which a process computes once and shares with every other non-uniformity, phase and
  profile at that speed;
- ``solve disk``: as a new process with the cache folder of the cold run (nothing in memory, the
  equilibrium and the twin's matrices at the speed read from disk);
- ``solve warm``: the same point with both in memory (the cost of each further point at that speed).

Prints wall time, simulated time, the periodicity error reached and the amplitudes of each, and the
ratios settle / solve. ``--studies``: instead, time the full-vehicle rows of chapter-5 studies (every
non-uniformity and phase at the given speeds) serially in one process, where the equilibria are shared.
Usage:
    python bench/bench_full_vehicle_ch5.py [--speeds 80,10] [--nonuniformity runout]
    python bench/bench_full_vehicle_ch5.py --studies ch5-runout ch5-peak --speeds 80
"""
import argparse
import os
import tempfile
import time

from nu_exudyn.models.catalogue import named_nonuniformity
from nu_exudyn.params.tyre import load_tyre
from nu_exudyn.paths import CACHE_ENV
from nu_exudyn.rigs import full_vehicle as fv

OLD_TOLERANCE = 0.03          # the settle-and-window rule's tolerance before issue 15


def _timed(fn):
    t = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t


def _line(label, out, wall):
    return (f"  {label:<11} wall {wall:7.1f} s  simulated {out['simulated_s']:6.2f} s  "
            f"error {100 * out['periodicity_error']:6.2f} % (tol {100 * out['periodicity_tolerance']:.0f} %)  "
            f"Fx_amp {out['Fx_amp_N']:8.2f} N  Fz_amp {out['Fz_amp_N']:8.2f} N  step {1e3 * out['step_s']:.3f} ms")


def _fresh_process(cache_dir=None):
    """Forget what a process keeps (equilibria, the twin's car); ``cache_dir``: the disk cache to use."""
    from nu_exudyn.rigs import full_vehicle_start as fs
    fv._EQUILIBRIA.clear()
    fs._TWINS.clear()
    fs.linear_car.cache_clear()
    os.environ[CACHE_ENV] = str(cache_dir)


def compare(tyre, name, speed_kmh):
    nonuni = named_nonuniformity(name, tyre, None)
    fv._preload("unloaded")          # the K&C preload, once per process: not part of either method
    settle, w_settle = _timed(lambda: fv.straight_run(tyre, nonuni, speed_kmh, method="settle",
                                                      tolerance=OLD_TOLERANCE))
    old_env = os.environ.get(CACHE_ENV)
    with tempfile.TemporaryDirectory() as cache:
        _fresh_process(cache)
        cold, w_cold = _timed(lambda: fv.straight_run(tyre, nonuni, speed_kmh))
        _fresh_process(cache)
        disk, w_disk = _timed(lambda: fv.straight_run(tyre, nonuni, speed_kmh))
        warm, w_warm = _timed(lambda: fv.straight_run(tyre, nonuni, speed_kmh))
    os.environ.pop(CACHE_ENV) if old_env is None else os.environ.__setitem__(CACHE_ENV, old_env)
    print(f"{name} at {speed_kmh:g} km/h")
    print(_line("settle", settle, w_settle))
    print(_line("solve cold", cold, w_cold) + f"  (equilibrium {cold['shared_start_s']:.1f} s simulated)")
    print(_line("solve disk", disk, w_disk))
    print(_line("solve warm", warm, w_warm))
    print(f"  ratio settle / solve: warm {w_settle / w_warm:.1f}x, disk {w_settle / w_disk:.1f}x, "
          f"cold {w_settle / w_cold:.1f}x (wall); simulated {settle['simulated_s'] / warm['simulated_s']:.1f}x warm; "
          f"amplitude change Fx {100 * (warm['Fx_amp_N'] / settle['Fx_amp_N'] - 1):+.2f} %, "
          f"Fz {100 * (warm['Fz_amp_N'] / settle['Fz_amp_N'] - 1):+.2f} %")


def studies(tyre, names, speeds):
    from dataclasses import replace
    from nu_exudyn.studies.definitions import STUDIES
    from nu_exudyn.studies.kinds.chapter5 import chapter5_point
    total, points = 0.0, 0
    for name in names:
        study = replace(STUDIES[name], speeds_kmh=speeds)
        grid = sorted({p[:4] for p in study.grid(False) if p[0] == "full_vehicle"})
        grid = [p + (v,) for p in grid for v in speeds]
        t = time.perf_counter()
        rows = [chapter5_point(tyre, p) for p in grid]
        wall = time.perf_counter() - t
        failed = sum(r.get("status", "ok") != "ok" for r in rows)
        print(f"{name}: {len(grid)} points, {wall:6.1f} s wall ({failed} failed)")
        total, points = total + wall, points + len(grid)
    print(f"all: {points} points in {total:.1f} s wall, {total / max(points, 1):.2f} s per point")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--speeds", default="80,10", help="comma-separated speeds [km/h]")
    ap.add_argument("--nonuniformity", default="runout")
    ap.add_argument("--studies", nargs="*", default=None)
    a = ap.parse_args(argv)
    tyre = load_tyre("radial_vehicle")
    speeds = tuple(float(v) for v in a.speeds.split(","))
    if a.studies:
        studies(tyre, a.studies, speeds)
        return
    for v in speeds:
        compare(tyre, a.nonuniformity, v)


if __name__ == "__main__":
    main()
