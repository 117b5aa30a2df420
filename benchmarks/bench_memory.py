#!/usr/bin/env python3
"""Benchmark: peak memory and time of `analyze` (no finite-move checks) against the number of poses.

    python benchmarks/bench_memory.py [--counts 10000,100000,1000000] [--method position]

Each size runs in a fresh subprocess: random valid poses are made (`experiment(..., poses=N)`),
then `analyze(exp, profiles=False)` is timed, and the process's peak resident set size
(ru_maxrss) is read before and after the analysis. The analysis folds the Jacobian chunk by
chunk into a triangular factor (kinident/analysis/factor.py), so its memory beyond the poses
themselves should stay flat while its time grows linearly. Prints the figures and the ratios
against the smallest size. Reports only; no assertions.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

CHILD = r"""
import json, resource, sys, time
sys.path.insert(0, {root!r})
from kinident import analyze, experiment
n, method = {n}, {method!r}
t0 = time.perf_counter()
exp = experiment("puma560", method, poses=n, seed=0)
t1 = time.perf_counter()
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
a = analyze(exp, profiles=False)
t2 = time.perf_counter()
after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(json.dumps({{"poses_s": t1 - t0, "analyze_s": t2 - t1, "rss_before_mb": before / 1024,
                  "rss_peak_mb": after / 1024, "rank": a.rank, "complete_rank": a.complete_rank}}))
"""


def run(n: int, method: str) -> dict:
    code = CHILD.format(root=str(ROOT), n=n, method=method)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--counts", default="10000,100000,1000000")
    ap.add_argument("--method", default="position")
    args = ap.parse_args(argv)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"analyze(puma560, {args.method!r}, profiles=False); fresh subprocess per size; load average {load:.1f}")
    print(f"{'poses':>9} {'make poses':>11} {'analyze':>9} {'per pose':>9} {'RSS before':>11} {'RSS peak':>9} "
          f"{'growth':>7}  rank/complete")
    first = None
    for n in (int(c) for c in args.counts.split(",")):
        r = run(n, args.method)
        grow = r["rss_peak_mb"] - r["rss_before_mb"]
        first = first or (n, r)
        print(f"{n:>9,} {r['poses_s']:>10.2f}s {r['analyze_s']:>8.2f}s {r['analyze_s'] / n * 1e6:>7.2f}µs "
              f"{r['rss_before_mb']:>9.0f}MB {r['rss_peak_mb']:>7.0f}MB {grow:>5.0f}MB  "
              f"{r['rank']}/{r['complete_rank']}")
    n0, r0 = first
    print(f"time per pose relative to {n0:,} poses is the linearity check; the RSS growth during the "
          "analysis is what the chunked factor holds (the poses are in 'RSS before').")


if __name__ == "__main__":
    main()
