"""Time the full-vehicle rows of the chapter-5 studies (issue 6): every non-uniformity and phase at
5 km/h resolution, 5-150 km/h, in parallel over speed points with processes (``map_points``).

Prints the wall time per study and in all, the number of points and the mean wall seconds per point
(baseline: one point alone, serial, measured first in the same run).
Usage:
    python bench/bench_full_vehicle_ch5.py [--jobs 2] [--studies ch5-runout ch5-phase ...] [--speeds 5,80,150]
"""
import argparse
from dataclasses import replace
from functools import partial
import time

from nu_exudyn.params.tyre import load_tyre
from nu_exudyn.studies.definitions import STUDIES
from nu_exudyn.pipeline.executor import map_points
from nu_exudyn.studies.kinds.chapter5 import chapter5_point as _chapter5_point

CH5 = ("ch5-runout", "ch5-stiffness", "ch5-peak", "ch5-harmonic", "ch5-phase")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--studies", nargs="*", default=list(CH5))
    ap.add_argument("--speeds", default="", help="comma-separated speeds [km/h] instead of the study grid")
    a = ap.parse_args(argv)
    tyre = load_tyre("radial_vehicle")
    t0 = time.perf_counter()
    _chapter5_point(tyre, ("full_vehicle", "single_point", "runout", None, 80.0))
    single = time.perf_counter() - t0
    print(f"baseline: one point (runout, 80 km/h) serial: {single:.1f} s")
    total, points = 0.0, 0
    for name in a.studies:
        study = STUDIES[name]
        if a.speeds:
            study = replace(study, speeds_kmh=tuple(float(v) for v in a.speeds.split(",")))
        grid = [p for p in study.grid(False) if p[0] == "full_vehicle"]
        if a.speeds:
            grid = [p[:4] + (v,) for p in {p[:4] for p in grid} for v in study.speeds_kmh]
        t = time.perf_counter()
        rows = map_points(partial(_chapter5_point, tyre), grid, a.jobs, name, None)
        wall = time.perf_counter() - t
        failed = sum(r.get("status") != "ok" for r in rows)
        print(f"{name}: {len(grid)} points, {wall:6.1f} s wall ({failed} failed)")
        total += wall
        points += len(grid)
    print(f"all: {points} points in {total:.1f} s wall with {a.jobs} processes; "
          f"{total / max(points, 1):.2f} s per point, ratio per point / serial single point = "
          f"{total / max(points, 1) / single:.2f}")


if __name__ == "__main__":
    main()
