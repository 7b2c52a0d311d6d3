"""Time `nu-report all` twice with one fresh cache: the first run simulates everything, the second has
nothing to simulate. Prints both wall times, their ratio (goal < 0.10) and the first run's per-study
breakdown. Usage:
    python bench/bench_cache.py [--quick] [--jobs N] [--keep DIR]
"""
import argparse
import json
from pathlib import Path
import subprocess
import sys
import tempfile
import time


def run_all(out: Path, cache: Path, quick: bool, jobs):
    cmd = [sys.executable, "-m", "nu_exudyn.cli", "all", "--out", str(out), "--cache-dir", str(cache)]
    cmd += ["--quick"] if quick else []
    cmd += ["--jobs", str(jobs)] if jobs else []
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True)
    lines = []
    for line in proc.stdout:            # echoed as studies finish: a long run shows where it is
        lines.append(line)
        print(f"  {time.perf_counter() - t0:7.1f} s | {line}", end="", flush=True)
    wall = time.perf_counter() - t0
    if proc.wait() != 0:
        sys.exit(f"nu-report all failed ({proc.returncode})")
    return wall, "".join(lines)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true")
    p.add_argument("--jobs", type=int, default=None)
    p.add_argument("--keep", type=Path, default=None, help="work in this folder and keep it")
    args = p.parse_args()
    base = args.keep or Path(tempfile.mkdtemp(prefix="bench_cache."))
    out, cache = base / "reports", base / "cache"
    first, log1 = run_all(out, cache, args.quick, args.jobs)
    summaries = [json.loads(f.read_text()) for f in sorted(out.glob("*/summary.json"))]
    second, log2 = run_all(out, cache, args.quick, args.jobs)
    cached = log2.count("(from cache)")
    print(f"grid: {'quick' if args.quick else 'standard'}, jobs: {args.jobs or 'all cores'}, folder: {base}")
    print(f"first run (simulates):   {first:8.1f} s")
    print(f"second run (all cached): {second:8.1f} s   studies from cache: {cached}/{len(summaries)}")
    print(f"ratio second/first: {second / first:.3f}  (goal < 0.10)")
    print("per study, first run (simulation only):")
    for s in sorted(summaries, key=lambda s: -s["wall_s"]):
        print(f"  {s['study']:28s} {s['points']:5d} points {s['failed_points']:3d} failed {s['wall_s']:8.1f} s")
    sim = sum(s["wall_s"] for s in summaries)
    print(f"  {'(figures, report, PDF, start-up)':28s} {'':22s} {first - sim:8.1f} s")


if __name__ == "__main__":
    main()
