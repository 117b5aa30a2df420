#!/usr/bin/env python3
"""Benchmark: what the cell costs (issue 17, section 6).

    python benchmarks/bench_cell.py [--rows 100000]

Prints, in this process (imports excluded): reading a poses file of ROWS poses in radians and
the same poses in degrees (`q1_deg`, converted exactly), their ratio; drawing 1,000 ur5 position
candidates with and without a workspace that keeps about a third of them, and 200 puma560
plane candidates with a half-space; the tour of 32, 100 and 300 chosen poses (nearest neighbour
+ 2-opt) and how much shorter it is than the candidates' order. Reports only; no assertions.
"""
from __future__ import annotations

import argparse
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import kinident  # noqa: E402
from kinident.design.tour import home_of, joint_metric, path_length, tour  # noqa: E402
from kinident.io import poses_csv  # noqa: E402


def timed(f, repeat: int = 3):
    best, out = float("inf"), None
    for _ in range(repeat):
        t = time.perf_counter()
        out = f()
        best = min(best, time.perf_counter() - t)
    return best, out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--rows", type=int, default=100_000)
    rows = ap.parse_args().rows
    print(f"python {platform.python_version()}, numpy {np.__version__}, {os.cpu_count()} CPUs "
          f"(load average {os.getloadavg()[0]:.2f})")
    Q = np.random.default_rng(0).uniform(-3, 3, (rows, 6))
    with tempfile.TemporaryDirectory() as tmp:
        rad, deg = Path(tmp) / "rad.csv", Path(tmp) / "deg.csv"
        rad.write_text(poses_csv(Q))
        t_write, text = timed(lambda: poses_csv(Q, degrees=[f"q{k}" for k in range(1, 7)]), 1)
        deg.write_text(text)
        t_rad, a = timed(lambda: kinident.experiment("ur5", "position", poses_file=str(rad)), 1)
        t_deg, b = timed(lambda: kinident.experiment("ur5", "position", poses_file=str(deg)), 1)
    same = np.array_equal(a.Q, b.Q)
    print(f"read {rows:,} poses: radians {t_rad:.2f} s, degrees {t_deg:.2f} s (x{t_deg / t_rad:.2f}); "
          f"bit-identical: {same}; writing them in degrees {t_write:.2f} s")
    t0, _ = timed(lambda: kinident.experiment("ur5", "position", poses=1000))
    t1, e = timed(lambda: kinident.experiment("ur5", "position", poses=1000, workspace=["z>=0.2", "x>=-0.3"]))
    print(f"1,000 ur5 position candidates: {1e3 * t0:.1f} ms free, {1e3 * t1:.1f} ms in z>=0.2 and x>=-0.3 "
          f"(x{t1 / t0:.1f})")
    t0, _ = timed(lambda: kinident.experiment("puma560", "plane", poses=200), 1)
    t1, _ = timed(lambda: kinident.experiment("puma560", "plane", poses=200, workspace="x>=0.3"), 1)
    print(f"200 puma560 plane candidates (IK): {t0:.2f} s free, {t1:.2f} s in x>=0.3 (x{t1 / t0:.1f})")
    metric = joint_metric(e.model)
    home, _ = home_of(e.robot, e.model.n)
    for m in (32, 100, 300):
        P = e.Q[:m]
        t, order = timed(lambda: tour(P, home, metric))
        before, after = path_length(P, np.arange(m), home, metric), path_length(P, order, home, metric)
        print(f"tour of {m} poses: {1e3 * t:.1f} ms, {after:.1f} s against {before:.1f} s in the given order "
              f"({100 * (1 - after / before):.0f} % shorter)")


if __name__ == "__main__":
    main()
