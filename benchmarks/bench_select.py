#!/usr/bin/env python3
"""Benchmark: optimal pose selection (`identify poses`).

    python benchmarks/bench_select.py [--repeat 3] [--seed 0]

Prints, for puma560:

  * 30 poses from 1,000 candidates (methods pose and position): the five indices of the chosen
    set against the median and best of 100 random sets, and the D-efficiency against the
    continuous D-optimal bound (target >= 0.97);
  * 30 poses from 5,000 candidates, end to end (candidates, selection, summary and poses file;
    target <= 2 s): in-process median of --repeat runs, and one run as a fresh process
    (interpreter start and imports included);
  * fixed-point, 32 poses: how far the chosen poses' tips are from the common point on the
    nominal model (target <= 1e-9 m);
  * the exchange against the plain algorithm (greedy, then Fedorov's exchange taking the best
    pair swap each step, written here independently with direct log-determinants), 30 of
    1,000, seeds 0-4: the D-efficiency of both against the same continuous bound (issue 8:
    the plain one must never be higher);
  * the peak memory of a selection (a fresh process per size) against the estimate that
    `identify poses --candidates N` checks before it starts;
  * the time of each stage for one 5,000-candidate run.

Times are wall-clock and CPU (user + system): on a shared machine the wall time also counts
the other processes, the CPU time does not. Reports only; no assertions.
"""
from __future__ import annotations

import argparse
import os
import platform
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))  # the plain baseline lives with the test that uses it

from kinident import experiment  # noqa: E402
from kinident.blas import single_thread_blas  # noqa: E402
from kinident.cli import main as main_cli  # noqa: E402
from kinident.design import select as sel  # noqa: E402
from kinident.design.memory import bytes_per_candidate  # noqa: E402
from kinident.kinematics import tool_points  # noqa: E402
from plain_fedorov import blocks, exact_logdet, plain  # noqa: E402

TARGET_EFF = 0.97
TARGET_SECONDS = 2.0
TARGET_POINT = 1e-9

CLI = "import sys; sys.path.insert(0, {root!r}); from kinident.cli import main; sys.exit(main(sys.argv[1:]))"


def cands(method: str, n: int, seed: int):
    return experiment("puma560", method, poses=n, seed=seed)


def run_cli(argv) -> int:
    return main_cli(argv)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    print(f"python {platform.python_version()}, numpy {np.__version__}, {platform.machine()}, "
          f"{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.1f}" if hasattr(os, "getloadavg") else "")

    print("\n30 poses from 1,000 candidates (puma560, criterion O1)")
    print(f"{'method':10s} {'base p':>6s} {'O1 chosen':>10s} {'median':>9s} {'best':>9s} "
          f"{'D-eff':>7s} {'certified':>9s} {'target':>7s} {'time':>7s}")
    for method in ("pose", "position"):
        c = cands(method, 1000, args.seed)
        t = time.perf_counter()
        s = sel.choose(c, 30, "O1", seed=args.seed)
        dt = time.perf_counter() - t
        print(f"{method:10s} {len(s.base_names):6d} {s.indices_chosen['O1']:10.5f} {s.random_median['O1']:9.5f} "
              f"{s.random_best['O1']:9.5f} {s.d_efficiency:7.4f} {s.d_efficiency_certified:9.4f} "
              f"{'>= ' + str(TARGET_EFF):>7s} {dt:6.2f}s")
        for k in ("O2", "O3", "O4", "O5"):
            print(f"{'':10s} {k:>6s} {s.indices_chosen[k]:10.5g} {s.random_median[k]:9.5g} {s.random_best[k]:9.5g}")

    print(f"\n30 poses from 5,000 candidates, end to end (target <= {TARGET_SECONDS:g} s)")
    with tempfile.TemporaryDirectory() as tmp:
        for method in ("pose", "position", "fixed-point"):
            argv = ["poses", "puma560", "--method", method, "--candidates", "5000", "--count", "30",
                    "--seed", str(args.seed), "--output", f"{tmp}/s.md", "--poses-out", f"{tmp}/p.csv"]
            times = []
            for _ in range(args.repeat):
                t = time.perf_counter()
                rc = run_cli(argv)
                times.append(time.perf_counter() - t)
            t = time.perf_counter()
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            proc = subprocess.run([sys.executable, "-c", CLI.format(root=str(ROOT)), *argv], capture_output=True)
            fresh = time.perf_counter() - t
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
            eff = next((ln for ln in Path(f"{tmp}/s.md").read_text().splitlines() if "D-efficiency" in ln), "")
            print(f"{method:12s} in-process median {np.median(times):5.2f} s (min {min(times):.2f}), fresh process "
                  f"{fresh:5.2f} s wall, {cpu:5.2f} s CPU, exit {rc}/{proc.returncode}; {eff.split(':')[-1].strip()}")

        print(f"\nfixed-point, 32 poses from 1,000 candidates (target <= {TARGET_POINT:g} m)")
        run_cli(["poses", "puma560", "--method", "fixed-point", "--count", "32", "--seed", str(args.seed),
                 "--output", f"{tmp}/fp.md", "--poses-out", f"{tmp}/fp.csv"])
        setup = experiment("puma560", "fixed-point", poses_file=f"{tmp}/fp.csv")
        p, *_ = tool_points(setup.model, setup.Q, setup.model.values, setup.rod)
        print(f"{setup.n_poses} poses; largest tip distance from their mean {np.abs(p - p.mean(0)).max():.2e} m, "
              f"from the nominal point {np.abs(p - np.array([0.6, -0.4, 0.3])).max():.2e} m")

    print("\nexchange against plain greedy + Fedorov (best pair swap), 30 of 1,000, D-efficiency to the same bound")
    print(f"{'method':12s} {'seed':>4s} {'identify':>9s} {'plain':>9s} {'ratio':>8s}")
    for method in ("position", "fixed-point", "pose"):
        for seed in range(5):
            c = cands(method, 1000, seed)
            s = sel.choose(c, 30, "O1", seed=seed, n_random=0)
            A, pb = blocks(c, s.base_names)
            ours, theirs = exact_logdet(A, pb, s.indices), exact_logdet(A, pb, plain(A, pb, 30))
            ratio = float(np.exp((theirs - ours) / pb))
            print(f"{method:12s} {seed:4d} {s.d_efficiency:9.4f} {s.d_efficiency * ratio:9.4f} {1 / ratio:8.5f}")

    print("\npeak memory of a selection (fresh process; 30 poses) against the estimate checked before it starts")
    for method in ("pose", "fixed-point"):
        peaks = {}
        for n in (2000, 16000):
            code = MEM.format(root=str(ROOT), method=method, n=n)
            out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True).stdout.split()
            peaks[n] = (int(out[0]), int(out[1]))
        per = (peaks[16000][1] - peaks[2000][1]) * 1024 / 14000
        e = cands(method, 2, 0)
        est = bytes_per_candidate(e.rows_per_pose, len(e.names), len(e.unknowns))
        print(f"{method:12s} peak RSS {peaks[2000][1] / 1024:6.0f} MB (2,000), {peaks[16000][1] / 1024:6.0f} MB "
              f"(16,000): {per / 1e3:5.1f} kB per candidate; estimate {est / 1e3:5.1f} kB ({est / per:.2f}x)")

    print("\nstages of one selection, pose, 5,000 candidates, 30 poses (the steps of select_poses)")
    clock = [time.perf_counter(), time.process_time()]

    def lap(what):
        now, cpu = time.perf_counter(), time.process_time()
        print(f"  {what:44s} {now - clock[0]:6.3f} s wall {cpu - clock[1]:6.3f} s CPU")
        clock[:] = [now, cpu]

    c = cands("pose", 5000, args.seed)
    lap("candidates (experiment(..., poses=5000))")
    with single_thread_blas():
        cand = sel.prepare_candidates(c)
        lap("Jacobian, scaling, base set")
        des = sel.continuous_design(cand)
        lap("continuous design (Titterington)")
        prefix, _ = sel.greedy_rank(cand)
        pool = sel.search_pool(cand, des, 30, prefix)
        sel._best_of_starts(cand, prefix, 30, "O1", des, pool, None)
        lap(f"greedy + exchange from every start (pool {pool.size})")
        rng = np.random.default_rng(np.random.SeedSequence([args.seed, 1]))
        sel.exact_sigma_batch(cand, sel.random_sets(cand, 30, sel.RANDOM_SETS, rng))
        lap("100 random sets")


MEM = ("import sys, resource; sys.path.insert(0, {root!r}); from kinident.design import select_poses; "
       "b = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss; "
       "select_poses('puma560', {method!r}, count=30, poses={n}, n_random=0); "
       "print(b, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)")


if __name__ == "__main__":
    main()
